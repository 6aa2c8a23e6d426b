//! The occupant load criterion inside the summary's pass: the virtual
//! occupant's phases and the segment that ends one (module docs of
//! [`super`] for the definition).

use super::segment::{Segment, crossing_in};
use super::{OLC_FREE_TRAVEL_M, OLC_RESTRAINED_TRAVEL_M, Olc, PulseSummary};

/// Where the OLC's virtual occupant is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum OlcPhase {
    /// Before `t1`.
    FreeFlight,
    /// After `t1` (s), before `t2`.
    Restrained(f64),
    /// The OLC is known.
    Done,
}

/// OLC over one segment that may end a phase: finds `t1`, then the first
/// sign change of `g` after it; writes the OLC once `t2` is in this segment.
#[inline(never)]
pub(super) fn scan_olc(
    phase: OlcPhase,
    seg: &Segment,
    t_a: f64,
    out: &mut PulseSummary,
) -> OlcPhase {
    let h = seg.h;
    let mut lo = 0.0;
    let t1 = match phase {
        OlcPhase::Done => return phase,
        OlcPhase::Restrained(t1) => t1,
        // Called only when s reaches the free travel in this segment.
        OlcPhase::FreeFlight => {
            lo = crossing_in(|tau| seg.s(tau) - OLC_FREE_TRAVEL_M, 0.0, h);
            t_a + lo
        }
    };
    let total = OLC_FREE_TRAVEL_M + OLC_RESTRAINED_TRAVEL_M;
    let g = |tau: f64| seg.s(tau) - 0.5 * seg.dv(tau) * (t_a + tau - t1) - total;
    // The per-sample test has a margin: here the polynomial decides, except
    // that g already at or above 0 where the segment starts (by an ulp of
    // rounding at the last sample) ends the phase there.
    if g(lo) < 0.0 && g(h) < 0.0 {
        return OlcPhase::Restrained(t1);
    }
    let tau = crossing_in(g, lo, h);
    let t2 = t_a + tau;
    let dv2 = seg.dv(tau);
    if t2 > t1 {
        out.olc = Some(Olc {
            olc_mps2: dv2 / (t2 - t1),
            t1_s: t1,
            t2_s: t2,
            delta_v_t2_mps: dv2,
        });
        OlcPhase::Done
    } else {
        OlcPhase::Restrained(t1)
    }
}

/// Whether the OLC test of `scan` passes for the restrained phase from `t1`.
#[inline(always)]
pub(super) fn may_end_restraint(s_b: f64, dv_b: f64, t_b: f64, t1: f64) -> bool {
    let total = OLC_FREE_TRAVEL_M + OLC_RESTRAINED_TRAVEL_M;
    // The same test as `scan_olc`'s, with margin for its rounding.
    s_b - 0.5 * dv_b * (t_b - t1) - total >= -1e-9 * total
}
