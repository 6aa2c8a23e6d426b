//! The fire-algorithm step contract in C: a built-in algorithm of
//! rttf-core (`dv-gate`, `window`, `predicted`, `immunity`, `vt-boundary`,
//! `combined`), latched per event (`Sensor<Algorithm>`), in caller storage,
//! fed after every
//! `rttf_step` (`rttf_sensor_update`) or with hand-made inputs
//! (`rttf_sensor_observe`); and the evaluator's `SensingInput` for a C
//! algorithm of the ECU's own (`rttf_sensing_input_get`).
//!
//! The parameter tables are rttf-core's (`AlgorithmKind::params`): names,
//! SI units, defaults and ranges are checked there, not copied here. As in
//! [`crate::api`], every pointer is checked before anything changes, and a
//! call that returns an error has done nothing.
#![allow(unsafe_code)]

use core::ffi::{CStr, c_char, c_void};

use rttf_core::sensing::{Algorithm, AlgorithmKind, Sensor};

use crate::api::{check_in, check_optional_out, check_out, evaluator, write_optional};
use crate::convert;
use crate::types::{rttf_algorithm_kind, rttf_sensing_input, rttf_status};
use crate::{RTTF_NO_STEP, RTTF_SENSOR_ALIGN, RTTF_SENSOR_SIZE, SENSOR_MAGIC, rttf_sensor};

type Result<T> = core::result::Result<T, rttf_status>;

macro_rules! tri {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(code) => return code,
        }
    };
}

fn kind(kind: rttf_algorithm_kind) -> Result<AlgorithmKind> {
    u8::try_from(kind)
        .ok()
        .and_then(AlgorithmKind::from_code)
        .ok_or(rttf_status::RTTF_E_ALGORITHM_KIND)
}

fn check_sensor(s: *const rttf_sensor) -> Result<*const rttf_sensor> {
    if s.is_null() {
        Err(rttf_status::RTTF_E_NULL)
    } else if !(s as usize).is_multiple_of(RTTF_SENSOR_ALIGN) {
        Err(rttf_status::RTTF_E_ALIGNMENT)
    } else {
        Ok(s)
    }
}

/// The sensor behind a handle, for reading.
///
/// # Safety
///
/// `s` is NULL or points to `RTTF_SENSOR_SIZE` readable bytes that no one
/// writes for `'a`.
unsafe fn sensor<'a>(s: *const rttf_sensor) -> Result<&'a Sensor<Algorithm>> {
    let s = check_sensor(s)?;
    // SAFETY: non-null and aligned (checked), readable (the contract); the
    // magic is a plain `u32` read through a raw place, valid for any bytes.
    let magic = unsafe { (&raw const (*s).magic).read() };
    if magic != SENSOR_MAGIC {
        return Err(rttf_status::RTTF_E_NOT_INITIALISED);
    }
    // SAFETY: the magic is written only by `rttf_sensor_init`, after a valid
    // sensor; no writer for `'a` (the contract).
    Ok(unsafe { &(*s).inner })
}

/// The sensor behind a handle, for writing.
///
/// # Safety
///
/// `s` is NULL or points to `RTTF_SENSOR_SIZE` readable and writable bytes
/// that no one else accesses for `'a`.
unsafe fn sensor_mut<'a>(s: *mut rttf_sensor) -> Result<&'a mut Sensor<Algorithm>> {
    // SAFETY: this function's contract covers the read-only one.
    unsafe { sensor(s) }?;
    // SAFETY: checked and initialised as above; exclusive for `'a`.
    Ok(unsafe { &mut (*s).inner })
}

/// The number of parameters of algorithm `kind` (its table's length) in
/// `*out_count`; `RTTF_E_ALGORITHM_KIND` for an unknown kind.
///
/// # Safety
///
/// `out_count` is NULL or points to a writable `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_algorithm_param_count(
    kind_code: rttf_algorithm_kind,
    out_count: *mut usize,
) -> rttf_status {
    let out = tri!(check_out(out_count));
    let k = tri!(kind(kind_code));
    // SAFETY: checked (non-null, aligned), writable (the contract).
    unsafe { out.write(k.params().len()) };
    rttf_status::RTTF_OK
}

/// Builds a sensor (a built-in algorithm, its decision latched per event)
/// in the caller's storage and writes the handle to `*out_sensor` when not
/// NULL.
///
/// `params` holds `n_params` values in table order and SI units (see the
/// `RTTF_ALGORITHM_*` kinds): `n_params` 0 (and `params` may be NULL) takes
/// the table's defaults, otherwise it must be the table's length
/// (`rttf_algorithm_param_count`). Checks, in order: NULL `storage`
/// (`RTTF_E_NULL`), `storage_size` (`RTTF_E_STORAGE_SIZE`), alignment
/// (`RTTF_E_ALIGNMENT`), `kind` (`RTTF_E_ALGORITHM_KIND`), `n_params`
/// (`RTTF_E_ALGORITHM_PARAM`), NULL `params` with `n_params` > 0
/// (`RTTF_E_NULL`), each value (`RTTF_E_ALGORITHM_RANGE`). On an error the
/// storage is left as it was.
///
/// # Safety
///
/// `storage` is NULL or points to `storage_size` writable bytes that no one
/// else accesses while the sensor is in use; `params` is NULL or points to
/// `n_params` readable floats; `out_sensor` is NULL or points to a writable
/// `rttf_sensor *`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensor_init(
    storage: *mut c_void,
    storage_size: usize,
    kind_code: rttf_algorithm_kind,
    params: *const f32,
    n_params: usize,
    out_sensor: *mut *mut rttf_sensor,
) -> rttf_status {
    if storage.is_null() {
        return rttf_status::RTTF_E_NULL;
    }
    if storage_size < RTTF_SENSOR_SIZE {
        return rttf_status::RTTF_E_STORAGE_SIZE;
    }
    let s: *mut rttf_sensor = storage.cast();
    tri!(check_sensor(s));
    let out = tri!(check_optional_out(out_sensor));
    let k = tri!(kind(kind_code));
    let mut algorithm = Algorithm::new(k);
    if n_params != 0 {
        if n_params != k.params().len() {
            return rttf_status::RTTF_E_ALGORITHM_PARAM;
        }
        let params = tri!(check_in(params));
        for i in 0..n_params {
            // SAFETY: `params` is non-null and aligned (checked) and points
            // to `n_params` readable floats (the contract); `i < n_params`.
            let v = unsafe { params.add(i).read() };
            tri!(algorithm.set_index(i, v).map_err(convert::param_error));
        }
    }
    // SAFETY: `storage` is non-null, aligned to RTTF_SENSOR_ALIGN and at
    // least RTTF_SENSOR_SIZE writable bytes (checked; both cover the
    // sensor, checked at compile time); the old bytes are not dropped.
    unsafe {
        s.write(rttf_sensor {
            magic: SENSOR_MAGIC,
            inner: Sensor::new(algorithm),
        });
    }
    // SAFETY: `out` checked (null or aligned), writable (the contract).
    unsafe { write_optional(out, s) };
    rttf_status::RTTF_OK
}

/// Sets the parameter named `name` (NUL-terminated ASCII, as in the
/// table: e.g. "threshold") to `value` (SI) after checking its range, and
/// resets the sensor: the change takes effect from the next event.
/// `RTTF_E_ALGORITHM_PARAM` for a name the algorithm does not have,
/// `RTTF_E_ALGORITHM_RANGE` for a value out of range (nothing changed).
///
/// # Safety
///
/// `sensor` as in `rttf_sensor_reset`; `name` is NULL or a NUL-terminated
/// string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensor_set_param(
    sensor: *mut rttf_sensor,
    name: *const c_char,
    value: f32,
) -> rttf_status {
    if name.is_null() {
        return rttf_status::RTTF_E_NULL;
    }
    // SAFETY: the contract of `sensor_mut` is this function's.
    let s = tri!(unsafe { sensor_mut(sensor) });
    // SAFETY: non-null, NUL-terminated (the contract).
    let name = unsafe { CStr::from_ptr(name) }.to_bytes();
    let k = s.algorithm().kind();
    let Some(i) = k.params().iter().position(|p| p.name.as_bytes() == name) else {
        return rttf_status::RTTF_E_ALGORITHM_PARAM;
    };
    tri!(
        s.algorithm_mut()
            .set_index(i, value)
            .map_err(convert::param_error)
    );
    rttf_status::RTTF_OK
}

/// Sets parameter `index` of the table (0-based) to `value` (SI), as
/// `rttf_sensor_set_param`.
///
/// # Safety
///
/// As `rttf_sensor_reset`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensor_set_param_index(
    sensor: *mut rttf_sensor,
    index: usize,
    value: f32,
) -> rttf_status {
    // SAFETY: the contract of `sensor_mut` is this function's.
    let s = tri!(unsafe { sensor_mut(sensor) });
    if index >= s.algorithm().kind().params().len() {
        return rttf_status::RTTF_E_ALGORITHM_PARAM;
    }
    tri!(
        s.algorithm_mut()
            .set_index(index, value)
            .map_err(convert::param_error)
    );
    rttf_status::RTTF_OK
}

/// Writes parameter `index`'s value (SI) to `*out_value`.
///
/// # Safety
///
/// `sensor` is NULL or points to storage given to `rttf_sensor_init`;
/// `out_value` is NULL or points to a writable float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensor_get_param(
    sensor: *const rttf_sensor,
    index: usize,
    out_value: *mut f32,
) -> rttf_status {
    let out = tri!(check_out(out_value));
    // SAFETY: the contract of `sensor` is this function's.
    let s = tri!(unsafe { self::sensor(sensor) });
    let Some(&v) = s.algorithm().param_values().get(index) else {
        return rttf_status::RTTF_E_ALGORITHM_PARAM;
    };
    // SAFETY: checked, writable (the contract).
    unsafe { out.write(v) };
    rttf_status::RTTF_OK
}

/// Forgets the event and its fire; the parameters stay.
///
/// # Safety
///
/// `sensor` is NULL or points to storage given to `rttf_sensor_init` (or to
/// any `RTTF_SENSOR_SIZE` writable bytes, which give
/// `RTTF_E_NOT_INITIALISED`), not in use by another call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensor_reset(sensor: *mut rttf_sensor) -> rttf_status {
    // SAFETY: the contract of `sensor_mut` is this function's.
    let s = tri!(unsafe { sensor_mut(sensor) });
    s.reset();
    rttf_status::RTTF_OK
}

/// The step contract: call after every `rttf_step` (and
/// `rttf_report_gap`) of `ev`. Feeds the algorithm what the evaluator knows
/// at its last step when an event is on (nothing otherwise), and writes to
/// `*out_fired` (when not NULL) whether the sensor has fired in the current
/// (or last) event: latched, so it stays true for the rest of the event.
/// Calling it twice after one sample is harmless. Drive the fire line (and
/// `rttf_command_fire`) on the first true.
///
/// # Safety
///
/// `sensor` as in `rttf_sensor_reset`; `ev` is NULL or points to storage
/// given to `rttf_init`, not written during the call; `out_fired` is NULL
/// or points to a writable `bool`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensor_update(
    sensor: *mut rttf_sensor,
    ev: *const crate::rttf_evaluator,
    out_fired: *mut bool,
) -> rttf_status {
    let out = tri!(check_optional_out(out_fired));
    // SAFETY: the contract of `evaluator` is this function's for `ev`.
    let ev = tri!(unsafe { evaluator(ev) });
    // SAFETY: the contract of `sensor_mut` is this function's.
    let s = tri!(unsafe { sensor_mut(sensor) });
    let fired = s.update(ev);
    // SAFETY: `out` checked, writable (the contract).
    unsafe { write_optional(out, fired) };
    rttf_status::RTTF_OK
}

/// Feeds one hand-made input (a replay, a test): as `rttf_sensor_update`
/// with `*input` for the evaluator's. A new event is recognised from
/// `input->event` changing or `input->step` going back.
///
/// # Safety
///
/// `sensor` as in `rttf_sensor_reset`; `input` is NULL or points to a
/// readable `rttf_sensing_input`; `out_fired` is NULL or points to a
/// writable `bool`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensor_observe(
    sensor: *mut rttf_sensor,
    input: *const rttf_sensing_input,
    out_fired: *mut bool,
) -> rttf_status {
    let input = tri!(check_in(input));
    let out = tri!(check_optional_out(out_fired));
    // SAFETY: the contract of `sensor_mut` is this function's.
    let s = tri!(unsafe { sensor_mut(sensor) });
    // SAFETY: non-null and aligned (checked), readable (the contract);
    // every field is an integer or a float: any bytes are a valid value.
    let input = rttf_core::sensing::SensingInput::from(&unsafe { input.read() });
    let fired = s.observe(&input);
    // SAFETY: `out` checked, writable (the contract).
    unsafe { write_optional(out, fired) };
    rttf_status::RTTF_OK
}

/// The step of the sensor's first fire decision in the current (or last)
/// event to `*out_step`, `RTTF_NO_STEP` when it has not fired.
///
/// # Safety
///
/// `sensor` is NULL or points to storage given to `rttf_sensor_init`;
/// `out_step` is NULL or points to a writable `uint32_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensor_fire_step(
    sensor: *const rttf_sensor,
    out_step: *mut u32,
) -> rttf_status {
    let out = tri!(check_out(out_step));
    // SAFETY: the contract of `sensor` is this function's.
    let s = tri!(unsafe { self::sensor(sensor) });
    // SAFETY: checked, writable (the contract).
    unsafe { out.write(s.fire_step().unwrap_or(RTTF_NO_STEP)) };
    rttf_status::RTTF_OK
}

/// What a fire algorithm sees at the evaluator's last step (rttf-core's
/// `Evaluator::sensing_input`), for an algorithm written in C: written to
/// `*out` while an event is on; `RTTF_E_NO_EVENT` otherwise (before time
/// zero, while debouncing, on and after the step that ended the event),
/// `*out` untouched.
///
/// # Safety
///
/// `ev` is NULL or points to storage given to `rttf_init`; `out` is NULL
/// or points to a writable `rttf_sensing_input`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rttf_sensing_input_get(
    ev: *const crate::rttf_evaluator,
    out: *mut rttf_sensing_input,
) -> rttf_status {
    let out = tri!(check_out(out));
    // SAFETY: the contract of `evaluator` is this function's.
    let ev = tri!(unsafe { evaluator(ev) });
    let Some(input) = ev.sensing_input() else {
        return rttf_status::RTTF_E_NO_EVENT;
    };
    // SAFETY: checked, writable (the contract).
    unsafe { out.write(rttf_sensing_input::from(&input)) };
    rttf_status::RTTF_OK
}
