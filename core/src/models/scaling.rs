//! Test weight and test speed scaling.
//!
//! **Models.** The same structure (`k`, `c`) carrying the mass `r m`
//! (`with_mass_ratio`) has `wn' = wn / sqrt(r)` and, for a Kelvin element,
//! `z' = z / sqrt(r)` (a Maxwell element: `z' = z sqrt(r)`). For the
//! spring-mass model at the same `v0` that gives `C' = C sqrt(r)`,
//! `tm' = tm sqrt(r)` and a peak deceleration `/ sqrt(r)`. Another impact
//! speed (`with_impact_speed`) scales a linear model's pulse by `v'/v0` and
//! leaves its times unchanged. These are exact for the models.
//!
//! **Recorded pulses** ([`scale_pulse`]). *An approximation*, valid only to
//! the extent that the structure that made the record is linear and
//! undamped (or its damping scales with it): the record is stretched in time
//! by `sqrt(r)` and scaled in amplitude by `(v'/v) / sqrt(r)`,
//!
//! ```text
//! a'(t) = (v'/v) a(t / sqrt(r)) / sqrt(r)
//! ```
//!
//! which keeps `dv' = (v'/v) dv` and scales the crush by `(v'/v) sqrt(r)`.
//! A real structure is not linear (crush rate effects, bottoming out, other
//! load paths at another speed); use it for what-if studies, not in place of
//! a test.

use super::{ModelError, check_ratio};

/// Number of samples [`scale_pulse`] writes for `n` input samples and the
/// mass ratio `r`: `floor((n - 1) sqrt(r)) + 1` (0 for no input); `None`
/// for a ratio outside the accepted range.
pub fn scaled_pulse_len(n: usize, mass_ratio: f64) -> Option<usize> {
    let r = check_ratio(mass_ratio).ok()?;
    if n == 0 {
        return Some(0);
    }
    let last = libm::floor((n - 1) as f64 * libm::sqrt(r));
    if last.is_finite() && last < (usize::MAX / 2) as f64 {
        Some(last as usize + 1)
    } else {
        None
    }
}

/// Scales a recorded pulse (any unit, any sign convention, one sample per
/// period `T`) to the mass ratio `r = m'/m` and the speed ratio `v'/v`,
/// into `out` on the same sample grid (linear-structure approximation, see
/// the module docs): `out[k] = (v'/v) a(k T / sqrt(r)) / sqrt(r)`, with `a`
/// interpolated linearly between samples. Returns the number of samples
/// written ([`scaled_pulse_len`]); `out` beyond it is left untouched.
///
/// Errors: [`ModelError::Ratio`] for a ratio not finite or outside
/// `1e-6..=1e6`, [`ModelError::Buffer`] when `out` is shorter than
/// [`scaled_pulse_len`]. Non-finite samples propagate to the samples
/// interpolated from them.
pub fn scale_pulse(
    samples: &[f64],
    mass_ratio: f64,
    speed_ratio: f64,
    out: &mut [f64],
) -> Result<usize, ModelError> {
    let r = check_ratio(mass_ratio)?;
    let q = check_ratio(speed_ratio)?;
    let n = scaled_pulse_len(samples.len(), r).ok_or(ModelError::Ratio)?;
    let Some(dst) = out.get_mut(..n) else {
        return Err(ModelError::Buffer);
    };
    let sr = libm::sqrt(r);
    let gain = q / sr;
    let last = samples.len().saturating_sub(1);
    for (k, o) in dst.iter_mut().enumerate() {
        let pos = k as f64 / sr;
        let i = libm::floor(pos);
        let frac = pos - i;
        let i = (i as usize).min(last);
        let a0 = samples.get(i).copied().unwrap_or(0.0);
        let a1 = samples.get(i + 1).copied().unwrap_or(a0);
        let a = if frac > 0.0 {
            a0 + frac * (a1 - a0)
        } else {
            a0
        };
        *o = gain * a;
    }
    Ok(n)
}
