//! Fitting the closed-form and impact models to a recorded pulse
//! (`rttf-sim fit`, and the vehicle of `v2v --vehicle1-from`).
//!
//! The record gives `v0`, the dynamic crush `C`, its time `tm`, `tc/tm`
//! and its restitution `e` (the pulse summary of `evaluate`). Each model is
//! fitted from these where its parameters are fixed by them, and by least
//! squares where it has shape parameters they leave free:
//!
//! | model | parameters | fitted from |
//! |---|---|---|
//! | `sine` | `v0`, `w = v0/C` | `v0`, `C` (the chapter's use) |
//! | `esw` | `v0`, `A = v0^2/(2C)` | `v0`, `C` |
//! | `tesw` | `v0`, `d0`, `d1` | `v0`, `C`, `tm` (needs `tc/tm` in `[1/3, 2/3]`) |
//! | `kelvin` | `v0`, `z`, `f` | least squares on `dv` up to `tm` and on `e` |
//! | `standard-solid` | `v0`, `k1/m`, `k2/m`, `c/m` | least squares on `dv` up to `tm` and on `e` |
//! | `maxwell` | `v0`, `z`, `f` | least squares on `dv` up to `tm` |
//! | `halfsine`, `haversine`, `front-triangle`, `rear-triangle` | `dv = v0`, `T` | least squares on `dv` up to `tm` |
//!
//! The least squares are Levenberg–Marquardt ([`crate::least_squares`])
//! on the `dv` residuals at [`LS_POINTS`] samples spread over `[0, tm]`;
//! the restitution-aware fits add one row, the rebound velocity's error
//! `v0 (e_model - e_record)` weighted by `sqrt(N)` ([`RESTITUTION_WEIGHT`]):
//! the rebound counts as much as the whole loading curve, so a Kelvin
//! front identified from a test rebounds as the test did (the loading
//! alone gives `z` near 0 and `e` near 0.9 on real tests). A record that
//! shows no rebound (`e = 0`: cut at `tm`, or a front that does not spring
//! back) is fitted on `dv` alone, and the method says so.
//!
//! The record's `dv` and `s` are the exact integrals of its first-order
//! hold (the core's rule). Each fit reports its RMS error on `dv` and on
//! `s` over the samples in `[0, tm]`, its parameters' standard errors
//! (`sigma^2 (J^T J)^-1` of the `dv` residuals; for the models identified
//! from `v0`, `C`, `tm` the same formula at the identified point), its
//! ISO/TS 18571 rating against the record ([`crate::rating`]) and its
//! RTTF beside the record's.

use rttf_core::models::{
    Esw, FrontTriangle, Halfsine, Haversine, Kelvin, MAX_DAMPING_RATIO, Maxwell, Model, ModelError,
    ModelKind, PulseModel, RearTriangle, SpringMass, StandardSolid, Tesw,
};
use serde::Serialize;

use crate::evaluate::V0Source;
use crate::least_squares::{Coordinate, Solution};
use crate::rating::FitRating;

/// Most samples the least-squares residuals are taken at.
pub const LS_POINTS: usize = 100;

/// Weight of the restitution row, times `sqrt(N)` (`N` the `dv`
/// residuals): 1 makes the squared rebound-velocity error count as much as
/// the same error at every `dv` sample up to `tm`.
pub const RESTITUTION_WEIGHT: f64 = 1.0;

/// The mass a fitted standard solid carries, kg: a barrier pulse fixes
/// only `k1/m`, `k2/m` and `c/m`, so the elements are per kilogram.
pub const SOLID_FIT_MASS_KG: f64 = 1.0;

/// The models `fit` knows, in the order it reports them.
pub const FIT_KINDS: [ModelKind; 10] = [
    ModelKind::Sine,
    ModelKind::Esw,
    ModelKind::Tesw,
    ModelKind::Kelvin,
    ModelKind::StandardSolid,
    ModelKind::Maxwell,
    ModelKind::Halfsine,
    ModelKind::Haversine,
    ModelKind::FrontTriangle,
    ModelKind::RearTriangle,
];

/// A recorded pulse reduced to what the fits need (SI units, time zero at
/// index 0).
#[derive(Clone, Debug)]
pub struct Record {
    /// Sample period, s.
    pub period_s: f64,
    /// Deceleration at each sample (`-a_x`, positive while slowing), m/s^2:
    /// the pulse the rating compares ([`read_record`] filters an
    /// unfiltered record's at CFC 60 for it).
    pub decel: Vec<f64>,
    /// Velocity change at each sample, m/s.
    pub delta_v: Vec<f64>,
    /// Sled displacement at each sample, m.
    pub sled: Vec<f64>,
    /// Impact speed, m/s.
    pub v0: f64,
    /// Where `v0` came from ([`crate::evaluate::resolve_v0`]).
    pub v0_source: V0Source,
    /// Dynamic crush, m.
    pub crush: f64,
    /// Time of dynamic crush, s.
    pub tm: f64,
    /// The record's restitution `e = (max dv - v0) / v0` (0 without
    /// rebound), as `evaluate` reports it.
    pub restitution: f64,
    /// Time of the largest `dv`, s (the end of the rebound): the end of the
    /// rated interval.
    pub t_max_delta_v: f64,
}

/// Why a record cannot be fitted.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// The vehicle never comes to rest in the record: no `C`, `tm`.
    #[error(
        "the velocity change never reaches v0 = {v0:.3} m/s (largest {max_dv:.3} m/s): no dynamic crush or tm to fit (give the test's --v0?)"
    )]
    NoDynamicCrush {
        /// The impact speed, m/s.
        v0: f64,
        /// The largest velocity change, m/s.
        max_dv: f64,
    },
    /// Too few samples before `tm`.
    #[error("only {0} samples up to tm: at least 8 are needed to fit")]
    TooShort(usize),
    /// This model cannot be fitted to this record.
    #[error("{kind}: {why}")]
    Model {
        /// The model.
        kind: ModelKind,
        /// Why.
        why: String,
    },
}

impl Record {
    /// From SAE J211 accelerations `accel` (m/s^2, from time zero, period
    /// `h`) and the impact speed `v0` (taken as given: [`V0Source::Option`];
    /// set [`Record::v0_source`] otherwise); the summary's `C` and `tm`
    /// must be known.
    pub fn new(
        accel: &[f64],
        h: f64,
        v0: f64,
        crush: Option<f64>,
        tm: Option<f64>,
    ) -> Result<Self, FitError> {
        let (delta_v, sled) = integrate(accel, h);
        let (k_max, max_dv) = delta_v
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0), |b, (k, v)| if v > b.1 { (k, v) } else { b });
        let (Some(crush), Some(tm)) = (crush, tm) else {
            return Err(FitError::NoDynamicCrush { v0, max_dv });
        };
        let r = Self {
            period_s: h,
            decel: accel.iter().map(|a| -a).collect(),
            delta_v,
            sled,
            v0,
            v0_source: V0Source::Option,
            crush,
            tm,
            restitution: (max_dv - v0).max(0.0) / v0,
            t_max_delta_v: (k_max as f64 * h).max(tm),
        };
        let n = r.samples_to_tm();
        if n < 8 {
            return Err(FitError::TooShort(n));
        }
        Ok(r)
    }

    /// Number of samples in `[0, tm]`.
    pub fn samples_to_tm(&self) -> usize {
        let n = (self.tm / self.period_s + 1e-9).floor() as usize + 1;
        n.min(self.delta_v.len())
    }

    /// `tc / tm = C / (v0 tm)`.
    pub fn centroid_ratio(&self) -> f64 {
        self.crush / (self.v0 * self.tm)
    }

    /// RMS of `model dv - record dv` and of `model s - record s` over the
    /// samples in `[0, tm]`, (m/s, m).
    pub fn rms_errors(&self, model: &dyn PulseModel) -> (f64, f64) {
        let n = self.samples_to_tm();
        let (mut e_dv, mut e_s) = (0.0, 0.0);
        for k in 0..n {
            let t = k as f64 * self.period_s;
            e_dv += (model.delta_v(t) - self.delta_v[k]).powi(2);
            e_s += (model.sled_displacement(t) - self.sled[k]).powi(2);
        }
        let n = n as f64;
        ((e_dv / n).sqrt(), (e_s / n).sqrt())
    }

    /// The `dv` residuals `model - record` (m/s) at at most [`LS_POINTS`]
    /// samples evenly spread over `[0, tm]` (each impact-model evaluation
    /// is a matrix exponential), and with `restitution` the weighted
    /// rebound row (module docs).
    fn residuals(&self, model: &dyn PulseModel, restitution: bool) -> Vec<f64> {
        let n = self.samples_to_tm();
        let stride = n.div_ceil(LS_POINTS).max(1);
        let mut r: Vec<f64> = (0..n)
            .step_by(stride)
            .map(|k| model.delta_v(k as f64 * self.period_s) - self.delta_v[k])
            .collect();
        if restitution {
            let e = model.restitution().unwrap_or(0.0);
            let w = RESTITUTION_WEIGHT * (r.len() as f64).sqrt();
            r.push(w * self.v0 * (e - self.restitution));
        }
        r
    }
}

/// `dv` and `s` of SAE J211 accelerations (m/s^2, period `h` s) at each
/// sample on the first-order hold: the core's
/// [`hold_states`](rttf_core::summary::hold_states).
pub fn integrate(accel: &[f64], h: f64) -> (Vec<f64>, Vec<f64>) {
    rttf_core::summary::hold_states(accel, rttf_core::SignConvention::SaeJ211, h)
        .map(|st| (st.delta_v_mps, st.travel_m))
        .unzip()
}

/// One fitted model.
#[derive(Clone, Debug)]
pub struct Fit {
    /// The model.
    pub model: Model,
    /// How its parameters were found: `v0, C`, `v0, C, tm` or
    /// `least squares on ...`.
    pub method: &'static str,
    /// RMS error on `dv` up to `tm`, m/s.
    pub rms_delta_v_mps: f64,
    /// RMS error on `s` up to `tm`, m.
    pub rms_sled_m: f64,
    /// Each shape parameter's standard error, by its [`parameters`] name
    /// (same unit), `None` where the Jacobian is singular there.
    pub standard_errors: Vec<(&'static str, Option<f64>)>,
    /// Residual evaluations of the least squares (0 for an identification).
    pub evaluations: usize,
    /// Whether the least squares met a convergence test (an identification
    /// is exact: `true`); when not, the model is the best point found.
    pub converged: bool,
    /// The ISO/TS 18571 rating of the model against the record, on the
    /// pulse and on `dv`.
    pub rating: FitRating,
}

/// A model's parameters by name (SI units), as `fit` reports them.
pub fn parameters(model: &Model) -> Vec<(&'static str, f64)> {
    let mut p = vec![("v0_mps", model.impact_speed())];
    match model {
        Model::Sine(m) => p.push(("omega_rad_s", m.omega())),
        Model::Esw(m) => p.push(("level_mps2", m.level())),
        Model::Tesw(m) => {
            p.extend([
                ("d0_mps2", m.d0()),
                ("d1_mps2", m.d1()),
                ("ratio", m.ratio()),
            ]);
        }
        Model::Kelvin(m) => {
            p.extend([
                ("damping_ratio", m.damping_ratio()),
                ("frequency_hz", m.frequency_hz()),
            ]);
        }
        Model::Maxwell(m) => {
            p.extend([
                ("damping_ratio", m.damping_ratio()),
                ("frequency_hz", m.frequency_hz()),
            ]);
        }
        Model::Halfsine(_)
        | Model::Haversine(_)
        | Model::FrontTriangle(_)
        | Model::RearTriangle(_) => {
            p.extend([
                ("delta_v_mps", model.total_delta_v()),
                ("duration_s", model.duration()),
            ]);
        }
        Model::StandardSolid(m) => {
            let (k1, k2, c) = m.elements();
            p.extend([
                ("mass_kg", m.mass()),
                ("k1_n_per_m", k1),
                ("k2_n_per_m", k2),
                ("damper_n_s_per_m", c),
            ]);
        }
    }
    p
}

/// A model built from its shape parameters (natural units) at the record's
/// `v0`.
type Build<'a> = dyn Fn(&[f64]) -> Result<Model, ModelError> + 'a;

/// One model's shape parameters: their [`parameters`] names, coordinates
/// and builder.
struct Shape<'a> {
    names: &'static [&'static str],
    coords: &'static [Coordinate],
    build: &'a Build<'a>,
    /// Whether the restitution row is part of the residuals.
    restitution: bool,
}

impl Shape<'_> {
    fn residuals(&self, r: &Record, x: &[f64]) -> Option<Vec<f64>> {
        (self.build)(x)
            .ok()
            .map(|m| r.residuals(&m, self.restitution))
    }

    /// Least squares from `starts`: the model, its solution.
    fn solve(&self, r: &Record, starts: &[Vec<f64>]) -> Option<(Model, Solution)> {
        let f = |x: &[f64]| self.residuals(r, x);
        let s = crate::least_squares::solve(&f, self.coords, starts)?;
        Some(((self.build)(&s.params).ok()?, s))
    }

    /// The standard errors at an identified point `x` (no minimisation).
    fn errors_at(&self, r: &Record, x: &[f64]) -> Vec<(&'static str, Option<f64>)> {
        let f = |x: &[f64]| self.residuals(r, x);
        let se = crate::least_squares::standard_errors_at(&f, self.coords, x);
        self.names.iter().copied().zip(se).collect()
    }
}

const Z_F: [Coordinate; 2] = [
    Coordinate::Logistic {
        hi: MAX_DAMPING_RATIO,
    },
    Coordinate::Log,
];
const Z_F_NAMES: [&str; 2] = ["damping_ratio", "frequency_hz"];

/// The Kelvin damping ratio whose restitution is `e`
/// (`e = exp(-2 z acos z / sqrt(1 - z^2))`, falling in `z`), by bisection.
fn kelvin_damping_for_restitution(e: f64) -> f64 {
    let e_of = |z: f64| (-2.0 * z * z.acos() / (1.0 - z * z).sqrt()).exp();
    let (mut lo, mut hi) = (0.0, MAX_DAMPING_RATIO);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if e_of(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Fits `kind` to the record.
pub fn fit(r: &Record, kind: ModelKind) -> Result<Fit, FitError> {
    let bad = |why: String| FitError::Model { kind, why };
    let me = |e: ModelError| bad(e.to_string());
    let v0 = r.v0;
    let f_start = 1.0 / (4.0 * r.tm);
    // The restitution row needs a rebound to match (a record cut at tm, or
    // of a structure that does not spring back, has e = 0).
    let rebounds = r.restitution > 0.0;
    let none = || bad("least squares found no model the record accepts".into());
    // An identified model: exact, with the errors at its point.
    let identified = |model: Model, method, shape: &Shape<'_>, x: &[f64]| {
        (model, method, shape.errors_at(r, x), 0, true)
    };
    let solved = |shape: &Shape<'_>, starts: &[Vec<f64>], method| {
        let (model, s) = shape.solve(r, starts).ok_or_else(none)?;
        let se = shape.names.iter().copied().zip(s.standard_errors).collect();
        Ok::<_, FitError>((model, method, se, s.evaluations, s.converged))
    };
    let kelvin = |x: &[f64]| Kelvin::new(v0, x[0], x[1]).map(Model::from);
    let maxwell = |x: &[f64]| Maxwell::new(v0, x[0], x[1]).map(Model::from);
    let solid = |x: &[f64]| {
        StandardSolid::from_elements(v0, SOLID_FIT_MASS_KG, x[0], x[1], x[2]).map(Model::from)
    };
    let (model, method, standard_errors, evaluations, converged) = match kind {
        ModelKind::Sine => {
            let m = SpringMass::new(v0, r.crush).map_err(me)?;
            let w = m.omega();
            let b = |x: &[f64]| SpringMass::new(v0, v0 / x[0]).map(Model::from);
            let shape = Shape {
                names: &["omega_rad_s"],
                coords: &[Coordinate::Log],
                build: &b,
                restitution: false,
            };
            identified(m.into(), "v0, C", &shape, &[w])
        }
        ModelKind::Esw => {
            let m = Esw::new(v0, r.crush).map_err(me)?;
            let a = m.level();
            let b = |x: &[f64]| Esw::new(v0, v0 * v0 / (2.0 * x[0])).map(Model::from);
            let shape = Shape {
                names: &["level_mps2"],
                coords: &[Coordinate::Log],
                build: &b,
                restitution: false,
            };
            identified(m.into(), "v0, C", &shape, &[a])
        }
        ModelKind::Tesw => {
            let m = Tesw::new(v0, r.crush, r.tm).map_err(me)?;
            let (d0, d1) = (m.d0(), m.d1());
            // From (d0, d1): tm = 2 v0/(d0 + d1), d1 - d0 = (v0/tm)(12 r - 6).
            let b = |x: &[f64]| {
                let tm = 2.0 * v0 / (x[0] + x[1]);
                let ratio = ((x[1] - x[0]) * tm / v0 + 6.0) / 12.0;
                Tesw::new(v0, ratio * v0 * tm, tm).map(Model::from)
            };
            let shape = Shape {
                names: &["d0_mps2", "d1_mps2"],
                coords: &[Coordinate::Linear, Coordinate::Linear],
                build: &b,
                restitution: false,
            };
            identified(m.into(), "v0, C, tm", &shape, &[d0, d1])
        }
        ModelKind::Kelvin => {
            let shape = Shape {
                names: &Z_F_NAMES,
                coords: &Z_F,
                build: &kelvin,
                restitution: rebounds,
            };
            let mut starts = vec![
                vec![
                    kelvin_damping_for_restitution(r.restitution.max(1e-3)),
                    f_start,
                ],
                vec![0.1, f_start],
                vec![0.5, f_start],
            ];
            if let Ok(k) = Kelvin::from_barrier_test(v0, r.crush, r.tm) {
                starts.insert(0, vec![k.damping_ratio(), k.frequency_hz()]);
            }
            let method = if rebounds {
                "least squares on dv to tm and e"
            } else {
                "least squares on dv to tm (the record shows no rebound)"
            };
            solved(&shape, &starts, method)?
        }
        ModelKind::StandardSolid => {
            let shape = Shape {
                names: &["k1_n_per_m", "k2_n_per_m", "damper_n_s_per_m"],
                coords: &[Coordinate::Square, Coordinate::Log, Coordinate::Log],
                build: &solid,
                restitution: rebounds,
            };
            // Starts near Kelvin fronts (k2 -> inf at fixed c is Kelvin):
            // k1 = wn^2, c = 2 z wn, a stiff Maxwell spring; k1 may go to 0
            // (the Maxwell model).
            let wn = 2.0 * std::f64::consts::PI * f_start;
            let mut starts = Vec::new();
            for z in [kelvin_damping_for_restitution(r.restitution.max(1e-3)), 0.3] {
                starts.push(vec![wn * wn, 3.0 * wn * wn, 2.0 * z * wn]);
            }
            let method = if rebounds {
                "least squares on dv to tm and e (per kg)"
            } else {
                "least squares on dv to tm (per kg; the record shows no rebound)"
            };
            solved(&shape, &starts, method)?
        }
        ModelKind::Maxwell => {
            let shape = Shape {
                names: &Z_F_NAMES,
                coords: &Z_F,
                build: &maxwell,
                restitution: false,
            };
            solved(
                &shape,
                &[vec![0.1, f_start], vec![0.5, f_start]],
                "least squares on dv",
            )?
        }
        ModelKind::Halfsine => duration_fit(r, |t| Halfsine::new(v0, t).map(Model::from), none)?,
        ModelKind::Haversine => duration_fit(r, |t| Haversine::new(v0, t).map(Model::from), none)?,
        ModelKind::FrontTriangle => {
            duration_fit(r, |t| FrontTriangle::new(v0, t).map(Model::from), none)?
        }
        ModelKind::RearTriangle => {
            duration_fit(r, |t| RearTriangle::new(v0, t).map(Model::from), none)?
        }
    };
    let (rms_delta_v_mps, rms_sled_m) = r.rms_errors(&model);
    let rating = crate::rating::rate_fit(r, &model);
    Ok(Fit {
        model,
        method,
        rms_delta_v_mps,
        rms_sled_m,
        standard_errors,
        evaluations,
        converged,
        rating,
    })
}

/// What one fitting route gives: model, method, standard errors,
/// evaluations, converged.
type RouteFit = (
    Model,
    &'static str,
    Vec<(&'static str, Option<f64>)>,
    usize,
    bool,
);

/// A shape's duration `T` (with `dv = v0`) by least squares on `dv`.
fn duration_fit(
    r: &Record,
    build: impl Fn(f64) -> Result<Model, ModelError>,
    none: impl Fn() -> FitError,
) -> Result<RouteFit, FitError> {
    let b = |x: &[f64]| build(x[0]);
    let shape = Shape {
        names: &["duration_s"],
        coords: &[Coordinate::Log],
        build: &b,
        restitution: false,
    };
    let (model, s) = shape
        .solve(r, &[vec![r.tm], vec![1.4 * r.tm]])
        .ok_or_else(none)?;
    let se = shape.names.iter().copied().zip(s.standard_errors).collect();
    Ok((
        model,
        "least squares on dv (T; dv = v0)",
        se,
        s.evaluations,
        s.converged,
    ))
}

/// The vehicle front a barrier record gives `v2v --vehicle1-from`: its
/// restitution-aware Kelvin fit ([`fit`] with `kelvin`).
pub fn kelvin_front(r: &Record) -> Result<(Kelvin, Fit), FitError> {
    let f = fit(r, ModelKind::Kelvin)?;
    match f.model {
        Model::Kelvin(k) => Ok((k, f)),
        _ => unreachable!("fit(kelvin) gives a Kelvin model"),
    }
}

/// One point of the chapter's normalized view (Figs. 4.9–4.10).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NormalizedPoint {
    /// `p = t / tc`.
    pub p: f64,
    /// `x / c`, the record's crush over its dynamic crush.
    pub x_over_c: f64,
    /// `s / c`, the sled displacement over the dynamic crush.
    pub s_over_c: f64,
}

/// The record in normalized form at each sample up to `tm`:
/// `x/c` and `s/c` against `p = t/tc` (`x = v0 t - s`, `tc = C/v0`). For
/// the spring-mass model these are `sin p` and `p - sin p`.
pub fn normalized(r: &Record) -> Vec<NormalizedPoint> {
    let tc = r.crush / r.v0;
    (0..r.samples_to_tm())
        .map(|k| {
            let t = k as f64 * r.period_s;
            let s = r.sled[k];
            NormalizedPoint {
                p: t / tc,
                x_over_c: (r.v0 * t - s) / r.crush,
                s_over_c: s / r.crush,
            }
        })
        .collect()
}

/// `x/c` of a normalized curve at `p` (linear between points), `None`
/// outside it.
pub fn x_over_c_at(curve: &[NormalizedPoint], p: f64) -> Option<f64> {
    let i = curve.partition_point(|q| q.p < p);
    if i == 0 {
        return (curve.first()?.p == p).then(|| curve[0].x_over_c);
    }
    let (a, b) = (curve[i - 1], *curve.get(i)?);
    let w = (p - a.p) / (b.p - a.p);
    Some(a.x_over_c + w * (b.x_over_c - a.x_over_c))
}

/// The largest spread (max minus min) of `x/c` across the curves, over
/// 200 points of `p` in the range they share; `None` for fewer than two
/// curves.
pub fn normalized_spread(curves: &[Vec<NormalizedPoint>]) -> Option<f64> {
    if curves.len() < 2 {
        return None;
    }
    let p_max = curves
        .iter()
        .map(|c| c.last().map_or(0.0, |q| q.p))
        .fold(f64::INFINITY, f64::min);
    let mut spread = 0.0_f64;
    for i in 0..=200 {
        let p = p_max * f64::from(i) / 200.0;
        let xs: Vec<f64> = curves.iter().filter_map(|c| x_over_c_at(c, p)).collect();
        if xs.len() == curves.len() {
            let (lo, hi) = xs
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            spread = spread.max(hi - lo);
        }
    }
    Some(spread)
}

/// The warning a command gives when the record's `v0` is a guess (the one
/// rule, [`crate::evaluate::resolve_v0`]), naming the file; `None` when it
/// is not.
pub fn v0_warning(file: &std::path::Path, r: &Record) -> Option<String> {
    crate::evaluate::v0_guess_warning(r.v0, r.v0_source).map(|w| format!("{}: {w}", file.display()))
}

/// Each clearance (m) with the record's RTTF (s).
pub type RecordedRttf = Vec<(f64, Option<f64>)>;

/// Reads `file` and reduces it to a [`Record`], with the record's RTTF per
/// clearance.
pub fn read_record(
    file: &std::path::Path,
    read: &crate::input::ReadOptions,
    options: &crate::evaluate::EvalOptions,
) -> anyhow::Result<(Record, RecordedRttf)> {
    let pulse = crate::evaluate::load(file, read)?;
    let prepared = crate::evaluate::prepare(pulse.clone(), options)?;
    let e = crate::evaluate::evaluate(pulse, options)?;
    let accel = &prepared.pulse.samples_mps2[prepared.zero..];
    let summary = &prepared.summary;
    let h = prepared.pulse.sample_period_s;
    // A pulse whose dv reaches v0 only to within the sampling error (a
    // sampled shape with dv = v0 exactly loses ~1e-6 of it on the hold) has
    // no tm in the summary: within 1e-4 of v0, take its largest dv's.
    let (crush, tm) = match (summary.dynamic_crush_m, summary.t_dynamic_crush_s) {
        (Some(c), Some(tm)) => (Some(c), Some(tm)),
        _ if summary.max_delta_v_mps >= prepared.v0 * (1.0 - 1e-4) => {
            let tm = summary.t_max_delta_v_s;
            let (_, sled) = integrate(accel, h);
            let k = ((tm / h).round() as usize).min(sled.len().saturating_sub(1));
            (Some(prepared.v0 * tm - sled[k]), Some(tm))
        }
        _ => (None, None),
    };
    let mut record = Record::new(accel, h, prepared.v0, crush, tm)
        .map_err(|err| anyhow::anyhow!("{}: {err}", file.display()))?;
    record.v0_source = prepared.v0_source;
    if options.cfc.is_none() {
        // ISO/TS 18571 rates filtered signals: an unfiltered record's pulse
        // is rated at CFC 60 (SAE J211's class for a vehicle's structure).
        let cfc60 = crate::filter::CfcFilter::j211(rttf_core::cfc::CfcClass::Cfc60);
        if let Ok(f) = crate::filter::filter_phaseless(&prepared.pulse.samples_mps2, h, cfc60) {
            record.decel = f[prepared.zero..].iter().map(|a| -a).collect();
        }
    }
    let recorded = e
        .clearances
        .iter()
        .map(|c| (c.clearance_m, c.rttf_s))
        .collect();
    Ok((record, recorded))
}

// The `fit` command's report, which the review page reads too.

/// One clearance: the record's RTTF and a fit's.
#[derive(Clone, Debug, Serialize)]
pub struct FitClearance {
    /// Clearance, m.
    pub clearance_m: f64,
    /// The fitted model's RTTF, s.
    pub rttf_s: Option<f64>,
    /// Minus the record's, s.
    pub error_s: Option<f64>,
}

/// One model's fit (JSON keys are a contract).
#[derive(Clone, Debug, Serialize)]
pub struct FitReport {
    /// The model's name.
    pub model: &'static str,
    /// How its parameters were found.
    pub method: &'static str,
    /// Its parameters, SI (`v0_mps`, `damping_ratio`, `frequency_hz`, ...).
    pub parameters: serde_json::Map<String, serde_json::Value>,
    /// RMS error on dv over `[0, tm]`, m/s.
    pub rms_delta_v_mps: f64,
    /// RMS error on s over `[0, tm]`, m.
    pub rms_sled_m: f64,
    /// The model's own `tc/tm`, where it has one.
    pub centroid_ratio: Option<f64>,
    /// Its coefficient of restitution.
    pub restitution: Option<f64>,
    /// Its shape parameters' standard errors, by parameter name (same
    /// units; `null` where the Jacobian is singular).
    pub standard_errors: serde_json::Map<String, serde_json::Value>,
    /// Residual evaluations of the least squares (0: identified).
    pub evaluations: usize,
    /// Whether the least squares converged (when not, the best point).
    pub converged: bool,
    /// The ISO/TS 18571 rating against the record, pulse and dv.
    pub rating: FitRating,
    /// Per clearance.
    pub clearances: Vec<FitClearance>,
}

/// One file's report.
#[derive(Clone, Debug, Serialize)]
pub struct FileFit {
    /// The file.
    pub file: String,
    /// Impact speed, m/s.
    pub v0_mps: f64,
    /// Dynamic crush, m.
    pub dynamic_crush_m: f64,
    /// Its time, s.
    pub t_dynamic_crush_s: f64,
    /// Where `v0` came from (`option`, `file`, `file_guess`,
    /// `max_delta_v`).
    pub v0_source: V0Source,
    /// Whether `v0` is a guess (then `warnings` says so).
    pub v0_guessed: bool,
    /// `tc/tm`.
    pub centroid_ratio: f64,
    /// The record's restitution `e` (0 without rebound).
    pub restitution: f64,
    /// What the user should know (a guessed `v0`, a fit that did not
    /// converge).
    pub warnings: Vec<String>,
    /// The record's RTTF per clearance (the core's, as `evaluate`).
    pub recorded: RecordedRttf,
    /// The fits.
    pub fits: Vec<FitReport>,
    /// Models that could not be fitted, with why.
    pub not_fitted: Vec<String>,
}

/// A file read and fitted.
pub struct Fitted {
    /// The report.
    pub report: FileFit,
    /// The record.
    pub record: Record,
    /// The fits.
    pub fits: Vec<Fit>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record sampled from a model at 10 kHz, with the model's own `C`
    /// and `tm` (as the summary would find them).
    fn record_of(m: &dyn PulseModel) -> Record {
        let h = 1e-4;
        let n = ((m.duration() + 0.02) / h).ceil() as usize;
        let a: Vec<f64> = (0..n).map(|k| -m.sampled_decel(k as f64 * h)).collect();
        Record::new(
            &a,
            h,
            m.impact_speed(),
            m.dynamic_crush(),
            m.t_dynamic_crush(),
        )
        .unwrap()
    }

    #[test]
    fn integrate_is_exact_on_a_ramp() {
        // d(t) = t (1 m/s^3): dv = t^2/2, s = t^3/6, exact on the hold.
        let h = 0.01;
        let a: Vec<f64> = (0..=100).map(|k| -(f64::from(k) * h)).collect();
        let (dv, s) = integrate(&a, h);
        assert!((dv[100] - 0.5).abs() < 1e-12);
        assert!((s[100] - 1.0 / 6.0).abs() < 1e-12);
    }

    #[test]
    fn fits_recover_the_parameters_of_synthetic_pulses() {
        let k = Kelvin::new(15.6464, 0.2835, 2.84).unwrap();
        let f = fit(&record_of(&k), ModelKind::Kelvin).unwrap();
        let Model::Kelvin(g) = f.model else { panic!() };
        assert!(
            (g.damping_ratio() - 0.2835).abs() < 1e-3,
            "{}",
            g.damping_ratio()
        );
        assert!(
            (g.frequency_hz() - 2.84).abs() < 2e-3,
            "{}",
            g.frequency_hz()
        );
        assert!(f.rms_delta_v_mps < 1e-3 && f.rms_sled_m < 1e-4, "{f:?}");

        let m = Maxwell::new(15.0, 0.35, 3.2).unwrap();
        let f = fit(&record_of(&m), ModelKind::Maxwell).unwrap();
        let Model::Maxwell(g) = f.model else { panic!() };
        assert!(
            (g.damping_ratio() - 0.35).abs() < 1e-4,
            "{}",
            g.damping_ratio()
        );
        assert!(
            (g.frequency_hz() - 3.2).abs() < 1e-4,
            "{}",
            g.frequency_hz()
        );

        let hs = Halfsine::new(13.0, 0.09).unwrap();
        let f = fit(&record_of(&hs), ModelKind::Halfsine).unwrap();
        assert!(
            (f.model.duration() - 0.09).abs() < 1e-6,
            "{}",
            f.model.duration()
        );
        assert!(f.rms_delta_v_mps < 1e-4, "{f:?}");

        let t = Tesw::new(15.0, 0.6, 0.075).unwrap();
        let f = fit(&record_of(&t), ModelKind::Tesw).unwrap();
        let Model::Tesw(g) = f.model else { panic!() };
        assert!(
            (g.d0() - t.d0()).abs() < 1e-3 * t.d0().abs() + 0.05,
            "{}",
            g.d0()
        );

        let s = SpringMass::new(6.25856, 0.254).unwrap();
        let f = fit(&record_of(&s), ModelKind::Sine).unwrap();
        let Model::Sine(g) = f.model else { panic!() };
        assert!((g.omega() - 6.25856 / 0.254).abs() < 1e-3 * g.omega());
    }

    #[test]
    fn a_record_without_rebound_is_fitted_on_dv_alone() {
        // A rear-loaded triangle (tc/tm = 2/3 > 2/pi) does not rebound: no
        // restitution row (a Kelvin front cannot have e below 0.135).
        let tri = RearTriangle::new(15.0, 0.08).unwrap();
        let r = record_of(&tri);
        assert_eq!(r.restitution, 0.0);
        let f = fit(&r, ModelKind::Kelvin).unwrap();
        assert!(f.method.contains("no rebound"), "{}", f.method);
        assert!(f.rms_delta_v_mps < 1.0, "{f:?}");
    }

    #[test]
    fn the_standard_solid_is_fitted_and_recovers_its_elements() {
        // Per kg: k1 = 300 N/m, k2 = 900 N/m, c = 25 N s/m.
        let m = StandardSolid::from_elements(15.0, 1.0, 300.0, 900.0, 25.0).unwrap();
        let r = record_of(&m);
        assert!(r.restitution > 0.0);
        let f = fit(&r, ModelKind::StandardSolid).unwrap();
        let Model::StandardSolid(g) = f.model else {
            panic!()
        };
        let (k1, k2, c) = g.elements();
        for (got, want) in [(k1, 300.0), (k2, 900.0), (c, 25.0)] {
            assert!((got - want).abs() < 2e-3 * want, "{:?} {f:?}", g.elements());
        }
        assert!(f.converged && f.rms_delta_v_mps < 1e-3, "{f:?}");
        assert!((f.model.restitution().unwrap() - r.restitution).abs() < 1e-3);
        assert_eq!(f.standard_errors.len(), 3);
    }

    #[test]
    fn kelvin_matches_the_records_restitution() {
        // A Kelvin record's rebound is its own: the joint fit is exact.
        let k = Kelvin::new(15.0, 0.45, 3.0).unwrap();
        let r = record_of(&k);
        assert!((r.restitution - k.restitution().unwrap()).abs() < 1e-3);
        let f = fit(&r, ModelKind::Kelvin).unwrap();
        let Model::Kelvin(g) = f.model else { panic!() };
        assert!((g.damping_ratio() - 0.45).abs() < 1e-3, "{f:?}");
        assert!(f.rating.delta_v.unwrap().overall > 0.99, "{:?}", f.rating);
    }

    #[test]
    fn kelvin_damping_for_restitution_inverts_the_closed_form() {
        for z in [0.05, 0.2835, 0.6, 0.9] {
            let e = Kelvin::new(15.0, z, 3.0).unwrap().restitution().unwrap();
            assert!((kelvin_damping_for_restitution(e) - z).abs() < 1e-9);
        }
    }

    #[test]
    fn normalized_sine_record_is_sin_p_and_speed_invariant_kelvin_curves_coincide() {
        let s = SpringMass::new(6.25856, 0.254).unwrap();
        for q in normalized(&record_of(&s)) {
            assert!((q.x_over_c - q.p.sin()).abs() < 1e-5, "{q:?}");
            assert!((q.s_over_c - (q.p - q.p.sin())).abs() < 1e-5, "{q:?}");
        }
        let curves: Vec<_> = [8.0, 12.0, 16.0]
            .iter()
            .map(|&v| normalized(&record_of(&Kelvin::new(v, 0.25, 3.0).unwrap())))
            .collect();
        assert!(normalized_spread(&curves).unwrap() < 2e-3);
        // A different structure does not lie on them.
        let other = normalized(&record_of(&Kelvin::new(12.0, 0.6, 3.0).unwrap()));
        let mut mixed = curves.clone();
        mixed.push(other);
        assert!(normalized_spread(&mixed).unwrap() > 0.02);
    }
}
