//! `rttf.Evaluator`: the streaming core itself (`rttf_core::Evaluator`, the
//! one the firmware and the C API run), sample by sample or block by block.

use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use rttf_core::occupant::RestrainedOccupant;
use rttf_core::{
    AccelUnit, Config, Evaluator as Core, Phase, SignConvention, StepOutcome, TimeOrigin,
};
use rttf_sim::evaluate::MAX_CLEARANCES;
use rttf_sim::occupant_spec::OccupantSpec;

use crate::errors::config_error;

/// The streaming RTTF evaluator of the firmware and the C API.
///
/// Evaluator(*, sample_rate_hz, clearances=(0.127,), inflation=0.030,
///           time_origin="first_sample", sign="j211", unit="g", v0=None,
///           full_scale=None, event_threshold=3 g, debounce=0.001,
///           end_quiet=0.020, max_event=0.3, fire_gate=3.7, occupant=None)
///
/// Every argument is a keyword. sample_rate_hz is required: the core
/// integrates with a fixed sample period, fixed at construction (1 to
/// 100 kHz). clearances: m (1 to 8). inflation: s.
/// time_origin: "first_sample" (recorded data aligned to first contact) or
///     "threshold" (an ECU's wake-up: the first sample of a run of
///     `debounce` s over `event_threshold` m/s^2).
/// sign: "j211" (a frontal deceleration negative) or "decel_positive".
/// unit: of the samples, "g" or "m/s^2". v0: impact speed, m/s (for the
///     vehicle displacement). full_scale: the sensor's, in `unit`.
/// occupant: None or "unbelted" (free flight), or
///     "belted:slack=LEN,frequency=FREQ[,damping=Z]" (the CLI's
///     `--occupant` syntax and parser): the belted occupant's travel then
///     gives the requirement (`rttf_s`, `reached_mask`, ...), free flight's
///     is reported beside it. "dummy:..." needs the test's file: identify
///     the restraint with `rttf.identify_occupant` and give it as belted.
///
/// `step(a)` and `step_block(array)` feed samples (bit-identical however the
/// stream is cut) and return what changed; `status()` gives the fields of
/// the C API's `rttf_evaluator_status`, with None where C has NaN or
/// `RTTF_NO_STEP` (not known yet). Raises ConfigError for a
/// configuration out of range (naming the field, as the core's check does).
#[pyclass(module = "rttf")]
pub struct Evaluator {
    core: Core<MAX_CLEARANCES>,
    block: Vec<f32>,
}

fn outcome(py: Python<'_>, o: StepOutcome) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("reached_mask", o.reached)?;
    d.set_item("fire_required_mask", o.fire_required)?;
    d.set_item("event_started", o.event_started)?;
    d.set_item("event_ended", o.event_ended)?;
    Ok(d)
}

fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::AwaitingFirstSample => "awaiting_first_sample",
        Phase::Armed => "armed",
        Phase::Debouncing => "debouncing",
        Phase::InEvent => "in_event",
        Phase::Latched => "latched",
    }
}

#[pymethods]
impl Evaluator {
    #[new]
    #[pyo3(signature = (*, sample_rate_hz, clearances = vec![0.127], inflation = 0.030,
        time_origin = "first_sample", sign = "j211", unit = "g", v0 = None, full_scale = None,
        event_threshold = None, debounce = 0.001, end_quiet = 0.020, max_event = 0.3,
        fire_gate = None, occupant = None))]
    fn new(
        sample_rate_hz: f64,
        clearances: Vec<f64>,
        inflation: f64,
        time_origin: &str,
        sign: &str,
        unit: &str,
        v0: Option<f64>,
        full_scale: Option<f64>,
        event_threshold: Option<f64>,
        debounce: f64,
        end_quiet: f64,
        max_event: f64,
        fire_gate: Option<f64>,
        occupant: Option<&str>,
    ) -> PyResult<Self> {
        let restraint = match occupant.map(crate::evaluation::occupant_spec).transpose()? {
            None | Some(OccupantSpec::Unbelted) => None,
            Some(OccupantSpec::Belted(r)) => Some(r),
            Some(OccupantSpec::Dummy { seat, segment }) => {
                return Err(config_error(format!(
                    "occupant \"dummy:{}:{}\": the Evaluator streams samples and reads no file: \
                     identify the dummy with rttf.identify_occupant(path) and give its restraint \
                     as \"belted:slack=LEN,frequency=FREQ[,damping=Z]\"",
                    seat.name(),
                    segment.name()
                )));
            }
        };
        let origin = match time_origin {
            "first_sample" => TimeOrigin::FirstSample,
            "threshold" => TimeOrigin::Threshold,
            o => {
                return Err(config_error(format!(
                    "time_origin {o:?}: one of \"first_sample\", \"threshold\""
                )));
            }
        };
        let sign = match sign {
            "j211" => SignConvention::SaeJ211,
            "decel_positive" => SignConvention::DecelerationPositive,
            s => {
                return Err(config_error(format!(
                    "sign {s:?}: one of \"j211\", \"decel_positive\""
                )));
            }
        };
        let unit = match unit {
            "g" => AccelUnit::G,
            "m/s^2" | "m/s2" | "mps2" => AccelUnit::MetrePerSecondSquared,
            u => return Err(config_error(format!("unit {u:?}: one of \"g\", \"m/s^2\""))),
        };
        if clearances.is_empty() || clearances.len() > MAX_CLEARANCES {
            return Err(config_error(format!(
                "clearances: 1 to {MAX_CLEARANCES}, not {}",
                clearances.len()
            )));
        }
        let c: Vec<f32> = clearances.iter().map(|&x| x as f32).collect();
        let mut config = Config::<MAX_CLEARANCES>::new((1.0 / sample_rate_hz) as f32)
            .with_clearances(&c)
            .with_inflation(inflation as f32)
            .with_origin(origin)
            .with_sign(sign)
            .with_unit(unit)
            .with_event_end(end_quiet as f32, max_event as f32)
            .with_occupant(restraint);
        let threshold = event_threshold.map_or(config.event_threshold_mps2, |t| t as f32);
        config = config.with_event_threshold(threshold, debounce as f32);
        if let Some(v) = v0 {
            config = config.with_impact_speed(v as f32);
        }
        if let Some(f) = full_scale {
            config = config.with_full_scale(f as f32);
        }
        if let Some(g) = fire_gate {
            config = config.with_fire_gate(g as f32);
        }
        let core = Core::new(&config).map_err(|e| config_error(format!("Evaluator: {e}")))?;
        Ok(Self {
            core,
            block: Vec::new(),
        })
    }

    /// Feeds one sample (in the configured unit and sign); returns what
    /// changed: `reached_mask`, `fire_required_mask` (bit i: clearance i),
    /// `event_started`, `event_ended`.
    fn step<'py>(&mut self, py: Python<'py>, accel: f64) -> PyResult<Bound<'py, PyDict>> {
        outcome(py, self.core.step(accel as f32))
    }

    /// Feeds a block of samples (a 1-D numpy array, float32 or float64;
    /// float64 is rounded to the core's float32 as `evaluate` rounds it):
    /// bit-identical to stepping them one by one. Returns what changed over
    /// the block.
    fn step_block<'py>(
        &mut self,
        py: Python<'py>,
        samples: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let o = if let Ok(a) = samples.extract::<PyReadonlyArray1<'_, f32>>() {
            if let Ok(s) = a.as_slice() {
                self.core.step_block(s)
            } else {
                self.block.clear();
                self.block.extend(a.as_array().iter().copied());
                self.core.step_block(&self.block)
            }
        } else {
            let v = crate::pulse::float_array(py, "samples", samples)?;
            self.block.clear();
            self.block.extend(v.iter().map(|&x| x as f32));
            self.core.step_block(&self.block)
        };
        outcome(py, o)
    }

    /// Reports `missing` lost samples (a dropped frame): time advances with
    /// the last deceleration held; the event is marked degraded.
    fn report_gap<'py>(&mut self, py: Python<'py>, missing: u32) -> PyResult<Bound<'py, PyDict>> {
        outcome(py, self.core.report_gap(missing))
    }

    /// Records the caller's fire command at the current step (the first one
    /// of an event counts); False outside an event.
    fn command_fire(&mut self) -> bool {
        self.core.command_fire()
    }

    /// Back to the state after construction.
    fn reset(&mut self) {
        self.core.reset();
    }

    /// What a fire algorithm sees at the last step (a dict of `step`, `t`,
    /// `period`, `decel`, `dv`, `travel`, `event`, `degraded`), or None
    /// outside an event.
    fn sensing_input<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(i) = self.core.sensing_input() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("step", i.step)?;
        d.set_item("t", i.t_s)?;
        d.set_item("period", i.period_s)?;
        d.set_item("decel", i.decel_mps2)?;
        d.set_item("dv", i.delta_v_mps)?;
        d.set_item("travel", i.travel_m)?;
        d.set_item("event", i.event)?;
        d.set_item("degraded", i.degraded)?;
        Ok(Some(d))
    }

    /// A snapshot with the fields of the C API's `rttf_evaluator_status`:
    /// `phase` (its name), `step_index`, `time_s`, `sample_period_s`,
    /// `travel_m`, `delta_v_mps`, `deceleration_mps2`,
    /// `vehicle_displacement_m`, `reached_mask`, `fire_required_mask`,
    /// `degraded`, `fire_required`, `fire_step`, `events`,
    /// `clearance_count`, `faults` (dict), the belted occupant's
    /// `has_occupant`, `occupant_travel_m` (m), `occupant_velocity_mps`
    /// (m/s, relative to the vehicle), `occupant_decel_mps2` (m/s^2,
    /// positive slowing), `occupant_peak_decel_mps2`, `occupant_peak_s`
    /// (s), `occupant_contact_s` (s, the slack taken up) and
    /// `ridedown_efficiency` (0 to 1; needs `v0`), and `clearances` (one
    /// dict per clearance: `clearance_m`, `t_clearance_s`, `rttf_s`,
    /// `margin_s`, `known_step`, `fire_required_step`, `has_rttf`,
    /// `has_fire_required_step`, `has_margin`, `has_free_flight`,
    /// `contact_velocity_mps`, `t_free_flight_s`, `rttf_free_flight_s`;
    /// with an occupant, `t_clearance_s` and `rttf_s` are the belted
    /// occupant's and the free flight's are beside them). Where C gives NaN
    /// or `RTTF_NO_STEP` for "not known" (a clearance not reached, no fire
    /// command, no margin, no vehicle displacement without `v0`, no
    /// occupant), this gives None: a number here is always a value, and
    /// `has_rttf`, `has_fire_required_step`, `has_margin`,
    /// `has_free_flight` and `has_occupant` say the same as `is not None`.
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let ev = &self.core;
        let k = ev.kinematics();
        let d = PyDict::new(py);
        d.set_item("phase", phase_name(ev.phase()))?;
        d.set_item("step_index", ev.step_index())?;
        d.set_item("time_s", ev.time_s())?;
        d.set_item("sample_period_s", ev.sample_period_s())?;
        d.set_item("travel_m", k.travel)?;
        d.set_item("delta_v_mps", k.delta_v)?;
        d.set_item("deceleration_mps2", k.decel)?;
        d.set_item("vehicle_displacement_m", ev.vehicle_displacement())?;
        d.set_item("reached_mask", ev.reached_mask())?;
        d.set_item("fire_required_mask", ev.fire_required_mask())?;
        d.set_item("degraded", ev.degraded())?;
        d.set_item("fire_required", ev.fire_required())?;
        d.set_item("fire_step", ev.fire_step())?;
        d.set_item("events", ev.events())?;
        d.set_item("clearance_count", ev.clearance_count())?;
        let f = ev.faults();
        let faults = PyDict::new(py);
        faults.set_item("nan", f.nan)?;
        faults.set_item("infinite", f.infinite)?;
        faults.set_item("saturated", f.saturated)?;
        faults.set_item("gaps", f.gaps)?;
        faults.set_item("missing_samples", f.missing_samples)?;
        d.set_item("faults", faults)?;
        let occ = ev.occupant();
        d.set_item("has_occupant", occ.is_some())?;
        d.set_item("occupant_travel_m", occ.map(RestrainedOccupant::travel))?;
        d.set_item(
            "occupant_velocity_mps",
            occ.map(RestrainedOccupant::velocity),
        )?;
        d.set_item(
            "occupant_decel_mps2",
            occ.map(RestrainedOccupant::occupant_decel),
        )?;
        d.set_item(
            "occupant_peak_decel_mps2",
            occ.map(|o| o.peak_decel().value),
        )?;
        d.set_item("occupant_peak_s", occ.map(|o| o.peak_decel().t_s))?;
        d.set_item(
            "occupant_contact_s",
            occ.and_then(RestrainedOccupant::contact).map(|c| c.t_s),
        )?;
        d.set_item(
            "ridedown_efficiency",
            occ.and_then(RestrainedOccupant::ridedown_efficiency),
        )?;
        let mut list = Vec::new();
        for i in 0..ev.clearance_count() {
            let Some(r) = ev.clearance(i) else { continue };
            let c = PyDict::new(py);
            c.set_item("clearance_m", r.clearance_m)?;
            c.set_item("t_clearance_s", r.t_clearance_s)?;
            c.set_item("rttf_s", r.rttf_s)?;
            c.set_item("margin_s", r.margin_s)?;
            c.set_item("known_step", r.known_step)?;
            c.set_item("fire_required_step", r.fire_required_step)?;
            c.set_item("has_rttf", r.rttf_s.is_some())?;
            c.set_item("has_fire_required_step", r.fire_required_step.is_some())?;
            c.set_item("has_margin", r.margin_s.is_some())?;
            c.set_item("has_free_flight", r.free_flight_t_s.is_some())?;
            c.set_item("contact_velocity_mps", r.contact_velocity_mps)?;
            c.set_item("t_free_flight_s", r.free_flight_t_s)?;
            c.set_item("rttf_free_flight_s", r.free_flight_rttf_s)?;
            list.push(c);
        }
        d.set_item("clearances", list)?;
        Ok(d)
    }
}
