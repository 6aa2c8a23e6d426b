//! Freestanding proof for rttf-core.
//!
//! * `#![no_std]`, `#![no_main]`: if anything in the dependency graph pulled in `std`, the
//!   build would fail with "duplicate lang item `panic_impl`".
//! * The panic handler calls `rttf_panic_path_survived`,
//!   which is defined nowhere: the link fails while any panic path reachable
//!   from `main` survives optimisation. The build succeeding is the proof.
//! * At run time it streams a 20 g square wave through the evaluator and
//!   exits 0 only if the time to 127 mm matches the closed form
//!   `t = sqrt(2 delta / A)` = 35.9867 ms to 1 us, and if every built-in
//!   fire algorithm ([`rttf_core::sensing`]), fed by the evaluator through a
//!   latched `Sensor` (faults included), fires on it.
//!
//! Build with `cargo build --release` only: a debug build keeps panic paths
//! (and the host's precompiled `core` wants an unwinder), so it cannot link.
#![no_std]
#![no_main]

use rttf_core::sensing::{Algorithm, AlgorithmKind, Sensor};
use rttf_core::{Config, Evaluator};

unsafe extern "C" {
    /// Never defined: a reference to it that survives optimisation fails the link.
    fn rttf_panic_path_survived() -> !;
}

fn evaluate() -> bool {
    let config = Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.1524]);
    let Ok(mut ev) = Evaluator::new(&config) else {
        return false;
    };
    // Both entry points: one sample at a time, and blocks.
    let mut i = 0u32;
    while i < 1000 {
        // Opaque to the optimiser, so the loop is not folded away.
        ev.step(core::hint::black_box(-20.0));
        i += 1;
    }
    let block = [-20.0_f32; 100];
    for _ in 0..10 {
        ev.step_block(core::hint::black_box(&block));
    }
    ev.report_gap(core::hint::black_box(3));
    ev.step(core::hint::black_box(f32::NAN));
    let expected = 0.035_986_7_f32;
    match ev.clearance(0).and_then(|r| r.t_clearance_s) {
        Some(t) => (t - expected).abs() < 1.0e-6 && ev.faults().nan == 1,
        None => false,
    }
}

/// Every built-in fire algorithm, configured by name and by a parameter
/// set, through a latched sensor on a 20 g square wave with a NaN sample
/// and a gap: each must fire.
fn sense() -> bool {
    for kind in AlgorithmKind::ALL {
        let mut algorithm = Algorithm::new(core::hint::black_box(kind));
        let Some(first) = kind.params().first() else {
            return false;
        };
        if algorithm
            .set(first.name, core::hint::black_box(first.default))
            .is_err()
        {
            return false;
        }
        let Ok(mut ev) = Evaluator::new(&Config::<1>::new(1.0e-4)) else {
            return false;
        };
        let mut sensor = Sensor::new(algorithm);
        let mut i = 0u32;
        while i < 1000 {
            let x = if i == 500 { f32::NAN } else { -20.0 };
            ev.step(core::hint::black_box(x));
            if i == 600 {
                ev.report_gap(core::hint::black_box(7));
            }
            sensor.update(&ev);
            i += 1;
        }
        if !sensor.fired() {
            return false;
        }
    }
    true
}

/// Entry point, called by the C start files (there is no Rust runtime).
#[unsafe(no_mangle)]
pub extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    if evaluate() && sense() { 0 } else { 1 }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: never executed: the symbol is undefined, so a build that still
    // references this handler fails to link.
    unsafe { rttf_panic_path_survived() }
}
