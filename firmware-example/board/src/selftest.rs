//! The built-in self-test: the pulse in flash through the whole firmware
//! path (sensor read, queue, evaluator, fire algorithm, fire line), checked
//! against the closed-form RTTF and against the fire algorithm's step
//! computed on the host by the build script.

use core::convert::Infallible;

use embedded_hal::digital::OutputPin;
use rttf_core::sensing::{Algorithm, AlgorithmKind};
use rttf_core::{Config, ConfigError, Phase};
use rttf_firmware::adxl375::FULL_SCALE_G;
use rttf_firmware::{FireSettings, Firmware, VehicleAccelerometer};
use rttf_link::FirePolicy;

use crate::pulse::{
    ALGORITHM_CODE, ALGORITHM_PARAMS, CLEARANCES_M, EXPECTED_FIRE_STEP, EXPECTED_RTTF_S, PERIOD_S,
    PULSE_G,
};

/// Samples streamed.
pub const SAMPLES: u32 = PULSE_G.len() as u32;
/// Largest accepted difference from the closed form, s.
pub const TOLERANCE_S: f32 = 0.1e-3;

/// A "sensor" that reads the pulse table, then 0 g.
#[derive(Debug, Default)]
pub struct TableSensor {
    next: usize,
}

impl VehicleAccelerometer for TableSensor {
    type Error = Infallible;

    fn read_vehicle_x_g(&mut self) -> Result<f32, Infallible> {
        let g = PULSE_G.get(self.next).copied().unwrap_or(0.0);
        self.next = self.next.saturating_add(1);
        Ok(g)
    }
}

/// The evaluator configuration: 10 kHz, 5 in and 6 in, 30 ms, ADXL375
/// full scale, time zero at the first sample.
pub fn config() -> Config<2> {
    Config::<2>::new(PERIOD_S)
        .with_clearances(&CLEARANCES_M)
        .with_full_scale(FULL_SCALE_G)
}

/// The self-test's fire algorithm ([`crate::pulse::ALGORITHM_SPEC`], the `window`
/// defaults), built from the code and values the build script derived from
/// the spec; `None` only if they were out of the table's range (the build
/// script parsed and checked them, so never in practice).
pub fn algorithm() -> Option<Algorithm> {
    let mut a = Algorithm::new(AlgorithmKind::from_code(ALGORITHM_CODE)?);
    for (i, &v) in ALGORITHM_PARAMS.iter().enumerate() {
        a.set_index(i, v).ok()?;
    }
    Some(a)
}

/// The self-test's fire settings: the 2 ms pulse, driven by the fire
/// algorithm alone (not the predictor, no link commands).
pub fn settings() -> FireSettings {
    FireSettings {
        policy: FirePolicy {
            on_predictor: false,
            on_command: false,
        },
        ..FireSettings::default()
    }
}

/// The self-test firmware on `pin`: [`config`], [`settings`], [`algorithm`].
pub fn firmware<P: OutputPin>(pin: P) -> Result<Firmware<2, P>, ConfigError> {
    let mut fw = Firmware::new(&config(), pin, settings())?;
    fw.set_algorithm(algorithm());
    Ok(fw)
}

/// What the firmware ended with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// RTTF per clearance, s.
    pub rttf_s: [Option<f32>; 2],
    /// Step at which the predictor required fire, per clearance.
    pub fire_required_step: [Option<u32>; 2],
    /// Step of the fire-line pulse.
    pub fire_step: Option<u32>,
    /// The fire algorithm's latched fire step.
    pub sensor_fire_step: Option<u32>,
    /// Fire-line pulses.
    pub pulses: u32,
    /// Whether a fault touched the event.
    pub degraded: bool,
    /// Samples lost by the queue.
    pub lost: u32,
    /// Final phase.
    pub phase: Phase,
    /// Steps evaluated.
    pub steps: u32,
}

/// Reads the outcome off the firmware.
pub fn outcome<P: OutputPin>(fw: &Firmware<2, P>) -> Outcome {
    let ev = fw.evaluator();
    let c = |i| ev.clearance(i);
    Outcome {
        rttf_s: [c(0).and_then(|r| r.rttf_s), c(1).and_then(|r| r.rttf_s)],
        fire_required_step: [
            c(0).and_then(|r| r.fire_required_step),
            c(1).and_then(|r| r.fire_required_step),
        ],
        fire_step: ev.fire_step(),
        sensor_fire_step: fw.sensor().and_then(rttf_core::sensing::Sensor::fire_step),
        pulses: fw.fire_line().pulses(),
        degraded: ev.degraded(),
        lost: fw.counters().lost_samples,
        phase: ev.phase(),
        steps: ev.step_index(),
    }
}

/// Why the self-test failed.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Failure {
    /// A clearance was never reached.
    NotReached(usize),
    /// An RTTF off the closed form by more than [`TOLERANCE_S`].
    Rttf {
        /// Clearance index.
        clearance: usize,
        /// Measured, s.
        got: f32,
        /// Closed form, s.
        want: f32,
    },
    /// A fault (lost sample) touched the event.
    Degraded,
    /// Not exactly one fire pulse.
    Pulses(u32),
    /// The fire algorithm's step (or the fire line's) is not the one the
    /// build script computed on the host.
    FireStep {
        /// The algorithm's latched step on the device.
        sensor: Option<u32>,
        /// The fire line's step.
        line: Option<u32>,
        /// Computed on the host.
        want: u32,
    },
}

/// The verdict: each RTTF within 0.1 ms of the closed form, no fault,
/// exactly one fire pulse, and the fire algorithm's latched step (and the
/// fire line's) equal to the one computed on the host.
pub fn verdict(o: &Outcome) -> Result<(), Failure> {
    for (i, (got, want)) in o.rttf_s.iter().zip(EXPECTED_RTTF_S).enumerate() {
        let got = got.ok_or(Failure::NotReached(i))?;
        let err = (got - want).abs();
        if err.is_nan() || err > TOLERANCE_S {
            return Err(Failure::Rttf {
                clearance: i,
                got,
                want,
            });
        }
    }
    if o.degraded {
        return Err(Failure::Degraded);
    }
    if o.pulses != 1 {
        return Err(Failure::Pulses(o.pulses));
    }
    let want = EXPECTED_FIRE_STEP;
    if o.sensor_fire_step != Some(want) || o.fire_step != Some(want) {
        return Err(Failure::FireStep {
            sensor: o.sensor_fire_step,
            line: o.fire_step,
            want,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::convert::Infallible;
    use heapless::spsc::Queue;
    use rttf_firmware::{Sample, SampleProducer};

    struct Pin;
    impl embedded_hal::digital::ErrorType for Pin {
        type Error = Infallible;
    }
    impl OutputPin for Pin {
        fn set_low(&mut self) -> Result<(), Infallible> {
            Ok(())
        }
        fn set_high(&mut self) -> Result<(), Infallible> {
            Ok(())
        }
    }

    /// The same path as on the target, with the "interrupt" producing
    /// bursts of samples between main-loop drains.
    fn run(queue_burst: usize) -> Outcome {
        let mut q: Queue<Sample, 64> = Queue::new();
        let (p, mut c) = q.split();
        let mut producer = SampleProducer::new(p);
        let mut sensor = TableSensor::default();
        let mut fw = firmware(Pin).unwrap();
        let mut left = SAMPLES as usize;
        while left > 0 {
            for _ in 0..queue_burst.min(left) {
                producer.sample(&mut sensor);
                left -= 1;
            }
            fw.drain(&mut c);
        }
        outcome(&fw)
    }

    #[test]
    fn self_test_passes_on_the_host() {
        let o = run(16);
        assert_eq!(verdict(&o), Ok(()), "{o:?}");
        assert_eq!(o.phase, Phase::Latched);
        assert_eq!(o.lost, 0);
        // The expected values are the worked cases of docs/method.md (section 4).
        assert!((EXPECTED_RTTF_S[0] - 0.0308).abs() < 0.05e-3);
        assert!((EXPECTED_RTTF_S[1] - 0.0349).abs() < 0.05e-3);
        assert_eq!(o.sensor_fire_step, Some(EXPECTED_FIRE_STEP));
    }

    #[test]
    fn the_generated_algorithm_is_the_spec() {
        let spec: Algorithm = crate::pulse::ALGORITHM_SPEC.parse().unwrap();
        assert_eq!(algorithm(), Some(spec));
    }

    #[test]
    fn expected_fire_step_is_the_window_on_the_closed_form() {
        // dv(t) = v0 (1 - cos w t); the windowed dv over W = 10 ms is
        // v0 (cos w(t - W) - cos w t) once t > W, increasing until the
        // pulse's middle; it first reaches 1.0 m/s at the root, found by
        // bisection in f64. The streamed f32 step is within a sample of it.
        let v0 = f64::from(crate::pulse::V0_MPS);
        let w = v0 / f64::from(crate::pulse::CRUSH_M);
        let windowed = |t: f64| {
            let before = if t > 0.010 {
                1.0 - (w * (t - 0.010)).cos()
            } else {
                0.0
            };
            v0 * ((1.0 - (w * t).cos()) - before)
        };
        let (mut lo, mut hi) = (0.0, 0.060);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if windowed(mid) >= 1.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let step = hi / f64::from(PERIOD_S);
        assert!(
            (f64::from(EXPECTED_FIRE_STEP) - step).abs() <= 1.0,
            "{EXPECTED_FIRE_STEP} vs closed form {step}"
        );
    }

    #[test]
    fn an_overrun_shows_as_a_degraded_event() {
        // Bursts longer than the queue: samples are lost, counted, reported.
        let o = run(100);
        assert!(o.lost > 0);
        assert!(o.degraded);
        assert!(verdict(&o).is_err());
    }
}
