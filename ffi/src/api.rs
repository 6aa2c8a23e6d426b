//! The exported C functions.
//!
//! This module and the panic handler are the only places where `unsafe` is
//! allowed: here the C pointers are checked (null, alignment, the magic word
//! of initialised storage) and then dereferenced. Every check comes before
//! any state changes, so a call that returns an error has done nothing.
//!
//! The pointer checks catch NULL, misalignment and storage that was never
//! initialised; they cannot catch a pointer to memory that is not the
//! caller's, which is each function's `# Safety` contract. No function is
//! reentrant on the same evaluator: calls on one handle must not overlap
//! (from threads or interrupts); distinct handles are independent.
#![allow(unsafe_code)]

use crate::convert;
use crate::types::{
    rttf_clearance, rttf_config, rttf_evaluator_status, rttf_model_kind, rttf_outcome, rttf_status,
};
use crate::{Evaluator, MAGIC, RTTF_EVALUATOR_ALIGN, RTTF_EVALUATOR_SIZE, rttf_evaluator};
use core::ffi::{c_char, c_void};
use rttf_core::models::PulseModel;

type Result<T> = core::result::Result<T, rttf_status>;

/// Unwraps a `Result<_, rttf_status>` or returns the error code.
macro_rules! tri {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(code) => return code,
        }
    };
}

/// Checks a required input pointer.
pub(crate) fn check_in<T>(p: *const T) -> Result<*const T> {
    if p.is_null() {
        Err(rttf_status::RTTF_E_NULL)
    } else if !p.is_aligned() {
        Err(rttf_status::RTTF_E_ALIGNMENT)
    } else {
        Ok(p)
    }
}

/// Checks an optional output pointer: `None` for NULL.
pub(crate) fn check_optional_out<T>(p: *mut T) -> Result<Option<*mut T>> {
    if p.is_null() {
        Ok(None)
    } else if !p.is_aligned() {
        Err(rttf_status::RTTF_E_ALIGNMENT)
    } else {
        Ok(Some(p))
    }
}

/// Checks a required output pointer.
pub(crate) fn check_out<T>(p: *mut T) -> Result<*mut T> {
    check_optional_out(p)?.ok_or(rttf_status::RTTF_E_NULL)
}

/// Checks a handle's address: not NULL, aligned to `RTTF_EVALUATOR_ALIGN`.
fn check_handle(ev: *const rttf_evaluator) -> Result<*const rttf_evaluator> {
    if ev.is_null() {
        Err(rttf_status::RTTF_E_NULL)
    } else if !(ev as usize).is_multiple_of(RTTF_EVALUATOR_ALIGN) {
        Err(rttf_status::RTTF_E_ALIGNMENT)
    } else {
        Ok(ev)
    }
}

/// The evaluator behind a handle, for reading.
///
/// # Safety
///
/// `ev` is NULL or points to `RTTF_EVALUATOR_SIZE` readable bytes that no
/// one writes for `'a`.
pub(crate) unsafe fn evaluator<'a>(ev: *const rttf_evaluator) -> Result<&'a Evaluator> {
    let ev = check_handle(ev)?;
    // SAFETY: non-null and aligned (checked), readable (the contract); the
    // magic word is a plain `u32`, valid for any bytes, read through a raw
    // place so that no reference to a possibly uninitialised evaluator exists.
    let magic = unsafe { (&raw const (*ev).magic).read() };
    if magic != MAGIC {
        return Err(rttf_status::RTTF_E_NOT_INITIALISED);
    }
    // SAFETY: the magic word is only written by `rttf_init`, after a valid
    // evaluator, so the storage holds one; no writer for `'a` (the contract).
    Ok(unsafe { &(*ev).inner })
}

/// The evaluator behind a handle, for writing.
///
/// # Safety
///
/// `ev` is NULL or points to `RTTF_EVALUATOR_SIZE` readable and writable
/// bytes that no one else accesses for `'a`.
unsafe fn evaluator_mut<'a>(ev: *mut rttf_evaluator) -> Result<&'a mut Evaluator> {
    // SAFETY: the contract of this function covers the read-only one.
    unsafe { evaluator(ev) }?;
    // SAFETY: checked and initialised as above; exclusive for `'a` (the
    // contract).
    Ok(unsafe { &mut (*ev).inner })
}

/// Writes `value` to an optional output checked by [`check_optional_out`].
///
/// # Safety
///
/// `out`, when `Some`, points to writable memory for a `T`.
pub(crate) unsafe fn write_optional<T>(out: Option<*mut T>, value: T) {
    if let Some(p) = out {
        // SAFETY: non-null and aligned (checked), writable (the contract);
        // `T` is a plain `repr(C)` value with no destructor to run on the
        // old contents.
        unsafe { p.write(value) };
    }
}

/// The default configuration for a sample rate, Hz: SAE J211 signs, samples
/// in g, one clearance of 0.127 m (5 in), 30 ms inflation, no full scale, no
/// impact speed, time zero at the first sample, event threshold 3 g for
/// 1 ms, event end after 20 ms below it or 300 ms in all, fire gate
/// 3.6 m/s. Never fails: a rate outside
/// 1 kHz to 100 kHz is reported by `rttf_init` as `RTTF_E_SAMPLE_PERIOD`.
#[unsafe(no_mangle)]
pub extern "C" fn rttf_config_default(rate_hz: f32) -> rttf_config {
    convert::default_config(rate_hz)
}

/// Checks every field of `config` without building an evaluator; returns
/// `RTTF_OK` or the code of the first field out of range (`RTTF_E_UNIT`,
/// `RTTF_E_SIGN`, `RTTF_E_ORIGIN`, `RTTF_E_IMPACT_SPEED` for the enumerated
/// fields and the flag, `RTTF_E_RESTRAINT_*` for a restraint given with
/// `has_restraint` 1 (or a `has_restraint` neither 0 nor 1), then
/// `RTTF_E_SAMPLE_PERIOD` to `RTTF_E_FIRE_GATE` in the order of the
/// header), `RTTF_E_NULL` or
/// `RTTF_E_ALIGNMENT`.
///
/// # Safety
///
/// `config` is NULL or points to a readable `rttf_config`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_config_validate(config: *const rttf_config) -> rttf_status {
    let config = tri!(check_in(config));
    // SAFETY: non-null and aligned (checked), readable (the contract); every
    // field is an integer or a float, so any bytes are a valid value.
    let config = unsafe { config.read() };
    match convert::core_config(&config) {
        Ok(_) => rttf_status::RTTF_OK,
        Err(code) => code,
    }
}

/// Builds an evaluator in the caller's storage and writes the handle (the
/// address of the storage) to `*out_ev` when `out_ev` is not NULL.
///
/// `storage` must be at least `RTTF_EVALUATOR_SIZE` bytes aligned to
/// `RTTF_EVALUATOR_ALIGN`: an `rttf_evaluator_storage` is both. Checks, in
/// order: NULL `storage` or `config` (`RTTF_E_NULL`), `storage_size`
/// (`RTTF_E_STORAGE_SIZE`), alignment of `storage`, `config` and `out_ev`
/// (`RTTF_E_ALIGNMENT`), then the configuration (`rttf_config_validate`'s
/// codes). On any error the storage is left as it was: an evaluator already
/// in it stays usable. Initialising storage that holds an evaluator replaces
/// it. The library keeps no pointer to `config`.
///
/// # Safety
///
/// `storage` is NULL or points to `storage_size` writable bytes that no one
/// else accesses while the evaluator is in use; `config` is NULL or points
/// to a readable `rttf_config`; `out_ev` is NULL or points to a writable
/// `rttf_evaluator *`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_init(
    storage: *mut c_void,
    storage_size: usize,
    config: *const rttf_config,
    out_ev: *mut *mut rttf_evaluator,
) -> rttf_status {
    if storage.is_null() || config.is_null() {
        return rttf_status::RTTF_E_NULL;
    }
    if storage_size < RTTF_EVALUATOR_SIZE {
        return rttf_status::RTTF_E_STORAGE_SIZE;
    }
    let ev: *mut rttf_evaluator = storage.cast();
    tri!(check_handle(ev));
    let config = tri!(check_in(config));
    let out_ev = tri!(check_optional_out(out_ev));
    // SAFETY: non-null and aligned (checked), readable (the contract); every
    // field is an integer or a float, so any bytes are a valid value.
    let config = unsafe { config.read() };
    let config = tri!(convert::core_config(&config));
    let inner = tri!(Evaluator::new(&config).map_err(rttf_status::from));
    // SAFETY: `storage` is non-null, aligned to RTTF_EVALUATOR_ALIGN (at
    // least the evaluator's alignment, checked at compile time) and at least
    // RTTF_EVALUATOR_SIZE (at least the evaluator's size, checked at compile
    // time) writable bytes (checked size, the contract). Whatever was there
    // is plain bytes to Rust and is overwritten without being dropped.
    unsafe {
        ev.write(rttf_evaluator {
            magic: MAGIC,
            inner,
        });
    }
    // SAFETY: `out_ev` checked (null or aligned), writable (the contract).
    unsafe { write_optional(out_ev, ev) };
    rttf_status::RTTF_OK
}

/// Forgets the event and the fault counters; the configuration stays. The
/// evaluator then waits for its first sample (or the threshold, as
/// configured).
///
/// # Safety
///
/// `ev` is NULL or points to storage given to `rttf_init` (or to any
/// `RTTF_EVALUATOR_SIZE` writable bytes, which give
/// `RTTF_E_NOT_INITIALISED` unless initialised), not in use by another call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_reset(ev: *mut rttf_evaluator) -> rttf_status {
    // SAFETY: the contract of `evaluator_mut` is this function's.
    let ev = tri!(unsafe { evaluator_mut(ev) });
    ev.reset();
    rttf_status::RTTF_OK
}

/// Feeds one acceleration sample (in the configured unit and sign: by
/// default g, SAE J211, deceleration negative), one sample period after the
/// previous one. Writes what changed to `*out` when `out` is not NULL.
///
/// Returns `RTTF_OK`, or a warning: `RTTF_W_NON_FINITE` for a NaN or
/// infinite sample (held as the last deceleration, counted, event
/// degraded), `RTTF_W_SATURATED` for a sample at or beyond the full scale
/// (the configured one, or 10^6 m/s^2 where that comes first; clipped,
/// counted, event degraded); or `RTTF_E_NULL`, `RTTF_E_ALIGNMENT`,
/// `RTTF_E_NOT_INITIALISED` for a bad handle (nothing done). The warning
/// is decided from the sample itself, by the test the evaluator applies,
/// not from a counter changing: it is given for every faulty sample, also
/// once its counter in `rttf_faults` has saturated at `UINT32_MAX`.
///
/// # Safety
///
/// As `rttf_reset`; `out` is NULL or points to a writable `rttf_outcome`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_step(
    ev: *mut rttf_evaluator,
    sample: f32,
    out: *mut rttf_outcome,
) -> rttf_status {
    let out = tri!(check_optional_out(out));
    // SAFETY: the contract of `evaluator_mut` is this function's.
    let ev = tri!(unsafe { evaluator_mut(ev) });
    let o = ev.step(sample);
    #[cfg(feature = "panic-probe")]
    {
        // A bounds check the optimiser cannot remove: a panic path.
        let table = [0_u8; 2];
        core::hint::black_box(table[core::hint::black_box(ev.step_index()) as usize]);
    }
    // SAFETY: `out` checked, writable (the contract).
    unsafe { write_optional(out, convert::outcome(o)) };
    convert::sample_warning(ev, sample)
}

/// Feeds `count` consecutive samples from `samples` (the same as `count`
/// calls of `rttf_step`: the results are bit-identical however a stream is
/// cut into blocks) and writes the union of their outcomes to `*out` when
/// `out` is not NULL. `samples` may be NULL only when `count` is 0.
///
/// Returns as `rttf_step`, the warning covering every sample of the block
/// (`RTTF_W_NON_FINITE` before `RTTF_W_SATURATED`), and `RTTF_E_RANGE` when
/// `count` floats do not fit in the address space.
///
/// # Safety
///
/// As `rttf_step`; `samples` is NULL or points to `count` readable floats
/// that do not overlap the evaluator's storage.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_step_block(
    ev: *mut rttf_evaluator,
    samples: *const f32,
    count: usize,
    out: *mut rttf_outcome,
) -> rttf_status {
    let out = tri!(check_optional_out(out));
    let samples: &[f32] = if count == 0 {
        &[]
    } else {
        let p = tri!(check_in(samples));
        if count > isize::MAX as usize / size_of::<f32>() {
            return rttf_status::RTTF_E_RANGE;
        }
        // SAFETY: non-null and aligned (checked), `count` readable floats
        // (the contract) whose size fits in `isize` (checked), not written
        // during the call (they do not overlap the evaluator, the contract).
        unsafe { core::slice::from_raw_parts(p, count) }
    };
    // SAFETY: the contract of `evaluator_mut` is this function's.
    let ev = tri!(unsafe { evaluator_mut(ev) });
    let before = *ev.faults();
    let o = ev.step_block(samples);
    // SAFETY: `out` checked, writable (the contract).
    unsafe { write_optional(out, convert::outcome(o)) };
    convert::block_warning(ev, &before, samples)
}

/// Reports `missing` samples lost before the next one (an overrun or a
/// dropped frame). In an event, time advances over the gap with the last
/// deceleration held; a gap breaks a debounce run. The gap is counted and
/// the event marked degraded. `missing` = 0 does nothing. Writes what
/// changed to `*out` when `out` is not NULL.
///
/// # Safety
///
/// As `rttf_step`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_report_gap(
    ev: *mut rttf_evaluator,
    missing: u32,
    out: *mut rttf_outcome,
) -> rttf_status {
    let out = tri!(check_optional_out(out));
    // SAFETY: the contract of `evaluator_mut` is this function's.
    let ev = tri!(unsafe { evaluator_mut(ev) });
    let o = ev.report_gap(missing);
    // SAFETY: `out` checked, writable (the contract).
    unsafe { write_optional(out, convert::outcome(o)) };
    rttf_status::RTTF_OK
}

/// Records the sensing algorithm's fire command at the current step (the
/// last sample fed). Only the first command of an event counts; later ones
/// return `RTTF_OK` and change nothing. Outside an event (before time zero)
/// returns `RTTF_E_NO_EVENT` and records nothing.
///
/// # Safety
///
/// As `rttf_reset`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_command_fire(ev: *mut rttf_evaluator) -> rttf_status {
    // SAFETY: the contract of `evaluator_mut` is this function's.
    let ev = tri!(unsafe { evaluator_mut(ev) });
    if ev.command_fire() {
        rttf_status::RTTF_OK
    } else {
        rttf_status::RTTF_E_NO_EVENT
    }
}

/// Writes a snapshot of the evaluator (phase, time, travel, velocity change,
/// masks, fault counters and every clearance's result) to `*out`.
///
/// # Safety
///
/// `ev` is NULL or points to storage given to `rttf_init` (or to any
/// `RTTF_EVALUATOR_SIZE` readable bytes), not written by another call;
/// `out` is NULL or points to a writable `rttf_evaluator_status` outside
/// that storage.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_get_status(
    ev: *const rttf_evaluator,
    out: *mut rttf_evaluator_status,
) -> rttf_status {
    let out = tri!(check_out(out));
    // SAFETY: the contract of `evaluator` is this function's.
    let ev = tri!(unsafe { evaluator(ev) });
    let status = convert::status(ev);
    // SAFETY: `out` checked (non-null, aligned), writable (the contract).
    unsafe { out.write(status) };
    rttf_status::RTTF_OK
}

/// Writes the result for clearance `index` (in configuration order) to
/// `*out`; `RTTF_E_RANGE` when `index` is not below the clearance count.
///
/// # Safety
///
/// As `rttf_get_status`, with `out` pointing to a writable `rttf_clearance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_clearance_result(
    ev: *const rttf_evaluator,
    index: u32,
    out: *mut rttf_clearance,
) -> rttf_status {
    let out = tri!(check_out(out));
    // SAFETY: the contract of `evaluator` is this function's.
    let ev = tri!(unsafe { evaluator(ev) });
    let Some(r) = ev.clearance(index as usize) else {
        return rttf_status::RTTF_E_RANGE;
    };
    // SAFETY: `out` checked (non-null, aligned), writable (the contract).
    unsafe { out.write(convert::clearance(&r)) };
    rttf_status::RTTF_OK
}

/// Closed-form model: the first time `t >= 0` (s) at which the unbelted
/// occupant's free-flight travel relative to the vehicle (the sled
/// displacement `s(t)`) reaches `clearance_m` (m), for the model `kind`
/// built from the impact speed `v0_mps` (m/s, positive) and the dynamic
/// crush `crush_m` (m, positive); written to `*out_t_s`. In `double`: the
/// models are the reference the `float` evaluator is judged against.
///
/// Errors: `RTTF_E_NULL`/`RTTF_E_ALIGNMENT` for `out_t_s`, `RTTF_E_MODEL_*`
/// for the model, `RTTF_E_RANGE` for a clearance that is negative or not
/// finite.
///
/// # Safety
///
/// `out_t_s` is NULL or points to a writable `double`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_model_time_to_travel(
    kind: rttf_model_kind,
    v0_mps: f64,
    crush_m: f64,
    clearance_m: f64,
    out_t_s: *mut f64,
) -> rttf_status {
    let out = tri!(check_out(out_t_s));
    let model = tri!(convert::model(kind, v0_mps, crush_m));
    let Some(t) = model.time_to_travel(clearance_m) else {
        return rttf_status::RTTF_E_RANGE;
    };
    // SAFETY: `out` checked (non-null, aligned), writable (the contract).
    unsafe { out.write(t) };
    rttf_status::RTTF_OK
}

/// Closed-form model: the required time to fire (s from time zero) for a
/// clearance `clearance_m` (m) and a bag inflation time `inflation_s` (s):
/// `rttf_model_time_to_travel - inflation_s`, negative when the bag would be
/// late even if fired at zero; written to `*out_rttf_s`.
///
/// Errors as `rttf_model_time_to_travel`, and `RTTF_E_RANGE` for an
/// inflation time that is not finite.
///
/// # Safety
///
/// `out_rttf_s` is NULL or points to a writable `double`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_model_required_time_to_fire(
    kind: rttf_model_kind,
    v0_mps: f64,
    crush_m: f64,
    clearance_m: f64,
    inflation_s: f64,
    out_rttf_s: *mut f64,
) -> rttf_status {
    let out = tri!(check_out(out_rttf_s));
    let model = tri!(convert::model(kind, v0_mps, crush_m));
    let Some(t) = model.required_time_to_fire(clearance_m, inflation_s) else {
        return rttf_status::RTTF_E_RANGE;
    };
    // SAFETY: `out` checked (non-null, aligned), writable (the contract).
    unsafe { out.write(t) };
    rttf_status::RTTF_OK
}

/// Closed-form model: the sled displacement `s(t)` (m), the unbelted
/// occupant's free-flight travel relative to the vehicle at `t_s` (s from
/// time zero; 0 before it); written to `*out_m`. `RTTF_E_RANGE` for a time
/// that is not finite; other errors as `rttf_model_time_to_travel`.
///
/// # Safety
///
/// `out_m` is NULL or points to a writable `double`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_model_sled_displacement(
    kind: rttf_model_kind,
    v0_mps: f64,
    crush_m: f64,
    t_s: f64,
    out_m: *mut f64,
) -> rttf_status {
    let out = tri!(check_out(out_m));
    let model = tri!(convert::model(kind, v0_mps, crush_m));
    if !t_s.is_finite() {
        return rttf_status::RTTF_E_RANGE;
    }
    let s = model.sled_displacement(t_s);
    // SAFETY: `out` checked (non-null, aligned), writable (the contract).
    unsafe { out.write(s) };
    rttf_status::RTTF_OK
}

/// A static, NUL-terminated English description of a status code (never
/// NULL; "unknown status code" for a value that is not one).
#[unsafe(no_mangle)]
pub extern "C" fn rttf_status_message(status: i32) -> *const c_char {
    crate::types::message(status).as_ptr()
}

/// The figures of a lumped-parameter barrier model, NaN where one does not
/// exist.
fn impact_summary<M: PulseModel>(m: &M, z: f64, f_hz: f64) -> crate::types::rttf_impact_model {
    crate::types::rttf_impact_model {
        v0_mps: m.impact_speed(),
        damping_ratio: z,
        frequency_hz: f_hz,
        crush_m: m.dynamic_crush().unwrap_or(f64::NAN),
        t_crush_s: m.t_dynamic_crush().unwrap_or(f64::NAN),
        t_separation_s: m.separation_time().unwrap_or(f64::NAN),
        restitution: m.restitution().unwrap_or(f64::NAN),
        peak_decel_mps2: m.peak_decel(),
    }
}

/// Writes `value` to a checked output pointer.
fn write_out<T>(p: *mut T, value: T) -> rttf_status {
    let out = tri!(check_out(p));
    // SAFETY: `out` checked (non-null, aligned), writable (each caller's
    // `# Safety` contract).
    unsafe { out.write(value) };
    rttf_status::RTTF_OK
}

/// A Kelvin front (spring and damper in parallel) identified from a barrier
/// test: impact speed `v0_mps` (m/s), dynamic crush `crush_m` (m) at
/// `t_crush_s` (s). The test's `tc/tm = C/(v0 tm)` fixes the damping ratio
/// (it must lie in the underdamped range 0.368 to 0.637); its figures are
/// written to `*out`.
///
/// Errors: `RTTF_E_NULL`/`RTTF_E_ALIGNMENT` for `out`,
/// `RTTF_E_MODEL_CENTROID_RATIO` for a `tc/tm` no Kelvin element gives,
/// `RTTF_E_MODEL_*` for the other parameters.
///
/// # Safety
///
/// `out` is NULL or points to a writable `rttf_impact_model`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_model_kelvin_from_barrier_test(
    v0_mps: f64,
    crush_m: f64,
    t_crush_s: f64,
    out: *mut crate::types::rttf_impact_model,
) -> rttf_status {
    tri!(check_out(out));
    let k = tri!(
        rttf_core::models::Kelvin::from_barrier_test(v0_mps, crush_m, t_crush_s)
            .map_err(rttf_status::from)
    );
    write_out(out, impact_summary(&k, k.damping_ratio(), k.frequency_hz()))
}

/// A Kelvin or (with `maxwell` non-zero) a Maxwell front against a rigid
/// barrier from its impact speed `v0_mps` (m/s), damping ratio
/// `damping_ratio` (0 to below 1) and natural frequency `frequency_hz`
/// (Hz); its figures are written to `*out`, and, for the clearance
/// `clearance_m` (m) and inflation time `inflation_s` (s), its required
/// time to fire to `*out_rttf_s` (NaN when the clearance is never reached).
///
/// Errors: `RTTF_E_NULL`/`RTTF_E_ALIGNMENT` for the outputs, `RTTF_E_RANGE`
/// for a parameter out of range (a damping ratio of 1 or more, a negative
/// clearance, ...), `RTTF_E_MODEL_SPEED` for the speed.
///
/// # Safety
///
/// `out` and `out_rttf_s` are NULL or point to writable storage of their
/// types.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_model_lumped(
    maxwell: u32,
    v0_mps: f64,
    damping_ratio: f64,
    frequency_hz: f64,
    clearance_m: f64,
    inflation_s: f64,
    out: *mut crate::types::rttf_impact_model,
    out_rttf_s: *mut f64,
) -> rttf_status {
    tri!(check_out(out));
    tri!(check_out(out_rttf_s));
    if !(clearance_m >= 0.0 && clearance_m.is_finite() && inflation_s.is_finite()) {
        return rttf_status::RTTF_E_RANGE;
    }
    let (summary, rttf) = if maxwell == 0 {
        let m = tri!(
            rttf_core::models::Kelvin::new(v0_mps, damping_ratio, frequency_hz)
                .map_err(rttf_status::from)
        );
        (
            impact_summary(&m, damping_ratio, frequency_hz),
            m.required_time_to_fire(clearance_m, inflation_s),
        )
    } else {
        let m = tri!(
            rttf_core::models::Maxwell::new(v0_mps, damping_ratio, frequency_hz)
                .map_err(rttf_status::from)
        );
        (
            impact_summary(&m, damping_ratio, frequency_hz),
            m.required_time_to_fire(clearance_m, inflation_s),
        )
    };
    match write_out(out, summary) {
        rttf_status::RTTF_OK => write_out(out_rttf_s, rttf.unwrap_or(f64::NAN)),
        e => e,
    }
}

/// Two vehicles head-on (masses `mass1_kg`, `mass2_kg`, kg), each front a
/// Kelvin element given by its damping ratio and natural frequency (Hz, as
/// identified from its own barrier test by
/// `rttf_model_kelvin_from_barrier_test`), at `closing_speed_mps` (m/s), the
/// two in series through a massless interface; for the clearance
/// `clearance_m` (m) and inflation time `inflation_s` (s), each vehicle's
/// velocity change, peak, time to the clearance and required time to fire
/// are written to `*out`.
///
/// Errors: `RTTF_E_NULL`/`RTTF_E_ALIGNMENT` for `out`, `RTTF_E_RANGE` for a
/// mass, damping ratio, frequency, clearance or inflation time out of range,
/// `RTTF_E_MODEL_SPEED` for the closing speed.
///
/// # Safety
///
/// `out` is NULL or points to a writable `rttf_v2v_result`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_model_v2v(
    mass1_kg: f64,
    damping_ratio1: f64,
    frequency1_hz: f64,
    mass2_kg: f64,
    damping_ratio2: f64,
    frequency2_hz: f64,
    closing_speed_mps: f64,
    clearance_m: f64,
    inflation_s: f64,
    out: *mut crate::types::rttf_v2v_result,
) -> rttf_status {
    use rttf_core::models::{Kelvin, V2v};
    tri!(check_out(out));
    if !(clearance_m >= 0.0 && clearance_m.is_finite() && inflation_s.is_finite()) {
        return rttf_status::RTTF_E_RANGE;
    }
    // The fronts' own speed does not enter the series solution: only their
    // structure (z, f) does; the closing speed drives the crash.
    let front1 = tri!(
        Kelvin::new(closing_speed_mps, damping_ratio1, frequency1_hz).map_err(rttf_status::from)
    );
    let front2 = tri!(
        Kelvin::new(closing_speed_mps, damping_ratio2, frequency2_hz).map_err(rttf_status::from)
    );
    let crash = tri!(
        V2v::new(mass1_kg, &front1, mass2_kg, &front2, closing_speed_mps)
            .map_err(rttf_status::from)
    );
    let [v1, v2] = crash.vehicles();
    let (p1, p2) = (crash.pulse1(), crash.pulse2());
    let nan = |x: Option<f64>| x.unwrap_or(f64::NAN);
    write_out(
        out,
        crate::types::rttf_v2v_result {
            restitution: crash.restitution(),
            t_separation_s: crash.separation_time(),
            delta_v_mps: [v1.delta_v_mps, v2.delta_v_mps],
            peak_decel_mps2: [v1.peak_decel_mps2, v2.peak_decel_mps2],
            t_clearance_s: [
                nan(p1.time_to_travel(clearance_m)),
                nan(p2.time_to_travel(clearance_m)),
            ],
            rttf_s: [
                nan(p1.required_time_to_fire(clearance_m, inflation_s)),
                nan(p2.required_time_to_fire(clearance_m, inflation_s)),
            ],
        },
    )
}
