//! The evaluator, the fire algorithm and the fire line together.

use embedded_hal::digital::OutputPin;
use heapless::spsc::Consumer;
use rttf_core::sensing::{Algorithm, DEFAULT_FIRE_HOLD_S, FireLine, FireLogic, FirePolicy, Sensor};
use rttf_core::{Config, ConfigError, Evaluator, StepOutcome};
use rttf_link::{Application, LinkConfig, LinkPhase, Refusal, Status};

use crate::fire::FireControl;
use crate::sampler::Sample;

/// Fire-line settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FireSettings {
    /// How long a fire pulse is held, s (rounded up to whole sample periods).
    pub hold_s: f32,
    /// What fires.
    pub policy: FirePolicy,
}

impl Default for FireSettings {
    /// A [`DEFAULT_FIRE_HOLD_S`] (2 ms) pulse, a typical squib firing
    /// time, on the predictor or a command.
    fn default() -> Self {
        Self {
            hold_s: DEFAULT_FIRE_HOLD_S,
            policy: FirePolicy::default(),
        }
    }
}

/// Counters of the firmware's own (beside the evaluator's faults).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FirmwareCounters {
    /// Samples lost by a full queue (reported to the evaluator as gaps).
    pub lost_samples: u32,
    /// Fire commands ignored (outside an event, after the pulse, or not
    /// allowed by the policy).
    pub fire_ignored: u32,
}

/// The firmware: evaluator, fire algorithm, fire line, policy, counters.
///
/// When a fire algorithm is set ([`Firmware::set_algorithm`]), it runs as
/// a latched [`Sensor`] beside the evaluator. What drives the fire line is
/// core's [`FireLogic`] (the rule the link's software device and the host's
/// mirror run too): the sensor fed only inside an event, the predictor and
/// the link's command as the [`FirePolicy`] says, the line driven once per
/// event whichever comes first, and held for [`FireSettings::hold_s`].
pub struct Firmware<const N: usize, P> {
    ev: Evaluator<N>,
    sensor: Option<Sensor<Algorithm>>,
    fire: FireLogic<FireControl<P>>,
    settings: FireSettings,
    counters: FirmwareCounters,
}

impl<const N: usize, P: OutputPin> Firmware<N, P> {
    /// Builds the evaluator from `config` and arms the fire line on `pin`.
    pub fn new(config: &Config<N>, pin: P, settings: FireSettings) -> Result<Self, ConfigError> {
        let ev = Evaluator::new(config)?;
        let hold = FireLine::hold_steps(settings.hold_s, config.sample_period_s);
        Ok(Self {
            ev,
            sensor: None,
            fire: FireLogic::new(settings.policy, FireControl::new(pin, hold)),
            settings,
            counters: FirmwareCounters::default(),
        })
    }

    /// Replaces the evaluator (a new configuration); the fire line re-arms
    /// once any pulse in progress is over. On error nothing changes.
    pub fn reconfigure(
        &mut self,
        config: &Config<N>,
        policy: FirePolicy,
    ) -> Result<(), ConfigError> {
        self.ev = Evaluator::new(config)?;
        if let Some(s) = self.sensor.as_mut() {
            s.reset();
        }
        self.settings.policy = policy;
        self.fire.set_policy(policy);
        self.fire.clear_ignored();
        self.counters = FirmwareCounters::default();
        // The hold time is kept in seconds: recount it at the new rate.
        let pin_hold = FireLine::hold_steps(self.settings.hold_s, config.sample_period_s);
        self.fire.line_mut().set_hold(pin_hold);
        self.fire.line_mut().rearm();
        Ok(())
    }

    /// Sets (or removes) the fire algorithm; it starts with the next event
    /// (the sensor starts unfired).
    pub fn set_algorithm(&mut self, algorithm: Option<Algorithm>) {
        self.sensor = algorithm.map(Sensor::new);
    }

    /// The fire algorithm's sensor, when one is set.
    pub fn sensor(&self) -> Option<&Sensor<Algorithm>> {
        self.sensor.as_ref()
    }

    /// Resets the evaluator (event and counters), the sensor, and re-arms
    /// the fire line.
    pub fn reset(&mut self) {
        self.ev.reset();
        if let Some(s) = self.sensor.as_mut() {
            s.reset();
        }
        self.counters = FirmwareCounters::default();
        self.fire.clear_ignored();
        self.fire.line_mut().rearm();
    }

    /// Runs one dequeued sample: its gap first, then the sample.
    pub fn process(&mut self, sample: Sample) -> StepOutcome {
        let mut out = StepOutcome::default();
        if sample.lost_before > 0 {
            self.counters.lost_samples = self
                .counters
                .lost_samples
                .saturating_add(sample.lost_before);
            out = self.gap(sample.lost_before);
        }
        let o = self.step(sample.value);
        out | o
    }

    /// Runs every sample waiting in the queue; returns how many.
    pub fn drain(&mut self, queue: &mut Consumer<'_, Sample>) -> u32 {
        let mut n: u32 = 0;
        while let Some(s) = queue.dequeue() {
            self.process(s);
            n = n.saturating_add(1);
        }
        n
    }

    /// One sample: evaluator step, then the fire line.
    #[inline]
    pub fn step(&mut self, sample: f32) -> StepOutcome {
        let out = self.ev.step(sample);
        self.after(out, 1);
        out
    }

    /// A gap of `missing` samples (lost by the queue or the link). Out of
    /// line: a fault path, kept off the per-sample one.
    #[cold]
    #[inline(never)]
    pub fn gap(&mut self, missing: u32) -> StepOutcome {
        if missing == 0 {
            return StepOutcome::default();
        }
        let out = self.ev.report_gap(missing);
        self.after(out, missing);
        out
    }

    #[inline]
    fn after(&mut self, out: StepOutcome, elapsed: u32) {
        if self
            .fire
            .after(&mut self.ev, self.sensor.as_mut(), out, elapsed)
        {
            info!("fire at step {=u32}", self.ev.step_index());
        }
    }

    /// The sensing algorithm's fire command (from the replay link): fires
    /// now if the policy allows commands, an event is on and the line is
    /// armed; otherwise counted as ignored.
    pub fn command_fire(&mut self) -> bool {
        let fired = self.fire.command(&mut self.ev);
        if fired {
            info!("fire at step {=u32}", self.ev.step_index());
        }
        self.counters.fire_ignored = self.fire.commands_ignored();
        fired
    }

    /// The evaluator.
    pub fn evaluator(&self) -> &Evaluator<N> {
        &self.ev
    }

    /// The fire line.
    pub fn fire_line(&self) -> &FireControl<P> {
        self.fire.line()
    }

    /// The firmware's counters.
    pub fn counters(&self) -> &FirmwareCounters {
        &self.counters
    }

    /// The state as a link status (the link fills its own fields).
    pub fn status(&self) -> Status {
        let mut s = Status::from_evaluator(&self.ev);
        s.fire_line_active = self.fire.line().active();
        s.fired = self.ev.fire_step().is_some();
        s.fire_pulses = self.fire.line().pulses();
        s.fire_ignored = self.counters.fire_ignored;
        s.set_sensor(self.sensor.as_ref());
        s
    }
}

/// The replay-link application: the same [`Firmware`], fed by `Samples`
/// frames instead of the sensor, configured by the host.
pub struct ReplayApp<const N: usize, P> {
    fw: Firmware<N, P>,
    configured: bool,
}

impl<const N: usize, P: OutputPin> ReplayApp<N, P> {
    /// Waits for a `Configure`; `fw` runs until then with its own
    /// configuration but refuses samples.
    pub fn new(fw: Firmware<N, P>) -> Self {
        Self {
            fw,
            configured: false,
        }
    }

    /// The firmware.
    pub fn firmware(&self) -> &Firmware<N, P> {
        &self.fw
    }
}

impl<const N: usize, P: OutputPin> Application for ReplayApp<N, P> {
    fn configure(&mut self, config: &LinkConfig) -> Result<(), Refusal> {
        self.configured = false;
        let algorithm = Refusal::algorithm_of(config)?;
        self.fw
            .reconfigure(&config.to_config::<N>(), config.fire_policy)
            .map_err(Refusal::config_rejected)?;
        self.fw.set_algorithm(algorithm);
        self.configured = true;
        Ok(())
    }

    fn samples(&mut self, missing_before: u32, samples: &[f32]) -> Result<(), Refusal> {
        if !self.configured {
            return Err(Refusal::NOT_CONFIGURED);
        }
        self.fw.gap(missing_before);
        for &x in samples {
            self.fw.step(x);
        }
        Ok(())
    }

    fn fire(&mut self) -> Result<(), Refusal> {
        if !self.configured {
            return Err(Refusal::NOT_CONFIGURED);
        }
        self.fw.command_fire();
        Ok(())
    }

    fn reset(&mut self) -> Result<(), Refusal> {
        if !self.configured {
            return Err(Refusal::NOT_CONFIGURED);
        }
        self.fw.reset();
        Ok(())
    }

    fn status(&self) -> Status {
        if self.configured {
            self.fw.status()
        } else {
            Status {
                phase: LinkPhase::NotConfigured,
                ..Status::default()
            }
        }
    }
}
