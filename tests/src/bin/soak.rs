//! `soak`: streams a very long run of samples through one
//! `rttf_core::Evaluator` and checks that nothing drifts, wraps or stops
//! counting silently.
//!
//! ```text
//! soak [--samples N]      default 10^10 (11.6 days of 10 kHz), at least 10^6;
//!                         N may be written 4.4e9
//! ```
//!
//! The run is noise-only stretches (uniform noise of +-1 g, below the 3 g
//! wake-up threshold) with events spread through it: must-fire barrier
//! pulses (latched, a fire command inside, then re-armed by `reset`, as an
//! ECU does), must-fire pulses with a gap, a NaN and a saturated sample
//! inside, no-fire pulses (the event starts and ends by itself) and misuse
//! knocks. Between events the stretches carry NaN and saturated samples and
//! reported gaps, and in the first epoch gaps large enough to saturate
//! `missing_samples`. The first epoch (no reset) is longer than 2^32
//! samples when the run is, so the evaluator runs more samples than a u32
//! counts without a reset.
//!
//! Checked, with the process exiting 1 on the first failure:
//! * every event gives bit for bit the result (RTTF, crossing times, known
//!   and fire steps, margin, phase, degraded, outcome flags, dv and travel)
//!   that the same event gives on a fresh evaluator at the start; events
//!   are cut into blocks differently each time;
//! * the travel `s` and `dv` are finite after every event;
//! * every fault counter and the event counter equal the run's own u64
//!   counts, saturated at `u32::MAX`, never lower than before (no wrap),
//!   and `FaultCounters::saturated` / `Evaluator::events_saturated` say so
//!   exactly when a count has passed `u32::MAX`.

#![forbid(unsafe_code)]

use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use rand::rngs::SmallRng;
use rand::{Rng as _, SeedableRng as _};
use rttf_core::{Config, Evaluator, FaultCounters, Phase, StepOutcome, TimeOrigin};

const RATE_HZ: f32 = 10_000.0;
const G0: f64 = 9.806_65;
/// Sensor full scale, g (ADXL375).
const FULL_SCALE_G: f32 = 200.0;
/// Noise table: cycled through for every stretch.
const NOISE_LEN: usize = 1 << 16;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// 35 mph rigid barrier, halfsine 15.6 m/s over 90 ms: reaches both
    /// clearances, a fire command at sample 100 (in time), latched, then re-armed.
    MustFire,
    /// The same with a 7-sample gap at 250, a NaN at 260 and a saturated
    /// sample at 270.
    MustFireFaulted,
    /// 1.8 m/s over 60 ms (below the 8 mph no-fire limit): the event
    /// starts and ends by itself.
    NoFire,
    /// A knock: 25 g for 2 ms.
    Misuse,
}

const KINDS: [Kind; 4] = [
    Kind::MustFire,
    Kind::MustFireFaulted,
    Kind::NoFire,
    Kind::Misuse,
];

/// An event's samples (g, SAE J211: deceleration negative) and what is
/// done inside it.
struct Event {
    kind: Kind,
    samples: Vec<f32>,
    fire_at: Option<usize>,
    gap_at: Option<(usize, u32)>,
    nan_at: Option<usize>,
    saturate_at: Option<usize>,
}

fn halfsine(dv_mps: f64, duration_s: f64, tail: usize) -> Vec<f32> {
    let n = (duration_s * f64::from(RATE_HZ)).round() as usize;
    let peak = dv_mps * std::f64::consts::PI / (2.0 * duration_s);
    let mut v: Vec<f32> = (0..=n)
        .map(|i| {
            let t = i as f64 / f64::from(RATE_HZ);
            (-peak * (std::f64::consts::PI * t / duration_s).sin() / G0) as f32
        })
        .collect();
    // A quiet tail long enough for the event to end (end_quiet 20 ms, max
    // event 300 ms): the same small values every time.
    v.extend((0..tail).map(|i| 0.05 * ((i % 7) as f32 - 3.0)));
    v
}

fn event(kind: Kind) -> Event {
    let tail = 3500;
    let mut e = Event {
        kind,
        samples: Vec::new(),
        fire_at: None,
        gap_at: None,
        nan_at: None,
        saturate_at: None,
    };
    match kind {
        Kind::MustFire => {
            e.samples = halfsine(15.6, 0.090, tail);
            e.fire_at = Some(100);
        }
        Kind::MustFireFaulted => {
            e.samples = halfsine(15.6, 0.090, tail);
            e.fire_at = Some(100);
            e.gap_at = Some((250, 7));
            e.nan_at = Some(260);
            e.saturate_at = Some(270);
        }
        Kind::NoFire => e.samples = halfsine(1.8, 0.060, tail),
        Kind::Misuse => {
            e.samples = vec![-25.0; 20];
            e.samples
                .extend((0..tail).map(|i| 0.05 * ((i % 5) as f32 - 2.0)));
        }
    }
    if let Some(i) = e.nan_at {
        e.samples[i] = f32::NAN;
    }
    if let Some(i) = e.saturate_at {
        e.samples[i] = -2.0 * FULL_SCALE_G;
    }
    e
}

fn config() -> Config<2> {
    Config::<2>::from_rate_hz(RATE_HZ)
        .with_clearances(&[0.127, 0.1524])
        .with_full_scale(FULL_SCALE_G)
        .with_origin(TimeOrigin::Threshold)
}

/// Everything an event leaves in the evaluator, as bits.
fn fingerprint(ev: &Evaluator<2>, out: StepOutcome) -> Vec<u64> {
    let opt_f = |x: Option<f32>| x.map_or(u64::MAX, |v| u64::from(v.to_bits()));
    let opt_u = |x: Option<u32>| x.map_or(u64::MAX, u64::from);
    let mut v = vec![
        ev.phase() as u64,
        u64::from(ev.degraded()),
        u64::from(ev.step_index()),
        opt_u(ev.fire_step()),
        u64::from(ev.reached_mask()),
        u64::from(ev.fire_required_mask()),
        u64::from(out.reached),
        u64::from(out.fire_required),
        u64::from(out.event_started),
        u64::from(out.event_ended),
        u64::from(ev.delta_v().to_bits()),
        u64::from(ev.travel().to_bits()),
    ];
    for i in 0..ev.clearance_count() {
        let r = ev.clearance(i).expect("clearance in range");
        v.extend([
            opt_f(r.t_clearance_s),
            opt_f(r.rttf_s),
            opt_u(r.known_step),
            opt_u(r.fire_required_step),
            opt_f(r.margin_s),
        ]);
    }
    v
}

/// The run's own counts since the last reset (u64: they never saturate).
#[derive(Clone, Copy, Debug, Default)]
struct Expected {
    nan: u64,
    infinite: u64,
    saturated: u64,
    gaps: u64,
    missing: u64,
    events: u64,
}

fn sat(x: u64) -> u32 {
    u32::try_from(x).unwrap_or(u32::MAX)
}

impl Expected {
    fn counters(&self) -> FaultCounters {
        FaultCounters {
            nan: sat(self.nan),
            infinite: sat(self.infinite),
            saturated: sat(self.saturated),
            gaps: sat(self.gaps),
            missing_samples: sat(self.missing),
        }
    }
}

struct Soak {
    ev: Evaluator<2>,
    noise: Vec<f32>,
    noise_at: usize,
    rng: SmallRng,
    expected: Expected,
    last: FaultCounters,
    last_events: u32,
    fed: u64,
    failures: u32,
    saturation_seen: bool,
    epochs: u64,
    longest_epoch: u64,
    epoch_start: u64,
}

impl Soak {
    fn fail(&mut self, what: &str) {
        self.failures += 1;
        eprintln!("soak: FAILED at sample {}: {what}", self.fed);
    }

    /// `n` samples of noise, in blocks of varying length, with NaN and
    /// saturated samples and gaps between some blocks.
    fn noise(&mut self, mut n: u64, faults: bool) {
        while n > 0 {
            let len = self.rng.random_range(1..=4096u64).min(n) as usize;
            let at = self.noise_at;
            let end = (at + len).min(NOISE_LEN);
            let o = self.ev.step_block(&self.noise[at..end]);
            let took = end - at;
            self.noise_at = end % NOISE_LEN;
            self.fed += took as u64;
            n -= took as u64;
            if o != StepOutcome::default() {
                self.fail(&format!("noise changed the state: {o:?}"));
            }
            if faults {
                match self.rng.random_range(0..4096u32) {
                    0 => {
                        self.ev.step(f32::NAN);
                        self.expected.nan += 1;
                        self.fed += 1;
                    }
                    1 => {
                        self.ev.step(f32::NEG_INFINITY);
                        self.expected.infinite += 1;
                        self.fed += 1;
                    }
                    2 => {
                        // Positive x acceleration: saturated, clipped, and
                        // far below the deceleration threshold.
                        self.ev.step(FULL_SCALE_G * 1.5);
                        self.expected.saturated += 1;
                        self.fed += 1;
                    }
                    3 => {
                        let missing = self.rng.random_range(1..=50u32);
                        self.ev.report_gap(missing);
                        self.expected.gaps += 1;
                        self.expected.missing += u64::from(missing);
                    }
                    _ => {}
                }
            }
        }
    }

    /// Feeds one event in blocks cut at random, with its fire command,
    /// gap and faults; returns the union of the outcomes and the events it
    /// started (by the counter).
    fn feed_event(ev: &mut Evaluator<2>, e: &Event, rng: Option<&mut SmallRng>) -> StepOutcome {
        let mut out = StepOutcome::default();
        let mut cuts: Vec<usize> = e.fire_at.into_iter().collect();
        cuts.extend(e.gap_at.map(|(i, _)| i));
        if let Some(rng) = rng {
            for _ in 0..rng.random_range(0..=6) {
                cuts.push(rng.random_range(1..e.samples.len()));
            }
        }
        cuts.push(e.samples.len());
        cuts.sort_unstable();
        cuts.dedup();
        let mut at = 0;
        for c in cuts {
            out |= ev.step_block(&e.samples[at..c]);
            at = c;
            if e.fire_at == Some(c) {
                ev.command_fire();
            }
            if let Some((g, missing)) = e.gap_at
                && g == c
            {
                out |= ev.report_gap(missing);
            }
        }
        out
    }

    fn check_counters(&mut self) {
        let f = *self.ev.faults();
        let want = self.expected.counters();
        if f != want {
            self.fail(&format!("fault counters {f:?}, expected {want:?}"));
        }
        let monotone = f.nan >= self.last.nan
            && f.infinite >= self.last.infinite
            && f.saturated >= self.last.saturated
            && f.gaps >= self.last.gaps
            && f.missing_samples >= self.last.missing_samples
            && self.ev.events() >= self.last_events;
        if !monotone {
            self.fail(&format!(
                "a counter went down (wrapped): {:?} after {:?}",
                f, self.last
            ));
        }
        let e = &self.expected;
        let past =
            [e.nan, e.infinite, e.saturated, e.gaps, e.missing].map(|c| c >= u64::from(u32::MAX));
        let mask = past
            .iter()
            .enumerate()
            .fold(0u8, |m, (i, &p)| m | (u8::from(p) << i));
        if f.saturated_mask() != mask || f.saturated() != (mask != 0) {
            self.fail(&format!(
                "saturation flags {:#07b}, expected {mask:#07b}",
                f.saturated_mask()
            ));
        }
        self.saturation_seen |= f.saturated();
        let events = self.ev.events();
        if events != sat(self.expected.events)
            || self.ev.events_saturated() != (self.expected.events >= u64::from(u32::MAX))
        {
            self.fail(&format!(
                "events {events}, expected {}",
                self.expected.events
            ));
        }
        self.last = f;
        self.last_events = events;
    }

    fn rearm(&mut self) {
        self.check_counters();
        self.ev.reset();
        self.expected = Expected::default();
        self.last = FaultCounters::default();
        self.last_events = 0;
        self.epochs += 1;
        self.longest_epoch = self.longest_epoch.max(self.fed - self.epoch_start);
        self.epoch_start = self.fed;
    }
}

struct Reference {
    print: Vec<u64>,
    events: u32,
    faults: FaultCounters,
}

/// `soak`: a very long run of samples through one evaluator, every
/// event's result and every counter checked.
#[derive(Parser)]
#[command(name = "soak")]
struct Args {
    /// Samples to stream, at least 1e6 (10^10 is 11.6 days of 10 kHz); a
    /// run past 2^32 + 2^26 has a first epoch longer than a u32 counts.
    #[arg(long, default_value = "1e10", value_parser = sample_count)]
    samples: u64,
}

/// A count of samples: a number of at least 10^6, `4.4e9` accepted.
fn sample_count(text: &str) -> Result<u64, String> {
    text.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x >= 1e6)
        .map(|x| x as u64)
        .ok_or_else(|| format!("{text}: a count of at least 1e6"))
}

fn main() -> ExitCode {
    let total = Args::parse().samples;
    let Ok(fresh) = Evaluator::new(&config()) else {
        eprintln!("soak: the configuration is invalid");
        return ExitCode::FAILURE;
    };
    // Uniform noise of +-1 g in steps of 1 mg, from a fixed seed.
    let mut rng = SmallRng::seed_from_u64(0x9E37_79B9_7F4A_7C15);
    let noise: Vec<f32> = (0..NOISE_LEN)
        .map(|_| rng.random_range(0..=2000u32) as f32 / 1000.0 - 1.0)
        .collect();
    let events: Vec<Event> = KINDS.iter().map(|&k| event(k)).collect();

    // The reference of each kind: a fresh evaluator, 1000 samples of noise,
    // the event in one block per segment.
    let mut refs = Vec::new();
    for e in &events {
        let mut ev = fresh.clone();
        ev.step_block(&noise[..1000]);
        let out = Soak::feed_event(&mut ev, e, None);
        let r = Reference {
            print: fingerprint(&ev, out),
            events: ev.events(),
            faults: *ev.faults(),
        };
        let latched = ev.phase() == Phase::Latched;
        let must_fire = matches!(e.kind, Kind::MustFire | Kind::MustFireFaulted);
        if latched != must_fire || r.events != 1 || !ev.travel().is_finite() {
            eprintln!(
                "soak: the reference {:?} is not what it should be: phase {:?}, {} events",
                e.kind,
                ev.phase(),
                r.events
            );
            return ExitCode::FAILURE;
        }
        if must_fire {
            let c = ev.clearance(0).expect("clearance 0");
            println!(
                "soak: reference {:?}: RTTF {:.3} ms (known at step {}), fire at step {}, margin {:.3} ms, degraded {}",
                e.kind,
                c.rttf_s.unwrap_or(f32::NAN) * 1e3,
                c.known_step.unwrap_or(0),
                ev.fire_step().unwrap_or(0),
                c.margin_s.unwrap_or(f32::NAN) * 1e3,
                ev.degraded()
            );
        }
        refs.push(r);
    }

    let mut soak = Soak {
        ev: fresh,
        noise,
        noise_at: 0,
        rng: SmallRng::seed_from_u64(0xD1B5_4A32_D192_ED03),
        expected: Expected::default(),
        last: FaultCounters::default(),
        last_events: 0,
        fed: 0,
        failures: 0,
        saturation_seen: false,
        epochs: 0,
        longest_epoch: 0,
        epoch_start: 0,
    };
    // The first epoch: no latching events, longer than 2^32 samples when
    // the run allows, and the gaps that saturate `missing_samples`.
    let first_epoch = if total >= (1 << 32) + (1 << 26) {
        (1u64 << 32) + (1 << 24)
    } else {
        total / 2
    };
    let spacing = (total / 2000).max(100_000);
    let start = Instant::now();
    let mut count = [0u64; 4];
    let mut next_report = total / 10;
    let mut big_gaps = 0;
    let mut k = 0usize;
    while soak.fed < total && soak.failures == 0 {
        let in_first = soak.fed < first_epoch;
        let stretch = soak
            .rng
            .random_range(spacing / 2..=spacing * 3 / 2)
            .min(total - soak.fed);
        soak.noise(stretch, true);
        if in_first && big_gaps < 3 && soak.fed > first_epoch / 4 * (big_gaps + 1) {
            // 3 * 2^31 missing samples: past u32::MAX on the second.
            soak.ev.report_gap(1 << 31);
            soak.expected.gaps += 1;
            soak.expected.missing += 1 << 31;
            big_gaps += 1;
        }
        if soak.fed >= total {
            break;
        }
        // Kinds: in the first epoch only those that re-arm by themselves.
        let kind = if soak.fed < first_epoch {
            [2, 3][k % 2]
        } else {
            k % 4
        };
        k += 1;
        let e = &events[kind];
        let before = (*soak.ev.faults(), soak.ev.events());
        let out = Soak::feed_event(&mut soak.ev, e, Some(&mut soak.rng));
        soak.fed += e.samples.len() as u64;
        count[kind] += 1;
        let r = &refs[kind];
        let print = fingerprint(&soak.ev, out);
        if print != r.print {
            soak.fail(&format!(
                "{:?} #{} differs from the reference:\n  got  {print:?}\n  want {:?}",
                e.kind, count[kind], r.print
            ));
        }
        if !soak.ev.travel().is_finite() || !soak.ev.delta_v().is_finite() {
            soak.fail("travel or dv not finite");
        }
        // The event's own counts, as the reference counted them.
        soak.expected.events += u64::from(r.events);
        soak.expected.nan += u64::from(r.faults.nan);
        soak.expected.saturated += u64::from(r.faults.saturated);
        soak.expected.gaps += u64::from(r.faults.gaps);
        soak.expected.missing += u64::from(r.faults.missing_samples);
        let after = (*soak.ev.faults(), soak.ev.events());
        if after.1 < before.1 {
            soak.fail("the event counter went down");
        }
        soak.check_counters();
        if soak.ev.phase() == Phase::Latched {
            soak.rearm();
        }
        if soak.fed >= next_report {
            let secs = start.elapsed().as_secs_f64();
            println!(
                "soak: {:.2e} samples ({:.1} days of 10 kHz), {} events, {:.1} s, {:.2} ns/sample",
                soak.fed as f64,
                soak.fed as f64 / f64::from(RATE_HZ) / 86_400.0,
                count.iter().sum::<u64>(),
                secs,
                secs * 1e9 / soak.fed as f64
            );
            next_report += total / 10;
        }
    }
    soak.check_counters();
    soak.longest_epoch = soak.longest_epoch.max(soak.fed - soak.epoch_start);
    let secs = start.elapsed().as_secs_f64();
    println!(
        "soak: {} samples ({:.2} days of 10 kHz; u32 holds {}) in {secs:.1} s ({:.2} ns/sample)",
        soak.fed,
        soak.fed as f64 / f64::from(RATE_HZ) / 86_400.0,
        u32::MAX,
        secs * 1e9 / soak.fed as f64
    );
    println!(
        "soak: events: {} must-fire, {} must-fire with gap/NaN/saturation, {} no-fire, {} misuse; every one identical to its reference",
        count[0], count[1], count[2], count[3]
    );
    println!(
        "soak: {} re-arms (reset after a latched event); longest epoch without reset {} samples; counter saturation {} and reported",
        soak.epochs,
        soak.longest_epoch,
        if soak.saturation_seen {
            "reached"
        } else {
            "not reached"
        }
    );
    let enough = soak.saturation_seen || total < (1 << 32);
    if soak.failures == 0 && enough {
        println!("soak: ok");
        ExitCode::SUCCESS
    } else {
        if !enough {
            eprintln!("soak: FAILED: the saturation of missing_samples was never seen");
        }
        println!("soak: FAILED ({} failures)", soak.failures);
        ExitCode::FAILURE
    }
}
