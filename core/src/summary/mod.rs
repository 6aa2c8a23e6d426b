//! Summary measures of a sampled deceleration pulse.
//!
//! [`summarize`] takes a slice of deceleration samples (m/s^2, positive
//! slowing the vehicle: `d = -a_x` of SAE J211-1), uniformly spaced by
//! `period_s`, with time zero at index 0, and returns a [`PulseSummary`]
//! in one pass, without allocating. Samples may be `f64` or `f32`.
//! [`summarize_signed`] also reads SAE J211 accelerations as recorded, and
//! takes `v0` as known, unknown or the pulse's largest velocity change.
//!
//! Between samples the deceleration is linear in time (first-order hold)
//! and each quantity is integrated exactly over the segment, by the same
//! rule as [`crate::kinematics`] (in `f64` here): over a segment of length
//! `h` from `d_a` to `d_b`, at `tau` into it,
//!
//! ```text
//! dv(tau) = dv_a + d_a tau + (d_b - d_a) tau^2 / (2h)
//! s(tau)  = s_a + dv_a tau + d_a tau^2 / 2 + (d_b - d_a) tau^3 / (6h)
//! x(t)    = v0 t - s(t)
//! ```
//!
//! so a piecewise-linear pulse sampled at its corners is integrated exactly;
//! a smooth one with an error in `dv` of at most `t h^2 max|d''| / 12`.
//! At the samples `s` is held as `h q + r` (`q` sums dv, `r` the hold's
//! cubic terms), which differs from the direct update by rounding only.
//! The vehicle displacement `x` has its maxima where dv rises through `v0`
//! and is evaluated only there and at the end. Times inside a segment
//! (`tm`, the OLC times) are solved on these polynomials with
//! [`crate::solve::bracketed_root`] (tolerance a few ulp of `h`, at most 51
//! evaluations each). Crossings are found where a quantity changes side
//! between two samples (a double crossing inside one segment is not seen),
//! and one the running sums see at a sample is kept even when the
//! polynomial falls an ulp short there.
//!
//! **Speed.** Blocks of 32 samples are integrated and then
//! screened branch-free; only a block that may hold an event (an interior
//! dv peak above the maximum, `v0` reached, an OLC phase ending) is scanned
//! sample by sample. About 6 ns a sample on a noisy record
//! (`cargo bench -p rttf-sim --bench evaluate_stages`).
//!
//! **Occupant load criterion (OLC)**, docs/method.md section 6: a virtual
//! occupant flies freely (its travel relative to the vehicle is the sled
//! displacement `s`) until `s(t1) = 65 mm`; it then decelerates at a
//! constant rate `a` from `v0` so that its velocity equals the vehicle's,
//! `v0 - a (t2 - t1) = v0 - dv(t2)`, exactly when its relative travel since
//! `t1` is 235 mm. With `a = dv(t2) / (t2 - t1)` the relative travel over
//! `[t1, t2]` is `s(t2) - s(t1) - a (t2 - t1)^2 / 2`, so `t2` is the first
//! root after `t1` of
//!
//! ```text
//! g(t2) = s(t2) - dv(t2) (t2 - t1) / 2 - 0.300 m      (g(t1) = -0.235 m)
//! ```
//!
//! found by scanning the samples for the first sign change of `g` and a
//! bracketed solve inside that segment. `OLC = (v0 - v(t2)) / (t2 - t1) =
//! dv(t2) / (t2 - t1)`, in m/s^2 ([`Olc::olc_g`] in g); it does not need `v0`.
//! For a constant deceleration `A` up to `t2` it is `A 300/235 = (60/47) A`.

mod hold;
mod olc;
mod scan;
mod segment;

pub use hold::{HoldState, HoldStates, delta_v_at, hold_states, time_to_travel};

use scan::summarize_with;

use crate::config::SignConvention;
use crate::units::G0;

/// OLC free-flight travel before the virtual restraint acts, m.
pub const OLC_FREE_TRAVEL_M: f64 = 0.065;
/// OLC restrained travel, m.
pub const OLC_RESTRAINED_TRAVEL_M: f64 = 0.235;
/// Shortest accepted sample period, s.
pub const MIN_PERIOD_S: f64 = 1.0e-9;
/// Longest accepted sample period, s.
pub const MAX_PERIOD_S: f64 = 1.0;
/// Largest accepted impact speed, m/s.
pub const MAX_IMPACT_SPEED_MPS: f64 = 1.0e3;

/// Why a pulse could not be summarised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SummaryError {
    /// No samples.
    Empty,
    /// Sample period not finite or outside
    /// [`MIN_PERIOD_S`]..=[`MAX_PERIOD_S`].
    SamplePeriod,
    /// Impact speed not finite, not positive, or above
    /// [`MAX_IMPACT_SPEED_MPS`].
    ImpactSpeed,
    /// The sample at this index is NaN or infinite.
    NonFiniteSample(usize),
}

impl core::fmt::Display for SummaryError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SummaryError::Empty => f.write_str("no samples"),
            SummaryError::SamplePeriod => f.write_str("sample period must be finite, 1 ns to 1 s"),
            SummaryError::ImpactSpeed => {
                f.write_str("impact speed must be finite, positive and at most 1000 m/s")
            }
            SummaryError::NonFiniteSample(i) => write!(f, "sample {i} is not finite"),
        }
    }
}

impl core::error::Error for SummaryError {}

/// The occupant load criterion and its times (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Olc {
    /// OLC, m/s^2.
    pub olc_mps2: f64,
    /// End of free flight (65 mm relative travel), s.
    pub t1_s: f64,
    /// End of the restrained phase (300 mm in all), s.
    pub t2_s: f64,
    /// Vehicle velocity change at `t2`, m/s (`v(t2) = v0 - dv(t2)`).
    pub delta_v_t2_mps: f64,
}

impl Olc {
    /// OLC in g (9.80665 m/s^2).
    pub fn olc_g(&self) -> f64 {
        self.olc_mps2 / G0
    }
}

/// Summary of a sampled pulse; times in s from index 0, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PulseSummary {
    /// Number of samples.
    pub samples: usize,
    /// Sample period, s.
    pub period_s: f64,
    /// Time of the last sample, s.
    pub duration_s: f64,
    /// Largest deceleration sample, m/s^2.
    pub peak_decel_mps2: f64,
    /// Time of the first largest sample, s.
    pub t_peak_decel_s: f64,
    /// Largest velocity change (on the first-order hold, so possibly between
    /// samples), m/s; 0 at time zero if it never rises.
    pub max_delta_v_mps: f64,
    /// Time of the largest velocity change, s.
    pub t_max_delta_v_s: f64,
    /// Velocity change at the last sample, m/s.
    pub final_delta_v_mps: f64,
    /// Sled displacement (unbelted occupant travel) at the last sample, m.
    pub final_travel_m: f64,
    /// The impact speed given, m/s.
    pub impact_speed_mps: Option<f64>,
    /// `tm`: first time the velocity change reaches `v0` (interpolated on
    /// the hold); `None` without `v0` or if the vehicle never comes to rest
    /// in the record.
    pub t_dynamic_crush_s: Option<f64>,
    /// Dynamic crush `c = x(tm)`, m.
    pub dynamic_crush_m: Option<f64>,
    /// Centroid time `tc = c / v0`, s.
    pub t_centroid_s: Option<f64>,
    /// `tc / tm`.
    pub centroid_ratio: Option<f64>,
    /// Largest vehicle displacement in the record, m (with `v0`; defined
    /// even where the vehicle does not quite come to rest).
    pub max_vehicle_displacement_m: Option<f64>,
    /// Time of the largest vehicle displacement, s.
    pub t_max_vehicle_displacement_s: Option<f64>,
    /// Occupant load criterion; `None` if the record ends before `t2`.
    pub olc: Option<Olc>,
}

/// Summarises a deceleration pulse (module docs): `samples` in m/s^2
/// (positive slowing), `period_s` in s, optional impact speed in m/s.
pub fn summarize<S: Copy + Into<f64>>(
    samples: &[S],
    period_s: f64,
    impact_speed_mps: Option<f64>,
) -> Result<PulseSummary, SummaryError> {
    let impact = impact_speed_mps.map_or(ImpactSpeed::Unknown, ImpactSpeed::Known);
    summarize_signed(
        samples,
        SignConvention::DecelerationPositive,
        period_s,
        impact,
    )
}

/// Where a summary's impact speed `v0` comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImpactSpeed {
    /// None: no `tm`, `c`, `tc` or vehicle displacement.
    Unknown,
    /// Given, m/s (finite, positive, at most [`MAX_IMPACT_SPEED_MPS`]).
    Known(f64),
    /// The pulse's largest velocity change, found in the summary's own pass:
    /// `v0 = max dv`, which overestimates `v0` when the vehicle rebounds
    /// (the module docs), so `tm` is the time of that maximum.
    LargestDeltaV,
}

/// [`summarize`] for samples in either sign convention: with
/// [`SignConvention::SaeJ211`] the samples are accelerations (a frontal
/// deceleration negative, as recorded) and are negated as they are read, so
/// a caller need not copy or flip the record. The summary is in deceleration
/// terms either way (`peak_decel_mps2` positive for a crash).
pub fn summarize_signed<S: Copy + Into<f64>>(
    samples: &[S],
    sign: SignConvention,
    period_s: f64,
    impact: ImpactSpeed,
) -> Result<PulseSummary, SummaryError> {
    if let ImpactSpeed::Known(v0) = impact
        && !(v0.is_finite() && v0 > 0.0 && v0 <= MAX_IMPACT_SPEED_MPS)
    {
        return Err(SummaryError::ImpactSpeed);
    }
    match sign {
        SignConvention::DecelerationPositive => {
            summarize_with::<S, false>(samples, period_s, impact)
        }
        SignConvention::SaeJ211 => summarize_with::<S, true>(samples, period_s, impact),
    }
}

/// The occupant load criterion alone (module docs): `samples` in m/s^2
/// (positive slowing), `period_s` in s; `Ok(None)` if the record ends first.
pub fn olc<S: Copy + Into<f64>>(samples: &[S], period_s: f64) -> Result<Option<Olc>, SummaryError> {
    summarize(samples, period_s, None).map(|s| s.olc)
}
