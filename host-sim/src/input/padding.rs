//! Zero padding after the end of a record.
//!
//! NHTSA's files (EV5 curves and per-curve TSV downloads) can hold exact
//! zeros past the end of the data acquisition, sometimes followed by a short
//! block of unrelated samples: NHTSA test 2320's curve 78 has 74 zeros from
//! 0.31 s, then other values to 0.33 s. Integrated, they would stop the
//! vehicle's velocity change dead and add a spurious pulse after it.
//!
//! Rule: the record is cut at the first run of exact zeros that lasts at
//! least [`MIN_PADDING_S`] and starts after the event (after the sample of
//! largest magnitude). Real accelerometer data is never exactly zero for
//! 5 ms: noise and quantisation make it flicker. Readers report the cut as
//! a warning; `--keep-padding` keeps the record whole.

use crate::pulse::RecordedPulse;

/// Shortest run of exact zeros taken as padding, s.
pub const MIN_PADDING_S: f64 = 5.0e-3;

/// Index of the first sample of trailing zero padding (see the module
/// docs), or `None` when there is none.
pub fn padding_start(samples: &[f64], period_s: f64) -> Option<usize> {
    let peak = samples
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?
        .0;
    let need = (MIN_PADDING_S / period_s * (1.0 - 1e-9)).ceil().max(1.0) as usize;
    let mut run = 0;
    for (i, &x) in samples.iter().enumerate().skip(peak + 1) {
        if x == 0.0 {
            run += 1;
            if run >= need {
                return Some(i + 1 - run);
            }
        } else {
            run = 0;
        }
    }
    None
}

/// Cuts trailing zero padding from `pulse` (unless `keep`), and says so in
/// its warnings either way.
pub fn cut_padding(pulse: &mut RecordedPulse, keep: bool) {
    let Some(at) = padding_start(&pulse.samples_mps2, pulse.sample_period_s) else {
        return;
    };
    let t = pulse.time_of(at);
    let n = pulse.len() - at;
    let other = pulse.samples_mps2[at..]
        .iter()
        .filter(|&&x| x != 0.0)
        .count();
    if keep {
        pulse.warnings.push(format!(
            "zero padding from {t:.5} s ({n} samples to the end, {other} of them not zero) kept (--keep-padding)"
        ));
    } else {
        pulse.samples_mps2.truncate(at);
        pulse.padding_cut = Some(crate::pulse::PaddingCut {
            at_s: t,
            samples: n,
            not_zero: other,
        });
        pulse.warnings.push(format!(
            "zero padding from {t:.5} s cut: {n} samples to the end ({other} of them not zero) dropped; --keep-padding keeps them"
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_first_long_run_after_the_peak() {
        // 1 kHz: 5 ms is 5 samples.
        let mut x = vec![0.0; 10]; // pre-trigger zeros are not padding
        x.extend([-1.0, -5.0, -20.0, -5.0, -1.0]);
        x.extend([0.0; 4]); // too short
        x.push(0.3);
        x.extend([0.0; 5]); // this one
        x.extend([7.0, 7.0]);
        assert_eq!(padding_start(&x, 1e-3), Some(20));
        assert_eq!(padding_start(&x[..24], 1e-3), None);
        assert_eq!(padding_start(&[], 1e-3), None);
    }

    #[test]
    fn cuts_or_keeps_with_a_warning() {
        let mut x = vec![-10.0, -20.0, -10.0, -1.0];
        x.extend([0.0; 6]);
        x.push(3.0);
        let mut p = RecordedPulse::new(
            "a",
            "c",
            1e-3,
            0.0,
            x.clone(),
            crate::pulse::RecordedUnit::G,
        );
        let mut q = p.clone();
        cut_padding(&mut p, false);
        assert_eq!(p.samples_mps2, x[..4].to_vec());
        assert!(
            p.warnings[0].contains("0.00400 s cut: 7 samples"),
            "{:?}",
            p.warnings
        );
        assert!(p.warnings[0].contains("1 of them not zero"));
        cut_padding(&mut q, true);
        assert_eq!(q.samples_mps2, x);
        assert!(q.warnings[0].contains("kept"));
    }
}
