//! The restrained occupant identified from a test's dummy
//! (docs/method.md section 5.2): the measured travel of a dummy segment
//! relative to the vehicle, and the restraint (slack, frequency, optionally
//! damping) of core's [`RestrainedOccupant`] fitted to it by
//! Levenberg–Marquardt.
//!
//! * **Channels.** The dummy's x acceleration by [`dummy_rule`]; the
//!   vehicle pulse by [`crate::input::channel_rule`], on the dummy's
//!   vehicle. Both must share the sample period and have a sample at time
//!   zero.
//! * **Measured travel** `s_m(t) = integral_0^t integral_0^r (a_o - a_v)`
//!   (SAE J211 accelerations, m/s^2, forward positive), from rest at
//!   `t = 0`, on the first-order hold of [`rttf_core::summary::hold_states`]
//!   (the same rule as the vehicle's free flight), both channels as
//!   recorded: a double integral is a low-pass of its own (CFC 180 on both
//!   moves the Camry's 127 mm crossing by under 0.001 ms). The
//!   crossing of a clearance is solved on the hold's cubic.
//! * **Model travel**: core's [`RestrainedOccupant`] streamed on the
//!   vehicle pulse as recorded, from time zero, sampled at each sample.
//! * **Fit**: residuals `s_model(t_k) - s_m(t_k)` at every sample of
//!   `[0, until]` (default: the first of the measured travel's maximum and
//!   100 ms); Levenberg–Marquardt ([`crate::least_squares`], the model
//!   fits' solver) on slack and frequency (and damping with
//!   [`IdentifyOptions::fit_damping`]), started from each slack of a coarse
//!   grid at its best frequency (the best end wins), the Jacobian by central differences (one-sided at a
//!   bound). The parameters are held in core's [`Restraint::new`] box by
//!   projection ([`Coordinate::Clamped`]); the slack may end at its bound 0
//!   (a pretensioner takes the slack up at once: reported, not an error);
//!   a frequency or damping that runs to its bound is an error, and so is a
//!   fit that does not converge (both give the best point).
//! * **Standard errors** `sqrt(diag(sigma^2 (J^T J)^-1))`, `sigma^2 =
//!   sum r^2 / (m - n)`, at the solution (none for a slack at its bound,
//!   the others taken with it held). The residuals of a smooth travel
//!   sampled at 10 kHz are strongly correlated, so these are the usual
//!   least-squares figures, not confidence intervals.
//! * **Peaks**: the measured deceleration `-a_o` at CFC 180 (phaseless, as
//!   SAE J211 prescribes for the chest), the model's `a_o`, both over the
//!   record from time zero; the ridedown efficiency is the model's on the
//!   recorded pulse (core's), when `v0` is known.

use std::path::{Path, PathBuf};

use rttf_core::cfc::CfcClass;
use rttf_core::config::{MAX_CLEARANCES, SignConvention};
use rttf_core::occupant::{
    MAX_DAMPING, MAX_FREQUENCY_HZ, MAX_SLACK_M, MIN_FREQUENCY_HZ, OccupantError,
    RestrainedOccupant, Restraint,
};
use serde::Serialize;

use crate::filter::{CfcFilter, filter_phaseless};
use crate::input::dummy_rule::{self, Seat, Segment};
use crate::input::{InputError, ReadOptions};
use crate::least_squares::{self, Coordinate};
use crate::pulse::RecordedPulse;

/// The longest default fit window, s.
pub const MAX_DEFAULT_UNTIL_S: f64 = 0.1;
/// Fewest samples a fit window must hold.
pub const MIN_FIT_SAMPLES: usize = 20;

/// What [`identify`] is asked.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifyOptions {
    /// The seat.
    pub seat: Seat,
    /// The body segment.
    pub segment: Segment,
    /// End of the fit window, s from time zero; `None`: the first of the
    /// measured travel's maximum and [`MAX_DEFAULT_UNTIL_S`].
    pub until_s: Option<f64>,
    /// Fit the damping ratio too (else it is 0).
    pub fit_damping: bool,
    /// Clearances, m (at most [`MAX_CLEARANCES`]).
    pub clearances_m: Vec<f64>,
    /// Bag inflation time, s.
    pub inflation_s: f64,
    /// Impact speed, m/s (default: the file's), for the ridedown efficiency.
    pub v0_mps: Option<f64>,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        let e = crate::evaluate::EvalOptions::default();
        Self {
            seat: Seat::Driver,
            segment: Segment::Chest,
            until_s: None,
            fit_damping: false,
            clearances_m: e.clearances_m,
            inflation_s: e.inflation_s,
            v0_mps: None,
        }
    }
}

/// Why a dummy could not be identified.
#[derive(Debug, thiserror::Error)]
pub enum IdentifyError {
    /// A file could not be read, or has no such dummy channel.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The two records cannot be combined or streamed.
    #[error("{}: {what}", .file.display())]
    Record {
        /// The test.
        file: PathBuf,
        /// What was wrong.
        what: String,
    },
    /// `--until` outside the record.
    #[error("{}: --until {until_s} s: {what}", .file.display())]
    Until {
        /// The test.
        file: PathBuf,
        /// The value given, s.
        until_s: f64,
        /// What was wrong.
        what: String,
    },
    /// The fit did not converge, or ran out of core's parameter range.
    #[error(
        "{}: the restraint fit {what}; best point: slack {:.2} mm, frequency {:.3} Hz, damping {:.3}, RMS {:.2} mm",
        .file.display(), .best.slack_m() * 1e3, .best.frequency_hz(), .best.damping(), .rms_m * 1e3
    )]
    Fit {
        /// The test.
        file: PathBuf,
        /// What happened.
        what: String,
        /// The best point found.
        best: Restraint,
        /// Its RMS error, m.
        rms_m: f64,
    },
}

/// The measured travel of a dummy segment relative to the vehicle, at each
/// sample from time zero (SI, forward positive).
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredTravel {
    /// Sample period, s.
    pub period_s: f64,
    /// Relative acceleration `a_o - a_v`, m/s^2 (the travel's second
    /// derivative).
    pub relative_accel_mps2: Vec<f64>,
    /// Relative velocity, m/s.
    pub velocity_mps: Vec<f64>,
    /// Travel, m.
    pub travel_m: Vec<f64>,
}

impl MeasuredTravel {
    /// From the vehicle's and the occupant's accelerations (SAE J211,
    /// m/s^2, time zero at index 0, period `period_s`), on the first-order
    /// hold (module docs).
    pub fn new(vehicle_mps2: &[f64], occupant_mps2: &[f64], period_s: f64) -> Self {
        let rel: Vec<f64> = occupant_mps2
            .iter()
            .zip(vehicle_mps2)
            .map(|(o, v)| o - v)
            .collect();
        let (velocity_mps, travel_m) =
            rttf_core::summary::hold_states(&rel, SignConvention::DecelerationPositive, period_s)
                .map(|s| (s.delta_v_mps, s.travel_m))
                .unzip();
        Self {
            period_s,
            relative_accel_mps2: rel,
            velocity_mps,
            travel_m,
        }
    }

    /// The first time the travel reaches `level` (m), s, solved on the
    /// hold's cubic inside the interval; `None` if never.
    pub fn crossing(&self, level: f64) -> Option<f64> {
        let h = self.period_s;
        let k = self.travel_m.iter().position(|&s| s >= level)?;
        if k == 0 {
            return Some(0.0);
        }
        let (s_a, u_a) = (self.travel_m[k - 1], self.velocity_mps[k - 1]);
        let (x_a, x_b) = (self.relative_accel_mps2[k - 1], self.relative_accel_mps2[k]);
        let cubic =
            |t: f64| s_a + t * (u_a + t * (0.5 * x_a + t * (x_b - x_a) / (6.0 * h))) - level;
        let tau = rttf_core::solve::bracketed_root(cubic, 0.0, h, h * 1e-9).map_or(h, |r| r.x);
        Some((k - 1) as f64 * h + tau)
    }

    /// Index and value (m) of the largest travel.
    pub fn maximum(&self) -> (usize, f64) {
        self.travel_m
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |b, (i, s)| if s > b.1 { (i, s) } else { b },
            )
    }
}

/// Core's occupant streamed over a whole deceleration record.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelRun {
    /// Travel at each sample, m.
    pub travel_m: Vec<f64>,
    /// Per clearance: the crossing time, s.
    pub crossings_s: Vec<Option<f64>>,
    /// Peak occupant deceleration, m/s^2, and its time, s.
    pub peak_decel: (f64, f64),
    /// Ridedown efficiency, when `v0` is known.
    pub efficiency: Option<f64>,
    /// Time the slack was taken up, s.
    pub contact_s: Option<f64>,
}

/// Streams core's [`RestrainedOccupant`] with `restraint` on the vehicle
/// deceleration `decel` (m/s^2, positive slowing, time zero at index 0).
pub fn stream(
    restraint: &Restraint,
    decel: &[f32],
    period_s: f64,
    clearances_m: &[f64],
    v0_mps: Option<f64>,
) -> Result<ModelRun, OccupantError> {
    let cl: Vec<f32> = clearances_m.iter().map(|&c| c as f32).collect();
    let mut occ = RestrainedOccupant::<MAX_CLEARANCES>::new(
        restraint,
        period_s as f32,
        &cl,
        v0_mps.map(|v| v as f32),
    )?;
    let mut travel_m = Vec::with_capacity(decel.len());
    if let Some((&first, rest)) = decel.split_first() {
        occ.reset(first);
        travel_m.push(f64::from(occ.travel()));
        for &d in rest {
            occ.step(d);
            travel_m.push(f64::from(occ.travel()));
        }
    }
    let crossings_s = (0..occ.clearance_count())
        .map(|i| occ.crossing(i).and_then(|c| c.t_s).map(f64::from))
        .collect();
    let peak = occ.peak_decel();
    Ok(ModelRun {
        travel_m,
        crossings_s,
        peak_decel: (f64::from(peak.value), f64::from(peak.t_s)),
        efficiency: occ.ridedown_efficiency().map(f64::from),
        contact_s: occ.contact().map(|c| f64::from(c.t_s)),
    })
}

/// The fitted restraint.
#[derive(Clone, Debug, PartialEq)]
pub struct RestraintFit {
    /// The restraint.
    pub restraint: Restraint,
    /// Standard errors of slack (m), frequency (Hz), damping (`None`: at
    /// its bound,
    /// not fitted, or `J^T J` singular).
    pub standard_errors: [Option<f64>; 3],
    /// RMS of the residuals over the window, m.
    pub rms_m: f64,
    /// Residuals in the window.
    pub samples: usize,
    /// Whether the slack ended at its lower bound 0.
    pub slack_at_bound: bool,
    /// How Levenberg–Marquardt ended (`converged (ftol)`, ...).
    pub termination: String,
    /// Residual evaluations it took.
    pub evaluations: usize,
}

/// Lower and upper bound of each fitted parameter: core's limits (the
/// damping strictly below its limit).
const LOWER: [f64; 3] = [0.0, MIN_FREQUENCY_HZ as f64, 0.0];
const UPPER: [f64; 3] = [
    MAX_SLACK_M as f64,
    MAX_FREQUENCY_HZ as f64,
    MAX_DAMPING as f64 * (1.0 - 1e-6),
];
/// Difference steps of slack (m), frequency (Hz) and damping: wide enough
/// for the core's `f32` travel.
const STEP: [f64; 3] = [1.0e-4, 1.0e-2, 1.0e-3];

/// The fitted parameters as the solver moves them: held in core's box.
fn coordinates(n: usize) -> Vec<Coordinate> {
    (0..n)
        .map(|k| Coordinate::Clamped {
            lo: LOWER[k],
            hi: UPPER[k],
            step: STEP[k],
        })
        .collect()
}

/// The restraint at fitted parameters `x` (slack, frequency[, damping]).
fn restraint_at(x: &[f64]) -> Option<Restraint> {
    let damping = x.get(2).copied().unwrap_or(0.0);
    Restraint::new(x[0] as f32, x[1] as f32, damping as f32).ok()
}

fn rms(r: &[f64]) -> f64 {
    (r.iter().map(|v| v * v).sum::<f64>() / r.len().max(1) as f64).sqrt()
}

/// Fits the restraint to `measured` (m, at each sample from time zero up
/// to the window's end) on the vehicle deceleration `decel` (m/s^2,
/// positive slowing, at least as long); `file` names the test in errors.
/// The solver is the model fits' ([`crate::least_squares`]).
pub fn fit_restraint(
    file: &Path,
    decel: &[f32],
    period_s: f64,
    measured: &[f64],
    fit_damping: bool,
) -> Result<RestraintFit, IdentifyError> {
    let n = if fit_damping { 3 } else { 2 };
    let decel = &decel[..measured.len().min(decel.len())];
    let residuals = |x: &[f64]| -> Option<Vec<f64>> {
        let run = stream(&restraint_at(x)?, decel, period_s, &[], None).ok()?;
        Some(
            run.travel_m
                .iter()
                .zip(measured)
                .map(|(m, s)| m - s)
                .collect(),
        )
    };
    // Starts: for each slack of a coarse grid, its best frequency (a fit
    // from a slack of 0 alone can end held at that bound).
    let mut starts = Vec::new();
    for &slack in &[0.0, 0.02, 0.05, 0.1] {
        let mut best = (None, f64::INFINITY);
        for &f in &[3.0, 5.0, 7.0, 9.0, 12.0, 16.0, 22.0, 30.0] {
            let mut p = vec![slack, f, if fit_damping { 0.2 } else { 0.0 }];
            p.truncate(n);
            if let Some(r) = residuals(&p) {
                let e = rms(&r);
                if e < best.1 {
                    best = (Some(p), e);
                }
            }
        }
        starts.extend(best.0);
    }
    let solution = least_squares::solve(&residuals, &coordinates(n), &starts).ok_or_else(|| {
        IdentifyError::Record {
            file: file.to_path_buf(),
            what: "the restraint fit found no point the core can stream".into(),
        }
    })?;
    let p = &solution.params;
    let best = restraint_at(p).unwrap_or(Restraint::FREE_FLIGHT);
    let rms_m = solution.rms;
    let fail = |what: String| IdentifyError::Fit {
        file: file.to_path_buf(),
        what,
        best,
        rms_m,
    };
    if !solution.converged {
        return Err(fail(format!(
            "did not converge ({}, after {} evaluations)",
            solution.termination, solution.evaluations
        )));
    }
    let at_lower = |k: usize| p[k] <= LOWER[k];
    let at_upper = |k: usize| p[k] >= UPPER[k];
    if at_lower(1) || at_upper(1) {
        return Err(fail(format!(
            "runs to the frequency limit ({MIN_FREQUENCY_HZ} to {MAX_FREQUENCY_HZ} Hz of the core)"
        )));
    }
    if fit_damping && at_upper(2) {
        return Err(fail(format!(
            "runs to the damping limit ({MAX_DAMPING} of the core)"
        )));
    }
    if at_upper(0) {
        return Err(fail(format!(
            "runs to the slack limit ({MAX_SLACK_M} m of the core)"
        )));
    }
    let mut standard_errors = [None; 3];
    standard_errors[..n].copy_from_slice(&solution.standard_errors);
    Ok(RestraintFit {
        restraint: best,
        standard_errors,
        rms_m,
        samples: decel.len(),
        slack_at_bound: at_lower(0),
        termination: solution.termination.clone(),
        evaluations: solution.evaluations,
    })
}

/// One clearance of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClearanceTimes {
    /// Clearance, m.
    pub clearance_m: f64,
    /// The measured travel reaches it, s.
    pub t_measured_s: Option<f64>,
    /// The fitted model's travel reaches it, s.
    pub t_model_s: Option<f64>,
    /// Free flight (the unbelted occupant) reaches it, s.
    pub t_free_flight_s: Option<f64>,
    /// `t_measured_s` less the inflation time, s.
    pub rttf_measured_s: Option<f64>,
    /// `t_model_s` less the inflation time, s.
    pub rttf_model_s: Option<f64>,
}

/// The `occupant` report (SI units; JSON keys are a contract).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OccupantReport {
    /// The test, as given.
    pub file: String,
    /// `driver`, `passenger`.
    pub seat: &'static str,
    /// `chest`, `pelvis`, `head`.
    pub segment: &'static str,
    /// The dummy channel, with its description.
    pub channel: String,
    /// The vehicle pulse's channel, with its description.
    pub vehicle_channel: String,
    /// Fitted slack, m.
    pub slack_m: f64,
    /// Fitted natural frequency, Hz.
    pub frequency_hz: f64,
    /// Damping ratio (0 when not fitted).
    pub damping: f64,
    /// Standard error of the slack, m.
    pub slack_se_m: Option<f64>,
    /// Standard error of the frequency, Hz.
    pub frequency_se_hz: Option<f64>,
    /// Standard error of the damping ratio (`None` when not fitted).
    pub damping_se: Option<f64>,
    /// Whether the damping was fitted.
    pub damping_fitted: bool,
    /// Whether the slack ended at its bound 0.
    pub slack_at_bound: bool,
    /// End of the fit window, s.
    pub until_s: f64,
    /// RMS of model minus measured travel over the window, m.
    pub rms_m: f64,
    /// How the fit ended.
    pub termination: String,
    /// Per clearance.
    pub clearances: Vec<ClearanceTimes>,
    /// Largest measured deceleration of the segment at CFC 180, m/s^2.
    pub peak_decel_measured_mps2: Option<f64>,
    /// Its time, s.
    pub t_peak_decel_measured_s: Option<f64>,
    /// The model's largest occupant deceleration, m/s^2.
    pub peak_decel_model_mps2: f64,
    /// Its time, s.
    pub t_peak_decel_model_s: f64,
    /// The model's ridedown efficiency on the recorded pulse.
    pub ridedown_efficiency: Option<f64>,
    /// Impact speed used, m/s.
    pub v0_mps: Option<f64>,
    /// What a user should know.
    pub warnings: Vec<String>,
}

/// The traces behind a report, at each sample from time zero.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupantTraces {
    /// Sample period, s.
    pub period_s: f64,
    /// Measured travel, m.
    pub measured_m: Vec<f64>,
    /// The fitted model's travel, m.
    pub model_m: Vec<f64>,
    /// Free flight, m.
    pub free_flight_m: Vec<f64>,
}

/// A dummy identified.
#[derive(Clone, Debug, PartialEq)]
pub struct Identified {
    /// The fitted restraint, for core's [`RestrainedOccupant`].
    pub restraint: Restraint,
    /// The report.
    pub report: OccupantReport,
    /// The fit's details.
    pub fit: RestraintFit,
    /// The traces.
    pub traces: OccupantTraces,
}

/// A pulse's samples from time zero, or an error naming `file`.
fn from_zero<'a>(
    file: &Path,
    p: &'a RecordedPulse,
    what: &str,
) -> Result<&'a [f64], IdentifyError> {
    let zero = p
        .index_of_time_zero()
        .ok_or_else(|| IdentifyError::Record {
            file: file.to_path_buf(),
            what: format!(
                "the {what} channel {} has no sample at time zero (it runs {} to {} s)",
                p.channel,
                p.t0_s,
                p.t_end_s()
            ),
        })?;
    Ok(&p.samples_mps2[zero..])
}

fn listed(p: &RecordedPulse) -> String {
    if p.channel_description.is_empty() {
        p.channel.clone()
    } else {
        format!("{}  {}", p.channel, p.channel_description)
    }
}

/// Identifies the restraint of `options.seat`'s dummy in the test `file`
/// (module docs): the dummy and vehicle channels by their rules, the
/// measured travel, the fit, and the report.
pub fn identify(file: &Path, options: &IdentifyOptions) -> Result<Identified, IdentifyError> {
    let record = |what: String| IdentifyError::Record {
        file: file.to_path_buf(),
        what,
    };
    let dummy = dummy_rule::find(file, options.seat, options.segment, None)?;
    let mut warnings = dummy.warnings.clone();
    let read = |channel: Option<String>| ReadOptions {
        channel,
        vehicle: dummy.vehicle,
        keep_padding: false,
    };
    let occupant = crate::input::read_pulse(file, &read(Some(dummy.selector.clone())))?;
    let vehicle = crate::input::read_pulse(file, &read(None))?;
    let h = vehicle.sample_period_s;
    if (occupant.sample_period_s - h).abs() > 1e-9 * h {
        return Err(record(format!(
            "the dummy channel is sampled every {} s and the vehicle pulse every {h} s: they must match",
            occupant.sample_period_s
        )));
    }
    let a_o = from_zero(file, &occupant, "dummy")?;
    let a_v = from_zero(file, &vehicle, "vehicle")?;
    let len = a_o.len().min(a_v.len());
    let (a_o, a_v) = (&a_o[..len], &a_v[..len]);
    let measured = MeasuredTravel::new(a_v, a_o, h);
    let decel: Vec<f32> = a_v.iter().map(|&a| (-a) as f32).collect();

    // The fit window.
    let (k_max, _) = measured.maximum();
    let last = (len - 1) as f64 * h;
    let until_s = match options.until_s {
        Some(u) => {
            let bad = |what: String| IdentifyError::Until {
                file: file.to_path_buf(),
                until_s: u,
                what,
            };
            if !(u.is_finite() && u > 0.0) {
                return Err(bad("must be a positive time".into()));
            }
            if u > last + 0.5 * h {
                return Err(bad(format!(
                    "past the end of the record ({last:.4} s from time zero)"
                )));
            }
            if ((u / h) as usize) < MIN_FIT_SAMPLES {
                return Err(bad(format!(
                    "shorter than {MIN_FIT_SAMPLES} samples ({:.4} s)",
                    MIN_FIT_SAMPLES as f64 * h
                )));
            }
            u
        }
        None => (k_max as f64 * h).min(MAX_DEFAULT_UNTIL_S),
    };
    let k_until = ((until_s / h + 1e-9) as usize).min(len - 1);
    if k_until < MIN_FIT_SAMPLES {
        return Err(record(format!(
            "the measured travel peaks at {:.4} s, fewer than {MIN_FIT_SAMPLES} samples after time zero: give --until",
            k_max as f64 * h
        )));
    }
    let fit = fit_restraint(
        file,
        &decel,
        h,
        &measured.travel_m[..=k_until],
        options.fit_damping,
    )?;

    // The report: the model over the whole record, free flight beside it.
    let v0 = options.v0_mps.or(vehicle.v0_mps);
    if v0.is_none() {
        warnings.push("no impact speed in the file or --v0: no ridedown efficiency".into());
    }
    let occupant_error = |e: OccupantError| record(e.to_string());
    let model =
        stream(&fit.restraint, &decel, h, &options.clearances_m, v0).map_err(occupant_error)?;
    let free = stream(
        &Restraint::FREE_FLIGHT,
        &decel,
        h,
        &options.clearances_m,
        None,
    )
    .map_err(occupant_error)?;
    if model.contact_s.is_none_or(|t| t > until_s) {
        return Err(IdentifyError::Fit {
            file: file.to_path_buf(),
            what: "never loads the restraint inside the window: its frequency cannot be told"
                .into(),
            best: fit.restraint,
            rms_m: fit.rms_m,
        });
    }
    let rttf = |t: Option<f64>| t.map(|t| t - options.inflation_s);
    let clearances = options
        .clearances_m
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let t_measured = measured.crossing(c);
            let t_model = model.crossings_s[i];
            ClearanceTimes {
                clearance_m: c,
                t_measured_s: t_measured,
                t_model_s: t_model,
                t_free_flight_s: free.crossings_s[i],
                rttf_measured_s: rttf(t_measured),
                rttf_model_s: rttf(t_model),
            }
        })
        .collect();
    // The measured peak at CFC 180 over the record from time zero.
    let zero = occupant.index_of_time_zero().unwrap_or(0);
    let peak_measured =
        match filter_phaseless(&occupant.samples_mps2, h, CfcFilter::j211(CfcClass::Cfc180)) {
            Ok(f) => f[zero..zero + len]
                .iter()
                .enumerate()
                .map(|(k, a)| (k, -a))
                .fold(None, |b: Option<(usize, f64)>, (k, d)| match b {
                    Some((_, m)) if m >= d => b,
                    _ => Some((k, d)),
                }),
            Err(e) => {
                warnings.push(format!("no measured peak: CFC 180 at this rate: {e}"));
                None
            }
        };
    let r = fit.restraint;
    let report = OccupantReport {
        file: file.display().to_string(),
        seat: options.seat.name(),
        segment: options.segment.name(),
        channel: dummy.listed.clone(),
        vehicle_channel: listed(&vehicle),
        slack_m: f64::from(r.slack_m()),
        frequency_hz: f64::from(r.frequency_hz()),
        damping: f64::from(r.damping()),
        slack_se_m: fit.standard_errors[0],
        frequency_se_hz: fit.standard_errors[1],
        damping_se: fit.standard_errors[2],
        damping_fitted: options.fit_damping,
        slack_at_bound: fit.slack_at_bound,
        until_s: k_until as f64 * h,
        rms_m: fit.rms_m,
        termination: fit.termination.clone(),
        clearances,
        peak_decel_measured_mps2: peak_measured.map(|p| p.1),
        t_peak_decel_measured_s: peak_measured.map(|p| p.0 as f64 * h),
        peak_decel_model_mps2: model.peak_decel.0,
        t_peak_decel_model_s: model.peak_decel.1,
        ridedown_efficiency: model.efficiency,
        v0_mps: v0,
        warnings,
    };
    Ok(Identified {
        restraint: r,
        report,
        traces: OccupantTraces {
            period_s: h,
            measured_m: measured.travel_m,
            model_m: model.travel_m,
            free_flight_m: free.travel_m,
        },
        fit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn measured_travel_is_exact_on_a_ramp_and_its_crossing_on_the_cubic() {
        // a_o - a_v = 100 t (m/s^3 t): s = 100 t^3 / 6, exact on the hold;
        // 0.127 m is reached at t = (6 * 0.127 / 100)^(1/3) = 0.196 72 s.
        let h = 1e-3;
        let vehicle: Vec<f64> = (0..300).map(|k| -100.0 * f64::from(k) * h).collect();
        let occupant = vec![0.0; 300];
        let m = MeasuredTravel::new(&vehicle, &occupant, h);
        assert!((m.travel_m[200] - 100.0 * 0.2_f64.powi(3) / 6.0).abs() < 1e-12);
        let t = m.crossing(0.127).unwrap();
        assert!((t - (6.0 * 0.127 / 100.0_f64).cbrt()).abs() < 1e-10, "{t}");
        assert_eq!(m.crossing(10.0), None);
        assert_eq!(m.maximum().0, 299);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(12))]

        /// On a travel core's own occupant makes, the fit lands on its
        /// parameters wherever they are in a belt's range.
        #[test]
        fn the_fit_finds_the_parameters_of_cores_own_travel(
            slack in 0.0..0.08f64,
            f in 4.0..20.0f64,
        ) {
            let h = 1e-4;
            let decel: Vec<f32> = (0..1000)
                .map(|k| (200.0 * (std::f64::consts::PI * f64::from(k) * h / 0.1).sin()) as f32)
                .collect();
            let truth = Restraint::new(slack as f32, f as f32, 0.0).unwrap();
            let measured = stream(&truth, &decel, h, &[], None).unwrap().travel_m;
            let fit = fit_restraint(Path::new("t"), &decel, h, &measured, false).unwrap();
            let r = fit.restraint;
            prop_assert!((f64::from(r.slack_m()) - slack).abs() < 1e-4, "{r:?}");
            prop_assert!((f64::from(r.frequency_hz()) - f).abs() < 2e-3 * f, "{r:?}");
            prop_assert!(fit.rms_m < 1e-6, "{}", fit.rms_m);
        }
    }
}
