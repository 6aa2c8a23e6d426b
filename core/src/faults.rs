//! Fault counters: every counter saturates at `u32::MAX`, never wraps.
//!
//! A counter at `u32::MAX` has stopped counting: it reads "`u32::MAX` or
//! more". [`FaultCounters::saturated`] says so explicitly (it is derived
//! from the counters, so counting costs nothing more), and the soak
//! (`cargo xtask soak`) drives `missing_samples` there and checks it.

/// A fault of one raw sample, as the evaluator's step classifies it
/// ([`Evaluator::sample_fault`](crate::Evaluator::sample_fault), the one
/// definition `step` and `step_block` apply).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleFault {
    /// NaN or infinite: replaced by the last deceleration, counted in
    /// [`FaultCounters::nan`] or [`FaultCounters::infinite`].
    NonFinite,
    /// Finite, with a magnitude at or beyond the full scale the evaluator
    /// applies: clipped to it, counted in [`FaultCounters::saturated`].
    Saturated,
}

/// Input faults seen by the evaluator since construction or reset.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FaultCounters {
    /// NaN samples (replaced by the last deceleration).
    pub nan: u32,
    /// Infinite samples (replaced by the last deceleration).
    pub infinite: u32,
    /// Samples at or beyond the sensor full scale (clipped to it).
    pub saturated: u32,
    /// Gaps reported by the caller.
    pub gaps: u32,
    /// Samples missing in those gaps.
    pub missing_samples: u32,
}

impl FaultCounters {
    pub(crate) fn record_non_finite(&mut self, sample: f32) {
        if sample.is_nan() {
            self.nan = self.nan.saturating_add(1);
        } else {
            self.infinite = self.infinite.saturating_add(1);
        }
    }

    /// Whether a counter has saturated at `u32::MAX` (stopped counting: it
    /// means "`u32::MAX` or more" from then on). [`FaultCounters::sample_faults`]
    /// may saturate before any single counter does.
    pub fn saturated(&self) -> bool {
        self.saturated_mask() != 0
    }

    /// Which counters have saturated at `u32::MAX`: bit 0 `nan`, 1
    /// `infinite`, 2 `saturated`, 3 `gaps`, 4 `missing_samples`.
    pub fn saturated_mask(&self) -> u8 {
        [
            self.nan,
            self.infinite,
            self.saturated,
            self.gaps,
            self.missing_samples,
        ]
        .iter()
        .enumerate()
        .fold(0, |m, (i, &c)| m | (u8::from(c == u32::MAX) << i))
    }

    /// Total of the sample faults (non-finite, saturated, missing).
    pub fn sample_faults(&self) -> u32 {
        self.nan
            .saturating_add(self.infinite)
            .saturating_add(self.saturated)
            .saturating_add(self.missing_samples)
    }
}

#[cfg(test)]
mod tests {
    use crate::{Config, Evaluator};

    #[test]
    fn a_saturated_counter_says_so() {
        let mut ev = Evaluator::<1>::new(&Config::<1>::from_rate_hz(10_000.0)).unwrap();
        assert!(!ev.faults().saturated());
        ev.report_gap(u32::MAX - 1);
        assert!(!ev.faults().saturated());
        ev.report_gap(1);
        assert_eq!(ev.faults().missing_samples, u32::MAX);
        assert_eq!(ev.faults().saturated_mask(), 1 << 4);
        ev.report_gap(5);
        assert_eq!(ev.faults().missing_samples, u32::MAX, "saturates, no wrap");
        assert!(ev.faults().saturated());
        assert_eq!(ev.faults().gaps, 3);
        assert!(!ev.events_saturated());
        ev.reset();
        assert!(!ev.faults().saturated());
    }
}
