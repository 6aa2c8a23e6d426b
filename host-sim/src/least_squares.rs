//! Nonlinear least squares for the model fits: Levenberg–Marquardt (the
//! `levenberg-marquardt` crate, MINPACK's `lmder` on nalgebra), with the
//! parameters' standard errors at the solution.
//!
//! Each parameter has a natural value (what the model takes: a damping
//! ratio, a frequency in Hz, a duration in s) and an unbounded coordinate
//! the solver moves in ([`Coordinate`]): `ln x` for a positive parameter,
//! a logistic for one bounded on both sides, so that no step leaves the
//! model's domain; or the parameter itself held in a box by projection
//! ([`Coordinate::Clamped`], for a model computed in `f32` whose residuals
//! need a wider difference step). The Jacobian is taken by central
//! differences in the coordinates (step `1e-6`; a clamped parameter's own
//! step, one-sided at a bound). A residual vector the model cannot give (its
//! constructor refuses the point) is replaced by a large constant one, so
//! the solver rejects the step.
//!
//! **Standard errors** are `sqrt(diag(sigma^2 (J^T J)^-1))` at the
//! solution, `sigma^2 = SSR / (m - n)` (`m` residuals, `n` parameters), in
//! the coordinates, then carried to the natural parameters by the
//! coordinate's derivative (the delta method; each coordinate maps one
//! parameter). They are the errors of the weighted problem as posed: with
//! correlated residuals (the samples of a smooth record are) they are a
//! lower bound, a measure of how well the record fixes each parameter, not
//! a confidence interval.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra::{DMatrix, DVector, Dyn, Owned};

/// How the solver moves one parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Coordinate {
    /// Any real parameter: the solver moves it as it is.
    Linear,
    /// A positive parameter: the solver moves `ln x`.
    Log,
    /// A parameter `x >= 0` that may sit at 0 (a standard solid's `k1`):
    /// the solver moves `p`, `x = p^2`.
    Square,
    /// A parameter in `(0, hi)`: the solver moves `p`, `x = hi / (1 + exp(-p))`.
    Logistic {
        /// The upper bound (exclusive).
        hi: f64,
    },
    /// A parameter in `[lo, hi]`: the solver moves `x` itself, and the
    /// model sees it projected into the box (a parameter the fit pushes
    /// out ends at its bound exactly); its Jacobian column is a difference
    /// over `step` (natural units) at the projected point, one-sided at a
    /// bound.
    Clamped {
        /// The lower bound (inclusive).
        lo: f64,
        /// The upper bound (inclusive).
        hi: f64,
        /// The difference step, in the parameter's units.
        step: f64,
    },
}

impl Coordinate {
    /// The natural value of coordinate `p`.
    fn natural(self, p: f64) -> f64 {
        match self {
            Self::Linear => p,
            Self::Log => p.exp(),
            Self::Square => p * p,
            Self::Logistic { hi } => hi / (1.0 + (-p).exp()),
            Self::Clamped { lo, hi, .. } => p.clamp(lo, hi),
        }
    }

    /// The coordinate of natural value `x` (clamped into the domain).
    fn coordinate(self, x: f64) -> f64 {
        match self {
            Self::Linear => x,
            Self::Log => x.max(1e-300).ln(),
            Self::Square => x.max(0.0).sqrt(),
            Self::Logistic { hi } => {
                let u = (x / hi).clamp(1e-9, 1.0 - 1e-9);
                (u / (1.0 - u)).ln()
            }
            Self::Clamped { lo, hi, .. } => x.clamp(lo, hi),
        }
    }

    /// `dx/dp` at coordinate `p`.
    fn derivative(self, p: f64) -> f64 {
        match self {
            Self::Linear | Self::Clamped { .. } => 1.0,
            Self::Log => p.exp(),
            Self::Square => 2.0 * p,
            Self::Logistic { hi } => {
                let u = 1.0 / (1.0 + (-p).exp());
                hi * u * (1.0 - u)
            }
        }
    }

    /// Whether natural value `x` sits at a bound the fit may run to: a
    /// [`Coordinate::Square`] at 0 (below `1e-9` of `scale`, the largest
    /// parameter), a [`Coordinate::Clamped`] at either end.
    fn at_bound(self, x: f64, scale: f64) -> bool {
        match self {
            Self::Square => x <= 1e-9 * scale,
            Self::Clamped { lo, hi, .. } => x <= lo || x >= hi,
            Self::Linear | Self::Log | Self::Logistic { .. } => false,
        }
    }
}

/// The residual vector at natural parameters, `None` where the model
/// refuses them.
pub type Residuals<'a> = dyn Fn(&[f64]) -> Option<Vec<f64>> + 'a;

/// A least-squares solution.
#[derive(Clone, Debug)]
pub struct Solution {
    /// The natural parameters at the solution.
    pub params: Vec<f64>,
    /// Their standard errors (module docs), `None` for a parameter the
    /// residuals do not depend on there, and all `None` where `J^T J` is
    /// singular or there are no more residuals than parameters.
    pub standard_errors: Vec<Option<f64>>,
    /// `sqrt(SSR / m)`: the RMS of the (weighted) residuals.
    pub rms: f64,
    /// Residual evaluations the solver made (the Jacobian's included).
    pub evaluations: usize,
    /// Whether the solver met a convergence test (MINPACK's `ftol`, `xtol`
    /// or `gtol`).
    pub converged: bool,
    /// Why the solver stopped: `converged (ftol)`, `converged (xtol)`,
    /// `converged (gtol)`, ... ([`termination_text`]).
    pub termination: String,
}

/// Value of each residual where the model refuses a point.
const REFUSED: f64 = 1e6;
/// Central-difference step in the coordinates.
const STEP: f64 = 1e-6;
/// MINPACK's `ftol` and `xtol` (`lmder1`'s `sqrt(eps)`): the relative
/// reduction of the sum of squares, and of the step, below which the
/// solver stops. The crate's default (`30 eps`) asks more digits than a
/// central-difference Jacobian (about `1e-10` relative) can give.
const TOLERANCE: f64 = 1.490_116_119_384_765_6e-8;

struct Problem<'a, 'b> {
    f: &'b Residuals<'a>,
    coords: &'b [Coordinate],
    p: DVector<f64>,
    m: usize,
    evaluations: std::cell::Cell<usize>,
}

impl<'a, 'b> Problem<'a, 'b> {
    /// The problem at natural point `x`.
    fn at(f: &'b Residuals<'a>, coords: &'b [Coordinate], x: &[f64], m: usize) -> Self {
        Problem {
            f,
            coords,
            p: DVector::from_iterator(
                coords.len(),
                x.iter().zip(coords).map(|(&x, c)| c.coordinate(x)),
            ),
            m,
            evaluations: std::cell::Cell::new(0),
        }
    }

    fn natural(&self, p: &DVector<f64>) -> Vec<f64> {
        p.iter()
            .zip(self.coords)
            .map(|(&p, c)| c.natural(p))
            .collect()
    }

    fn eval(&self, p: &DVector<f64>) -> DVector<f64> {
        self.evaluations.set(self.evaluations.get() + 1);
        match (self.f)(&self.natural(p)) {
            Some(r) if r.len() == self.m && r.iter().all(|x| x.is_finite()) => DVector::from_vec(r),
            _ => DVector::from_element(self.m, REFUSED),
        }
    }

    fn jacobian_at(&self, p: &DVector<f64>) -> DMatrix<f64> {
        let n = p.len();
        let mut j = DMatrix::zeros(self.m, n);
        for k in 0..n {
            let (mut a, mut b) = (p.clone(), p.clone());
            // Outside its box a clamped parameter sits at the bound: the
            // column is the bound's (one-sided inward), so that a solver
            // pushed out can step back in when the residuals ask it to.
            let width = if let Coordinate::Clamped { lo, hi, step } = self.coords[k] {
                let q = p[k].clamp(lo, hi);
                a[k] = (q + step).min(hi);
                b[k] = (q - step).max(lo);
                a[k] - b[k]
            } else {
                a[k] += STEP;
                b[k] -= STEP;
                2.0 * STEP
            };
            let d = (self.eval(&a) - self.eval(&b)) / width;
            j.set_column(k, &d);
        }
        j
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, '_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.p.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.p.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.eval(&self.p))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        Some(self.jacobian_at(&self.p))
    }
}

/// Minimises `|f(x)|^2` from each of `starts` (natural parameters, one
/// [`Coordinate`] each) by Levenberg–Marquardt with MINPACK's tolerances
/// (`ftol = xtol = sqrt(eps)`, `gtol = 30 eps`) and at most `100 (n + 1)`
/// residual evaluations a run (the Jacobian's not counted); returns the
/// best solution found, or `None` when no start gave a residual vector the
/// model accepts.
///
/// A [`Coordinate::Clamped`] parameter a run ends with at a bound is then
/// held there while the others are solved again (the projection is flat
/// beyond the bound, which stalls a solver whose own coordinate has left
/// the box), and then run once more from one difference step inside the
/// bound, kept when it ends with lower residuals: the constrained minimum,
/// not the point a stalled run stopped at. (The residuals at that inside
/// point alone are no test: with the others compensating for the held
/// parameter they can rise there above a minimum a fraction of a step
/// inside; the occupant fit's proptest found slack 0.13 mm at 4 Hz fitted
/// as slack 0, 3.996 Hz.)
pub fn solve(f: &Residuals<'_>, coords: &[Coordinate], starts: &[Vec<f64>]) -> Option<Solution> {
    let m = starts.iter().find_map(|s| f(s)).map(|r| r.len())?;
    let mut evaluations = 0;
    let mut best: Option<Run> = None;
    for start in starts {
        let Some(run) = descend(f, coords, start, m, &mut evaluations) else {
            continue;
        };
        if best.as_ref().is_none_or(|b| run.ssr < b.ssr) {
            best = Some(run);
        }
    }
    let run = best?;
    let problem = Problem::at(f, coords, &run.x, m);
    Some(Solution {
        standard_errors: standard_errors(&problem, run.ssr),
        rms: (run.ssr / m as f64).sqrt(),
        params: run.x,
        evaluations,
        converged: run.converged,
        termination: run.termination,
    })
}

/// The end of one solve.
struct Run {
    /// Natural parameters.
    x: Vec<f64>,
    /// Sum of squared residuals there.
    ssr: f64,
    converged: bool,
    termination: String,
}

/// One Levenberg–Marquardt run from natural `start`; `None` where it ends
/// on a point the model refuses.
fn run_once(
    f: &Residuals<'_>,
    coords: &[Coordinate],
    start: &[f64],
    m: usize,
    evaluations: &mut usize,
) -> Option<Run> {
    let problem = Problem::at(f, coords, start, m);
    let (problem, report) = LevenbergMarquardt::new()
        .with_ftol(TOLERANCE)
        .with_xtol(TOLERANCE)
        .minimize(problem);
    *evaluations += problem.evaluations.get();
    let r = problem.eval(&problem.p);
    let ssr = r.norm_squared();
    if !ssr.is_finite() || r.iter().all(|&x| x == REFUSED) {
        return None;
    }
    Some(Run {
        x: problem.natural(&problem.p),
        ssr,
        converged: report.termination.was_successful(),
        termination: termination_text(&report.termination),
    })
}

/// A run from `start`, then the clamped parameters it ends at a bound held
/// there and the others solved again, then each of those run again from
/// just inside its bound, kept where that lowers the residuals ([`solve`]).
fn descend(
    f: &Residuals<'_>,
    coords: &[Coordinate],
    start: &[f64],
    m: usize,
    evaluations: &mut usize,
) -> Option<Run> {
    let mut end = run_once(f, coords, start, m, evaluations)?;
    let held: Vec<usize> = (0..coords.len())
        .filter(|&k| matches!(coords[k], Coordinate::Clamped { .. }))
        .filter(|&k| coords[k].at_bound(end.x[k], 0.0))
        .collect();
    if held.is_empty() {
        return Some(end);
    }
    let free: Vec<usize> = (0..coords.len()).filter(|k| !held.contains(k)).collect();
    if !free.is_empty() {
        let at = end.x.clone();
        let g = |y: &[f64]| {
            let mut x = at.clone();
            for (&k, &v) in free.iter().zip(y) {
                x[k] = v;
            }
            f(&x)
        };
        let sub_coords: Vec<Coordinate> = free.iter().map(|&k| coords[k]).collect();
        let sub_start: Vec<f64> = free.iter().map(|&k| end.x[k]).collect();
        if let Some(sub) = run_once(&g, &sub_coords, &sub_start, m, evaluations)
            && sub.ssr <= end.ssr
        {
            for (&k, &v) in free.iter().zip(&sub.x) {
                end.x[k] = v;
            }
            end = Run { x: end.x, ..sub };
        }
    }
    for &k in &held {
        let Coordinate::Clamped { lo, hi, step } = coords[k] else {
            continue;
        };
        let mut x = end.x.clone();
        x[k] = if x[k] <= lo { lo + step } else { hi - step };
        if let Some(released) = run_once(f, coords, &x, m, evaluations)
            && released.ssr < end.ssr
        {
            end = released;
        }
    }
    Some(end)
}

/// How Levenberg–Marquardt ended, in words: `converged (ftol)`,
/// `converged (xtol)`, `converged (ftol and xtol)`, `converged (gtol)`,
/// `converged (zero residuals)`, or the crate's reason otherwise.
pub fn termination_text(t: &TerminationReason) -> String {
    match t {
        TerminationReason::Converged { ftol, xtol } => match (ftol, xtol) {
            (true, true) => "converged (ftol and xtol)".into(),
            (true, false) => "converged (ftol)".into(),
            _ => "converged (xtol)".into(),
        },
        TerminationReason::Orthogonal => "converged (gtol)".into(),
        TerminationReason::ResidualsZero => "converged (zero residuals)".into(),
        other => format!("{other:?}"),
    }
}

/// The standard errors (module docs) of `f`'s parameters at the natural
/// point `x`, which need not be its minimum (a model identified from a
/// record's summary); `None` each where `f` refuses `x`.
pub fn standard_errors_at(f: &Residuals<'_>, coords: &[Coordinate], x: &[f64]) -> Vec<Option<f64>> {
    let Some(r) = f(x) else {
        return vec![None; coords.len()];
    };
    let ssr = r.iter().map(|v| v * v).sum();
    standard_errors(&Problem::at(f, coords, x, r.len()), ssr)
}

/// `sqrt(diag(sigma^2 (J^T J)^-1))` in the natural parameters (module
/// docs). A parameter the residuals do not depend on there (its Jacobian
/// column below `1e-9` of the largest), or one at its bound (a
/// [`Coordinate::Square`] below `1e-9` of the largest parameter: a standard
/// solid's `k1` run to 0; a [`Coordinate::Clamped`] at either end: a belt
/// slack taken up at once) has none, and the others are taken with it held.
fn standard_errors(problem: &Problem<'_, '_>, ssr: f64) -> Vec<Option<f64>> {
    let n = problem.coords.len();
    let j = problem.jacobian_at(&problem.p);
    let norms: Vec<f64> = j.column_iter().map(|c| c.norm()).collect();
    let largest = norms.iter().copied().fold(0.0, f64::max);
    let x = problem.natural(&problem.p);
    let scale = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let at_bound = |k: usize| problem.coords[k].at_bound(x[k], scale);
    let free: Vec<usize> = (0..n)
        .filter(|&k| norms[k] > 1e-9 * largest && !at_bound(k))
        .collect();
    let mut out = vec![None; n];
    if problem.m <= free.len() || free.is_empty() {
        return out;
    }
    let jf = j.select_columns(&free);
    let sigma2 = ssr / (problem.m - free.len()) as f64;
    let Some(inv) = (jf.transpose() * &jf).try_inverse() else {
        return out;
    };
    for (i, &k) in free.iter().enumerate() {
        let var = sigma2 * inv[(i, i)];
        out[k] = (var.is_finite() && var >= 0.0)
            .then(|| var.sqrt() * problem.coords[k].derivative(problem.p[k]).abs());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_exponential_and_its_standard_errors_match_the_closed_form() {
        // y = a exp(-b t) + noise-free: the solution is exact; with a known
        // perturbation the standard errors follow sigma^2 (J^T J)^-1.
        let t: Vec<f64> = (0..50).map(|k| f64::from(k) * 0.02).collect();
        let y: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(k, &t)| 2.0 * (-1.5 * t).exp() + if k % 2 == 0 { 1e-3 } else { -1e-3 })
            .collect();
        let f = |x: &[f64]| {
            Some(
                t.iter()
                    .zip(&y)
                    .map(|(&t, &y)| x[0] * (-x[1] * t).exp() - y)
                    .collect(),
            )
        };
        let s = solve(&f, &[Coordinate::Log, Coordinate::Log], &[vec![1.0, 1.0]]).unwrap();
        assert!(s.converged, "{s:?}");
        assert!((s.params[0] - 2.0).abs() < 2e-3, "{s:?}");
        assert!((s.params[1] - 1.5).abs() < 2e-3, "{s:?}");
        // Independent: J in the natural parameters, by hand.
        let (a, b) = (s.params[0], s.params[1]);
        let mut jtj = [[0.0; 2]; 2];
        let mut ssr = 0.0;
        for (&t, &y) in t.iter().zip(&y) {
            let g = [(-b * t).exp(), -a * t * (-b * t).exp()];
            for i in 0..2 {
                for k in 0..2 {
                    jtj[i][k] += g[i] * g[k];
                }
            }
            ssr += (a * (-b * t).exp() - y).powi(2);
        }
        let det = jtj[0][0] * jtj[1][1] - jtj[0][1] * jtj[1][0];
        let sigma2 = ssr / 48.0;
        let se = [
            (sigma2 * jtj[1][1] / det).sqrt(),
            (sigma2 * jtj[0][0] / det).sqrt(),
        ];
        for (k, want) in se.iter().enumerate() {
            let got = s.standard_errors[k].unwrap();
            assert!((got - want).abs() < 1e-3 * want, "{k}: {got} vs {want}");
        }
    }

    #[test]
    fn a_bounded_parameter_stays_in_its_domain_and_refused_points_are_avoided() {
        // Minimum of (x - 2)^2 with x in (0, 1): the solver ends near 1.
        let f = |x: &[f64]| (x[0] < 1.0).then(|| vec![x[0] - 2.0, 0.0]);
        let s = solve(&f, &[Coordinate::Logistic { hi: 1.0 }], &[vec![0.5]]).unwrap();
        assert!(s.params[0] > 0.99 && s.params[0] < 1.0, "{s:?}");
        // Clamped: the same minimum in [0, 1] ends at the bound exactly,
        // with no standard error there; inside, the one of a line.
        let c = Coordinate::Clamped {
            lo: 0.0,
            hi: 1.0,
            step: 1e-3,
        };
        let s = solve(&|x: &[f64]| Some(vec![x[0] - 2.0, 0.0]), &[c], &[vec![0.5]]).unwrap();
        assert_eq!(s.params[0], 1.0, "{s:?}");
        assert_eq!(s.standard_errors[0], None, "{s:?}");
        let line = |x: &[f64]| Some(vec![x[0] - 0.25, x[0] - 0.35]);
        let s = solve(&line, &[c], &[vec![0.9]]).unwrap();
        assert!((s.params[0] - 0.3).abs() < 1e-9, "{s:?}");
        // sigma^2 = SSR / (m - n) = 0.005; J^T J = 2: SE = sqrt(0.0025).
        assert!((s.standard_errors[0].unwrap() - 0.05).abs() < 1e-9, "{s:?}");
        assert!(s.termination.starts_with("converged"), "{s:?}");
        // Held at a bound, the others solved again: y = x0 + x1 t with x0
        // in [0, 1] and data asking x0 = -0.5: x0 = 0 and x1 the slope of
        // the line through the origin fitted by hand, sum(t y) / sum(t^2).
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [-0.5, 0.6, 1.4, 2.6];
        let f = |x: &[f64]| Some(t.iter().zip(&y).map(|(t, y)| x[0] + x[1] * t - y).collect());
        let s = solve(&f, &[c, Coordinate::Linear], &[vec![0.5, 0.0]]).unwrap();
        let slope = (0.6 + 2.8 + 7.8) / 14.0;
        assert_eq!(s.params[0], 0.0, "{s:?}");
        assert!((s.params[1] - slope).abs() < 1e-9, "{s:?} vs {slope}");
        // A model that refuses every point gives no solution.
        let none = |_: &[f64]| None;
        assert!(solve(&none, &[Coordinate::Log], &[vec![1.0]]).is_none());
    }
}
