//! The phaseless SAE J211-1 CFC filter for recorded data.
//!
//! The 2-pole stage of [`rttf_core::cfc`] is run forward over the record and
//! then backward over the forward output: 4 poles, amplitude response
//! `1 / (1 + (tan(pi f T) / wa)^4)`, no phase shift (a symmetric pulse keeps
//! its peak time).
//!
//! **End padding.** Each end of the record is extended before filtering by
//! an *odd (point) reflection* about the end sample,
//! `x[-k] = 2 x[0] - x[k]` and `x[n-1+k] = 2 x[n-1] - x[n-1-k]`, over
//! [`pad_len`] samples: at least 10 ms (after SAE J211-1; the CFC filter
//! of the method is `docs/method.md`, section 6), and at least one period of
//! the class frequency (`1/CFC`, about nine time constants of the stage) for
//! low classes. J211-1 asks that the filter's start-up transients fall
//! outside the data; reflecting (mirroring) the data at the ends and
//! extending it with the end values are the two usual ways. The odd
//! reflection chosen here is also `scipy.signal.filtfilt`'s default
//! (`padtype="odd"`): it continues both the value and the slope of the
//! record across each end, so a straight line comes out unchanged and the
//! end samples are not pulled toward an invented level. When the record is
//! shorter than the pad, the whole record (less its end sample) is
//! reflected. Each pass starts in the steady state of its first (padded)
//! input value ([`rttf_core::cfc::Biquad::steady`]), so only the slope's
//! start-up transient is left to decay inside the pad. The padding is then
//! cut off: the result has exactly the record's length.

#[cfg(doc)]
use rttf_core::cfc::Biquad;
use rttf_core::cfc::{CfcClass, CfcCoefficients, CfcError, CfcVariant};

use crate::pulse::RecordedPulse;

/// Minimum end padding, s (SAE J211-1).
pub const MIN_PAD_S: f64 = 0.010;

/// A CFC filter choice: class and design factor. `Option<CfcFilter>` with
/// `None` is "no filter" (`--cfc none`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CfcFilter {
    /// The channel frequency class.
    pub class: CfcClass,
    /// J211 or ISO 6487 design factor.
    pub variant: CfcVariant,
}

impl CfcFilter {
    /// A J211 filter of the given class.
    pub const fn j211(class: CfcClass) -> Self {
        Self {
            class,
            variant: CfcVariant::J211,
        }
    }

    /// An ISO 6487 filter of the given class.
    pub const fn iso6487(class: CfcClass) -> Self {
        Self {
            class,
            variant: CfcVariant::Iso6487,
        }
    }
}

/// The channel frequency classes SAE J211-1 defines, Hz.
pub const J211_CLASSES_HZ: [f64; 4] = [60.0, 180.0, 600.0, 1000.0];

impl CfcFilter {
    /// A warning when the class is not one SAE J211-1 defines (the filter is
    /// still applied at the frequency asked), `None` for 60, 180, 600, 1000.
    pub fn class_warning(&self) -> Option<String> {
        let hz = self.class.hz();
        (!J211_CLASSES_HZ.contains(&hz)).then(|| {
            format!(
                "CFC {} is not a class SAE J211-1 defines (60, 180, 600, 1000): filtered at it as asked",
                crate::quantity::readable(hz)
            )
        })
    }

    /// The highest class this filter's design allows at a sample period
    /// (s): the design frequency must stay below
    /// [`MAX_DESIGN_TO_NYQUIST`](rttf_core::cfc::MAX_DESIGN_TO_NYQUIST) of
    /// the Nyquist frequency.
    pub fn highest_class_hz(&self, sample_period_s: f64) -> f64 {
        rttf_core::cfc::MAX_DESIGN_TO_NYQUIST * 0.5 / sample_period_s / self.variant.factor()
    }

    /// Why this filter cannot be applied at a sample period (s), for
    /// people: the class, the rate, the highest class the rate allows, and
    /// the classes J211 defines.
    pub fn error_text(&self, sample_period_s: f64, e: CfcError) -> String {
        match e {
            CfcError::NearNyquist => {
                let highest = self.highest_class_hz(sample_period_s);
                let fitting: Vec<String> = J211_CLASSES_HZ
                    .iter()
                    .filter(|&&c| c <= highest)
                    .map(ToString::to_string)
                    .collect();
                format!(
                    "CFC {} cannot be realised at {} Hz: its design frequency ({} Hz) must be below 90 % of the Nyquist frequency, so the highest class at this rate is CFC {}; SAE J211-1 defines 60, 180, 600, 1000{}",
                    crate::quantity::readable(self.class.hz()),
                    crate::quantity::readable(1.0 / sample_period_s),
                    crate::quantity::readable(self.class.hz() * self.variant.factor()),
                    highest.floor(),
                    match fitting.len() {
                        4 => String::new(),
                        0 => " (none of them at this rate)".to_string(),
                        _ => format!(" (of those, {} at this rate)", fitting.join(", ")),
                    }
                )
            }
            e => e.to_string(),
        }
    }
}

/// Parses a `--cfc` value: `none` (no filter), a class `60`, `180`, `600`,
/// `1000` or any positive frequency in Hz, optionally written `cfc180`, and
/// optionally prefixed `iso:` / `j211:` for the design factor (default J211).
/// Case-insensitive.
pub fn parse_cfc(text: &str) -> Result<Option<CfcFilter>, String> {
    let t = text.trim().to_ascii_lowercase();
    let (variant, rest) = if let Some(r) = t.strip_prefix("iso:") {
        (CfcVariant::Iso6487, r)
    } else if let Some(r) = t.strip_prefix("j211:") {
        (CfcVariant::J211, r)
    } else {
        (CfcVariant::J211, t.as_str())
    };
    Ok(parse_cfc_class(rest)
        .map_err(|e| format!("CFC {text:?}: {e}"))?
        .map(|class| CfcFilter { class, variant }))
}

/// Parses a CFC class as command lines and files write it: `60`, `CFC 180`,
/// `cfc180`, a frequency in Hz, or no filter (`none`, `off`, `NOVALUE`,
/// `raw`, `unfiltered`, `0`, empty). Case-insensitive. The one CFC-name
/// parser: `--cfc` and the CSV and ISO-MME readers use it.
pub fn parse_cfc_class(text: &str) -> Result<Option<CfcClass>, String> {
    let v = text.trim().to_ascii_lowercase();
    if matches!(
        v.as_str(),
        "none" | "off" | "novalue" | "raw" | "unfiltered" | "0" | ""
    ) {
        return Ok(None);
    }
    let rest = v.strip_prefix("cfc").unwrap_or(&v).trim();
    let hz: f64 = rest
        .parse()
        .map_err(|_| "expected none, 60, 180, 600, 1000 or a frequency in Hz".to_string())?;
    CfcClass::from_hz(hz).map(Some).map_err(|e| e.to_string())
}

/// End padding, samples, for a class at a sample period:
/// `ceil(max(10 ms, 1/CFC) / T)`.
pub fn pad_len(class: CfcClass, sample_period_s: f64) -> usize {
    let pad_s = MIN_PAD_S.max(1.0 / class.hz());
    let n = (pad_s / sample_period_s - 1e-9).ceil();
    if n.is_finite() && n > 0.0 {
        n as usize
    } else {
        0
    }
}

/// Filters `samples` (period `sample_period_s`, s) forward and backward
/// with end padding (module docs); returns a new vector of the same length.
pub fn filter_phaseless(
    samples: &[f64],
    sample_period_s: f64,
    filter: CfcFilter,
) -> Result<Vec<f64>, CfcError> {
    let mut out = samples.to_vec();
    filter_phaseless_in_place(&mut out, sample_period_s, filter)?;
    Ok(out)
}

/// [`filter_phaseless`] in place. The padding is never stored whole: the
/// forward pass runs through the left pad's values as it makes them (its
/// outputs are not needed), and only the right pad's forward outputs, where
/// the backward pass starts, are kept (one pad of samples). On error the
/// samples are left as they were.
pub fn filter_phaseless_in_place(
    samples: &mut [f64],
    sample_period_s: f64,
    filter: CfcFilter,
) -> Result<(), CfcError> {
    let c = CfcCoefficients::new(filter.class, filter.variant, sample_period_s)?;
    let n = samples.len();
    if n < 2 {
        return Ok(());
    }
    let p = pad_len(filter.class, sample_period_s).min(n - 1);
    let (first, last) = (samples[0], samples[n - 1]);
    // The right pad, `x[n-1+k] = 2 x[n-1] - x[n-1-k]`, from the input.
    let mut right: Vec<f64> = (1..=p).map(|k| 2.0 * last - samples[n - 1 - k]).collect();
    let stage = LookAhead::new(&c);

    // Forward: left pad (outputs dropped), record, right pad (kept).
    let x0 = if p > 0 {
        2.0 * first - samples[p]
    } else {
        first
    };
    let mut fwd = stage.start(x0);
    for k in (1..=p).rev() {
        fwd.step(2.0 * first - samples[k]);
    }
    fwd.run(samples, false);
    fwd.run(&mut right, false);

    // Backward: from the end of the right pad, through it, then the record.
    let x0 = right.last().copied().unwrap_or(samples[n - 1]);
    let mut bwd = stage.start(x0);
    for &x in right.iter().rev() {
        bwd.step(x);
    }
    bwd.run(samples, true);
    Ok(())
}

/// The CFC stage in scattered look-ahead form, for a whole record.
///
/// The direct form `y[n] = a0 x[n] + a1 x[n-1] + a2 x[n-2] + b1 y[n-1] +
/// b2 y[n-2]` ([`Biquad::step`]) waits on `y[n-1]` every sample: a multiply
/// and an add, the whole cost of a pass. Multiplying numerator and
/// denominator by `D(-z) = 1 + b1 z^-1 - b2 z^-2` (with `D(z) = 1 - b1 z^-1 -
/// b2 z^-2`) leaves the transfer function as it is and gives
///
/// ```text
/// y[n] = v[n] + (b1^2 + 2 b2) y[n-2] - b2^2 y[n-4]
/// v[n] = a0 (x[n] + (2 + b1) x[n-1] + (1 + 2 b1 - b2) x[n-2]
///            + (b1 - 2 b2) x[n-3] - b2 x[n-4])
/// ```
///
/// whose recursion waits on `y[n-2]`: two independent chains, twice the
/// throughput. The added poles mirror the stage's (`-p` for each pole `p`),
/// so they have its radius and the form is as stable. The steady state of
/// a constant `x0` is the same (`y = x0`), so a pass starts there as
/// [`Biquad::steady`] does. Only rounding differs from the direct form
/// (tested to 1e-12 of full scale).
#[derive(Clone, Copy, Debug)]
struct LookAhead {
    /// `v[n]` taps on `x[n]` .. `x[n-4]`.
    c: [f64; 5],
    /// Coefficients of `y[n-2]` and `y[n-4]`.
    r2: f64,
    r4: f64,
}

impl LookAhead {
    fn new(c: &CfcCoefficients) -> Self {
        let (a0, b1, b2) = (c.a0, c.b1, c.b2);
        Self {
            c: [
                a0,
                a0 * (2.0 + b1),
                a0 * (1.0 + 2.0 * b1 - b2),
                a0 * (b1 - 2.0 * b2),
                -a0 * b2,
            ],
            r2: b1 * b1 + 2.0 * b2,
            r4: -b2 * b2,
        }
    }

    /// A pass starting in the steady state of a constant input `x0`.
    fn start(&self, x0: f64) -> Pass {
        Pass {
            stage: *self,
            x: [x0; 4],
            y: [x0; 4],
        }
    }
}

/// One pass of a [`LookAhead`] stage through a record: the stage and its
/// last four inputs and outputs (index 0 the latest).
#[derive(Clone, Copy, Debug)]
struct Pass {
    stage: LookAhead,
    x: [f64; 4],
    y: [f64; 4],
}

impl Pass {
    /// Takes one input, returns its output.
    #[inline(always)]
    fn step(&mut self, x: f64) -> f64 {
        let [c0, c1, c2, c3, c4] = self.stage.c;
        let [x1, x2, x3, x4] = self.x;
        let [y1, y2, y3, y4] = self.y;
        let v = c0 * x + c1 * x1 + c2 * x2 + c3 * x3 + c4 * x4;
        // `r2 y2` last: the chain is one multiply and one add per two
        // samples.
        let y = (v + self.stage.r4 * y4) + self.stage.r2 * y2;
        self.x = [x, x1, x2, x3];
        self.y = [y, y1, y2, y3];
        y
    }

    /// Filters `samples` in place, first to last or (`reverse`) last to
    /// first. Four samples a turn on a local copy of the pass, so that the
    /// delay line is renamed rather than moved (measured: twice as fast as
    /// one a turn); each sample is one [`Pass::step`].
    fn run(&mut self, samples: &mut [f64], reverse: bool) {
        let mut pass = *self;
        let mut step = |s: &mut f64| *s = pass.step(*s);
        if reverse {
            let mut chunks = samples.rchunks_exact_mut(4);
            chunks
                .by_ref()
                .for_each(|ch| ch.iter_mut().rev().for_each(&mut step));
            chunks.into_remainder().iter_mut().rev().for_each(&mut step);
        } else {
            let mut chunks = samples.chunks_exact_mut(4);
            chunks
                .by_ref()
                .for_each(|ch| ch.iter_mut().for_each(&mut step));
            chunks.into_remainder().iter_mut().for_each(&mut step);
        }
        *self = pass;
    }
}

/// [`filter_phaseless`], or a copy of the samples when `filter` is `None`.
pub fn apply_cfc(
    samples: &[f64],
    sample_period_s: f64,
    filter: Option<CfcFilter>,
) -> Result<Vec<f64>, CfcError> {
    match filter {
        Some(f) => filter_phaseless(samples, sample_period_s, f),
        None => Ok(samples.to_vec()),
    }
}

/// Filters a pulse's samples in place with the phaseless filter. Its
/// [`RecordedPulse::cfc`] becomes the lower of the class it had and the one
/// applied (filtering CFC 60 data at CFC 180 leaves it, to within the
/// pass band, CFC 60). `None` leaves the pulse as it is.
pub fn filter_pulse(pulse: &mut RecordedPulse, filter: Option<CfcFilter>) -> Result<(), CfcError> {
    let Some(f) = filter else {
        return Ok(());
    };
    filter_phaseless_in_place(&mut pulse.samples_mps2, pulse.sample_period_s, f)?;
    pulse.cfc = Some(match pulse.cfc {
        Some(old) if old.hz() <= f.class.hz() => old,
        _ => f.class,
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_cfc_values() {
        assert_eq!(parse_cfc("none"), Ok(None));
        assert_eq!(
            parse_cfc("180"),
            Ok(Some(CfcFilter::j211(CfcClass::Cfc180)))
        );
        assert_eq!(
            parse_cfc("CFC60"),
            Ok(Some(CfcFilter::j211(CfcClass::Cfc60)))
        );
        assert_eq!(
            parse_cfc("iso:1000"),
            Ok(Some(CfcFilter::iso6487(CfcClass::Cfc1000)))
        );
        assert_eq!(
            parse_cfc("100"),
            Ok(Some(CfcFilter::j211(CfcClass::Hz(100.0))))
        );
        assert!(parse_cfc("fast").is_err());
        assert!(parse_cfc("-60").is_err());
    }

    #[test]
    fn pad_is_at_least_10_ms() {
        assert_eq!(pad_len(CfcClass::Cfc180, 1.0e-4), 100);
        assert_eq!(pad_len(CfcClass::Cfc1000, 1.0e-4), 100);
        assert_eq!(pad_len(CfcClass::Cfc60, 1.0e-4), 167);
    }

    #[test]
    fn look_ahead_form_matches_the_direct_form() {
        use rttf_core::cfc::Biquad;
        // A noisy pulse with steps, through every class at 10 and 20 kHz.
        let x: Vec<f64> = (0..4000)
            .map(|i| {
                let t = f64::from(i);
                300.0 * (t / 700.0).sin()
                    + 40.0 * ((t * 0.37).sin() * 13.1).fract()
                    + if (1000..1400).contains(&i) {
                        250.0
                    } else {
                        0.0
                    }
            })
            .collect();
        for class in [
            CfcClass::Cfc60,
            CfcClass::Cfc180,
            CfcClass::Cfc600,
            CfcClass::Cfc1000,
        ] {
            for period in [1.0e-4, 5.0e-5] {
                let c = CfcCoefficients::new(class, CfcVariant::J211, period).unwrap();
                let mut direct = Biquad::steady(c, 17.0);
                let want: Vec<f64> = x.iter().map(|&u| direct.step(u)).collect();
                let mut got = x.clone();
                LookAhead::new(&c).start(17.0).run(&mut got, false);
                let worst = want
                    .iter()
                    .zip(&got)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(worst < 1e-12 * 600.0, "{class} at {period} s: {worst}");
            }
        }
    }

    #[test]
    fn short_records() {
        let f = CfcFilter::j211(CfcClass::Cfc60);
        assert!(filter_phaseless(&[], 1e-4, f).unwrap().is_empty());
        assert_eq!(filter_phaseless(&[3.0], 1e-4, f).unwrap(), vec![3.0]);
        let y = filter_phaseless(&[1.0, 2.0, 3.0], 1e-4, f).unwrap();
        assert_eq!(y.len(), 3);
        assert!(y.iter().all(|v| v.is_finite()));
    }
}
