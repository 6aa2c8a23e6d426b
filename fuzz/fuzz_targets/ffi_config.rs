//! The C ABI's `rttf_config_validate` and `rttf_init` on arbitrary
//! configurations (every field from the input's bits, or kept at its
//! default, as the input chooses), called as C calls them. Checked:
//! * `rttf_config_validate` and `rttf_init` agree: the same status code;
//! * a refused `rttf_init` leaves the storage as it was: the evaluator
//!   already in it is still usable and unchanged;
//! * an accepted configuration gives an evaluator that steps samples and
//!   reports a status without error;
//! * misaligned, NULL and short storage are refused with their codes.
#![no_main]
// It calls the C ABI as C does: every block says why it is sound.
#![allow(unsafe_code)]

use core::ffi::c_void;

use libfuzzer_sys::fuzz_target;
use rttf_ffi::api::{
    rttf_config_default, rttf_config_validate, rttf_get_status, rttf_init, rttf_step,
};
use rttf_ffi::{
    RTTF_EVALUATOR_SIZE, RTTF_EVALUATOR_WORDS, rttf_config, rttf_evaluator, rttf_evaluator_status,
    rttf_evaluator_storage, rttf_outcome, rttf_status,
};

struct Input<'a>(&'a [u8]);

impl Input<'_> {
    fn word(&mut self) -> Option<u32> {
        let (w, rest) = self.0.split_first_chunk::<4>()?;
        self.0 = rest;
        Some(u32::from_le_bytes(*w))
    }
}

/// The default configuration with the fields bit `i` of `mask` selects
/// replaced by the input's next words.
fn config(input: &mut Input<'_>) -> rttf_config {
    let mask = input.word().unwrap_or(0);
    let mut c = rttf_config_default(10_000.0);
    let mut k = 0;
    let mut take = |input: &mut Input<'_>| {
        let pick = mask & (1 << k) != 0;
        k += 1;
        if pick { input.word() } else { None }
    };
    let f = |w: u32| f32::from_bits(w);
    if let Some(w) = take(input) {
        c.sample_period_s = f(w);
    }
    if let Some(w) = take(input) {
        c.unit = w;
    }
    if let Some(w) = take(input) {
        c.sign = w;
    }
    if let Some(w) = take(input) {
        c.origin = w;
    }
    if let Some(w) = take(input) {
        c.clearance_count = w;
    }
    for i in 0..c.clearances_m.len() {
        if let Some(w) = take(input) {
            c.clearances_m[i] = f(w);
        }
    }
    for field in [
        &mut c.inflation_s,
        &mut c.full_scale,
        &mut c.impact_speed_mps,
        &mut c.event_threshold_mps2,
        &mut c.debounce_s,
        &mut c.end_quiet_s,
        &mut c.max_event_s,
        &mut c.fire_gate_mps,
        &mut c.restraint_slack_m,
        &mut c.restraint_frequency_hz,
        &mut c.restraint_damping,
    ] {
        if let Some(w) = take(input) {
            *field = f(w);
        }
    }
    if let Some(w) = take(input) {
        c.has_impact_speed = w;
    }
    if let Some(w) = take(input) {
        c.has_restraint = w;
    }
    c
}

fn status_of(ev: *const rttf_evaluator) -> rttf_evaluator_status {
    let mut s = core::mem::MaybeUninit::<rttf_evaluator_status>::uninit();
    // SAFETY: `ev` is an initialised evaluator in live storage; `s` is
    // writable and outside it.
    let r = unsafe { rttf_get_status(ev, s.as_mut_ptr()) };
    assert_eq!(r, rttf_status::RTTF_OK);
    // SAFETY: written by rttf_get_status (it returned RTTF_OK).
    unsafe { s.assume_init() }
}

fuzz_target!(|data: &[u8]| {
    let mut input = Input(data);
    let cfg = config(&mut input);
    // SAFETY: `cfg` is a live, aligned `rttf_config`.
    let valid = unsafe { rttf_config_validate(&raw const cfg) };

    // Storage that already holds an evaluator of the default configuration.
    let mut storage = Box::new(rttf_evaluator_storage {
        opaque: [0; RTTF_EVALUATOR_WORDS],
    });
    let base: *mut c_void = (&raw mut *storage).cast();
    let default = rttf_config_default(10_000.0);
    let mut ev: *mut rttf_evaluator = core::ptr::null_mut();
    // SAFETY: `storage` is RTTF_EVALUATOR_SIZE aligned bytes, owned here;
    // `default` and `ev` are live.
    let r = unsafe { rttf_init(base, RTTF_EVALUATOR_SIZE, &raw const default, &raw mut ev) };
    assert_eq!(r, rttf_status::RTTF_OK);
    // SAFETY: `ev` is the evaluator just built.
    unsafe { rttf_step(ev, -1.0, core::ptr::null_mut()) };
    let before = status_of(ev);

    // The same configuration through rttf_init.
    let mut ev2: *mut rttf_evaluator = core::ptr::null_mut();
    // SAFETY: as above.
    let init = unsafe { rttf_init(base, RTTF_EVALUATOR_SIZE, &raw const cfg, &raw mut ev2) };
    assert_eq!(init, valid, "rttf_init and rttf_config_validate disagree");
    if init == rttf_status::RTTF_OK {
        assert_eq!(ev2, ev, "the handle is the storage");
        let mut out = core::mem::MaybeUninit::<rttf_outcome>::uninit();
        while let Some(w) = input.word() {
            // SAFETY: `ev2` is initialised; `out` is writable.
            let r = unsafe { rttf_step(ev2, f32::from_bits(w), out.as_mut_ptr()) };
            assert!(
                matches!(
                    r,
                    rttf_status::RTTF_OK
                        | rttf_status::RTTF_W_NON_FINITE
                        | rttf_status::RTTF_W_SATURATED
                ),
                "{r:?}"
            );
        }
        let s = status_of(ev2);
        assert!(s.travel_m.is_finite() && s.delta_v_mps.is_finite());
    } else {
        assert!(ev2.is_null(), "a handle written on failure");
        assert_eq!(
            format!("{:?}", status_of(ev)),
            format!("{before:?}"),
            "a refused rttf_init changed the storage"
        );
    }

    // Misaligned, NULL and short storage.
    // SAFETY: one byte into owned storage: the library must refuse it for
    // its alignment before writing anything.
    let odd = unsafe { base.cast::<u8>().add(1) }.cast::<c_void>();
    // SAFETY: `odd` points into owned storage (refused before any write).
    let r = unsafe {
        rttf_init(
            odd,
            RTTF_EVALUATOR_SIZE,
            &raw const cfg,
            core::ptr::null_mut(),
        )
    };
    assert_eq!(r, rttf_status::RTTF_E_ALIGNMENT);
    // SAFETY: NULL storage is refused.
    let r = unsafe {
        rttf_init(
            core::ptr::null_mut(),
            1024,
            &raw const cfg,
            core::ptr::null_mut(),
        )
    };
    assert_eq!(r, rttf_status::RTTF_E_NULL);
    // SAFETY: a short size is refused before any write.
    let r = unsafe {
        rttf_init(
            base,
            RTTF_EVALUATOR_SIZE - 1,
            &raw const cfg,
            core::ptr::null_mut(),
        )
    };
    assert_eq!(r, rttf_status::RTTF_E_STORAGE_SIZE);
});
