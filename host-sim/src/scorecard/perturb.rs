//! Perturbations: every event repeated under sensor errors and scored at
//! its worst case (docs/method.md section 8, robustness).
//!
//! `--perturb SPEC` (repeatable) lists `key=value` items, comma-separated;
//! a value may be a range `a..b` (3 values: `a`, the middle, `b`) or
//! `a..b/n` (`n` evenly spaced values). A spec stands for every
//! combination of its values (times `seeds`), and the nominal case (no
//! perturbation) is always run too. Units as on the rest of the command
//! line.
//!
//! | key | value | what the sensor suffers |
//! |---|---|---|
//! | `gain` | factor, e.g. `0.9..1.1` | sensitivity error: every sample times it |
//! | `offset` | acceleration, e.g. `-1g..1g` | bias added to every sample (SAE J211 sign) |
//! | `noise` | acceleration, e.g. `0.5g` | Gaussian noise of that standard deviation, seeded |
//! | `rate` | frequency, e.g. `2kHz` | resampled to that rate after a causal 2nd-order Butterworth anti-alias filter at a quarter of it (a lower rate only) |
//! | `saturation` | acceleration, e.g. `50g` | clipped to that full scale |
//! | `drop` | fraction (`0.01`) or percent (`1%`) | each sample lost with that probability, seeded; lost samples reach the core as gaps (`Evaluator::report_gap`) |
//! | `wake` | duration, e.g. `0ms..2ms` | wake-up delay: the sensor's first sample is that late; its fire time still counts from the event's time zero |
//! | `seeds` | count | noise and drop realisations per combination (default 1) |
//! | `seed` | integer | the first seed (default 1) |
//!
//! The order is the sensor chain's: the true pulse, the anti-alias filter
//! and sampling (`rate`), gain and offset, noise, saturation, drops, wake
//! up. The RTTF is always the unperturbed event's: the perturbations are
//! the sensor's errors, not the crash's.

use rand::{Rng as _, SeedableRng as _};
use rand_distr::{Distribution as _, StandardNormal};
use rttf_core::sensing::{FireAlgorithm, Sensor};
use rttf_core::{Config, Evaluator};

use crate::quantity::{Acceleration, Duration, Frequency};

/// One perturbed repetition of an event.
#[derive(Clone, Debug, PartialEq)]
pub struct Perturbation {
    /// Gain factor.
    pub gain: f64,
    /// Offset, m/s^2.
    pub offset_mps2: f64,
    /// Noise standard deviation, m/s^2.
    pub noise_mps2: f64,
    /// Sample rate, Hz; `None`: the record's.
    pub rate_hz: Option<f64>,
    /// Full scale, m/s^2; `None`: none.
    pub full_scale_mps2: Option<f64>,
    /// Probability that a sample is lost.
    pub drop: f64,
    /// Wake-up delay, s.
    pub wake_s: f64,
    /// Seed of the noise and the drops.
    pub seed: u64,
}

impl Perturbation {
    /// No perturbation.
    pub const NOMINAL: Perturbation = Perturbation {
        gain: 1.0,
        offset_mps2: 0.0,
        noise_mps2: 0.0,
        rate_hz: None,
        full_scale_mps2: None,
        drop: 0.0,
        wake_s: 0.0,
        seed: 1,
    };

    /// Whether this is the nominal case.
    pub fn is_nominal(&self) -> bool {
        *self == Self::NOMINAL
    }

    /// A short description: `gain=0.9,noise=0.5g,seed=3`; `nominal`.
    pub fn label(&self) -> String {
        let g = rttf_core::units::G0;
        let mut parts = Vec::new();
        if self.gain != 1.0 {
            parts.push(format!("gain={}", round(self.gain)));
        }
        if self.offset_mps2 != 0.0 {
            parts.push(format!("offset={}g", round(self.offset_mps2 / g)));
        }
        if self.noise_mps2 != 0.0 {
            parts.push(format!("noise={}g", round(self.noise_mps2 / g)));
        }
        if let Some(r) = self.rate_hz {
            parts.push(format!("rate={}Hz", round(r)));
        }
        if let Some(f) = self.full_scale_mps2 {
            parts.push(format!("saturation={}g", round(f / g)));
        }
        if self.drop != 0.0 {
            parts.push(format!("drop={}", round(self.drop)));
        }
        if self.wake_s != 0.0 {
            parts.push(format!("wake={}ms", round(self.wake_s * 1e3)));
        }
        if self.noise_mps2 != 0.0 || self.drop != 0.0 {
            parts.push(format!("seed={}", self.seed));
        }
        if parts.is_empty() {
            "nominal".into()
        } else {
            parts.join(",")
        }
    }
}

fn round(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// Values of one key: a single value or an evenly spaced range.
fn values(text: &str, read: impl Fn(&str) -> Result<f64, String>) -> Result<Vec<f64>, String> {
    let Some((a, rest)) = text.split_once("..") else {
        return Ok(vec![read(text)?]);
    };
    let (b, n) = match rest.split_once('/') {
        Some((b, n)) => {
            let n: usize = n
                .trim()
                .parse()
                .ok()
                .filter(|&n| (2..=10_000).contains(&n))
                .ok_or_else(|| format!("{text:?}: the count after / must be 2 to 10000"))?;
            (b, n)
        }
        None => (rest, 3),
    };
    let (a, b) = (read(a)?, read(b)?);
    Ok((0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect())
}

fn quantity<Q: std::str::FromStr>(si: impl Fn(Q) -> f64) -> impl Fn(&str) -> Result<f64, String>
where
    Q::Err: std::fmt::Display,
{
    move |s: &str| s.trim().parse::<Q>().map(&si).map_err(|e| e.to_string())
}

fn number(s: &str) -> Result<f64, String> {
    let s = s.trim();
    let (t, scale) = match s.strip_suffix('%') {
        Some(t) => (t, 0.01),
        None => (s, 1.0),
    };
    t.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .map(|x| x * scale)
        .ok_or_else(|| format!("{s:?} is not a number"))
}

/// The perturbations of one `--perturb` spec (see the module docs).
pub fn parse_spec(spec: &str) -> Result<Vec<Perturbation>, String> {
    let mut axes: Vec<(&str, Vec<f64>)> = Vec::new();
    let (mut seeds, mut seed) = (1u64, 1u64);
    for item in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (k, v) = item
            .split_once('=')
            .ok_or_else(|| format!("{item:?}: perturbations are written key=value (gain, offset, noise, rate, saturation, drop, wake, seeds, seed)"))?;
        let (k, v) = (k.trim(), v.trim());
        let vals = match k {
            "gain" | "drop" => values(v, number)?,
            "offset" | "noise" | "saturation" | "full-scale" => {
                values(v, quantity(Acceleration::si))?
            }
            "rate" => values(v, quantity(Frequency::si))?,
            "wake" => values(v, quantity(Duration::si))?,
            "seeds" => {
                seeds = v
                    .parse()
                    .ok()
                    .filter(|&n| (1..=1_000_000).contains(&n))
                    .ok_or_else(|| format!("seeds={v}: a count from 1 to 1000000"))?;
                continue;
            }
            "seed" => {
                seed = v.parse().map_err(|_| format!("seed={v}: an integer"))?;
                continue;
            }
            _ => {
                return Err(format!(
                    "unknown perturbation {k:?}: one of gain, offset, noise, rate, saturation, drop, wake, seeds, seed"
                ));
            }
        };
        let ok = |x: &f64| match k {
            "noise" | "wake" => *x >= 0.0,
            "gain" | "rate" | "saturation" | "full-scale" => *x > 0.0,
            "drop" => (0.0..1.0).contains(x),
            _ => true,
        };
        if let Some(bad) = vals.iter().find(|x| !ok(x)) {
            return Err(format!("{k}={v}: {bad} is out of range"));
        }
        let key = if k == "full-scale" { "saturation" } else { k };
        axes.push((key, vals));
    }
    let mut out = vec![Perturbation::NOMINAL];
    for (k, vals) in &axes {
        let mut next = Vec::with_capacity(out.len() * vals.len());
        for p in &out {
            for &x in vals {
                let mut q = p.clone();
                match *k {
                    "gain" => q.gain = x,
                    "offset" => q.offset_mps2 = x,
                    "noise" => q.noise_mps2 = x,
                    "rate" => q.rate_hz = Some(x),
                    "saturation" => q.full_scale_mps2 = Some(x),
                    "drop" => q.drop = x,
                    _ => q.wake_s = x,
                }
                next.push(q);
            }
        }
        out = next;
    }
    let mut all = Vec::with_capacity(out.len() * seeds as usize);
    for p in out {
        for s in 0..seeds {
            let mut q = p.clone();
            q.seed = seed.wrapping_add(s);
            all.push(q);
        }
    }
    Ok(all)
}

/// The nominal case, then every spec's perturbations (duplicates of the
/// nominal case dropped).
pub fn expand(specs: &[String]) -> Result<Vec<Perturbation>, String> {
    let mut out = vec![Perturbation::NOMINAL];
    for spec in specs {
        let ps = parse_spec(spec).map_err(|e| format!("--perturb {spec:?}: {e}"))?;
        out.extend(ps.into_iter().filter(|p| !p.is_nominal()));
    }
    Ok(out)
}

/// `samples` (m/s^2, period `period_s`) as a sensor sampling at `rate_hz`
/// sees them: a causal 2nd-order Butterworth low-pass at `rate_hz / 4`
/// when the rate is lower, then linear interpolation at the new sample
/// times from time zero. Returns the samples and the new period.
pub fn resample(samples: &[f64], period_s: f64, rate_hz: f64) -> (Vec<f32>, f64) {
    let fs = 1.0 / period_s;
    let filtered: Vec<f64> = if rate_hz < fs {
        let k = (std::f64::consts::PI * (rate_hz / 4.0) / fs).tan();
        let norm = 1.0 / (1.0 + std::f64::consts::SQRT_2 * k + k * k);
        let b0 = k * k * norm;
        let (b1, b2) = (2.0 * b0, b0);
        let a1 = 2.0 * (k * k - 1.0) * norm;
        let a2 = (1.0 - std::f64::consts::SQRT_2 * k + k * k) * norm;
        // Starts at rest from the first sample's level (the record starts
        // before the event, at rest).
        let x0 = samples.first().copied().unwrap_or(0.0);
        let (mut x1, mut x2, mut y1, mut y2) = (x0, x0, x0, x0);
        samples
            .iter()
            .map(|&x| {
                let y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
                (x2, x1, y2, y1) = (x1, x, y1, y);
                y
            })
            .collect()
    } else {
        samples.to_vec()
    };
    let new_period = 1.0 / rate_hz;
    let span = (samples.len().saturating_sub(1)) as f64 * period_s;
    let n = (span / new_period + 1e-9).floor() as usize + 1;
    let out = (0..n)
        .map(|j| {
            let pos = j as f64 * new_period / period_s;
            let i = (pos.floor() as usize).min(filtered.len().saturating_sub(1));
            let f = pos - i as f64;
            let a = filtered[i];
            let b = filtered.get(i + 1).copied().unwrap_or(a);
            (a + (b - a) * f) as f32
        })
        .collect();
    (out, new_period)
}

/// Mixes a perturbation's seed with an event's salt (splitmix64).
fn mix(seed: u64, salt: u64) -> u64 {
    let mut z = seed ^ salt.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Runs `sensor` over `base` (m/s^2 from time zero at the configuration's
/// period `period_s`, the rate already applied) under `p`: returns the
/// first fire, s from the event's time zero. The core is `config`'s; the
/// run stops at the first fire. `salt` (the event's index) makes each
/// event's noise its own.
pub fn run<A: FireAlgorithm>(
    sensor: &mut Sensor<A>,
    config: &Config<1>,
    base: &[f32],
    period_s: f64,
    p: &Perturbation,
    salt: u64,
) -> Option<f64> {
    sensor.reset();
    let skip = drive(config, base, period_s, p, salt, |ev| sensor.update(ev))?;
    sensor
        .fire_step()
        .map(|n| (skip as f64 + f64::from(n)) * period_s)
}

/// The sensor chain of `p` over `base` (as [`run`]): steps a core of
/// `config` through the perturbed samples and calls `after` after every
/// step and every reported gap, until it answers `true`. Returns the
/// samples skipped by the wake-up delay; `None` when the core cannot be
/// built.
pub(crate) fn drive(
    config: &Config<1>,
    base: &[f32],
    period_s: f64,
    p: &Perturbation,
    salt: u64,
    mut after: impl FnMut(&Evaluator<1>) -> bool,
) -> Option<usize> {
    let mut ev = Evaluator::new(config).ok()?;
    let skip = ((p.wake_s / period_s).round() as usize).min(base.len());
    let gain = p.gain as f32;
    let offset = p.offset_mps2 as f32;
    let sigma = p.noise_mps2 as f32;
    let fs = p.full_scale_mps2.map_or(f32::INFINITY, |f| f as f32);
    let mut rng = rand::rngs::SmallRng::seed_from_u64(mix(p.seed, salt));
    let stream = &base[skip..];
    if sigma == 0.0 && p.drop == 0.0 {
        for &a in stream {
            ev.step((a * gain + offset).clamp(-fs, fs));
            if after(&ev) {
                break;
            }
        }
    } else {
        let mut gap = 0u32;
        for &a in stream {
            if p.drop > 0.0 && rng.random::<f64>() < p.drop {
                gap += 1;
                continue;
            }
            if gap > 0 {
                ev.report_gap(gap);
                gap = 0;
                if after(&ev) {
                    break;
                }
            }
            let n: f32 = if sigma > 0.0 {
                StandardNormal.sample(&mut rng)
            } else {
                0.0
            };
            ev.step((a * gain + offset + sigma * n).clamp(-fs, fs));
            if after(&ev) {
                break;
            }
        }
    }
    Some(skip)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spec_is_the_product_of_its_axes_times_its_seeds() {
        let ps = parse_spec("gain=0.9..1.1,noise=0.5g,seeds=4").unwrap();
        // nominal x 3 gains x 1 noise x 4 seeds
        assert_eq!(ps.len(), 12);
        assert_eq!(ps[0].gain, 0.9);
        assert!((ps[4].gain - 1.0).abs() < 1e-12);
        assert_eq!(ps[11].gain, 1.1);
        assert!((ps[0].noise_mps2 - 0.5 * rttf_core::units::G0).abs() < 1e-12);
        assert_eq!((ps[0].seed, ps[3].seed), (1, 4));
        assert_eq!(parse_spec("gain=0.9..1.1/11").unwrap().len(), 11);
        let all = expand(&["gain=0.9..1.1".into(), "wake=1ms".into()]).unwrap();
        // nominal, 0.9, 1.1 (the 1.0 one is nominal), wake
        assert_eq!(all.len(), 4);
        assert!(all[0].is_nominal());
        assert_eq!(all[3].label(), "wake=1ms");
    }

    #[test]
    fn bad_specs_say_what_is_wrong() {
        for (spec, what) in [
            ("gain", "key=value"),
            ("speed=3", "unknown perturbation"),
            ("noise=0.5", "is not a acceleration"),
            ("drop=1.5", "out of range"),
            ("gain=0.9..1.1/1", "2 to 10000"),
        ] {
            let e = parse_spec(spec).unwrap_err();
            assert!(e.contains(what), "{spec}: {e}");
        }
    }

    #[test]
    fn resampling_keeps_a_slow_pulse_and_halves_the_count() {
        let samples: Vec<f64> = (0..1001).map(|i| (i as f64 * 1e-4 * 10.0).sin()).collect();
        let (out, period) = resample(&samples, 1e-4, 5000.0);
        assert_eq!(period, 2e-4);
        assert_eq!(out.len(), 501);
        // 10 rad/s through a 1.25 kHz filter: delayed by ~0.18 ms only.
        let k = 250;
        let t = k as f64 * 2e-4;
        assert!((f64::from(out[k]) - (10.0 * (t - 0.18e-3)).sin()).abs() < 2e-3);
    }
}
