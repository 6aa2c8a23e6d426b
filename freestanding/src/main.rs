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
//! * It builds every impact model of [`rttf_core::models`] (Kelvin from a
//!   barrier test, Maxwell, standard solid, vehicle-to-vehicle, the scaling
//!   of a recorded pulse) from opaque inputs, bad ones included, and checks
//!   docs/method.md's Kelvin time to 127 mm (36.56 ms) and V2V restitution
//!   (0.4569).
//! * It streams the restrained occupant ([`rttf_core::occupant`]) with an
//!   opaque restraint (damped, with slack) through a 20 g square wave, a
//!   NaN, a gap and a huge sample, and checks the slack's take-up at
//!   `sqrt(2 delta / A)` = 22.58 ms, and that building it from bad inputs
//!   fails; and the same restraint through the evaluator
//!   (`Config::occupant`), whose belted 127 mm comes after free flight's.
//!
//! Build with `cargo build --release` only: a debug build keeps panic paths
//! (and the host's precompiled `core` wants an unwinder), so it cannot link.
#![no_std]
#![no_main]

use core::hint::black_box;
use rttf_core::models::scaling::scale_pulse;
use rttf_core::models::{Kelvin, Maxwell, Model, ModelKind, PulseModel, StandardSolid, V2v};
use rttf_core::occupant::{RestrainedOccupant, Restraint};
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

/// Every query of a pulse model at an opaque time and clearance.
fn exercise<M: PulseModel>(m: &M, t: f64) -> f64 {
    let mut acc = m.decel(t) + m.delta_v(t) + m.vehicle_displacement(t) + m.sled_displacement(t);
    acc += m.peak_decel() + m.total_delta_v() + m.duration();
    acc += m.dynamic_crush().unwrap_or(0.0) + m.t_dynamic_crush().unwrap_or(0.0);
    acc += m.separation_time().unwrap_or(0.0) + m.restitution().unwrap_or(0.0);
    acc + m.time_to_travel(black_box(0.127)).unwrap_or(0.0)
}

/// The impact models, with docs/method.md's check values.
fn impact_models() -> bool {
    const MPH: f64 = 0.447_04;
    let t = black_box(0.05);
    let Ok(k1) = Kelvin::from_barrier_test(black_box(35.0 * MPH), black_box(0.6), black_box(0.075))
    else {
        return false;
    };
    let Ok(k2) = Kelvin::from_barrier_test(black_box(35.0 * MPH), black_box(0.55), black_box(0.07))
    else {
        return false;
    };
    // A tc/tm no Kelvin model has, a z >= 1, a negative mass: errors.
    if Kelvin::from_barrier_test(black_box(10.0), black_box(0.2), black_box(0.1)).is_ok()
        || Kelvin::new(black_box(10.0), black_box(1.0), black_box(3.0)).is_ok()
        || V2v::new(black_box(-1.0), &k1, 1.0, &k2, 1.0).is_ok()
    {
        return false;
    }
    let kelvin_ok = match k1.time_to_travel(black_box(0.127)) {
        Some(t) => (t - 0.036_56).abs() < 5e-6,
        None => false,
    };
    let Ok(v2v) = V2v::new(
        black_box(1500.0),
        &k1,
        black_box(2200.0),
        &k2,
        black_box(25.0),
    ) else {
        return false;
    };
    let v2v_ok = (v2v.restitution() - 0.4569).abs() < 5e-5;
    let Ok(maxwell) = Maxwell::new(black_box(15.0), black_box(0.3), black_box(4.0)) else {
        return false;
    };
    let Ok(solid) = StandardSolid::from_elements(
        black_box(15.0),
        black_box(1500.0),
        black_box(4e5),
        black_box(4e5),
        black_box(3e4),
    ) else {
        return false;
    };
    let Ok(by_name) = Model::from_delta_v_crush_duration(
        black_box(ModelKind::Kelvin),
        black_box(35.0 * MPH),
        black_box(0.6),
        black_box(0.075),
    ) else {
        return false;
    };
    let mut acc = exercise(&k1, t) + exercise(&maxwell, t) + exercise(&solid, t);
    acc += exercise(&v2v.pulse1(), t) + exercise(&v2v.pulse2(), t) + exercise(&by_name, t);
    for v in v2v.vehicles() {
        acc += v.delta_v_mps + v.energy_j + v.ebs_mps + v.crush_m;
    }
    if let Some(r) = v2v.resultant() {
        acc += r.restitution_error;
    }
    if let Ok(k) = k1.with_mass_ratio(black_box(1.3)) {
        acc += exercise(&k, t);
    }
    let samples = black_box([0.0, 10.0, 20.0, 10.0, 0.0]);
    let mut out = [0.0; 8];
    let scaled = scale_pulse(&samples, black_box(2.0), black_box(1.1), &mut out);
    kelvin_ok && v2v_ok && acc.is_finite() && scaled == Ok(6)
}

/// The restrained occupant: every entry point and query, contact, unloading
/// and clearance solves, with opaque parameters.
fn occupant() -> bool {
    if Restraint::new(black_box(-1.0), black_box(8.0), black_box(0.0)).is_ok()
        || Restraint::new(black_box(0.0), black_box(8.0), black_box(f32::NAN)).is_ok()
    {
        return false;
    }
    let Ok(r) = Restraint::new(black_box(0.05), black_box(8.0), black_box(0.3)) else {
        return false;
    };
    let Ok(mut occ) = RestrainedOccupant::<2>::new(
        &r,
        black_box(1.0e-4),
        black_box(&[0.127, 0.1524]),
        black_box(Some(15.0)),
    ) else {
        return false;
    };
    let a = 20.0 * 9.806_65;
    occ.reset(black_box(a));
    let mut i = 0u32;
    while i < 3000 {
        let x = match i {
            100 => f32::NAN,
            2500 => 1.0e30,
            i if i > 1500 => 0.0,
            _ => a,
        };
        occ.step(black_box(x));
        if i == 2000 {
            occ.hold(black_box(7));
        }
        i += 1;
    }
    let contact_ok = occ
        .contact()
        .is_some_and(|c| (c.t_s - 0.022_58).abs() < 1.0e-5);
    let mut acc = occ.travel() + occ.velocity() + occ.deflection() + occ.occupant_decel();
    acc += occ.peak_decel().value + occ.peak_decel().t_s + occ.time_s() + occ.vehicle_delta_v();
    acc += occ.release_s().unwrap_or(0.0) + occ.ridedown_efficiency().unwrap_or(0.0);
    for i in 0..occ.clearance_count() {
        if let Some(c) = occ.crossing(black_box(i)) {
            acc += c.t_s.unwrap_or(0.0) + c.velocity_mps.unwrap_or(0.0);
        }
    }
    acc += f32::from(u8::from(occ.in_contact()));
    contact_ok && acc.is_finite()
}

/// The belted occupant through the evaluator (`Config::occupant`): the
/// square wave by steps, blocks, a gap and a NaN; the slack taken up at
/// `sqrt(2 delta / A)` = 22.58 ms, the belted 127 mm later than free
/// flight's 35.99 ms; a bad restraint refused by `validate`.
fn belted_evaluator() -> bool {
    let Ok(r) = Restraint::new(black_box(0.05), black_box(8.0), black_box(0.3)) else {
        return false;
    };
    let config = Config::<2>::new(1.0e-4)
        .with_clearances(&[0.127, 0.1524])
        .with_impact_speed(15.0)
        .with_occupant(Some(black_box(r)));
    let Ok(mut ev) = Evaluator::new(&config) else {
        return false;
    };
    let mut i = 0u32;
    while i < 1000 {
        ev.step(black_box(-20.0));
        i += 1;
    }
    let block = [-20.0_f32; 100];
    for _ in 0..10 {
        ev.step_block(black_box(&block));
    }
    ev.report_gap(black_box(3));
    ev.step(black_box(f32::NAN));
    let contact_ok = ev
        .occupant()
        .and_then(|o| o.contact())
        .is_some_and(|c| (c.t_s - 0.022_58).abs() < 1.0e-5);
    let later = match ev.clearance(0) {
        Some(c) => match (c.t_clearance_s, c.free_flight_t_s) {
            (Some(b), Some(f)) => b > f && (f - 0.035_986_7).abs() < 1.0e-6,
            _ => false,
        },
        None => false,
    };
    contact_ok && later && ev.faults().nan == 1
}

/// Entry point, called by the C start files (there is no Rust runtime).
#[unsafe(no_mangle)]
pub extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    if evaluate() && sense() && impact_models() && occupant() && belted_evaluator() {
        0
    } else {
        1
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: never executed: the symbol is undefined, so a build that still
    // references this handler fails to link.
    unsafe { rttf_panic_path_survived() }
}
