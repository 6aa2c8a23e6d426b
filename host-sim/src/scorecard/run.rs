//! Running a matrix: each event read and conditioned as `evaluate` does,
//! its RTTF from the core, and its fire time from one of the fire sources.
//!
//! A built-in algorithm runs on the very samples the evaluator integrates:
//! a `rttf_core::Evaluator` is stepped sample by sample and a latched
//! `Sensor` updated after each step; the fire time is `fire_step * period`
//! from the core's time zero, which `evaluate::prepare` puts at the file's
//! time zero.

use std::path::PathBuf;

use rayon::prelude::*;
use rttf_core::occupant::Restraint;
use rttf_core::sensing::{Algorithm, FireAlgorithm, Sensor};
use rttf_core::{AccelUnit, Config, Evaluator};
use serde::Serialize;

use super::class::{Class, ClassRules};
use super::matrix::{Matrix, MatrixRow};
use super::perturb::{self, Perturbation};
use super::requirement::Applied;
use super::verdict::Outcome;
use crate::evaluate::{EvalOptions, prepare};
use crate::filter::CfcFilter;
use crate::occupant_spec::OccupantSpec;

/// Where fire times come from.
#[derive(Clone, Debug)]
pub enum FireSource {
    /// The matrix's `fire_s` column: what the device under test reported.
    Column,
    /// A built-in algorithm (`--algorithm NAME[:k=v,...]`).
    Builtin(Box<Algorithm>),
    /// A C plug-in (`--algorithm-lib PATH.so[:v1,...]`): a shared library
    /// that implements the fire-algorithm ABI of `ffi/include/
    /// rttf_algorithm.h`, and its parameters (SI, the plug-in's order;
    /// empty for its defaults).
    Plugin {
        /// The library.
        path: PathBuf,
        /// Its parameters.
        params: Vec<f32>,
    },
    /// The firmware in QEMU (`--qemu ELF --algorithm ...`): every event
    /// replayed to the device, which runs the algorithm and drives its fire
    /// line; the fire time is the device's, and the device must agree with
    /// the host step for step.
    Qemu {
        /// The replay firmware.
        elf: PathBuf,
        /// The algorithm the device runs.
        algorithm: Box<Algorithm>,
    },
}

impl FireSource {
    /// What the report says the fire times are.
    pub fn describe(&self) -> String {
        match self {
            FireSource::Column => "the matrix's fire_s column".into(),
            FireSource::Builtin(a) => super::spec_text(a),
            FireSource::Plugin { path, .. } => format!("plug-in {}", path.display()),
            FireSource::Qemu { elf, algorithm } => format!(
                "firmware {} in QEMU running {}",
                elf.display(),
                super::spec_text(algorithm)
            ),
        }
    }
}

/// How a matrix is scored.
#[derive(Clone, Debug)]
pub struct ScoreOptions {
    /// Clearance for the RTTF, m (the first `--clearance`).
    pub clearance_m: f64,
    /// Inflation time, s.
    pub inflation_s: f64,
    /// CFC filter before evaluation.
    pub cfc: Option<CfcFilter>,
    /// On-time tolerance, s.
    pub tolerance_s: f64,
    /// Class rules.
    pub rules: ClassRules,
    /// Perturbations, the nominal case first.
    pub perturbations: Vec<Perturbation>,
    /// The occupant whose requirement (RTTF) each event is judged by,
    /// where its row's `occupant` cell is blank.
    pub occupant: OccupantSpec,
}

impl Default for ScoreOptions {
    fn default() -> Self {
        Self {
            clearance_m: f64::from(rttf_core::config::DEFAULT_CLEARANCE_M),
            inflation_s: f64::from(rttf_core::config::DEFAULT_INFLATION_S),
            cfc: None,
            tolerance_s: 0.0,
            rules: ClassRules::default(),
            perturbations: vec![Perturbation::NOMINAL],
            occupant: OccupantSpec::Unbelted,
        }
    }
}

/// The samples a sensor at one rate sees, with its core configuration.
#[derive(Clone, Debug)]
pub struct Base {
    /// Rate, Hz; `None` the record's own.
    pub rate_hz: Option<f64>,
    /// Samples from time zero, m/s^2, SAE J211.
    pub stream: Vec<f32>,
    /// Period, s.
    pub period_s: f64,
    /// The core's configuration.
    pub config: Config<1>,
}

/// One event, read, conditioned and evaluated.
#[derive(Clone, Debug)]
pub struct Event {
    /// Its matrix row.
    pub row: MatrixRow,
    /// Its class.
    pub class: Class,
    /// Whether the class came from the speed rules.
    pub class_from_rule: bool,
    /// The requirement its RTTF was computed for.
    pub requirement: Applied,
    /// Time to the clearance, s.
    pub t_clearance_s: Option<f64>,
    /// RTTF, s from time zero.
    pub rttf_s: Option<f64>,
    /// Largest velocity change, m/s.
    pub delta_v_mps: f64,
    /// The record's own rate first, then one per perturbation rate.
    pub bases: Vec<Base>,
}

impl Event {
    /// The base stream for `rate_hz`.
    pub fn base(&self, rate_hz: Option<f64>) -> &Base {
        self.bases
            .iter()
            .find(|b| b.rate_hz == rate_hz)
            .unwrap_or(&self.bases[0])
    }
}

fn config_for(period_s: f64, requirement: &Applied, v0: f64, len: usize) -> Config<1> {
    let duration = (len as f64 * period_s) as f32 + 1.0;
    let mut c = Config::<1>::new(period_s as f32)
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_clearances(&[requirement.clearance_m as f32])
        .with_inflation(requirement.inflation_s as f32)
        .with_event_end(duration.min(60.0), duration.min(60.0));
    if v0 > 0.0 {
        c = c.with_impact_speed(v0 as f32);
    }
    c
}

/// Reads, classes and evaluates every event of `matrix` (in parallel).
/// Errors name the matrix, the row's line and the column.
pub fn load_events(matrix: &Matrix, options: &ScoreOptions) -> anyhow::Result<Vec<Event>> {
    options.rules.validate().map_err(|e| anyhow::anyhow!(e))?;
    let mut rates: Vec<f64> = Vec::new();
    for p in &options.perturbations {
        if let Some(r) = p.rate_hz
            && !rates.contains(&r)
        {
            rates.push(r);
        }
    }
    // Classes first: an unclassed row is an error before any file is read.
    let mut classes = Vec::with_capacity(matrix.rows.len());
    for row in &matrix.rows {
        let (class, from_rule) = if let Some(c) = row.class {
            (c, false)
        } else {
            let c = options
                .rules
                .classify(row.impact_speed_mps)
                .ok_or_else(|| {
                    matrix.error(
                        row.line,
                        "class",
                        format!(
                            "no class, and no rule covers {:.3} m/s ({:.1} mph): {}",
                            row.impact_speed_mps,
                            row.impact_speed_mps / rttf_core::units::MPH,
                            options.rules.describe()
                        ),
                    )
                })?;
            (c, true)
        };
        classes.push((class, from_rule));
    }
    matrix
        .rows
        .par_iter()
        .zip(classes)
        .map(|(row, (class, class_from_rule))| {
            let at = |what: String| matrix.error(row.line, "file", what);
            let requirement =
                row.requirement
                    .apply(options.clearance_m, options.inflation_s, options.occupant);
            // The occupant resolved against this event's file, once. A
            // no-fire event has no requirement: its dummy is not resolved
            // (a misuse record has none) and it gets no RTTF.
            let unresolved =
                class == Class::No && matches!(requirement.occupant, OccupantSpec::Dummy { .. });
            let restraint = if unresolved {
                None
            } else {
                requirement.occupant.resolve(&row.path).map_err(|e| {
                    let from = match requirement.occupant_source {
                        super::requirement::Source::Matrix => "",
                        super::requirement::Source::Options => " (the command's --occupant)",
                    };
                    matrix.error(row.line, "occupant", format!("{}: {e}{from}", row.file))
                })?
            };
            let pulse = crate::evaluate::load(&row.path, &crate::input::ReadOptions::default())
                .map_err(|e| at(e.to_string()))?;
            let prepared = prepare(pulse, &eval_options(row, &requirement, options, restraint))
                .map_err(|e| at(e.to_string()))?;
            let period = prepared.pulse.sample_period_s;
            let samples = &prepared.pulse.samples_mps2[prepared.zero..];
            let stream = prepared.stream();
            let end_s = stream.len().saturating_sub(1) as f64 * period;
            if let Some(f) = row.fire_s
                && f > end_s
            {
                return Err(matrix.error(
                    row.line,
                    "fire_s",
                    format!(
                        "{f} s is beyond the end of the record ({end_s} s from time zero); \
                         fire_s is in seconds ({} ms written as s?)",
                        crate::quantity::readable(f)
                    ),
                ));
            }
            // The occupant as `prepare` resolved it for this event's file.
            let occupant = prepared.config.occupant;
            let config =
                config_for(period, &requirement, prepared.v0, stream.len()).with_occupant(occupant);
            config
                .validate()
                .map_err(|e| at(format!("cannot configure the core: {e}")))?;
            // The judge: the clean stream through the core.
            let mut ev = Evaluator::new(&config).map_err(|e| at(e.to_string()))?;
            let mut buf = [0.0_f32; 256];
            for chunk in stream.chunks(buf.len()) {
                buf[..chunk.len()].copy_from_slice(chunk);
                ev.step_block(&buf[..chunk.len()]);
            }
            let judged = ev.clearance(0).filter(|_| !unresolved);
            let t_clearance_s = judged.and_then(|r| r.t_clearance_s).map(f64::from);
            // The core's own RTTF, as `evaluate` reports it: the belted
            // occupant's when a restraint is configured (`rttf_belted_s`).
            let rttf_s = judged.and_then(|r| r.rttf_s).map(f64::from);
            let mut bases = vec![Base {
                rate_hz: None,
                stream,
                period_s: period,
                config,
            }];
            for &r in &rates {
                let (s, p) = perturb::resample(samples, period, r);
                let config =
                    config_for(p, &requirement, prepared.v0, s.len()).with_occupant(occupant);
                config.validate().map_err(|e| {
                    at(format!(
                        "--perturb rate={r} Hz cannot configure the core: {e}"
                    ))
                })?;
                bases.push(Base {
                    rate_hz: Some(r),
                    stream: s,
                    period_s: p,
                    config,
                });
            }
            Ok(Event {
                row: row.clone(),
                class,
                class_from_rule,
                requirement,
                t_clearance_s,
                rttf_s,
                delta_v_mps: prepared.summary.max_delta_v_mps,
                bases,
            })
        })
        .collect::<Result<Vec<_>, super::matrix::MatrixError>>()
        .map_err(anyhow::Error::from)
}

/// The fire time of every (event, perturbation) pair under `algorithm`,
/// `[event][perturbation]`, in parallel (rayon).
pub fn fire_times<A>(
    events: &[&Event],
    algorithm: &A,
    perturbations: &[Perturbation],
) -> Vec<Vec<Option<f64>>>
where
    A: FireAlgorithm + Clone + Send + Sync,
{
    let np = perturbations.len().max(1);
    let flat: Vec<Option<f64>> = (0..events.len() * np)
        .into_par_iter()
        .with_min_len(16)
        .map_init(
            || Sensor::new(algorithm.clone()),
            |sensor, k| {
                let (e, p) = (events[k / np], &perturbations[k % np]);
                let base = e.base(p.rate_hz);
                perturb::run(
                    sensor,
                    &base.config,
                    &base.stream,
                    base.period_s,
                    p,
                    e.row.line,
                )
            },
        )
        .collect();
    flat.chunks(np).map(<[_]>::to_vec).collect()
}

/// The fire times of every (event, perturbation) pair under one sensor,
/// `[event][perturbation]`, one run after the other (the sensor is reset
/// for each run): for an algorithm that cannot be cloned or shared between
/// threads (a C plug-in, an algorithm written in another language).
pub fn fire_times_sequential<A: FireAlgorithm>(
    events: &[&Event],
    sensor: &mut Sensor<A>,
    perturbations: &[Perturbation],
) -> Vec<Vec<Option<f64>>> {
    events
        .iter()
        .map(|e| {
            perturbations
                .iter()
                .map(|p| {
                    let base = e.base(p.rate_hz);
                    perturb::run(
                        &mut *sensor,
                        &base.config,
                        &base.stream,
                        base.period_s,
                        p,
                        e.row.line,
                    )
                })
                .collect()
        })
        .collect()
}

/// The device's fire time for each event: the file prepared as `evaluate`
/// prepares it and replayed to the firmware in QEMU, which runs
/// `algorithm`. A device that disagrees with the host at any frame is an
/// error naming the event.
fn qemu_fire_times(
    events: &[Event],
    elf: &std::path::Path,
    algorithm: &Algorithm,
    options: &ScoreOptions,
) -> anyhow::Result<Vec<Vec<Option<f64>>>> {
    events
        .iter()
        .map(|e| {
            let pulse = crate::evaluate::load(&e.row.path, &crate::input::ReadOptions::default())?;
            // The restraint `load_events` resolved for this event.
            let restraint = e.bases[0].config.occupant;
            let prepared = prepare(
                pulse,
                &eval_options(&e.row, &e.requirement, options, restraint),
            )?;
            let period = prepared.pulse.sample_period_s;
            let out = crate::hil::replay_qemu(elf, &prepared, algorithm)?;
            if !out.agree {
                anyhow::bail!(
                    "{}: the device and the host disagree (device fire step {:?}, host {:?})",
                    e.row.path.display(),
                    out.device_fire_step,
                    out.host_fire_step
                );
            }
            Ok(vec![out.device_fire_step.map(|n| f64::from(n) * period)])
        })
        .collect()
}

/// How an event is evaluated: `evaluate`'s options for the event's
/// requirement (its occupant already resolved to `restraint`), the
/// scorecard's filter and the row's impact speed.
fn eval_options(
    row: &MatrixRow,
    requirement: &Applied,
    options: &ScoreOptions,
    restraint: Option<Restraint>,
) -> EvalOptions {
    EvalOptions {
        clearances_m: vec![requirement.clearance_m],
        inflation_s: requirement.inflation_s,
        cfc: options.cfc,
        v0_mps: (row.impact_speed_mps > 0.0).then_some(row.impact_speed_mps),
        occupant: restraint.map_or(OccupantSpec::Unbelted, OccupantSpec::Belted),
        ..EvalOptions::default()
    }
}

/// One event's score: its worst case over the perturbations.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventScore {
    /// The matrix's `file` cell.
    pub file: String,
    /// The row's line in the matrix.
    pub line: u64,
    /// Class.
    pub class: Class,
    /// `matrix` or `rule`.
    pub class_source: &'static str,
    /// Mode.
    pub mode: String,
    /// Impact speed, m/s.
    pub impact_speed_mps: f64,
    /// Largest velocity change, m/s.
    pub delta_v_mps: f64,
    /// The requirement the RTTF is for (`clearance_m`, `inflation_s`,
    /// `occupant` and where each came from: `matrix` or `options`).
    #[serde(flatten)]
    pub requirement: Applied,
    /// Time to the clearance, s.
    pub t_clearance_s: Option<f64>,
    /// RTTF, s.
    pub rttf_s: Option<f64>,
    /// Fire time of the worst case, s.
    pub fire_s: Option<f64>,
    /// `rttf - fire` of the worst case, s.
    pub margin_s: Option<f64>,
    /// Verdict of the worst case.
    pub verdict: super::verdict::Verdict,
    /// Fire time without perturbation, s.
    pub nominal_fire_s: Option<f64>,
    /// The perturbation of the worst case (`null`: unperturbed).
    pub worst_case: Option<String>,
    /// Runs of this event.
    pub runs: usize,
    /// A no-fire event's misuse margin: the factor its amplitude could grow
    /// by before the algorithm fires, to 1 % ([`super::misuse`]); `null`
    /// for other classes and for fire times from the `fire_s` column or the
    /// firmware; 100 when it does not fire at 100 times its amplitude.
    pub misuse_margin: Option<f64>,
}

/// Scores `events` from their fire times `[event][perturbation]`.
pub fn score_events(
    events: &[&Event],
    fires: &[Vec<Option<f64>>],
    perturbations: &[Perturbation],
    tolerance_s: f64,
) -> Vec<EventScore> {
    events
        .iter()
        .zip(fires)
        .map(|(e, f)| {
            let outcomes: Vec<Outcome> = f
                .iter()
                .map(|&t| Outcome::new(e.class, e.rttf_s, t, tolerance_s))
                .collect();
            let mut worst = 0;
            for (i, o) in outcomes.iter().enumerate().skip(1) {
                if o.worse_than(&outcomes[worst], e.class) {
                    worst = i;
                }
            }
            let o = outcomes[worst];
            let label = perturbations
                .get(worst)
                .filter(|p| !p.is_nominal())
                .map(Perturbation::label);
            EventScore {
                file: e.row.file.clone(),
                line: e.row.line,
                class: e.class,
                class_source: if e.class_from_rule { "rule" } else { "matrix" },
                mode: e.row.mode.clone(),
                impact_speed_mps: e.row.impact_speed_mps,
                delta_v_mps: e.delta_v_mps,
                requirement: e.requirement,
                t_clearance_s: e.t_clearance_s,
                rttf_s: e.rttf_s,
                fire_s: o.fire_s,
                margin_s: o.margin_s,
                verdict: o.verdict,
                nominal_fire_s: f.first().copied().flatten(),
                worst_case: label,
                runs: f.len(),
                misuse_margin: None,
            }
        })
        .collect()
}

/// Scores a loaded matrix from `source`.
pub fn score(
    events: &[Event],
    source: &FireSource,
    options: &ScoreOptions,
) -> anyhow::Result<Vec<EventScore>> {
    let refs: Vec<&Event> = events.iter().collect();
    let mut margins = Vec::new();
    let fires = match source {
        FireSource::Column => {
            if options.perturbations.len() > 1 {
                anyhow::bail!(
                    "--perturb needs a fire algorithm (--algorithm, --algorithm-lib or --qemu): \
                     the matrix's fire_s column cannot be perturbed"
                );
            }
            events.iter().map(|e| vec![e.row.fire_s]).collect()
        }
        FireSource::Builtin(a) => {
            margins = super::misuse::margins(&refs, a.as_ref(), &options.perturbations);
            fire_times(&refs, a.as_ref(), &options.perturbations)
        }
        FireSource::Plugin { path, params } => {
            let lib = crate::plugin::Plugin::load(path)?;
            let mut sensor = Sensor::new(lib.instance(params)?);
            margins = super::misuse::margins_sequential(&refs, &mut sensor, &options.perturbations);
            fire_times_sequential(&refs, &mut sensor, &options.perturbations)
        }
        FireSource::Qemu { elf, algorithm } => {
            if options.perturbations.len() > 1 {
                anyhow::bail!(
                    "--perturb with --qemu: the firmware replays each event as recorded; \
                     perturb a built-in (--algorithm) or a plug-in (--algorithm-lib) instead"
                );
            }
            qemu_fire_times(events, elf, algorithm, options)?
        }
    };
    let mut scores = score_events(&refs, &fires, &options.perturbations, options.tolerance_s);
    for (s, m) in scores.iter_mut().zip(margins) {
        s.misuse_margin = m;
    }
    Ok(scores)
}

/// Reads the matrix, loads its events and scores them: the whole of
/// `rttf-sim score` but the report.
pub fn score_matrix(
    path: &std::path::Path,
    source: Option<FireSource>,
    options: &ScoreOptions,
) -> anyhow::Result<(Vec<EventScore>, FireSource)> {
    let matrix = super::matrix::read_matrix(path)?;
    let source = match source {
        Some(s) => s,
        None if matrix.has_fire_column => FireSource::Column,
        None => anyhow::bail!(
            "{}: no fire times: the matrix has no fire_s column, and none of --algorithm \
             (a built-in), --algorithm-lib (a C plug-in) or --qemu (the firmware) was given",
            path.display()
        ),
    };
    let events = load_events(&matrix, options)?;
    Ok((score(&events, &source, options)?, source))
}
