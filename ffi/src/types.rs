//! The C types of the interface: status codes, configuration, outcome and
//! status structures. Every type here is `#[repr(C)]` (or a fixed-width
//! integer) so that C and Rust agree on its layout.
//!
//! Types that C writes and Rust reads (the configuration, enumerated
//! arguments) hold only integers and floats, so that any bit pattern C
//! leaves in them is a valid Rust value: an unknown enumerated value is an
//! error code, never undefined behaviour.

use crate::RTTF_MAX_CLEARANCES;

/// Result of every fallible call. `RTTF_OK` (0) is success; negative values
/// are errors (the call did nothing, outputs untouched); positive values are
/// warnings (the call did its work, and a sample fault was found and
/// counted, the counter saturating at `UINT32_MAX`).
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum rttf_status {
    /// Success.
    RTTF_OK = 0,
    /// Warning: a sample was NaN or infinite. The evaluator held the last
    /// deceleration in its place, counted it (`faults.nan` or
    /// `faults.infinite`) and marked the event degraded. Given for every
    /// such sample, also once the counter has saturated.
    RTTF_W_NON_FINITE = 1,
    /// Warning: a sample was at or beyond the full scale (the configured
    /// one, or 10^6 m/s^2 where that comes first). The evaluator clipped it
    /// to full scale, counted it (`faults.saturated`) and marked the event
    /// degraded. Given for every such sample, also once the counter has
    /// saturated.
    RTTF_W_SATURATED = 2,
    /// A required pointer was NULL.
    RTTF_E_NULL = -1,
    /// The storage given to `rttf_init` is smaller than `RTTF_EVALUATOR_SIZE`.
    RTTF_E_STORAGE_SIZE = -2,
    /// A pointer is not aligned for its type (the storage: to
    /// `RTTF_EVALUATOR_ALIGN`).
    RTTF_E_ALIGNMENT = -3,
    /// The handle does not point to storage initialised by `rttf_init`.
    RTTF_E_NOT_INITIALISED = -4,
    /// An argument is out of range (clearance index, block length, a model's
    /// clearance or time, ...).
    RTTF_E_RANGE = -5,
    /// `rttf_command_fire` outside an event: before time zero there is no
    /// time to measure a fire command against; nothing was recorded.
    RTTF_E_NO_EVENT = -6,
    /// Configuration: `unit` is not an `RTTF_UNIT_*` value.
    RTTF_E_UNIT = -7,
    /// Configuration: `sign` is not an `RTTF_SIGN_*` value.
    RTTF_E_SIGN = -8,
    /// Configuration: `origin` is not an `RTTF_ORIGIN_*` value.
    RTTF_E_ORIGIN = -9,
    /// Configuration: sample period not finite or outside 10 us to 1 ms
    /// (100 kHz to 1 kHz).
    RTTF_E_SAMPLE_PERIOD = -10,
    /// Configuration: no clearance, or a clearance not finite and positive
    /// (or above 10 m).
    RTTF_E_CLEARANCE = -11,
    /// Configuration: `clearance_count` above `RTTF_MAX_CLEARANCES`.
    RTTF_E_TOO_MANY_CLEARANCES = -12,
    /// Configuration: inflation time not finite or outside 0 to 1 s.
    RTTF_E_INFLATION_TIME = -13,
    /// Configuration: full scale not positive (use `INFINITY` for none).
    RTTF_E_FULL_SCALE = -14,
    /// Configuration: impact speed not finite or outside 0 to 100 m/s, or
    /// `has_impact_speed` neither 0 nor 1.
    RTTF_E_IMPACT_SPEED = -15,
    /// Configuration: event threshold not finite or not positive.
    RTTF_E_EVENT_THRESHOLD = -16,
    /// Configuration: debounce (0 to 0.5 s), end-quiet time or maximum event
    /// length (0 to 60 s) out of range or out of order.
    RTTF_E_EVENT_TIMING = -17,
    /// Configuration: fire gate (velocity change) not finite or negative.
    RTTF_E_FIRE_GATE = -18,
    /// Configuration: restraint slack NaN, negative or finite above 1000 m,
    /// or `has_restraint` neither 0 nor 1.
    RTTF_E_RESTRAINT_SLACK = -19,
    /// Configuration: restraint natural frequency not finite or outside 0.5
    /// to 100 Hz.
    RTTF_E_RESTRAINT_FREQUENCY = -20,
    /// Configuration: restraint damping ratio not finite or outside 0 to
    /// below 2.
    RTTF_E_RESTRAINT_DAMPING = -21,
    /// Closed-form model: `kind` is not an `RTTF_MODEL_*` value.
    RTTF_E_MODEL_KIND = -30,
    /// Closed-form model: impact speed (velocity change) not finite or
    /// outside 1e-6 to 1e3 m/s.
    RTTF_E_MODEL_SPEED = -31,
    /// Closed-form model: dynamic crush not finite or outside 1e-6 to 1e3 m.
    RTTF_E_MODEL_CRUSH = -32,
    /// Closed-form model: the pulse duration derived from the speed and the
    /// crush is outside 1e-6 to 1e3 s.
    RTTF_E_MODEL_DURATION = -33,
    /// Closed-form model: the TESW centroid ratio is outside [1/3, 2/3].
    RTTF_E_MODEL_CENTROID_RATIO = -34,
    /// Fire algorithm: `kind` is not an `RTTF_ALGORITHM_*` value.
    RTTF_E_ALGORITHM_KIND = -40,
    /// Fire algorithm: no parameter of that name or index, or a parameter
    /// count that is neither 0 nor the length of the algorithm's table.
    RTTF_E_ALGORITHM_PARAM = -41,
    /// Fire algorithm: a parameter value is not finite or outside its
    /// table range.
    RTTF_E_ALGORITHM_RANGE = -42,
}

/// Unit of the acceleration samples: one of `RTTF_UNIT_*`.
pub type rttf_accel_unit = u32;
/// Samples in multiples of standard gravity, 1 g = 9.80665 m/s^2.
pub const RTTF_UNIT_G: rttf_accel_unit = 0;
/// Samples in m/s^2.
pub const RTTF_UNIT_MPS2: rttf_accel_unit = 1;

/// Sign convention of the samples: one of `RTTF_SIGN_*`.
pub type rttf_sign_convention = u32;
/// SAE J211-1: vehicle x axis forward, so a frontal deceleration is
/// negative.
pub const RTTF_SIGN_SAE_J211: rttf_sign_convention = 0;
/// Deceleration positive (data recorded the other way, or a sled pulse).
pub const RTTF_SIGN_DECELERATION_POSITIVE: rttf_sign_convention = 1;

/// Where time zero is: one of `RTTF_ORIGIN_*`.
pub type rttf_time_origin = u32;
/// Time zero is the first sample given (recorded data aligned to first
/// contact); after that event ends, later events start as with
/// `RTTF_ORIGIN_THRESHOLD`.
pub const RTTF_ORIGIN_FIRST_SAMPLE: rttf_time_origin = 0;
/// Time zero is the first sample of a run of `debounce_s` over the event
/// threshold (an ECU's wake-up).
pub const RTTF_ORIGIN_THRESHOLD: rttf_time_origin = 1;

/// Evaluator configuration. Start from `rttf_config_default(rate_hz)` and
/// change fields; `rttf_init` (or `rttf_config_validate`) checks every field
/// and returns the code of the first one out of range.
///
/// Defaults: SAE J211 signs, samples in g, one clearance of 0.127 m, 30 ms
/// inflation, no full scale (`INFINITY`), no impact speed, time zero at the
/// first sample, event threshold 3 g for 1 ms, event end after 20 ms below
/// it or 300 ms in all, fire gate 3.6 m/s.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct rttf_config {
    /// Sample period, s (10 us to 1 ms).
    pub sample_period_s: f32,
    /// Unit of the samples (`RTTF_UNIT_G` or `RTTF_UNIT_MPS2`).
    pub unit: rttf_accel_unit,
    /// Sign convention of the samples (`RTTF_SIGN_*`).
    pub sign: rttf_sign_convention,
    /// Time origin (`RTTF_ORIGIN_*`).
    pub origin: rttf_time_origin,
    /// Number of clearances in use, 1 to `RTTF_MAX_CLEARANCES`.
    pub clearance_count: u32,
    /// Clearances (free travel of the unbelted occupant to the deployed
    /// bag), m, each finite, positive and at most 10 m; the first
    /// `clearance_count` are used, in this order.
    pub clearances_m: [f32; RTTF_MAX_CLEARANCES],
    /// Bag inflation time, s (0 to 1 s): RTTF = t_clearance - inflation.
    pub inflation_s: f32,
    /// Sensor full scale in the sample unit (magnitude); a sample at or
    /// beyond it counts as saturated and is clipped. `INFINITY` for none.
    pub full_scale: f32,
    /// 1 when `impact_speed_mps` is set (the vehicle displacement is then
    /// computed), 0 when it is unknown.
    pub has_impact_speed: u32,
    /// Impact speed, m/s (0 to 100), positive; used only when
    /// `has_impact_speed` is 1.
    pub impact_speed_mps: f32,
    /// Event threshold on the deceleration, m/s^2 (positive).
    pub event_threshold_mps2: f32,
    /// Time over the threshold before an event starts, s (0 to 0.5 s).
    pub debounce_s: f32,
    /// Time below the threshold that ends an event, s.
    pub end_quiet_s: f32,
    /// Longest event, s; the event ends then in any case.
    pub max_event_s: f32,
    /// Velocity change, m/s, below which the reference predictor never
    /// requires fire.
    pub fire_gate_mps: f32,
    /// 1 when the occupant is belted (the restraint below is used, and the
    /// clearance results follow the belted occupant's travel: `rttf-core`'s
    /// `occupant` module, docs/method.md section 5.1), 0 for the unbelted
    /// occupant in free flight (the default).
    pub has_restraint: u32,
    /// Restraint slack (free travel before the belt pulls), m: 0 to 1000,
    /// or `INFINITY` (free flight). Used only when `has_restraint` is 1.
    pub restraint_slack_m: f32,
    /// Restraint natural frequency, Hz (0.5 to 100).
    pub restraint_frequency_hz: f32,
    /// Restraint damping ratio (0 to below 2; 0 undamped).
    pub restraint_damping: f32,
}

/// Where the evaluator is in its event cycle.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum rttf_phase {
    /// Waiting for the first sample (`RTTF_ORIGIN_FIRST_SAMPLE`).
    RTTF_PHASE_AWAITING_FIRST_SAMPLE = 0,
    /// Waiting for the deceleration to cross the event threshold.
    RTTF_PHASE_ARMED = 1,
    /// Over the threshold, inside the debounce time.
    RTTF_PHASE_DEBOUNCING = 2,
    /// In an event: time runs from time zero.
    RTTF_PHASE_IN_EVENT = 3,
    /// An event ended having reached at least one clearance; the results are
    /// latched until `rttf_reset`.
    RTTF_PHASE_LATCHED = 4,
}

/// What a step (or a block, or a gap) changed. Bit `i` of a mask stands for
/// clearance `i`, in configuration order.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct rttf_outcome {
    /// Clearances reached in this call: their RTTF became known.
    pub reached_mask: u8,
    /// Clearances for which the reference predictor raised fire-required in
    /// this call.
    pub fire_required_mask: u8,
    /// An event started in this call (time zero is known).
    pub event_started: bool,
    /// The event ended in this call.
    pub event_ended: bool,
}

/// Input fault counters since `rttf_init` or `rttf_reset`; each saturates at
/// `UINT32_MAX`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct rttf_faults {
    /// NaN samples (replaced by the last deceleration).
    pub nan: u32,
    /// Infinite samples (replaced by the last deceleration).
    pub infinite: u32,
    /// Samples at or beyond the full scale (clipped to it).
    pub saturated: u32,
    /// Gaps reported with `rttf_report_gap`.
    pub gaps: u32,
    /// Samples missing in those gaps.
    pub missing_samples: u32,
}

/// Result for one clearance of the current (or latched) event. A value that
/// is not known yet is NaN (times) or `RTTF_NO_STEP` (steps), and its
/// `has_*` flag is false.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct rttf_clearance {
    /// The clearance, m.
    pub clearance_m: f32,
    /// Time the travel reached the clearance, s from time zero, interpolated
    /// inside the sample interval; NaN while not reached.
    pub t_clearance_s: f32,
    /// Required time to fire, `t_clearance - inflation`, s from time zero
    /// (negative when the bag could not be in time even if fired at zero);
    /// NaN while not known.
    pub rttf_s: f32,
    /// `rttf - t_fire`, s, once both are known (negative: the fire command
    /// was late); NaN otherwise.
    pub margin_s: f32,
    /// Step (sample index from time zero) at which the RTTF became known;
    /// `RTTF_NO_STEP` while not known.
    pub known_step: u32,
    /// Step at which the reference predictor first required fire;
    /// `RTTF_NO_STEP` while it has not.
    pub fire_required_step: u32,
    /// The clearance was reached: `t_clearance_s`, `rttf_s` and `known_step`
    /// are set.
    pub has_rttf: bool,
    /// `fire_required_step` is set.
    pub has_fire_required_step: bool,
    /// `margin_s` is set (the RTTF and a fire command are both known).
    pub has_margin: bool,
    /// The free flight reached the clearance: `t_free_flight_s` and
    /// `rttf_free_flight_s` are set (with no restraint they equal
    /// `t_clearance_s` and `rttf_s`).
    pub has_free_flight: bool,
    /// The occupant's velocity relative to the vehicle when it reached the
    /// clearance (the configured occupant's: belted with a restraint), m/s;
    /// NaN while not reached.
    pub contact_velocity_mps: f32,
    /// Time the unbelted occupant's free flight reached the clearance, s;
    /// NaN while not reached.
    pub t_free_flight_s: f32,
    /// Free flight's RTTF, `t_free_flight - inflation`, s; NaN while not
    /// known.
    pub rttf_free_flight_s: f32,
}

/// Snapshot of an evaluator, from `rttf_get_status`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct rttf_evaluator_status {
    /// Phase of the event cycle.
    pub phase: rttf_phase,
    /// Sample index from time zero of the last sample, 0 at time zero.
    pub step_index: u32,
    /// Time of the last sample from time zero, s.
    pub time_s: f32,
    /// Sample period, s.
    pub sample_period_s: f32,
    /// Unbelted occupant free-flight travel relative to the vehicle since
    /// time zero (the sled displacement s), m, positive forward.
    pub travel_m: f32,
    /// Velocity change since time zero, m/s, positive when the vehicle
    /// slows (the occupant's speed relative to the vehicle interior).
    pub delta_v_mps: f32,
    /// Deceleration at the last sample, m/s^2, positive when slowing down.
    pub deceleration_mps2: f32,
    /// Vehicle displacement since time zero (the crush against a rigid
    /// barrier), m; NaN when the impact speed is not configured.
    pub vehicle_displacement_m: f32,
    /// Bit `i` set when clearance `i` has been reached (its RTTF is known).
    pub reached_mask: u8,
    /// Bit `i` set when the reference predictor requires fire for clearance
    /// `i`.
    pub fire_required_mask: u8,
    /// A fault (non-finite or saturated sample, gap) touched this event.
    pub degraded: bool,
    /// The reference predictor requires fire for at least one clearance.
    pub fire_required: bool,
    /// Step of the caller's fire command in this event; `RTTF_NO_STEP` if
    /// none.
    pub fire_step: u32,
    /// Events started since `rttf_init` or `rttf_reset` (saturating).
    pub events: u32,
    /// Number of clearances evaluated; entries of `clearances` past it have
    /// `clearance_m` 0 and nothing known (NaN, `RTTF_NO_STEP`, false).
    pub clearance_count: u32,
    /// Input fault counters.
    pub faults: rttf_faults,
    /// A restraint is configured: the `occupant_*` fields and
    /// `ridedown_efficiency` describe the belted occupant (else they are NaN).
    pub has_occupant: bool,
    /// Belted occupant travel relative to the vehicle, m, positive forward.
    pub occupant_travel_m: f32,
    /// Belted occupant velocity relative to the vehicle, m/s.
    pub occupant_velocity_mps: f32,
    /// Belted occupant deceleration (the restraint's pull per unit mass, the
    /// model's chest x deceleration), m/s^2, positive slowing.
    pub occupant_decel_mps2: f32,
    /// Its largest value in this event, m/s^2.
    pub occupant_peak_decel_mps2: f32,
    /// Time of that peak, s from time zero.
    pub occupant_peak_s: f32,
    /// Time the slack was first taken up, s; NaN before.
    pub occupant_contact_s: f32,
    /// Ridedown efficiency so far, `integral a_o v dt / (v0^2 / 2)`; NaN
    /// without a restraint or an impact speed.
    pub ridedown_efficiency: f32,
    /// Per-clearance results, in configuration order.
    pub clearances: [rttf_clearance; RTTF_MAX_CLEARANCES],
}

/// Longest configuration error text, with its NUL (checked at compile time).
const CONFIG_TEXT_LEN: usize = 128;

/// `text` as a NUL-terminated C string in a fixed array (compile time: a
/// text too long or holding a NUL does not compile).
const fn c_text(text: &str) -> [u8; CONFIG_TEXT_LEN] {
    let bytes = text.as_bytes();
    assert!(
        bytes.len() < CONFIG_TEXT_LEN,
        "a config error text is too long"
    );
    let mut out = [0u8; CONFIG_TEXT_LEN];
    let mut i = 0;
    while i < bytes.len() {
        assert!(bytes[i] != 0, "a config error text holds a NUL");
        out[i] = bytes[i];
        i += 1;
    }
    out
}

/// Core's texts of every `ConfigError`, by code, as C strings: the one
/// table of configuration error texts is core's
/// ([`rttf_core::ConfigError::message`]).
static CONFIG_TEXTS: [[u8; CONFIG_TEXT_LEN]; rttf_core::ConfigError::ALL.len()] = {
    let mut t = [[0u8; CONFIG_TEXT_LEN]; rttf_core::ConfigError::ALL.len()];
    let mut i = 0;
    while i < t.len() {
        t[i] = c_text(rttf_core::ConfigError::ALL[i].message());
        i += 1;
    }
    t
};

/// Core's text of the configuration error a status stands for (the
/// mapping is the one `From<ConfigError> for rttf_status`).
fn config_error_text(status: rttf_status) -> Option<&'static core::ffi::CStr> {
    let (i, _) = rttf_core::ConfigError::ALL
        .iter()
        .enumerate()
        .find(|(_, e)| rttf_status::from(**e) == status)?;
    core::ffi::CStr::from_bytes_until_nul(CONFIG_TEXTS.get(i)?).ok()
}

/// The description of a status code, for `rttf_status_message`.
pub(crate) fn message(status: i32) -> &'static core::ffi::CStr {
    use rttf_status as S;
    const CODES: [rttf_status; 32] = [
        S::RTTF_OK,
        S::RTTF_W_NON_FINITE,
        S::RTTF_W_SATURATED,
        S::RTTF_E_NULL,
        S::RTTF_E_STORAGE_SIZE,
        S::RTTF_E_ALIGNMENT,
        S::RTTF_E_NOT_INITIALISED,
        S::RTTF_E_RANGE,
        S::RTTF_E_NO_EVENT,
        S::RTTF_E_UNIT,
        S::RTTF_E_SIGN,
        S::RTTF_E_ORIGIN,
        S::RTTF_E_SAMPLE_PERIOD,
        S::RTTF_E_CLEARANCE,
        S::RTTF_E_TOO_MANY_CLEARANCES,
        S::RTTF_E_INFLATION_TIME,
        S::RTTF_E_FULL_SCALE,
        S::RTTF_E_IMPACT_SPEED,
        S::RTTF_E_EVENT_THRESHOLD,
        S::RTTF_E_EVENT_TIMING,
        S::RTTF_E_FIRE_GATE,
        S::RTTF_E_RESTRAINT_SLACK,
        S::RTTF_E_RESTRAINT_FREQUENCY,
        S::RTTF_E_RESTRAINT_DAMPING,
        S::RTTF_E_MODEL_KIND,
        S::RTTF_E_MODEL_SPEED,
        S::RTTF_E_MODEL_CRUSH,
        S::RTTF_E_MODEL_DURATION,
        S::RTTF_E_MODEL_CENTROID_RATIO,
        S::RTTF_E_ALGORITHM_KIND,
        S::RTTF_E_ALGORITHM_PARAM,
        S::RTTF_E_ALGORITHM_RANGE,
    ];
    let Some(code) = CODES.into_iter().find(|c| *c as i32 == status) else {
        return c"unknown status code";
    };
    // A configuration error's text is core's (`ConfigError::message`).
    if let Some(text) = config_error_text(code) {
        return text;
    }
    match code {
        S::RTTF_OK => c"ok",
        S::RTTF_W_NON_FINITE => c"warning: non-finite sample held and counted",
        S::RTTF_W_SATURATED => c"warning: saturated sample clipped and counted",
        S::RTTF_E_NULL => c"a required pointer is NULL",
        S::RTTF_E_STORAGE_SIZE => c"storage smaller than RTTF_EVALUATOR_SIZE",
        S::RTTF_E_ALIGNMENT => c"pointer not aligned for its type",
        S::RTTF_E_NOT_INITIALISED => c"handle does not point to storage initialised by rttf_init",
        S::RTTF_E_RANGE => c"argument out of range",
        S::RTTF_E_NO_EVENT => c"no event in progress: fire command not recorded",
        S::RTTF_E_UNIT => c"unknown sample unit",
        S::RTTF_E_SIGN => c"unknown sign convention",
        S::RTTF_E_ORIGIN => c"unknown time origin",
        S::RTTF_E_MODEL_KIND => c"unknown closed-form model kind",
        S::RTTF_E_MODEL_SPEED => c"model speed must be finite, 1e-6 to 1e3 m/s",
        S::RTTF_E_MODEL_CRUSH => c"model crush must be finite, 1e-6 to 1e3 m",
        S::RTTF_E_MODEL_DURATION => c"model pulse duration must be 1e-6 to 1e3 s",
        S::RTTF_E_MODEL_CENTROID_RATIO => c"TESW centroid ratio tc/tm must lie in [1/3, 2/3]",
        S::RTTF_E_ALGORITHM_KIND => c"unknown fire algorithm kind",
        S::RTTF_E_ALGORITHM_PARAM => {
            c"no such fire algorithm parameter, or a parameter count other than 0 or the table's"
        }
        S::RTTF_E_ALGORITHM_RANGE => c"fire algorithm parameter not finite or outside its range",
        // Answered above, from core's texts.
        S::RTTF_E_SAMPLE_PERIOD
        | S::RTTF_E_RESTRAINT_SLACK
        | S::RTTF_E_RESTRAINT_FREQUENCY
        | S::RTTF_E_RESTRAINT_DAMPING
        | S::RTTF_E_CLEARANCE
        | S::RTTF_E_TOO_MANY_CLEARANCES
        | S::RTTF_E_INFLATION_TIME
        | S::RTTF_E_FULL_SCALE
        | S::RTTF_E_IMPACT_SPEED
        | S::RTTF_E_EVENT_THRESHOLD
        | S::RTTF_E_EVENT_TIMING
        | S::RTTF_E_FIRE_GATE => c"configuration rejected",
    }
}

/// Closed-form crash pulse model: one of `RTTF_MODEL_*`. Each is built from
/// an impact speed `v0` (m/s) and a dynamic crush `c` (m), as rttf-core's
/// `Model::from_delta_v_crush` builds it.
pub type rttf_model_kind = u32;
/// Spring-mass (sine) model: `x(t) = c sin(w t)`, `w = v0 / c`; elastic, so
/// the total velocity change is `2 v0` (rebound).
pub const RTTF_MODEL_SPRING_MASS: rttf_model_kind = 0;
/// Equivalent square wave: constant deceleration `v0^2 / (2 c)` for
/// `tm = 2 c / v0`.
pub const RTTF_MODEL_ESW: rttf_model_kind = 1;
/// Tipped equivalent square wave with centroid ratio `tc/tm = 0.6`:
/// `tm = c / (0.6 v0)`.
pub const RTTF_MODEL_TESW: rttf_model_kind = 2;
/// Halfsine `d = D sin(pi t / T)` with `dv(T) = v0`; `T = 2 c / v0`.
pub const RTTF_MODEL_HALFSINE: rttf_model_kind = 3;
/// Haversine `d = (D/2)(1 - cos(2 pi t / T))` with `dv(T) = v0`; `T = 2 c / v0`.
pub const RTTF_MODEL_HAVERSINE: rttf_model_kind = 4;
/// Front-loaded triangle `d = D (1 - t/T)` with `dv(T) = v0`; `T = 3 c / v0`.
pub const RTTF_MODEL_FRONT_TRIANGLE: rttf_model_kind = 5;
/// Rear-loaded triangle `d = D t / T` with `dv(T) = v0`; `T = 3 c / (2 v0)`.
pub const RTTF_MODEL_REAR_TRIANGLE: rttf_model_kind = 6;

/// Built-in fire algorithm: one of `RTTF_ALGORITHM_*`, rttf-core's
/// `AlgorithmKind` codes (the replay link carries the same byte).
pub type rttf_algorithm_kind = u32;
/// `dv-gate`: the evaluator's reference predictor (dv above a gate and the
/// travel projected over the inflation time reaches the clearance).
/// Parameters: gate (m/s), clearance (m), inflation (s).
pub const RTTF_ALGORITHM_DV_GATE: rttf_algorithm_kind = 1;
/// `window`: the velocity change over a moving window reaches a threshold.
/// Parameters: window (s), threshold (m/s).
pub const RTTF_ALGORITHM_WINDOW: rttf_algorithm_kind = 2;
/// `predicted`: projected travel reaches the clearance, gated by the
/// windowed velocity change. Parameters: clearance (m), horizon (s),
/// window (s), severity (m/s).
pub const RTTF_ALGORITHM_PREDICTED: rttf_algorithm_kind = 3;
/// `immunity`: dv leaves the velocity-displacement immunity box.
/// Parameters: velocity (m/s), travel (m).
pub const RTTF_ALGORITHM_IMMUNITY: rttf_algorithm_kind = 4;
/// `vt-boundary`: dv crosses the velocity-time boundary `max(floor,
/// floor (t / knee)^2)` at or after the start. Parameters: floor (m/s),
/// knee (s), start (s).
pub const RTTF_ALGORITHM_VT_BOUNDARY: rttf_algorithm_kind = 5;
/// `combined`: the velocity-time boundary of `vt-boundary`, gated by the
/// velocity change over a window reaching a severity. Parameters: floor
/// (m/s), knee (s), start (s), window (s), severity (m/s).
pub const RTTF_ALGORITHM_COMBINED: rttf_algorithm_kind = 6;

/// What a fire algorithm sees at one step (`rttf-c-abi`, shared with the
/// host's plug-in loader), with its conversions to and from rttf-core's
/// `SensingInput`.
pub use rttf_c_abi::rttf_sensing_input;

/// A lumped-parameter front (Kelvin or Maxwell element) against a rigid
/// barrier, as `rttf_model_kelvin_*` and `rttf_model_maxwell_*` describe it:
/// SI units, `double` (the models are the reference the evaluator is judged
/// against).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rttf_impact_model {
    /// Impact speed, m/s.
    pub v0_mps: f64,
    /// Damping ratio `z` (0 to below 1).
    pub damping_ratio: f64,
    /// Undamped natural frequency `f = wn / 2 pi`, Hz.
    pub frequency_hz: f64,
    /// Dynamic crush `C`, m.
    pub crush_m: f64,
    /// Time of dynamic crush `tm`, s.
    pub t_crush_s: f64,
    /// Separation from the barrier (the contact force back to zero), s.
    pub t_separation_s: f64,
    /// Coefficient of restitution `e` (rebound speed over `v0`).
    pub restitution: f64,
    /// Largest deceleration, m/s^2.
    pub peak_decel_mps2: f64,
}

/// Two vehicles head-on, each front a Kelvin element, in series through a
/// massless interface (`rttf_model_v2v`). Index 0 is vehicle 1.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct rttf_v2v_result {
    /// Coefficient of restitution of the crash.
    pub restitution: f64,
    /// Separation, s.
    pub t_separation_s: f64,
    /// Each vehicle's velocity change, m/s.
    pub delta_v_mps: [f64; 2],
    /// Each vehicle's peak deceleration, m/s^2.
    pub peak_decel_mps2: [f64; 2],
    /// Each vehicle's time to the clearance, s (NaN: never reached).
    pub t_clearance_s: [f64; 2],
    /// Each vehicle's required time to fire, s (NaN: never reached).
    pub rttf_s: [f64; 2],
}
