//! The streaming evaluator: samples in, travel, RTTF and fire flags out.

use crate::config::{Config, ConfigError, TimeOrigin};
use crate::faults::{FaultCounters, SampleFault};
use crate::kinematics::{Kinematics, Segment};
use crate::occupant::RestrainedOccupant;
use crate::predictor::{Horizon, Projection};

/// Sentinel for "no step yet" in step fields.
const NO_STEP: u32 = u32::MAX;

/// Where the evaluator is in its event cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Waiting for the first sample ([`TimeOrigin::FirstSample`]).
    AwaitingFirstSample,
    /// Waiting for the deceleration to cross the event threshold.
    Armed,
    /// Over the threshold, inside the debounce time; kinematics run from the
    /// first sample over the threshold, which becomes time zero if the
    /// debounce completes.
    Debouncing,
    /// In an event: time runs from time zero.
    InEvent,
    /// An event ended having reached at least one clearance; results are
    /// latched until [`Evaluator::reset`].
    Latched,
}

/// What one step changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepOutcome {
    /// Bit `i` set: clearance `i` was reached in this step (its RTTF became
    /// known), by the configured occupant's travel (the belted one when a
    /// restraint is configured, else free flight).
    pub reached: u8,
    /// Bit `i` set: the reference predictor raised fire-required for clearance `i`.
    pub fire_required: u8,
    /// An event started in this step (time zero is known).
    pub event_started: bool,
    /// The event ended in this step.
    pub event_ended: bool,
}

impl core::ops::BitOrAssign for StepOutcome {
    /// The union of two outcomes (what a block of steps changed).
    #[inline]
    fn bitor_assign(&mut self, o: Self) {
        self.reached |= o.reached;
        self.fire_required |= o.fire_required;
        self.event_started |= o.event_started;
        self.event_ended |= o.event_ended;
    }
}

impl core::ops::BitOr for StepOutcome {
    type Output = Self;
    /// The union of two outcomes.
    #[inline]
    fn bitor(mut self, o: Self) -> Self {
        self |= o;
        self
    }
}

/// The event-end rule for one step of `n` samples at deceleration `d`: a
/// step at or over the threshold makes the event active and restarts the
/// quiet count; below it, once active, the quiet count grows by `n`
/// (saturating). Returns whether it reached `quiet_n`: the event ends
/// (the count stays below `quiet_n` until then, so one-sample steps never
/// get near `u32::MAX`).
#[inline(always)]
fn count_quiet(
    d: f32,
    threshold: f32,
    n: u32,
    quiet_n: u32,
    active: &mut bool,
    run: &mut u32,
) -> bool {
    if d >= threshold {
        *active = true;
        *run = 0;
        false
    } else if *active {
        *run = if n == 1 {
            run.wrapping_add(1)
        } else {
            run.saturating_add(n)
        };
        *run >= quiet_n
    } else {
        false
    }
}

/// Result for one clearance of the current (or latched) event.
///
/// The requirement (`t_clearance_s`, `rttf_s`, `known_step`, `margin_s`,
/// `contact_velocity_mps`) is the configured occupant's: the belted
/// occupant's travel when [`Config::occupant`] is set, else the unbelted
/// occupant's free flight. The free-flight crossing is reported beside it
/// (`free_flight_t_s`, equal to `t_clearance_s` without a restraint), and the
/// reference predictor (`fire_required_step`) always projects free flight
/// (docs/core.md, "The occupant").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClearanceResult {
    /// The clearance, m.
    pub clearance_m: f32,
    /// Time the configured occupant's travel reached the clearance, s from
    /// time zero, solved inside the sample interval; `None` while not
    /// reached.
    pub t_clearance_s: Option<f32>,
    /// Required time to fire, `t_clearance - inflation`, s from time zero
    /// (negative when the bag could not be in time even if fired at zero).
    pub rttf_s: Option<f32>,
    /// Step (sample index from time zero) at which the RTTF became known.
    pub known_step: Option<u32>,
    /// Step at which the reference predictor first required fire.
    pub fire_required_step: Option<u32>,
    /// `rttf - t_fire`, s, once both are known; negative is late.
    pub margin_s: Option<f32>,
    /// The occupant's velocity relative to the vehicle when it reached the
    /// clearance, m/s (the speed it meets the deployed bag at); `None` while
    /// not reached.
    pub contact_velocity_mps: Option<f32>,
    /// Time the unbelted occupant's free flight reached the clearance, s
    /// from time zero; `None` while not reached. Without a restraint it is
    /// `t_clearance_s`.
    pub free_flight_t_s: Option<f32>,
    /// Free flight's required time to fire, `free_flight_t_s - inflation`, s.
    pub free_flight_rttf_s: Option<f32>,
    /// Step at which the free flight's RTTF became known.
    pub free_flight_known_step: Option<u32>,
}

/// Streaming RTTF evaluator for up to `N` clearances (`N` at most 8).
///
/// Feed one sample per sample period with [`Evaluator::step`] (or a block
/// with [`Evaluator::step_block`]: the result is bit-identical however the
/// stream is cut). O(1) time and fixed memory per sample, no allocation and
/// no panic on any input: non-finite and saturated samples and reported gaps
/// are counted in [`FaultCounters`] and mark the event degraded.
// Independent flags of the event cycle, each a byte: a bit field would add
// masking to the step.
#[allow(clippy::struct_excessive_bools)]
#[derive(Clone, Debug)]
pub struct Evaluator<const N: usize> {
    // Parameters derived once from the configuration.
    period: f32,
    to_decel: f32,
    /// The inflation time (`horizon.tf`, s) and the predictor's factors of it.
    horizon: Horizon,
    full_scale: f32,
    v0: f32,
    threshold: f32,
    gate: f32,
    quiet_n: u32,
    max_n: u32,
    debounce_n: u16,
    clearances: [f32; N],
    /// Bit `i` set for each clearance in use.
    all: u8,
    has_v0: bool,
    origin: TimeOrigin,
    // Running state.
    phase: Phase,
    active: bool,
    degraded: bool,
    /// The sample being conditioned is faulty and begins an event (or its
    /// debounce): `begin` keeps the event degraded.
    begins_degraded: bool,
    reached: u8,
    flagged: u8,
    step: u32,
    run: u32,
    /// The smallest clearance not reached yet (infinite when all are), m.
    next_clearance: f32,
    kin: Kinematics,
    t_cross: [f32; N],
    known_step: [u32; N],
    flag_step: [u32; N],
    fire_step: u32,
    events: u32,
    faults: FaultCounters,
    /// Relative velocity at each free-flight crossing, m/s.
    v_cross: [f32; N],
    /// The belted occupant, streamed with the kinematics when a restraint
    /// is configured: reset, stepped and held where they are.
    occupant: Option<RestrainedOccupant<N>>,
    /// Clearances the belted occupant has reached, as its mask was last seen.
    belted_reached: u8,
    /// Step at which each belted crossing became known.
    belted_step: [u32; N],
}

/// Largest deceleration magnitude the evaluator integrates, m/s^2 (about
/// 102 000 g, far beyond any crash accelerometer): a finite sample beyond
/// it, whatever the configured full scale, counts as saturated and is
/// clipped, so that no finite input can overflow the integrals (a corrupt
/// `-1e38 g` sample would otherwise make `dv` and `s` infinite for the rest
/// of the event, unflagged).
pub const MAX_DECEL_MPS2: f32 = 1.0e6;

/// The full scale the evaluator applies, in the input unit: the configured
/// one, or less where [`MAX_DECEL_MPS2`] is reached first.
fn effective_full_scale(configured: f32, to_decel: f32) -> f32 {
    let limit = MAX_DECEL_MPS2 / libm::fabsf(to_decel);
    if configured < limit {
        configured
    } else {
        limit
    }
}

fn steps(duration_s: f32, period_s: f32) -> u32 {
    let n = duration_s / period_s + 0.5;
    if n >= u32::MAX as f32 {
        u32::MAX
    } else {
        n as u32
    }
}

impl<const N: usize> Evaluator<N> {
    const CAPACITY_OK: () = assert!(
        N >= 1 && N <= crate::config::MAX_CLEARANCES,
        "an evaluator holds 1 to MAX_CLEARANCES (8) clearances"
    );

    /// Validates `config` and builds an evaluator waiting for its first sample.
    ///
    /// ```
    /// use rttf_core::{Config, ConfigError, Evaluator};
    /// assert!(Evaluator::new(&Config::<1>::new(1.0e-4)).is_ok());
    /// // 10 Hz is below the 1 kHz the evaluator accepts: a typed error.
    /// let e = Evaluator::new(&Config::<1>::new(0.1)).unwrap_err();
    /// assert_eq!(e, ConfigError::SamplePeriod);
    /// ```
    pub fn new(config: &Config<N>) -> Result<Self, ConfigError> {
        let () = Self::CAPACITY_OK;
        config.validate()?;
        let t = config.sample_period_s;
        let mut clearances = [0.0; N];
        let n = config.clearance_count.min(N);
        clearances[..n].copy_from_slice(&config.clearances_m[..n]);
        let occupant = match &config.occupant {
            Some(r) => Some(RestrainedOccupant::new(
                r,
                t,
                &clearances[..n],
                config.impact_speed_mps,
            )?),
            None => None,
        };
        let mut ev = Self {
            period: t,
            to_decel: config.deceleration_factor(),
            horizon: Horizon::new(config.inflation_s),
            full_scale: effective_full_scale(config.full_scale, config.deceleration_factor()),
            v0: config.impact_speed_mps.unwrap_or(0.0),
            threshold: config.event_threshold_mps2,
            gate: config.fire_gate_mps,
            debounce_n: steps(config.debounce_s, t).clamp(1, u32::from(u16::MAX)) as u16,
            quiet_n: steps(config.end_quiet_s, t).max(1),
            max_n: steps(config.max_event_s, t).max(1),
            clearances,
            all: if n >= 8 { 0xFF } else { (1u8 << n) - 1 },
            has_v0: config.impact_speed_mps.is_some(),
            origin: config.origin,
            phase: Phase::Armed,
            active: false,
            degraded: false,
            begins_degraded: false,
            reached: 0,
            flagged: 0,
            step: 0,
            run: 0,
            next_clearance: f32::INFINITY,
            kin: Kinematics::at_rest(0.0),
            t_cross: [0.0; N],
            known_step: [NO_STEP; N],
            flag_step: [NO_STEP; N],
            fire_step: NO_STEP,
            events: 0,
            faults: FaultCounters::default(),
            v_cross: [0.0; N],
            occupant,
            belted_reached: 0,
            belted_step: [NO_STEP; N],
        };
        ev.reset();
        Ok(ev)
    }

    /// Forgets the event and the fault counters; waits for the first sample
    /// (or the threshold, as configured).
    pub fn reset(&mut self) {
        self.faults = FaultCounters::default();
        self.events = 0;
        self.clear_event();
        self.phase = match self.origin {
            TimeOrigin::FirstSample => Phase::AwaitingFirstSample,
            TimeOrigin::Threshold => Phase::Armed,
        };
    }

    #[cold]
    fn clear_event(&mut self) {
        self.phase = Phase::Armed;
        self.active = false;
        self.degraded = false;
        self.reached = 0;
        self.flagged = 0;
        self.step = 0;
        self.run = 0;
        self.next_clearance = self.lowest_pending(self.all);
        self.kin = Kinematics::at_rest(0.0);
        self.known_step = [NO_STEP; N];
        self.flag_step = [NO_STEP; N];
        self.fire_step = NO_STEP;
        if let Some(o) = &mut self.occupant {
            o.reset(0.0);
        }
        self.belted_reached = 0;
        self.belted_step = [NO_STEP; N];
    }

    /// How [`Evaluator::step`] (and [`Evaluator::step_block`]) treats
    /// `sample`: [`SampleFault::NonFinite`] for NaN or infinite (held as the
    /// last deceleration), else [`SampleFault::Saturated`] for a magnitude
    /// at or beyond the full scale the evaluator applies (the configured
    /// one, or less where [`MAX_DECEL_MPS2`] comes first; clipped to it),
    /// else `None`. The step applies this very test, and counts the fault
    /// it finds in [`FaultCounters`].
    ///
    /// It depends on the configuration alone, not on the state nor on the
    /// counters. A caller that reports every faulty sample (the C
    /// interface's warnings) asks here: a counter changing tells only while
    /// it is below `u32::MAX`, where it stops (see
    /// [`FaultCounters::saturated`]).
    ///
    /// ```
    /// use rttf_core::{Config, Evaluator, SampleFault};
    /// // 100 g full scale, samples in g.
    /// let ev = Evaluator::new(&Config::<1>::new(1.0e-4).with_full_scale(100.0)).unwrap();
    /// assert_eq!(ev.sample_fault(f32::NAN), Some(SampleFault::NonFinite));
    /// assert_eq!(ev.sample_fault(-100.0), Some(SampleFault::Saturated));
    /// assert_eq!(ev.sample_fault(-99.9), None);
    /// ```
    #[inline(always)]
    pub fn sample_fault(&self, sample: f32) -> Option<SampleFault> {
        if !sample.is_finite() {
            Some(SampleFault::NonFinite)
        } else if libm::fabsf(sample) >= self.full_scale {
            Some(SampleFault::Saturated)
        } else {
            None
        }
    }

    /// Converts a raw sample to deceleration (m/s^2), counting faults
    /// ([`Evaluator::sample_fault`]). A non-finite sample is replaced by the
    /// last deceleration (a hold); a sample at or beyond full scale is
    /// clipped to it.
    #[inline(always)]
    fn condition(&mut self, sample: f32) -> f32 {
        let mut x = sample;
        match self.sample_fault(sample) {
            None => {}
            Some(SampleFault::NonFinite) => {
                self.faults.record_non_finite(sample);
                self.degraded = true;
                self.note_begin(self.kin.decel);
                return self.kin.decel;
            }
            Some(SampleFault::Saturated) => {
                self.faults.saturated = self.faults.saturated.saturating_add(1);
                self.degraded = true;
                x = self.full_scale.copysign(x);
                self.note_begin(x * self.to_decel);
            }
        }
        x * self.to_decel
    }

    /// Notes whether a faulty sample, conditioned to `d`, is the one that
    /// begins an event (the first sample, or the first over the threshold
    /// while armed: what `advance` does with `d`), so that `begin` keeps
    /// the event it begins degraded.
    #[cold]
    #[inline(never)]
    fn note_begin(&mut self, d: f32) {
        self.begins_degraded = match self.phase {
            Phase::AwaitingFirstSample => true,
            Phase::Armed => d >= self.threshold,
            _ => false,
        };
    }

    /// Feeds one acceleration sample (input unit and sign as configured).
    ///
    /// ```
    /// use rttf_core::{Config, Evaluator};
    /// // A 20 g square wave at 10 kHz (SAE J211: deceleration negative):
    /// // s = A t^2 / 2 reaches 127 mm at t = 35.99 ms, between steps 359
    /// // and 360, so the RTTF (t - 30 ms) is known at step 360.
    /// let mut ev = Evaluator::new(&Config::<1>::new(1.0e-4)).unwrap();
    /// let mut known = None;
    /// for k in 0..600 {
    ///     if ev.step(-20.0).reached & 1 != 0 {
    ///         known = Some(k);
    ///     }
    /// }
    /// assert_eq!(known, Some(360));
    /// let r = ev.clearance(0).unwrap();
    /// assert_eq!(r.known_step, Some(360));
    /// assert!((r.rttf_s.unwrap() - 0.005_987).abs() < 1e-5);
    /// ```
    #[inline]
    pub fn step(&mut self, sample: f32) -> StepOutcome {
        let d = self.condition(sample);
        self.advance(d, 1)
    }

    /// Feeds a block of samples; returns the union of their outcomes.
    ///
    /// Bit-identical to calling [`Evaluator::step`] on each sample (the
    /// property tests hold it to that), but faster: inside an event, clean
    /// samples run through a loop that keeps the kinematics in registers.
    ///
    /// ```
    /// use rttf_core::{Config, Evaluator};
    /// let config = Config::<1>::new(1.0e-4);
    /// let samples = [-20.0_f32; 600];
    /// let (mut one, mut block) = (Evaluator::new(&config).unwrap(), Evaluator::new(&config).unwrap());
    /// for &x in &samples {
    ///     one.step(x);
    /// }
    /// // However the stream is cut, e.g. as a firmware drains its queue.
    /// for chunk in samples.chunks(64) {
    ///     block.step_block(chunk);
    /// }
    /// assert_eq!(one.clearance(0), block.clearance(0));
    /// assert_eq!(one.kinematics(), block.kinematics());
    /// ```
    pub fn step_block(&mut self, samples: &[f32]) -> StepOutcome {
        let mut out = StepOutcome::default();
        let mut rest = samples;
        // The belted occupant is stepped sample by sample (`step`); the fast
        // path is free flight's.
        let fast = self.occupant.is_none();
        while let Some((&x, tail)) = rest.split_first() {
            if fast && self.phase == Phase::InEvent {
                let done = self.run_in_event(rest, &mut out);
                rest = &rest[done.min(rest.len())..];
                if done > 0 {
                    continue;
                }
            }
            out |= self.step(x);
            rest = tail;
        }
        out
    }

    /// The in-event fast path of [`Evaluator::step_block`]: the same
    /// arithmetic as `step` for finite, unsaturated samples, with the running
    /// state in locals. Returns how many samples it consumed; it stops before
    /// a sample that needs the general path (fault, saturation) and after the
    /// event ends.
    #[inline(always)]
    fn run_in_event(&mut self, samples: &[f32], out: &mut StepOutcome) -> usize {
        // Parameters in locals: the optimiser keeps them in registers and
        // hoists what depends on them alone (such as `h^2`) out of the loop.
        let (period, to_decel, full_scale) = (self.period, self.to_decel, self.full_scale);
        let (threshold, gate, quiet_n, max_n) =
            (self.threshold, self.gate, self.quiet_n, self.max_n);
        let mut kin = self.kin;
        let mut step = self.step;
        let mut run = self.run;
        let mut active = self.active;
        let mut next_clearance = self.next_clearance;
        // The predictor's gate, or infinity once every clearance is flagged:
        // one comparison a sample either way.
        let watch = |ev: &Self| {
            if ev.flagged == ev.all {
                f32::INFINITY
            } else {
                gate
            }
        };
        let mut gate_watch = watch(self);
        // The event ends at `max_n` at the latest: no more samples than that.
        let room = max_n.saturating_sub(step) as usize;
        let samples = samples.get(..room).unwrap_or(samples);
        let mut consumed = samples.len();
        for (i, &x) in samples.iter().enumerate() {
            // Not NaN, not infinite, below full scale: else the general path.
            // In one comparison, exactly `self.sample_fault(x).is_some()`
            // (NaN compares false, and `full_scale` is never NaN).
            if !(x.abs() < full_scale) {
                consumed = i;
                break;
            }
            let d = x * to_decel;
            let step_a = step;
            let seg = kin.advance(d, period);
            step += 1;
            if kin.travel >= next_clearance || kin.delta_v > gate_watch {
                self.kin = kin;
                self.step = step;
                if kin.travel >= next_clearance {
                    self.record_crossings(seg.s_a, seg.dv_a, seg.d_a, d, kin.travel, step_a, out);
                    next_clearance = self.next_clearance;
                }
                if kin.delta_v > gate_watch {
                    self.predict(d, out);
                    gate_watch = watch(self);
                }
            }
            if count_quiet(d, threshold, 1, quiet_n, &mut active, &mut run) {
                consumed = i + 1;
                break;
            }
        }
        self.kin = kin;
        self.step = step;
        self.run = run;
        self.active = active;
        if run >= quiet_n || step >= max_n {
            self.end_event(out);
        }
        consumed
    }

    /// Reports `missing` samples lost before the next one (an overrun or a
    /// dropped frame). Time advances over the gap with the last deceleration
    /// held, the gap is counted, and the event is marked degraded.
    ///
    /// ```
    /// use rttf_core::{Config, Evaluator};
    /// let mut ev = Evaluator::new(&Config::<1>::new(1.0e-4)).unwrap();
    /// for _ in 0..100 {
    ///     ev.step(-20.0);
    /// }
    /// ev.report_gap(10); // 10 samples lost: held at the last 20 g
    /// assert_eq!(ev.step_index(), 109);
    /// assert_eq!((ev.faults().gaps, ev.faults().missing_samples), (1, 10));
    /// assert!(ev.degraded());
    /// ```
    pub fn report_gap(&mut self, missing: u32) -> StepOutcome {
        if missing == 0 {
            return StepOutcome::default();
        }
        self.faults.gaps = self.faults.gaps.saturating_add(1);
        self.faults.missing_samples = self.faults.missing_samples.saturating_add(missing);
        self.degraded = true;
        match self.phase {
            Phase::InEvent => {
                let d = self.kin.decel;
                self.advance(d, missing)
            }
            Phase::Debouncing => {
                // A gap breaks the debounce run: start over.
                self.clear_event();
                StepOutcome::default()
            }
            _ => StepOutcome::default(),
        }
    }

    /// Advances by `n` sample periods to deceleration `d` (m/s^2).
    #[inline(always)]
    fn advance(&mut self, d: f32, n: u32) -> StepOutcome {
        let mut out = StepOutcome::default();
        match self.phase {
            Phase::InEvent => {}
            Phase::AwaitingFirstSample => {
                self.begin(d, Phase::InEvent);
                self.active = d >= self.threshold;
                out.event_started = true;
                self.events = self.events.saturating_add(1);
                return out;
            }
            Phase::Armed => {
                if d >= self.threshold {
                    self.begin(d, Phase::Debouncing);
                    self.run = 1;
                    if self.run >= u32::from(self.debounce_n) {
                        self.start_event(&mut out);
                    }
                } else {
                    self.kin.decel = d;
                }
                return out;
            }
            Phase::Debouncing => {
                if d < self.threshold {
                    self.clear_event();
                    self.kin.decel = d;
                    return out;
                }
                self.run += 1;
                self.integrate(d, n, &mut out);
                if self.run >= u32::from(self.debounce_n) {
                    self.start_event(&mut out);
                }
                return out;
            }
            Phase::Latched => return out,
        }
        self.integrate(d, n, &mut out);
        // Event end: quiet after the event was active, or too long.
        let quiet = count_quiet(
            d,
            self.threshold,
            n,
            self.quiet_n,
            &mut self.active,
            &mut self.run,
        );
        if quiet || self.step >= self.max_n {
            self.end_event(&mut out);
        }
        out
    }

    #[cold]
    fn begin(&mut self, d: f32, phase: Phase) {
        let degraded = core::mem::take(&mut self.begins_degraded);
        self.clear_event();
        self.degraded = degraded;
        self.phase = phase;
        self.kin = Kinematics::at_rest(d);
        if let Some(o) = &mut self.occupant {
            o.reset(d);
        }
    }

    #[cold]
    fn start_event(&mut self, out: &mut StepOutcome) {
        self.phase = Phase::InEvent;
        self.active = true;
        self.run = 0;
        self.events = self.events.saturating_add(1);
        out.event_started = true;
    }

    #[cold]
    fn end_event(&mut self, out: &mut StepOutcome) {
        out.event_ended = true;
        if self.reached != 0 {
            self.phase = Phase::Latched;
        } else {
            // The fault counters run across events (clear_event keeps them).
            let d = self.kin.decel;
            self.clear_event();
            self.kin.decel = d;
        }
    }

    /// Integrates one segment of `n` periods and updates crossings and flags.
    #[inline(always)]
    fn integrate(&mut self, d: f32, n: u32, out: &mut StepOutcome) {
        let h = if n == 1 {
            self.period
        } else {
            self.period * n as f32
        };
        let step_a = self.step;
        let seg: Segment = self.kin.advance(d, h);
        // One period cannot overflow: in an event `step < max_n <= u32::MAX`
        // (the event ends at `max_n`), while debouncing `step < 2^16`. A gap
        // of any length saturates.
        self.step = if n == 1 {
            self.step.wrapping_add(1)
        } else {
            self.step.saturating_add(n)
        };
        let (s, dv, step) = (self.kin.travel, self.kin.delta_v, self.step);
        if s >= self.next_clearance {
            self.record_crossings(seg.s_a, seg.dv_a, seg.d_a, d, s, step_a, out);
        }
        if let Some(o) = &mut self.occupant {
            // The same segment: `d` is conditioned, and over a gap (`n > 1`)
            // it is the last deceleration, which `hold` holds. A step is the
            // occupant's with what this one has computed: `d` conditioned
            // as the occupant would, the vehicle's velocity change (the
            // same trapezoid) and the step count.
            let solved = if n == 1 {
                o.follow(d, dv, step)
            } else {
                o.hold(n);
                true
            };
            // The belted mask changes only where a crossing was solved.
            if solved && o.reached_mask() != self.belted_reached {
                self.record_belted(out);
            }
        }
        // The kinematics as locals (the occupant's out-of-line calls would
        // otherwise have them reloaded).
        if self.flagged != self.all && dv > self.gate {
            self.predict_from(s, dv, step, d, out);
        }
    }

    /// Notes the belted crossings that became known in this step.
    #[cold]
    #[inline(never)]
    fn record_belted(&mut self, out: &mut StepOutcome) {
        let mask = self
            .occupant
            .as_ref()
            .map_or(0, RestrainedOccupant::reached_mask);
        let new = mask & !self.belted_reached;
        for (i, step) in self.belted_step.iter_mut().enumerate() {
            if new & (1 << i) != 0 {
                *step = self.step;
            }
        }
        self.belted_reached = mask;
        out.reached |= new;
    }

    /// The reference predictor ([`crate::predictor`]), once the gate is open.
    #[inline]
    fn predict(&mut self, d: f32, out: &mut StepOutcome) {
        self.predict_from(self.kin.travel, self.kin.delta_v, self.step, d, out);
    }

    /// [`Self::predict`] from the travel `s` (m), velocity change `dv`
    /// (m/s) and step count `step` of the current kinematics.
    #[inline(always)]
    fn predict_from(&mut self, s: f32, dv: f32, step: u32, d: f32, out: &mut StepOutcome) {
        let t = step as f32 * self.period;
        let p = Projection::over(s, dv, d, t, self.horizon);
        for i in 0..self.clearance_count().min(N) {
            let bit = 1u8 << i;
            let delta = self.clearances[i];
            if self.flagged & bit == 0 && (p.reaches(delta) || s >= delta) {
                self.flagged |= bit;
                self.flag_step[i] = step;
                out.fire_required |= bit;
            }
        }
    }

    fn lowest_pending(&self, pending: u8) -> f32 {
        let mut lowest = f32::INFINITY;
        for i in 0..self.clearance_count().min(N) {
            if pending & (1 << i) != 0 {
                lowest = lowest.min(self.clearances[i]);
            }
        }
        lowest
    }

    #[cold]
    // The segment as scalars: they travel in FPU registers, so the hot path
    // spills nothing for this rarely taken call (measured on Cortex-M4F).
    // The segment's length is one period unless a gap was reported, which
    // `step - step_a` tells.
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn record_crossings(
        &mut self,
        s_a: f32,
        dv_a: f32,
        d_a: f32,
        d_b: f32,
        s_b: f32,
        step_a: u32,
        out: &mut StepOutcome,
    ) {
        let h = self.period * self.step.wrapping_sub(step_a) as f32;
        let seg = Segment {
            s_a,
            dv_a,
            d_a,
            d_b,
            h,
        };
        let t_a = step_a as f32 * self.period;
        for i in 0..self.clearance_count().min(N) {
            let bit = 1u8 << i;
            let delta = self.clearances[i];
            if self.reached & bit == 0 && s_b >= delta {
                let tau = if seg.s_a >= delta {
                    0.0
                } else {
                    seg.crossing(delta, s_b)
                };
                self.t_cross[i] = t_a + tau;
                self.v_cross[i] = seg.rate_at(tau, (d_b - d_a) / h);
                self.known_step[i] = self.step;
                self.reached |= bit;
                if self.occupant.is_none() {
                    out.reached |= bit;
                }
            }
        }
        self.next_clearance = self.lowest_pending(!self.reached & self.all);
    }

    /// Records the sensing algorithm's fire command at the current step.
    /// Only the first command of an event counts. Returns `false` (and
    /// records nothing) outside an event: before time zero there is no time
    /// to measure the fire against.
    ///
    /// ```
    /// use rttf_core::{Config, Evaluator};
    /// let mut ev = Evaluator::new(&Config::<1>::new(1.0e-4)).unwrap();
    /// for k in 0..600 {
    ///     ev.step(-20.0);
    ///     if k == 100 {
    ///         assert!(ev.command_fire()); // at step 100: 10 ms
    ///     }
    /// }
    /// assert_eq!(ev.fire_step(), Some(100));
    /// // The margin is RTTF - fire time: 5.99 ms - 10 ms, late.
    /// let margin = ev.clearance(0).unwrap().margin_s.unwrap();
    /// assert!((margin + 0.004_013).abs() < 1e-5);
    /// ```
    pub fn command_fire(&mut self) -> bool {
        match self.phase {
            Phase::InEvent | Phase::Latched => {
                if self.fire_step == NO_STEP {
                    self.fire_step = self.step;
                }
                true
            }
            _ => false,
        }
    }

    /// The phase of the event cycle.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Sample index from time zero of the last sample, 0 at time zero.
    pub fn step_index(&self) -> u32 {
        self.step
    }

    /// Time of the last sample from time zero, s.
    pub fn time_s(&self) -> f32 {
        self.step as f32 * self.period
    }

    /// Sample period, s.
    pub fn sample_period_s(&self) -> f32 {
        self.period
    }

    /// Kinematics of the current event (zero outside one).
    pub fn kinematics(&self) -> &Kinematics {
        &self.kin
    }

    /// Velocity change since time zero, m/s.
    pub fn delta_v(&self) -> f32 {
        self.kin.delta_v
    }

    /// Unbelted occupant travel relative to the vehicle since time zero, m.
    pub fn travel(&self) -> f32 {
        self.kin.travel
    }

    /// Travel rate (the occupant's speed relative to the vehicle), m/s.
    pub fn travel_rate(&self) -> f32 {
        self.kin.delta_v
    }

    /// Vehicle displacement since time zero, m, when the impact speed is set:
    /// `x = v0 t - s` (the crush against a rigid barrier).
    pub fn vehicle_displacement(&self) -> Option<f32> {
        self.has_v0
            .then(|| self.v0 * self.time_s() - self.kin.travel)
    }

    /// Number of clearances evaluated.
    pub fn clearance_count(&self) -> usize {
        self.all.count_ones() as usize
    }

    /// Result for clearance `i` (in configuration order); `None` past the end.
    pub fn clearance(&self, i: usize) -> Option<ClearanceResult> {
        if i >= self.clearance_count() || i >= N {
            return None;
        }
        let bit = 1u8 << i;
        let free = (self.reached & bit != 0).then_some(self.t_cross[i]);
        let (t, velocity, known) = match &self.occupant {
            Some(o) => {
                let c = o.crossing(i);
                (
                    c.and_then(|c| c.t_s),
                    c.and_then(|c| c.velocity_mps),
                    self.belted_step[i],
                )
            }
            None => (free, free.map(|_| self.v_cross[i]), self.known_step[i]),
        };
        let rttf = t.map(|t| t - self.horizon.tf);
        let fire = (self.fire_step != NO_STEP).then_some(self.fire_step as f32 * self.period);
        Some(ClearanceResult {
            clearance_m: self.clearances[i],
            t_clearance_s: t,
            rttf_s: rttf,
            known_step: (known != NO_STEP).then_some(known),
            fire_required_step: (self.flag_step[i] != NO_STEP).then_some(self.flag_step[i]),
            margin_s: match (rttf, fire) {
                (Some(r), Some(f)) => Some(r - f),
                _ => None,
            },
            contact_velocity_mps: velocity,
            free_flight_t_s: free,
            free_flight_rttf_s: free.map(|t| t - self.horizon.tf),
            free_flight_known_step: (self.known_step[i] != NO_STEP).then_some(self.known_step[i]),
        })
    }

    /// Whether the reference predictor requires fire for any clearance.
    pub fn fire_required(&self) -> bool {
        self.flagged != 0
    }

    /// Step of the caller's fire command, if one was given in this event.
    pub fn fire_step(&self) -> Option<u32> {
        (self.fire_step != NO_STEP).then_some(self.fire_step)
    }

    /// Bit `i` set when clearance `i` has been reached by the configured
    /// occupant (the belted one when a restraint is configured).
    pub fn reached_mask(&self) -> u8 {
        if self.occupant.is_some() {
            self.belted_reached
        } else {
            self.reached
        }
    }

    /// Bit `i` set when clearance `i` has been reached by the free flight
    /// (what the event's latch follows: docs/core.md).
    pub fn free_flight_reached_mask(&self) -> u8 {
        self.reached
    }

    /// The belted occupant of the current event, when a restraint is
    /// configured: its travel, deceleration (the model's chest estimate),
    /// peak, contact, release and ridedown efficiency, from the event's time
    /// zero (at rest outside an event).
    pub fn occupant(&self) -> Option<&RestrainedOccupant<N>> {
        self.occupant.as_ref()
    }

    /// Bit `i` set when the reference predictor requires fire for clearance `i`.
    pub fn fire_required_mask(&self) -> u8 {
        self.flagged
    }

    /// Fault counters since construction or [`Evaluator::reset`].
    pub fn faults(&self) -> &FaultCounters {
        &self.faults
    }

    /// Whether a fault (non-finite or saturated sample, gap) touched this event.
    pub fn degraded(&self) -> bool {
        self.degraded
    }

    /// Whether [`Evaluator::events`] has saturated at `u32::MAX` (stopped
    /// counting; see also [`FaultCounters::saturated`]).
    pub fn events_saturated(&self) -> bool {
        self.events == u32::MAX
    }

    /// Events started since construction or reset (saturating at
    /// `u32::MAX`: see [`Evaluator::events_saturated`]).
    pub fn events(&self) -> u32 {
        self.events
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{AccelUnit, SignConvention};
    use SampleFault::{NonFinite, Saturated};
    use proptest::prelude::*;

    /// The counters of sample faults saturated.
    fn full() -> FaultCounters {
        FaultCounters {
            nan: u32::MAX,
            infinite: u32::MAX,
            saturated: u32::MAX,
            ..FaultCounters::default()
        }
    }

    /// At saturated counters a fault no longer moves its counter (so no
    /// caller can tell it from a change), while the step still holds or
    /// clips the sample as `sample_fault` classifies it.
    #[test]
    fn saturated_counters_stop_but_the_classification_does_not() {
        let config = Config::<1>::new(1.0e-4).with_full_scale(100.0);
        let mut ev = Evaluator::new(&config).unwrap();
        ev.step(-20.0);
        ev.faults = full();
        let held = ev.kin.decel;
        for (x, fault) in [
            (f32::NAN, Some(NonFinite)),
            (f32::NEG_INFINITY, Some(NonFinite)),
            (-100.0, Some(Saturated)),
            (-1.0e30, Some(Saturated)),
            (-20.0, None),
        ] {
            assert_eq!(ev.sample_fault(x), fault, "{x}");
            let d = ev.condition(x);
            match fault {
                Some(NonFinite) => assert_eq!(d, held),
                Some(Saturated) => assert_eq!(d, -100.0 * config.deceleration_factor()),
                None => assert_eq!(d, -20.0 * config.deceleration_factor()),
            }
            assert_eq!(ev.faults, full(), "{x}: no counter moves");
        }
    }

    fn counter() -> impl Strategy<Value = u32> {
        prop_oneof![Just(0), Just(u32::MAX - 1), Just(u32::MAX), any::<u32>()]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// Whatever the counters hold and wherever the event is, the step
        /// (one sample, or a block of one) counts exactly the fault
        /// `sample_fault` gives for the sample, saturating, and nothing
        /// else; and `sample_fault` gives the same on a fresh evaluator of
        /// the same configuration.
        #[test]
        fn the_step_counts_what_sample_fault_says(
            bits in any::<u32>(),
            pick in 0u8..12,
            full_scale in prop_oneof![Just(f32::INFINITY), 0.5f32..2.0e5],
            mps2 in any::<bool>(),
            j211 in any::<bool>(),
            counters in [counter(), counter(), counter(), counter(), counter()],
            warm in 0usize..40,
        ) {
            let mut config = Config::<1>::new(1.0e-4)
                .with_full_scale(full_scale)
                .with_sign(if j211 {
                    SignConvention::SaeJ211
                } else {
                    SignConvention::DecelerationPositive
                });
            if mps2 {
                config = config.with_unit(AccelUnit::MetrePerSecondSquared);
            }
            let mut ev = Evaluator::new(&config).unwrap();
            for k in 0..warm {
                ev.step(-20.0 * (k % 3) as f32);
            }
            let fs = ev.full_scale;
            let x = match pick {
                0 => fs,
                1 => -fs,
                2 => fs.next_down(),
                3 => -fs.next_down(),
                4 => fs.next_up(),
                5 => f32::NAN,
                6 => f32::NEG_INFINITY,
                7 => f32::INFINITY,
                _ => f32::from_bits(bits),
            };
            let fault = ev.sample_fault(x);
            prop_assert_eq!(fault, Evaluator::new(&config).unwrap().sample_fault(x));
            let [nan, infinite, saturated, gaps, missing_samples] = counters;
            ev.faults = FaultCounters { nan, infinite, saturated, gaps, missing_samples };
            let mut want = ev.faults;
            match fault {
                Some(NonFinite) if x.is_nan() => want.nan = want.nan.saturating_add(1),
                Some(NonFinite) => want.infinite = want.infinite.saturating_add(1),
                Some(Saturated) => want.saturated = want.saturated.saturating_add(1),
                None => {}
            }
            let mut block = ev.clone();
            ev.step(x);
            block.step_block(&[x]);
            prop_assert_eq!(ev.faults, want, "{:e}", x);
            prop_assert_eq!(block.faults, want, "{:e}", x);
        }
    }
}
