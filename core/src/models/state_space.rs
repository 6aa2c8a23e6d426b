//! Exact solution of a three-state linear contact phase, shared by the
//! Maxwell, standard-solid and vehicle-to-vehicle models.
//!
//! A body of (effective) mass `m` meets a massless linear structure at
//! speed `v0`. The structure's crush `x` (m, positive inward), its rate `x'`
//! and one internal coordinate `w` (a damper's or an interface's
//! displacement, m) obey, while the contact force `F` is positive,
//!
//! ```text
//! d/dt [x, x', w] = A [x, x', w],      [x, x', w](0) = [0, v0, 0]
//! d(t) = F/m = -x''(t) = -A[1] . [x, x', w]        deceleration, m/s^2
//! ```
//!
//! The solution is `exp(A t)` applied to the initial state. To give the
//! velocity change and the sled displacement from their own states (no
//! cancellation in `v0 t - x` at small `t`), the system is augmented with
//! `dv' = d` and `s' = dv` to five states `z = [x, x', w, dv, s]`,
//! `z(t) = exp(M t) z(0)`, and `exp(M t)` is computed by scaling and
//! squaring: `M t` is halved `j` times until its infinity norm is at most
//! 1/2, the Taylor series to degree [`TAYLOR_DEGREE`] (truncation below
//! `0.5^17 / 17! = 2e-20` relative) is summed by Horner's rule, and the
//! result squared `j` times. This is exact up to rounding: no time stepping.
//!
//! Contact ends at the first `t > 0` where the force returns to zero. The
//! constructor finds it by scanning `d` on a grid of the caller's step (the
//! state propagated by the one-step matrix `exp(M h)`; the step doubles
//! after every 1024 steps without a crossing, so that the grid stays a fixed
//! fraction of the elapsed time and a slow, heavily damped return is still
//! reached, up to [`MAX_TIME_S`]) and refining the
//! first sign change with [`bracketed_root`]; on the same scan it finds the
//! peak deceleration (the largest `d` at a root of `d'` or at `t = 0`) and
//! the time of dynamic crush `tm` (the root of `x'`). Every loop is bounded;
//! nothing allocates or panics.
//!
//! Written by hand rather than with `nalgebra`: the matrices are 5x5 and
//! fixed, the only operation is the exponential, and iterator-only array
//! arithmetic keeps every indexing panic path out of the link-time proof.

use super::{MAX_TIME_S, ModelError, Span, check_time, extend, span};
use crate::solve::bracketed_root;

/// Degree of the Taylor polynomial of the scaled exponential.
pub(crate) const TAYLOR_DEGREE: u32 = 16;

/// Grid steps between doublings of the scan step.
const DOUBLING_BLOCK: u32 = 1024;

/// Augmented state size: `[x, x', w, dv, s]`.
const N: usize = 5;
type Mat = [[f64; N]; N];

fn identity() -> Mat {
    let mut m = [[0.0; N]; N];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = if i == j { 1.0 } else { 0.0 };
        }
    }
    m
}

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut c = [[0.0; N]; N];
    for (ci, ai) in c.iter_mut().zip(a) {
        for (aik, bk) in ai.iter().zip(b) {
            for (cij, bkj) in ci.iter_mut().zip(bk) {
                *cij += aik * bkj;
            }
        }
    }
    c
}

fn mul_vec(a: &Mat, v: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for (o, row) in out.iter_mut().zip(a) {
        *o = row.iter().zip(v).map(|(x, y)| x * y).sum();
    }
    out
}

/// `exp(m t)` by scaling and squaring (module docs). A non-finite `m t`
/// gives a NaN matrix.
fn expm(m: &Mat, t: f64) -> Mat {
    let mut b = *m;
    for row in &mut b {
        for x in row.iter_mut() {
            *x *= t;
        }
    }
    let norm = b
        .iter()
        .map(|row| row.iter().map(|x| libm::fabs(*x)).sum::<f64>())
        .fold(0.0, libm::fmax);
    if !norm.is_finite() || b.iter().flatten().any(|x| x.is_nan()) {
        return [[f64::NAN; N]; N];
    }
    let mut squarings: i32 = 0;
    let mut n = norm;
    while n > 0.5 && squarings < 1100 {
        n *= 0.5;
        squarings += 1;
    }
    let scale = libm::ldexp(1.0, -squarings);
    for row in &mut b {
        for x in row.iter_mut() {
            *x *= scale;
        }
    }
    // Horner: E = I + B/1 (I + B/2 (... (I + B/K))).
    let id = identity();
    let mut e = id;
    let mut k = TAYLOR_DEGREE;
    while k >= 1 {
        let mut be = mul(&b, &e);
        let inv = 1.0 / f64::from(k);
        for (row, irow) in be.iter_mut().zip(&id) {
            for (x, i) in row.iter_mut().zip(irow) {
                *x = *x * inv + i;
            }
        }
        e = be;
        k -= 1;
    }
    for _ in 0..squarings {
        e = mul(&e, &e);
    }
    e
}

/// How the constructor looks for the end of contact.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scan {
    /// Grid step, s (small against the fastest oscillation of the system).
    pub step: f64,
    /// Most grid steps before giving up with [`ModelError::NoSeparation`].
    pub max_steps: u32,
}

/// One contact phase of a three-state linear system, solved exactly (module
/// docs). Kinematics follow the conventions of [`super::PulseModel`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Contact3 {
    a: [[f64; 3]; 3],
    v0: f64,
    t_sep: f64,
    tm: Option<f64>,
    peak: f64,
    t_peak: f64,
    end: [f64; N],
}

/// The augmented matrix `M` of `A`.
fn augment(a: &[[f64; 3]; 3]) -> Mat {
    let mut m = [[0.0; N]; N];
    for (mrow, arow) in m.iter_mut().zip(a) {
        for (x, y) in mrow.iter_mut().zip(arow) {
            *x = *y;
        }
    }
    // dv' = d = -A[1] . [x, x', w]
    let [_, a1, _] = a;
    for (x, y) in m[3].iter_mut().zip(a1) {
        *x = -*y;
    }
    // s' = dv
    m[4][3] = 1.0;
    m
}

impl Contact3 {
    /// Solves the contact phase of `A` at impact speed `v0`, finding its
    /// end on the grid of `scan`.
    pub(crate) fn new(a: [[f64; 3]; 3], v0: f64, scan: Scan) -> Result<Self, ModelError> {
        let mut sys = Self {
            a,
            v0,
            t_sep: 0.0,
            tm: None,
            peak: 0.0,
            t_peak: 0.0,
            end: [0.0; N],
        };
        if !(scan.step.is_finite() && scan.step > 0.0) {
            return Err(ModelError::Duration);
        }
        let z0 = [0.0, v0, 0.0, 0.0, 0.0];
        let m = augment(&sys.a);
        let mut step = scan.step;
        let mut one_step = expm(&m, step);
        let mut z = z0;
        let mut t_prev = 0.0;
        let mut t_prev2 = 0.0;
        let d0 = sys.decel_of(&z0);
        let mut dd_prev = sys.jerk_of(&z0);
        if !(d0.is_finite() && dd_prev.is_finite()) {
            return Err(ModelError::NoSeparation);
        }
        sys.peak = d0;
        let mut sep = None;
        let mut k: u32 = 1;
        while k <= scan.max_steps && t_prev <= MAX_TIME_S {
            if k.is_multiple_of(DOUBLING_BLOCK) {
                // Nothing yet: look further, with a step that stays a fixed
                // fraction of the time elapsed (exp(2hM) = exp(hM)^2).
                one_step = mul(&one_step, &one_step);
                step *= 2.0;
            }
            z = mul_vec(&one_step, &z);
            let t = t_prev + step;
            let d = sys.decel_of(&z);
            let dd = sys.jerk_of(&z);
            if !(d.is_finite() && dd.is_finite()) {
                return Err(ModelError::NoSeparation);
            }
            if dd_prev > 0.0 && dd <= 0.0 {
                // A local maximum of d in (t_prev, t].
                if let Ok(r) = bracketed_root(|u| sys.jerk(u), t_prev, t, 4.0 * f64::EPSILON * t) {
                    let dp = sys.decel_raw(r.x);
                    if dp > sys.peak {
                        sys.peak = dp;
                        sys.t_peak = r.x;
                    }
                }
            }
            if d <= 0.0 {
                // The propagated state and the direct exponential differ by
                // rounding: where they disagree on the sign next to a root,
                // widen the bracket by a step to either side.
                let tol = 4.0 * f64::EPSILON * t;
                sep = [(t_prev, t), (t_prev2, t), (t_prev, t + step)]
                    .into_iter()
                    .find_map(|(lo, hi)| {
                        bracketed_root(|u| sys.decel_raw(u), lo, hi, tol)
                            .ok()
                            .filter(|r| r.x > 0.0)
                    })
                    .map(|r| r.x);
                break;
            }
            if d > sys.peak {
                sys.peak = d;
                sys.t_peak = t;
            }
            t_prev2 = t_prev;
            t_prev = t;
            dd_prev = dd;
            k += 1;
        }
        let t_sep = check_time(sep.ok_or(ModelError::NoSeparation)?)?;
        sys.t_sep = t_sep;
        sys.end = sys.state_raw(t_sep);
        // x' falls monotonically while d >= 0: one root on [0, t_sep] if the
        // body comes to rest before separating.
        let [_, v_end, _, _, _] = sys.end;
        sys.tm = if v_end <= 0.0 {
            bracketed_root(
                |u| {
                    let [_, v, _, _, _] = sys.state_raw(u);
                    v
                },
                0.0,
                t_sep,
                4.0 * f64::EPSILON * t_sep,
            )
            .ok()
            .map(|r| r.x)
        } else {
            None
        };
        if sys.end.iter().any(|x| !x.is_finite()) {
            return Err(ModelError::NoSeparation);
        }
        Ok(sys)
    }

    fn decel_of(&self, z: &[f64; N]) -> f64 {
        let [_, row, _] = &self.a;
        -row.iter().zip(z).map(|(a, b)| a * b).sum::<f64>()
    }

    fn jerk_of(&self, z: &[f64; N]) -> f64 {
        let dz = mul_vec(&augment(&self.a), z);
        self.decel_of(&dz)
    }

    /// The state `[x, x', w, dv, s]` at `t` of the contact-phase solution
    /// (no end of contact applied).
    pub(crate) fn state_raw(&self, t: f64) -> [f64; N] {
        let e = expm(&augment(&self.a), t);
        let mut z = [0.0; N];
        for (zi, row) in z.iter_mut().zip(&e) {
            let [_, col1, _, _, _] = row;
            *zi = col1 * self.v0;
        }
        z
    }

    /// The state derivative at `t` of the contact-phase solution.
    pub(crate) fn rate_raw(&self, t: f64) -> [f64; N] {
        mul_vec(&augment(&self.a), &self.state_raw(t))
    }

    fn decel_raw(&self, t: f64) -> f64 {
        self.decel_of(&self.state_raw(t))
    }

    fn jerk(&self, t: f64) -> f64 {
        self.jerk_of(&self.state_raw(t))
    }

    /// End of contact, s.
    pub(crate) fn separation(&self) -> f64 {
        self.t_sep
    }

    /// Impact speed, m/s.
    pub(crate) fn v0(&self) -> f64 {
        self.v0
    }

    /// Time of dynamic crush (`x' = 0`), s, if the body comes to rest.
    pub(crate) fn tm(&self) -> Option<f64> {
        self.tm
    }

    /// Peak deceleration, m/s^2, and its time, s.
    pub(crate) fn peak(&self) -> (f64, f64) {
        (self.peak, self.t_peak)
    }

    /// State at the end of contact.
    pub(crate) fn end_state(&self) -> [f64; N] {
        self.end
    }

    /// Deceleration at `t` (0 outside the contact).
    pub(crate) fn decel(&self, t: f64) -> f64 {
        match span(t, self.t_sep) {
            Span::Nan => f64::NAN,
            Span::Before | Span::After(_) => 0.0,
            Span::During(t) => libm::fmax(self.decel_raw(t), 0.0),
        }
    }

    /// Velocity change at `t`.
    pub(crate) fn delta_v(&self, t: f64) -> f64 {
        let [_, _, _, dv_end, _] = self.end;
        match span(t, self.t_sep) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => {
                let [_, _, _, dv, _] = self.state_raw(t);
                dv
            }
            Span::After(_) => dv_end,
        }
    }

    /// Crush (body displacement against the structure) at `t`.
    pub(crate) fn displacement(&self, t: f64) -> f64 {
        let [x_end, v_end, _, _, _] = self.end;
        match span(t, self.t_sep) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => {
                let [x, _, _, _, _] = self.state_raw(t);
                x
            }
            Span::After(dt) => extend(x_end, v_end, dt),
        }
    }

    /// Sled displacement at `t`.
    pub(crate) fn sled(&self, t: f64) -> f64 {
        let [_, _, _, dv_end, s_end] = self.end;
        match span(t, self.t_sep) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => {
                let [_, _, _, _, s] = self.state_raw(t);
                s
            }
            Span::After(dt) => extend(s_end, dv_end, dt),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expm_of_a_rotation_and_a_decay() {
        // x'' = -w^2 x as [x, x']: exp gives cos/sin.
        let w = 3.0;
        let mut m = [[0.0; N]; N];
        m[0][1] = 1.0;
        m[1][0] = -w * w;
        m[2][2] = -2.0;
        for t in [0.0, 1e-4, 0.3, 2.0, 10.0] {
            let e = expm(&m, t);
            assert!((e[0][0] - (w * t).cos()).abs() < 1e-13, "{t}");
            assert!((e[0][1] - (w * t).sin() / w).abs() < 1e-13, "{t}");
            assert!((e[2][2] - (-2.0 * t).exp()).abs() < 1e-14 * 1.0, "{t}");
        }
        assert!(expm(&m, f64::NAN)[0][0].is_nan());
        assert!(expm(&m, f64::INFINITY)[0][0].is_nan());
    }
}
