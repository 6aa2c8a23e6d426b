//! Conversions between the C types and `rttf-core`'s (safe code only).

use crate::types::{
    RTTF_MODEL_ESW, RTTF_MODEL_FRONT_TRIANGLE, RTTF_MODEL_HALFSINE, RTTF_MODEL_HAVERSINE,
    RTTF_MODEL_REAR_TRIANGLE, RTTF_MODEL_SPRING_MASS, RTTF_MODEL_TESW, RTTF_ORIGIN_FIRST_SAMPLE,
    RTTF_ORIGIN_THRESHOLD, RTTF_SIGN_DECELERATION_POSITIVE, RTTF_SIGN_SAE_J211, RTTF_UNIT_G,
    RTTF_UNIT_MPS2, rttf_clearance, rttf_config, rttf_evaluator_status, rttf_faults,
    rttf_model_kind, rttf_outcome, rttf_phase, rttf_status,
};
use crate::{CoreConfig, Evaluator, RTTF_MAX_CLEARANCES, RTTF_NO_STEP};
use rttf_core::models::{Model, ModelError, ModelKind};
use rttf_core::occupant::Restraint;
use rttf_core::{
    AccelUnit, ClearanceResult, ConfigError, FaultCounters, Phase, SampleFault, SignConvention,
    StepOutcome, TimeOrigin,
};

impl From<ConfigError> for rttf_status {
    fn from(e: ConfigError) -> Self {
        match e {
            ConfigError::SamplePeriod => rttf_status::RTTF_E_SAMPLE_PERIOD,
            ConfigError::Clearance => rttf_status::RTTF_E_CLEARANCE,
            ConfigError::TooManyClearances => rttf_status::RTTF_E_TOO_MANY_CLEARANCES,
            ConfigError::InflationTime => rttf_status::RTTF_E_INFLATION_TIME,
            ConfigError::FullScale => rttf_status::RTTF_E_FULL_SCALE,
            ConfigError::ImpactSpeed => rttf_status::RTTF_E_IMPACT_SPEED,
            ConfigError::EventThreshold => rttf_status::RTTF_E_EVENT_THRESHOLD,
            ConfigError::EventTiming => rttf_status::RTTF_E_EVENT_TIMING,
            ConfigError::FireGate => rttf_status::RTTF_E_FIRE_GATE,
            ConfigError::RestraintSlack => rttf_status::RTTF_E_RESTRAINT_SLACK,
            ConfigError::RestraintFrequency => rttf_status::RTTF_E_RESTRAINT_FREQUENCY,
            ConfigError::RestraintDamping => rttf_status::RTTF_E_RESTRAINT_DAMPING,
        }
    }
}

/// The C default configuration: `rttf-core`'s defaults for `rate_hz`.
pub(crate) fn default_config(rate_hz: f32) -> rttf_config {
    c_config(&CoreConfig::from_rate_hz(rate_hz))
}

/// Core's configuration as C's: the one conversion to the C struct. Every
/// core field by name, no `..` (and in [`core_config`], the way back, a
/// struct literal with no `..`): a new core field does not compile in
/// either until the C struct carries it.
pub(crate) fn c_config(config: &CoreConfig) -> rttf_config {
    let CoreConfig {
        sample_period_s,
        unit,
        sign,
        clearances_m,
        clearance_count,
        inflation_s,
        full_scale,
        impact_speed_mps,
        origin,
        event_threshold_mps2,
        debounce_s,
        end_quiet_s,
        max_event_s,
        fire_gate_mps,
        occupant,
    } = *config;
    // No restraint: zeros (a caller who sets `has_restraint` gives slack and
    // frequency; zeros are refused as a frequency).
    let restraint = occupant.map_or([0.0; 3], |r| [r.slack_m(), r.frequency_hz(), r.damping()]);
    rttf_config {
        sample_period_s,
        unit: match unit {
            AccelUnit::G => RTTF_UNIT_G,
            AccelUnit::MetrePerSecondSquared => RTTF_UNIT_MPS2,
        },
        sign: match sign {
            SignConvention::SaeJ211 => RTTF_SIGN_SAE_J211,
            SignConvention::DecelerationPositive => RTTF_SIGN_DECELERATION_POSITIVE,
        },
        origin: match origin {
            TimeOrigin::FirstSample => RTTF_ORIGIN_FIRST_SAMPLE,
            TimeOrigin::Threshold => RTTF_ORIGIN_THRESHOLD,
        },
        clearance_count: clearance_count as u32,
        clearances_m,
        inflation_s,
        full_scale,
        has_impact_speed: u32::from(impact_speed_mps.is_some()),
        impact_speed_mps: impact_speed_mps.unwrap_or(0.0),
        event_threshold_mps2,
        debounce_s,
        end_quiet_s,
        max_event_s,
        fire_gate_mps,
        has_restraint: u32::from(occupant.is_some()),
        restraint_slack_m: restraint[0],
        restraint_frequency_hz: restraint[1],
        restraint_damping: restraint[2],
    }
}

/// Converts and validates a C configuration: the first field out of range
/// gives its error code.
pub(crate) fn core_config(c: &rttf_config) -> Result<CoreConfig, rttf_status> {
    let unit = match c.unit {
        RTTF_UNIT_G => AccelUnit::G,
        RTTF_UNIT_MPS2 => AccelUnit::MetrePerSecondSquared,
        _ => return Err(rttf_status::RTTF_E_UNIT),
    };
    let sign = match c.sign {
        RTTF_SIGN_SAE_J211 => SignConvention::SaeJ211,
        RTTF_SIGN_DECELERATION_POSITIVE => SignConvention::DecelerationPositive,
        _ => return Err(rttf_status::RTTF_E_SIGN),
    };
    let origin = match c.origin {
        RTTF_ORIGIN_FIRST_SAMPLE => TimeOrigin::FirstSample,
        RTTF_ORIGIN_THRESHOLD => TimeOrigin::Threshold,
        _ => return Err(rttf_status::RTTF_E_ORIGIN),
    };
    let impact_speed_mps = match c.has_impact_speed {
        0 => None,
        1 => Some(c.impact_speed_mps),
        _ => return Err(rttf_status::RTTF_E_IMPACT_SPEED),
    };
    // Core's check and core's error (mapped as every configuration error).
    let occupant = match c.has_restraint {
        0 => None,
        1 => Some(
            Restraint::new(
                c.restraint_slack_m,
                c.restraint_frequency_hz,
                c.restraint_damping,
            )
            .map_err(ConfigError::from)?,
        ),
        _ => return Err(rttf_status::RTTF_E_RESTRAINT_SLACK),
    };
    // Every field by name, with no `..`: a new core field does not compile
    // here. The count is core's to check (`with_clearance_count`, then
    // `validate`); the entries past it are not carried.
    let count = c.clearance_count as usize;
    let mut clearances_m = [0.0; RTTF_MAX_CLEARANCES];
    for (d, s) in clearances_m
        .iter_mut()
        .zip(c.clearances_m.iter().take(count))
    {
        *d = *s;
    }
    let config = CoreConfig {
        sample_period_s: c.sample_period_s,
        unit,
        sign,
        clearances_m,
        clearance_count: 0,
        inflation_s: c.inflation_s,
        full_scale: c.full_scale,
        impact_speed_mps,
        origin,
        event_threshold_mps2: c.event_threshold_mps2,
        debounce_s: c.debounce_s,
        end_quiet_s: c.end_quiet_s,
        max_event_s: c.max_event_s,
        fire_gate_mps: c.fire_gate_mps,
        occupant,
    }
    .with_clearance_count(count);
    config.validate()?;
    Ok(config)
}

pub(crate) fn outcome(o: StepOutcome) -> rttf_outcome {
    rttf_outcome {
        reached_mask: o.reached,
        fire_required_mask: o.fire_required,
        event_started: o.event_started,
        event_ended: o.event_ended,
    }
}

/// The warning for one sample, as the evaluator's step classifies it
/// (`Evaluator::sample_fault`, which depends on the configuration alone):
/// `RTTF_W_NON_FINITE` for NaN or infinite, `RTTF_W_SATURATED` at or beyond
/// the full scale, else `RTTF_OK`. Not read from a fault counter changing:
/// a counter saturated at `u32::MAX` no longer moves.
pub(crate) fn sample_warning(ev: &Evaluator, sample: f32) -> rttf_status {
    match ev.sample_fault(sample) {
        None => rttf_status::RTTF_OK,
        Some(SampleFault::NonFinite) => rttf_status::RTTF_W_NON_FINITE,
        Some(SampleFault::Saturated) => rttf_status::RTTF_W_SATURATED,
    }
}

/// `FaultCounters::saturated_mask` bits of the counters of sample faults:
/// `nan`, `infinite`, `saturated`.
const SAMPLE_FAULT_COUNTERS: u8 = 0b111;

/// The warning for a block of samples: `RTTF_W_NON_FINITE` when
/// [`sample_warning`] gives it for any sample, else `RTTF_W_SATURATED` when
/// it gives that for any, else `RTTF_OK`.
///
/// Read from the counters (`before` the block and now) while they can
/// count, which spares a pass over the block: the step counts exactly the
/// faults `sample_fault` finds, and a counter below `u32::MAX` moves with
/// every fault it counts. Once one of them is at `u32::MAX` it no longer
/// moves, and the samples are classified one by one instead.
pub(crate) fn block_warning(
    ev: &Evaluator,
    before: &FaultCounters,
    samples: &[f32],
) -> rttf_status {
    if before.saturated_mask() & SAMPLE_FAULT_COUNTERS != 0 {
        let mut warning = rttf_status::RTTF_OK;
        for &x in samples {
            match sample_warning(ev, x) {
                rttf_status::RTTF_W_NON_FINITE => return rttf_status::RTTF_W_NON_FINITE,
                rttf_status::RTTF_W_SATURATED => warning = rttf_status::RTTF_W_SATURATED,
                _ => {}
            }
        }
        return warning;
    }
    let after = ev.faults();
    if after.nan != before.nan || after.infinite != before.infinite {
        rttf_status::RTTF_W_NON_FINITE
    } else if after.saturated != before.saturated {
        rttf_status::RTTF_W_SATURATED
    } else {
        rttf_status::RTTF_OK
    }
}

fn step_or_none(s: Option<u32>) -> u32 {
    s.unwrap_or(RTTF_NO_STEP)
}

pub(crate) fn clearance(r: &ClearanceResult) -> rttf_clearance {
    rttf_clearance {
        clearance_m: r.clearance_m,
        t_clearance_s: r.t_clearance_s.unwrap_or(f32::NAN),
        rttf_s: r.rttf_s.unwrap_or(f32::NAN),
        margin_s: r.margin_s.unwrap_or(f32::NAN),
        known_step: step_or_none(r.known_step),
        fire_required_step: step_or_none(r.fire_required_step),
        has_rttf: r.rttf_s.is_some(),
        has_fire_required_step: r.fire_required_step.is_some(),
        has_margin: r.margin_s.is_some(),
        has_free_flight: r.free_flight_t_s.is_some(),
        contact_velocity_mps: r.contact_velocity_mps.unwrap_or(f32::NAN),
        t_free_flight_s: r.free_flight_t_s.unwrap_or(f32::NAN),
        rttf_free_flight_s: r.free_flight_rttf_s.unwrap_or(f32::NAN),
    }
}

const EMPTY_CLEARANCE: rttf_clearance = rttf_clearance {
    clearance_m: 0.0,
    t_clearance_s: f32::NAN,
    rttf_s: f32::NAN,
    margin_s: f32::NAN,
    known_step: RTTF_NO_STEP,
    fire_required_step: RTTF_NO_STEP,
    has_rttf: false,
    has_fire_required_step: false,
    has_margin: false,
    has_free_flight: false,
    contact_velocity_mps: f32::NAN,
    t_free_flight_s: f32::NAN,
    rttf_free_flight_s: f32::NAN,
};

fn phase(p: Phase) -> rttf_phase {
    match p {
        Phase::AwaitingFirstSample => rttf_phase::RTTF_PHASE_AWAITING_FIRST_SAMPLE,
        Phase::Armed => rttf_phase::RTTF_PHASE_ARMED,
        Phase::Debouncing => rttf_phase::RTTF_PHASE_DEBOUNCING,
        Phase::InEvent => rttf_phase::RTTF_PHASE_IN_EVENT,
        Phase::Latched => rttf_phase::RTTF_PHASE_LATCHED,
    }
}

fn faults(f: &FaultCounters) -> rttf_faults {
    rttf_faults {
        nan: f.nan,
        infinite: f.infinite,
        saturated: f.saturated,
        gaps: f.gaps,
        missing_samples: f.missing_samples,
    }
}

pub(crate) fn status(ev: &Evaluator) -> rttf_evaluator_status {
    let mut clearances = [EMPTY_CLEARANCE; RTTF_MAX_CLEARANCES];
    for (i, slot) in clearances.iter_mut().enumerate() {
        if let Some(r) = ev.clearance(i) {
            *slot = clearance(&r);
        }
    }
    let kin = ev.kinematics();
    let occ = ev.occupant();
    let nan_or = |f: &dyn Fn(
        &rttf_core::occupant::RestrainedOccupant<RTTF_MAX_CLEARANCES>,
    ) -> Option<f32>| { occ.and_then(f).unwrap_or(f32::NAN) };
    rttf_evaluator_status {
        phase: phase(ev.phase()),
        step_index: ev.step_index(),
        time_s: ev.time_s(),
        sample_period_s: ev.sample_period_s(),
        travel_m: kin.travel,
        delta_v_mps: kin.delta_v,
        deceleration_mps2: kin.decel,
        vehicle_displacement_m: ev.vehicle_displacement().unwrap_or(f32::NAN),
        reached_mask: ev.reached_mask(),
        fire_required_mask: ev.fire_required_mask(),
        degraded: ev.degraded(),
        fire_required: ev.fire_required(),
        fire_step: step_or_none(ev.fire_step()),
        events: ev.events(),
        clearance_count: ev.clearance_count() as u32,
        faults: faults(ev.faults()),
        has_occupant: occ.is_some(),
        occupant_travel_m: nan_or(&|o| Some(o.travel())),
        occupant_velocity_mps: nan_or(&|o| Some(o.velocity())),
        occupant_decel_mps2: nan_or(&|o| Some(o.occupant_decel())),
        occupant_peak_decel_mps2: nan_or(&|o| Some(o.peak_decel().value)),
        occupant_peak_s: nan_or(&|o| Some(o.peak_decel().t_s)),
        occupant_contact_s: nan_or(&|o| o.contact().map(|c| c.t_s)),
        ridedown_efficiency: nan_or(&|o| o.ridedown_efficiency()),
        clearances,
    }
}

impl From<ModelError> for rttf_status {
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::Speed => rttf_status::RTTF_E_MODEL_SPEED,
            ModelError::Crush => rttf_status::RTTF_E_MODEL_CRUSH,
            ModelError::Duration => rttf_status::RTTF_E_MODEL_DURATION,
            ModelError::CentroidRatio | ModelError::KelvinCentroidRatio => {
                rttf_status::RTTF_E_MODEL_CENTROID_RATIO
            }
            ModelError::Overdetermined | ModelError::UnknownKind => rttf_status::RTTF_E_MODEL_KIND,
            // The impact models are not built through the C interface yet.
            ModelError::Mass
            | ModelError::DampingRatio
            | ModelError::Frequency
            | ModelError::Stiffness
            | ModelError::DampingCoefficient
            | ModelError::NoSeparation
            | ModelError::Ratio
            | ModelError::Buffer => rttf_status::RTTF_E_RANGE,
        }
    }
}

/// A closed-form model from a kind, an impact speed (m/s) and a crush (m),
/// built as `rttf_core::models::Model::from_delta_v_crush` builds it: every
/// model of rttf-core.
pub(crate) fn model(
    kind: rttf_model_kind,
    v0_mps: f64,
    crush_m: f64,
) -> Result<Model, rttf_status> {
    let kind = match kind {
        RTTF_MODEL_SPRING_MASS => ModelKind::Sine,
        RTTF_MODEL_ESW => ModelKind::Esw,
        RTTF_MODEL_TESW => ModelKind::Tesw,
        RTTF_MODEL_HALFSINE => ModelKind::Halfsine,
        RTTF_MODEL_HAVERSINE => ModelKind::Haversine,
        RTTF_MODEL_FRONT_TRIANGLE => ModelKind::FrontTriangle,
        RTTF_MODEL_REAR_TRIANGLE => ModelKind::RearTriangle,
        _ => return Err(rttf_status::RTTF_E_MODEL_KIND),
    };
    Ok(Model::from_delta_v_crush(kind, v0_mps, crush_m)?)
}

/// A parameter error of rttf-core as a status code.
pub(crate) fn param_error(e: rttf_core::sensing::ParamError) -> rttf_status {
    use rttf_core::sensing::ParamError as E;
    match e {
        E::UnknownAlgorithm => rttf_status::RTTF_E_ALGORITHM_KIND,
        E::OutOfRange { .. } | E::InvalidValue { .. } => rttf_status::RTTF_E_ALGORITHM_RANGE,
        E::UnknownParameter { .. } | E::Syntax { .. } => rttf_status::RTTF_E_ALGORITHM_PARAM,
    }
}
