//! Fitting the closed-form and impact models to a recorded pulse
//! (`rttf-sim fit`, and the vehicle of `v2v --vehicle1-from`).
//!
//! The record gives `v0`, the dynamic crush `C`, its time `tm` and
//! `tc/tm` (the pulse summary of `evaluate`). Each model is fitted from
//! these where its parameters are fixed by them, and by least squares on
//! the velocity change `dv(t)` over `[0, tm]` where it has a shape
//! parameter they leave free:
//!
//! | model | parameters | fitted from |
//! |---|---|---|
//! | `sine` | `v0`, `w = v0/C` | `v0`, `C` (the chapter's use) |
//! | `esw` | `v0`, `A = v0^2/(2C)` | `v0`, `C` |
//! | `tesw` | `v0`, `d0`, `d1` | `v0`, `C`, `tm` (needs `tc/tm` in `[1/3, 2/3]`) |
//! | `kelvin` | `v0`, `z`, `f` | `v0`, `C`, `tm` ([`Kelvin::from_barrier_test`]); least squares on `z`, `f` when `tc/tm` is outside `(0.368, 0.637]` |
//! | `maxwell` | `v0`, `z`, `f` | least squares on `z`, `f` |
//! | `halfsine`, `haversine`, `front-triangle`, `rear-triangle` | `dv = v0`, `T` | least squares on `T` |
//!
//! The record's `dv` and `s` are the exact integrals of its first-order
//! hold (the core's rule). Each fit reports its RMS error on `dv` and on
//! `s` over the samples in `[0, tm]`, and its RTTF beside the record's.
//! The least squares use a Nelder–Mead simplex (bounded iterations) on
//! the RMS `dv` error; every evaluation is a closed form.

use rttf_core::models::{
    Esw, FrontTriangle, Halfsine, Haversine, Kelvin, MAX_DAMPING_RATIO, Maxwell, Model, ModelError,
    ModelKind, PulseModel, RearTriangle, SpringMass, Tesw,
};
use serde::Serialize;

/// Most samples the least-squares cost is taken over.
pub const LS_POINTS: usize = 100;

/// The models `fit` knows, in the order it reports them.
pub const FIT_KINDS: [ModelKind; 9] = [
    ModelKind::Sine,
    ModelKind::Esw,
    ModelKind::Tesw,
    ModelKind::Kelvin,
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
    /// Velocity change at each sample, m/s.
    pub delta_v: Vec<f64>,
    /// Sled displacement at each sample, m.
    pub sled: Vec<f64>,
    /// Impact speed, m/s.
    pub v0: f64,
    /// Dynamic crush, m.
    pub crush: f64,
    /// Time of dynamic crush, s.
    pub tm: f64,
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
    /// `h`) and the impact speed `v0`; the summary's `C` and `tm` must be
    /// known.
    pub fn new(
        accel: &[f64],
        h: f64,
        v0: f64,
        crush: Option<f64>,
        tm: Option<f64>,
    ) -> Result<Self, FitError> {
        let (delta_v, sled) = integrate(accel, h);
        let (Some(crush), Some(tm)) = (crush, tm) else {
            return Err(FitError::NoDynamicCrush {
                v0,
                max_dv: delta_v.iter().copied().fold(0.0, f64::max),
            });
        };
        let r = Self {
            period_s: h,
            delta_v,
            sled,
            v0,
            crush,
            tm,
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

    /// RMS `dv` error on at most [`LS_POINTS`] samples evenly spread over
    /// `[0, tm]`: the least-squares cost (each impact-model evaluation is a
    /// matrix exponential).
    fn rms_dv(&self, model: &dyn PulseModel) -> f64 {
        let n = self.samples_to_tm();
        let stride = n.div_ceil(LS_POINTS).max(1);
        let (mut e, mut count) = (0.0, 0.0);
        for k in (0..n).step_by(stride) {
            let t = k as f64 * self.period_s;
            e += (model.delta_v(t) - self.delta_v[k]).powi(2);
            count += 1.0;
        }
        (e / count).sqrt()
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
    /// `least squares on dv`.
    pub method: &'static str,
    /// RMS error on `dv` up to `tm`, m/s.
    pub rms_delta_v_mps: f64,
    /// RMS error on `s` up to `tm`, m.
    pub rms_sled_m: f64,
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

/// Minimises `f` over `n` (1 or 2) coordinates from `start` with initial
/// steps `step` (Nelder–Mead, at most 300 iterations, stopping when the
/// simplex's values agree to `1e-12` relative). Returns the best point.
fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, start: &[f64], step: &[f64]) -> Vec<f64> {
    let n = start.len();
    let mut pts: Vec<(Vec<f64>, f64)> = (0..=n)
        .map(|i| {
            let mut p = start.to_vec();
            if i > 0 {
                p[i - 1] += step[i - 1];
            }
            let v = f(&p);
            (p, v)
        })
        .collect();
    for _ in 0..300 {
        pts.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (best, worst) = (pts[0].1, pts[n].1);
        if (worst - best).abs() <= 1e-12 * best.abs().max(1e-300) {
            break;
        }
        let centroid: Vec<f64> = (0..n)
            .map(|j| pts[..n].iter().map(|p| p.0[j]).sum::<f64>() / n as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            (0..n)
                .map(|j| centroid[j] + t * (pts[n].0[j] - centroid[j]))
                .collect()
        };
        let r = along(-1.0);
        let fr = f(&r);
        if fr < pts[0].1 {
            let e = along(-2.0);
            let fe = f(&e);
            pts[n] = if fe < fr { (e, fe) } else { (r, fr) };
        } else if fr < pts[n - 1].1 {
            pts[n] = (r, fr);
        } else {
            let c = along(if fr < pts[n].1 { -0.5 } else { 0.5 });
            let fc = f(&c);
            if fc < fr.min(pts[n].1) {
                pts[n] = (c, fc);
            } else {
                let b = pts[0].0.clone();
                for p in pts.iter_mut().skip(1) {
                    for (x, bj) in p.0.iter_mut().zip(&b) {
                        *x = bj + 0.5 * (*x - bj);
                    }
                    p.1 = f(&p.0);
                }
            }
        }
    }
    pts.sort_by(|a, b| a.1.total_cmp(&b.1));
    pts.swap_remove(0).0
}

/// A damped model's `(z, f)` by least squares on `dv`, `z` kept in
/// `[0, MAX_DAMPING_RATIO]` (a point outside costs infinity).
fn fit_zf(
    r: &Record,
    build: &dyn Fn(f64, f64, f64) -> Result<Model, ModelError>,
    f_start: f64,
) -> Option<Model> {
    // Coordinates: z and ln f (f stays positive, steps are relative).
    let cost = |p: &[f64]| {
        if !(0.0..=MAX_DAMPING_RATIO).contains(&p[0]) {
            return f64::INFINITY;
        }
        build(r.v0, p[0], p[1].exp()).map_or(f64::INFINITY, |m| r.rms_dv(&m))
    };
    let mut best: Option<(Vec<f64>, f64)> = None;
    // A few starts in z: the cost has a shallow valley along z and f.
    for z0 in [0.1, 0.5] {
        let p = nelder_mead(&cost, &[z0, f_start.ln()], &[0.1, 0.2]);
        let v = cost(&p);
        if best.as_ref().is_none_or(|b| v < b.1) {
            best = Some((p, v));
        }
    }
    let (p, v) = best?;
    v.is_finite().then(|| build(r.v0, p[0], p[1].exp()).ok())?
}

/// A shape's duration `T` (with `dv = v0`) by least squares on `dv`.
fn fit_duration(
    r: &Record,
    build: &dyn Fn(f64, f64) -> Result<Model, ModelError>,
) -> Option<Model> {
    let cost = |p: &[f64]| {
        if p[0] <= 0.0 {
            return f64::INFINITY;
        }
        build(r.v0, p[0]).map_or(f64::INFINITY, |m| r.rms_dv(&m))
    };
    let p = nelder_mead(&cost, &[r.tm], &[0.1 * r.tm]);
    cost(&p).is_finite().then(|| build(r.v0, p[0]).ok())?
}

/// Fits `kind` to the record.
pub fn fit(r: &Record, kind: ModelKind) -> Result<Fit, FitError> {
    let bad = |why: String| FitError::Model { kind, why };
    let me = |e: ModelError| bad(e.to_string());
    let (model, method): (Model, &'static str) = match kind {
        ModelKind::Sine => (SpringMass::new(r.v0, r.crush).map_err(me)?.into(), "v0, C"),
        ModelKind::Esw => (Esw::new(r.v0, r.crush).map_err(me)?.into(), "v0, C"),
        ModelKind::Tesw => (
            Tesw::new(r.v0, r.crush, r.tm).map_err(me)?.into(),
            "v0, C, tm",
        ),
        ModelKind::Kelvin => match Kelvin::from_barrier_test(r.v0, r.crush, r.tm) {
            Ok(k) => (k.into(), "v0, C, tm"),
            Err(ModelError::KelvinCentroidRatio) => (
                fit_zf(
                    r,
                    &|v, z, f| Kelvin::new(v, z, f).map(Model::from),
                    1.0 / (4.0 * r.tm),
                )
                .ok_or_else(|| bad("least squares found no underdamped model".into()))?,
                "least squares on dv (tc/tm outside 0.368..0.637)",
            ),
            Err(e) => return Err(me(e)),
        },
        ModelKind::Maxwell => (
            fit_zf(
                r,
                &|v, z, f| Maxwell::new(v, z, f).map(Model::from),
                1.0 / (4.0 * r.tm),
            )
            .ok_or_else(|| bad("least squares found no model".into()))?,
            "least squares on dv",
        ),
        ModelKind::Halfsine => shape(r, kind, |v, t| Halfsine::new(v, t).map(Model::from))?,
        ModelKind::Haversine => shape(r, kind, |v, t| Haversine::new(v, t).map(Model::from))?,
        ModelKind::FrontTriangle => {
            shape(r, kind, |v, t| FrontTriangle::new(v, t).map(Model::from))?
        }
        ModelKind::RearTriangle => shape(r, kind, |v, t| RearTriangle::new(v, t).map(Model::from))?,
        ModelKind::StandardSolid => {
            return Err(bad(
                "not fitted (three shape parameters): synth it from its elements".into(),
            ));
        }
    };
    let (rms_delta_v_mps, rms_sled_m) = r.rms_errors(&model);
    Ok(Fit {
        model,
        method,
        rms_delta_v_mps,
        rms_sled_m,
    })
}

fn shape(
    r: &Record,
    kind: ModelKind,
    build: impl Fn(f64, f64) -> Result<Model, ModelError>,
) -> Result<(Model, &'static str), FitError> {
    fit_duration(r, &build)
        .map(|m| (m, "least squares on dv (T; dv = v0)"))
        .ok_or_else(|| FitError::Model {
            kind,
            why: "least squares found no duration".into(),
        })
}

/// The vehicle front a barrier record gives `v2v --vehicle1-from`: its
/// Kelvin fit ([`fit`] with `kelvin`).
pub fn kelvin_front(r: &Record) -> Result<(Kelvin, &'static str), FitError> {
    let f = fit(r, ModelKind::Kelvin)?;
    match f.model {
        Model::Kelvin(k) => Ok((k, f.method)),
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
    let record = Record::new(accel, h, prepared.v0, crush, tm)
        .map_err(|err| anyhow::anyhow!("{}: {err}", file.display()))?;
    let recorded = e
        .clearances
        .iter()
        .map(|c| (c.clearance_m, c.rttf_s))
        .collect();
    Ok((record, recorded))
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
    fn kelvin_falls_back_to_least_squares_outside_its_ratio_range() {
        // A rear-loaded triangle has tc/tm = 2/3 > 2/pi: no barrier
        // identification, but a least-squares Kelvin near z = 0.
        let tri = RearTriangle::new(15.0, 0.08).unwrap();
        let r = record_of(&tri);
        assert!(r.centroid_ratio() > 0.64);
        let f = fit(&r, ModelKind::Kelvin).unwrap();
        assert!(f.method.starts_with("least squares"), "{}", f.method);
        assert!(f.rms_delta_v_mps < 1.0, "{f:?}");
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
