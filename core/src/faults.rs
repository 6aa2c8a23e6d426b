//! Fault counters: every counter saturates at `u32::MAX`, never wraps.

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

    /// Total of the sample faults (non-finite, saturated, missing).
    pub fn sample_faults(&self) -> u32 {
        self.nan
            .saturating_add(self.infinite)
            .saturating_add(self.saturated)
            .saturating_add(self.missing_samples)
    }
}
