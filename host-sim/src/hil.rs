//! Hardware-in-loop replay of one prepared file, with a fire algorithm,
//! for `rttf-sim replay` and the scorecard (`score --qemu ELF`).
//!
//! The file is prepared by [`crate::evaluate::prepare`] (exactly as
//! `evaluate` does) and streamed over the `rttf-link` protocol; the
//! `Configure` carries the fire algorithm, which the device runs beside its
//! evaluator as a latched `Sensor<Algorithm>` driving its fire line. The
//! host runs the same `rttf-core` evaluator and the same
//! `Sensor<Algorithm>` over the same samples, with the firmware's fire
//! logic, and after every frame compares the device's status with its own:
//! the evaluator's results and the sensor's latched fire step. `agree` is
//! true only when every status matched and the link counted no fault.
//!
//! ```no_run
//! use rttf_core::sensing::Algorithm;
//! use rttf_sim::evaluate::{EvalOptions, load, prepare};
//! use rttf_sim::input::ReadOptions;
//! # fn main() -> anyhow::Result<()> {
//! let pulse = load("examples/pulses/barrier_14mph_c10in_sine.csv".as_ref(), &ReadOptions::default())?;
//! let prepared = prepare(pulse, &EvalOptions::default())?;
//! let algorithm: Algorithm = "window:threshold=1.5".parse()?;
//! let elf = "firmware-example/target/thumbv7em-none-eabihf/release/replay";
//! let r = rttf_sim::hil::replay_qemu(elf.as_ref(), &prepared, &algorithm)?;
//! println!("device fired at {:?}, host at {:?}, agree {}", r.device_fire_step, r.host_fire_step, r.agree);
//! # Ok(())
//! # }
//! ```

use std::net::{TcpListener, TcpStream};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use rttf_core::sensing::{
    Algorithm, DEFAULT_FIRE_HOLD_S, FireLine, FireLogic, Param, ParamError, Sensor, Unit,
};
use rttf_core::{ConfigError, Evaluator};
use rttf_link::{
    FirePolicy, HostSession, IoTransport, LinkConfig, ReplayOptions, SampleDigest, SessionPolicy,
    Status, Transport,
};
use serde::Serialize;

use crate::evaluate::Prepared;
use crate::quantity::{Duration as Dur, Length, Speed};

/// Clearances a replay carries: 2, what the board firmware's self-test
/// holds (the replay firmware holds all of core's [`rttf_core::MAX_CLEARANCES`]),
/// so that one replay runs on either board binary.
pub const REPLAY_CLEARANCES: usize = 2;
const _: () = assert!(REPLAY_CLEARANCES <= rttf_core::MAX_CLEARANCES);

/// A fire algorithm from `NAME[:k=v,...]` with units on the values, as
/// everywhere on the command line (`window:window=10ms,threshold=1.5m/s`);
/// a plain number is read in the parameter's SI unit.
pub fn parse_algorithm(spec: &str) -> Result<Algorithm, ParamError> {
    Algorithm::from_spec(spec, |p: &Param, text: &str| {
        if let Ok(x) = text.parse::<f64>() {
            return Some(x as f32);
        }
        let si = match p.unit {
            Unit::Metre => text.parse::<Length>().ok()?.0,
            Unit::Second => text.parse::<Dur>().ok()?.0,
            Unit::MetrePerSecond => text.parse::<Speed>().ok()?.0,
        };
        Some(si as f32)
    })
}

/// How to replay.
#[derive(Clone, Copy, Debug)]
pub struct HilOptions {
    /// Samples per frame (1 to 32).
    pub block: usize,
    /// Pace the frames at the file's sample rate.
    pub realtime: bool,
    /// Whether the `Configure` asks the device to fire on the reference
    /// predictor when neither an algorithm nor `--fire-at` is under test.
    /// Every device obeys the flag (core's `FireLogic`); `replay --loopback`
    /// asks the software device not to, so that its report is the
    /// evaluator's alone.
    pub fires_on_predictor: bool,
}

impl Default for HilOptions {
    /// Frames of 16, lockstep, firing on the predictor.
    fn default() -> Self {
        Self {
            block: 16,
            realtime: false,
            fires_on_predictor: true,
        }
    }
}

/// The replay report of one file (JSON keys are a contract).
#[derive(Clone, Debug, Serialize)]
pub struct ReplayReport {
    /// The file.
    pub file: String,
    /// Samples streamed.
    pub samples: usize,
    /// Frames exchanged (configure included).
    pub frames: usize,
    /// The fire algorithm configured on the device, `NAME:k=v,...` (SI).
    pub algorithm: Option<String>,
    /// Host RTTF of the first clearance, s.
    pub host_rttf_s: Option<f64>,
    /// Device RTTF of the first clearance, s.
    pub device_rttf_s: Option<f64>,
    /// Host fire step: the evaluator's recorded fire (the algorithm's, or
    /// the `--fire-at` command's), else the reference predictor's first
    /// fire-required step.
    pub host_fire_step: Option<u32>,
    /// Device fire step, the same way.
    pub device_fire_step: Option<u32>,
    /// The host's `Sensor<Algorithm>`: its latched fire step.
    pub host_sensor_fire_step: Option<u32>,
    /// The device's `Sensor<Algorithm>`: its latched fire step.
    pub device_sensor_fire_step: Option<u32>,
    /// Whether the device drove its fire line in the event.
    pub device_fired: bool,
    /// Frame after which host and device first differed (none when agreed).
    pub first_mismatch_frame: Option<usize>,
    /// Link faults the device counted.
    pub device_link_faults: u32,
    /// Retransmissions by the host.
    pub host_retransmits: u32,
    /// True only when both ends saw the same samples and reached the same
    /// results (the sensor's fire step included) after every frame.
    pub agree: bool,
}

/// What the scorecard needs of one event replayed to a device.
#[derive(Clone, Debug)]
pub struct HilOutcome {
    /// The device's latched fire step (the algorithm's), `None`: no fire.
    pub device_fire_step: Option<u32>,
    /// The host's, from the same `Sensor<Algorithm>`.
    pub host_fire_step: Option<u32>,
    /// Device and host agreed after every frame, with no link fault.
    pub agree: bool,
    /// The whole report.
    pub report: ReplayReport,
}

/// The evaluator's and the sensor's results of a status, without the
/// link's bookkeeping.
fn results(s: &Status) -> impl PartialEq + std::fmt::Debug + '_ {
    (
        (
            s.step_index,
            s.phase,
            s.degraded,
            s.reached_mask,
            s.fire_required_mask,
            s.travel_m.to_bits(),
            s.delta_v_mps.to_bits(),
            s.fire_step,
        ),
        s.sensor_fire_step,
        s.algorithm,
        s.faults,
        s.clearances(),
        (s.next_sample, s.sample_digest),
    )
}

fn fire_step(s: &Status) -> Option<u32> {
    s.fire_step.or_else(|| {
        s.clearances()
            .iter()
            .filter_map(|c| c.fire_required_step)
            .min()
    })
}

/// `NAME:k=v,...` of an algorithm, SI values.
pub fn algorithm_spec(a: &Algorithm) -> String {
    let kind = a.kind();
    let items: Vec<String> = kind
        .params()
        .iter()
        .zip(a.param_values())
        .map(|(p, v)| format!("{}={v}", p.name))
        .collect();
    format!("{kind}:{}", items.join(","))
}

/// A transport that paces writes at a fixed interval (`--realtime`).
struct Paced<T> {
    inner: T,
    interval: Duration,
    next: Option<Instant>,
}

impl<T: Transport> Transport for Paced<T> {
    type Error = T::Error;

    fn write_all(&mut self, bytes: &[u8]) -> Result<(), Self::Error> {
        if let Some(at) = self.next {
            let now = Instant::now();
            if at > now {
                std::thread::sleep(at - now);
            }
        }
        self.next = Some(Instant::now() + self.interval);
        self.inner.write_all(bytes)
    }

    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        self.inner.read(buf)
    }
}

/// The host's mirror of a device: the evaluator, the sensor and the fire
/// policy (core's [`FireLogic`], the very rule the firmware and the link's
/// software device run, with the firmware's default hold,
/// [`DEFAULT_FIRE_HOLD_S`]) over the samples the host sent, and the digest
/// of those samples ([`SampleDigest`]), which a device's `Status` must equal.
pub struct DeviceMirror {
    ev: Evaluator<REPLAY_CLEARANCES>,
    sensor: Option<Sensor<Algorithm>>,
    fire: FireLogic,
    next_sample: u32,
    digest: SampleDigest,
}

impl DeviceMirror {
    /// The mirror of a device configured with `link` (its clearances, at
    /// most [`REPLAY_CLEARANCES`], and its fire policy) and running
    /// `algorithm`.
    pub fn new(link: &LinkConfig, algorithm: Option<&Algorithm>) -> anyhow::Result<Self> {
        let core = link.to_config::<REPLAY_CLEARANCES>();
        let hold = FireLine::hold_steps(DEFAULT_FIRE_HOLD_S, core.sample_period_s);
        // The count is checked by core's validation, once.
        let ev = Evaluator::new(&core).map_err(|e| match e {
            ConfigError::TooManyClearances => anyhow::anyhow!(
                "a replay carries at most {REPLAY_CLEARANCES} clearances (what the firmware holds), not {}",
                link.clearances().len()
            ),
            _ => anyhow::anyhow!("{e}"),
        })?;
        Ok(Self {
            ev,
            sensor: algorithm.cloned().map(Sensor::new),
            fire: FireLogic::new(link.fire_policy, FireLine::new(hold)),
            next_sample: 0,
            digest: SampleDigest::new(),
        })
    }

    /// One sample, as the device applies it.
    pub fn step(&mut self, x: f32) {
        let out = self.ev.step(x);
        self.digest.push(self.next_sample, x);
        self.next_sample = self.next_sample.saturating_add(1);
        self.fire.after(&mut self.ev, self.sensor.as_mut(), out, 1);
    }

    /// A gap of `missing` samples (a `Samples` frame that skips ahead).
    pub fn gap(&mut self, missing: u32) {
        if missing > 0 {
            let out = self.ev.report_gap(missing);
            self.next_sample = self.next_sample.saturating_add(missing);
            self.fire
                .after(&mut self.ev, self.sensor.as_mut(), out, missing);
        }
    }

    /// The `Fire` command, as the device's policy takes it.
    pub fn fire(&mut self) {
        self.fire.command(&mut self.ev);
    }

    /// `Reset`: the evaluator and the sensor start over, the line re-arms,
    /// sample index 0.
    pub fn reset(&mut self) {
        self.ev.reset();
        self.fire.clear_ignored();
        self.fire.line_mut().rearm();
        if let Some(s) = self.sensor.as_mut() {
            s.reset();
        }
        self.next_sample = 0;
        self.digest = SampleDigest::new();
    }

    /// The sample index the device should expect next.
    pub fn next_sample(&self) -> u32 {
        self.next_sample
    }

    /// What the device's status should say (the link's counters and the
    /// fire line's state aside).
    pub fn status(&self) -> Status {
        let mut s = Status::from_evaluator(&self.ev);
        s.set_sensor(self.sensor.as_ref());
        s.next_sample = self.next_sample;
        s.sample_digest = self.digest.value();
        s
    }

    /// Whether `device` reports the same results as the mirror: the
    /// evaluator's state to the bit, the clearances, the fault counters, the
    /// sensor's latched fire step, the sample index and the sample digest.
    pub fn agrees(&self, device: &Status) -> bool {
        let want = self.status();
        results(device) == results(&want)
    }
}

/// Replays a prepared file over `transport` with `algorithm` (or none:
/// the device's fire line follows the reference predictor or `--fire-at`),
/// comparing device and host after every frame.
pub fn replay_prepared<T: Transport>(
    transport: T,
    prepared: &Prepared,
    algorithm: Option<&Algorithm>,
    options: &HilOptions,
    session_id: u32,
) -> anyhow::Result<ReplayReport>
where
    T::Error: std::fmt::Debug,
{
    let samples = prepared.stream();
    let period = prepared.pulse.sample_period_s;
    // The device drives its fire line on the predictor's flag unless an
    // algorithm or the `--fire-at` command is under test (or the caller
    // asks it not to).
    let on_predictor =
        options.fires_on_predictor && prepared.fire_step.is_none() && algorithm.is_none();
    let mut link = LinkConfig::from_config(&prepared.config)
        .map_err(|e| anyhow::anyhow!("{}: {e:?}", prepared.file))?
        .with_fire_policy(FirePolicy {
            on_predictor,
            on_command: true,
        });
    if let Some(a) = algorithm {
        link = link.with_algorithm(a);
    }
    let mut host = DeviceMirror::new(&link, algorithm)
        .map_err(|e| anyhow::anyhow!("{}: {e}", prepared.file))?;
    let block = options.block.clamp(1, rttf_link::MAX_SAMPLES_PER_FRAME);
    let fire_after = prepared.fire_step.map(|n| n as u32);
    let interval = if options.realtime {
        Duration::from_secs_f64(period * block as f64)
    } else {
        Duration::ZERO
    };
    let mut session = HostSession::new(
        Paced {
            inner: transport,
            interval,
            next: None,
        },
        SessionPolicy::default(),
        session_id,
    );
    let (mut frames, mut mismatch, mut applied) = (1usize, None, 0usize);
    let mut prev_first = None;
    let last = session
        .replay(
            &link,
            &samples,
            &ReplayOptions {
                block_len: block,
                fire_after,
            },
            |first, status| {
                frames += 1;
                // Bring the host to the same sample, then compare.
                let upto = (status.next_sample as usize).min(samples.len());
                // A second status for the same block answers the `Fire` sent
                // after it: apply the command as the firmware does.
                if prev_first == Some(first) {
                    host.fire();
                }
                prev_first = Some(first);
                for &x in samples.iter().take(upto).skip(applied) {
                    host.step(x);
                }
                applied = applied.max(upto);
                if mismatch.is_none() && !host.agrees(status) {
                    mismatch = Some(frames);
                }
            },
        )
        .map_err(|e| anyhow::anyhow!("{}: replay failed: {e:?}", prepared.file))?;
    let want = host.status();
    if mismatch.is_none() && !host.agrees(&last) {
        mismatch = Some(frames);
    }
    let rttf = |s: &Status| s.clearances().first().and_then(|c| c.rttf_s).map(f64::from);
    let link_faults = last.link.faults();
    Ok(ReplayReport {
        file: prepared.file.clone(),
        samples: samples.len(),
        frames,
        algorithm: algorithm.map(algorithm_spec),
        host_rttf_s: rttf(&want),
        device_rttf_s: rttf(&last),
        host_fire_step: fire_step(&want),
        device_fire_step: fire_step(&last),
        host_sensor_fire_step: want.sensor_fire_step,
        device_sensor_fire_step: last.sensor_fire_step,
        device_fired: last.fired,
        first_mismatch_frame: mismatch,
        device_link_faults: link_faults,
        host_retransmits: session.stats().retransmits,
        agree: mismatch.is_none() && link_faults == 0 && applied == samples.len(),
    })
}

/// A running QEMU, killed when dropped.
pub struct Qemu(Child);

impl Drop for Qemu {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_port() -> anyhow::Result<u16> {
    let l = TcpListener::bind("127.0.0.1:0").context("no free loopback port")?;
    Ok(l.local_addr()?.port())
}

/// Boots `elf` in QEMU `mps2-an386` with UART0 on a free loopback TCP
/// port; returns the process (killed on drop) and the address.
pub fn start_qemu(elf: &Path) -> anyhow::Result<(Qemu, String)> {
    if !elf.is_file() {
        anyhow::bail!(
            "{}: no such firmware ELF (build it with scripts/firmware-toolchain.sh build)",
            elf.display()
        );
    }
    let port = free_port()?;
    let child = Command::new("qemu-system-arm")
        .args([
            "-cpu",
            "cortex-m4",
            "-machine",
            "mps2-an386",
            "-display",
            "none",
            "-monitor",
            "none",
        ])
        .args(["-semihosting-config", "enable=on,target=native"])
        .arg("-serial")
        .arg(format!("tcp:127.0.0.1:{port},server=on,wait=on,nodelay=on"))
        .arg("-kernel")
        .arg(elf)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .spawn()
        .context("cannot start qemu-system-arm (install it: scripts/firmware-toolchain.sh)")?;
    Ok((Qemu(child), format!("127.0.0.1:{port}")))
}

/// Connects to `addr`, retrying for `patience` (QEMU takes a moment to
/// listen); reads time out after 200 ms (an empty poll).
pub fn connect_tcp(addr: &str, patience: Duration) -> anyhow::Result<IoTransport<TcpStream>> {
    let deadline = Instant::now() + patience;
    loop {
        match IoTransport::connect_tcp(addr, Duration::from_millis(200)) {
            Ok(t) => return Ok(t),
            Err(_) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(e).with_context(|| format!("cannot connect to {addr}")),
        }
    }
}

/// Replays one prepared file (one event) to the replay firmware `elf` in
/// a fresh QEMU with `algorithm` configured, and returns the device's
/// latched fire step, the host's, and whether they agreed step for step.
///
/// This is what `score --qemu ELF` calls for each event. The fire step is
/// a step from the prepared file's time zero, as `evaluate` reports it.
/// Errors: the ELF missing, QEMU not installed or not listening within
/// 20 s, a link failure, or a file the link cannot carry (more than
/// [`REPLAY_CLEARANCES`] clearances).
pub fn replay_qemu(
    elf: &Path,
    prepared: &Prepared,
    algorithm: &Algorithm,
) -> anyhow::Result<HilOutcome> {
    let (qemu, addr) = start_qemu(elf)?;
    let t = connect_tcp(&addr, Duration::from_secs(20))?;
    let report = replay_prepared(
        t,
        prepared,
        Some(algorithm),
        &HilOptions::default(),
        0x5254_1001,
    );
    drop(qemu);
    let report = report?;
    Ok(HilOutcome {
        device_fire_step: report.device_sensor_fire_step,
        host_fire_step: report.host_sensor_fire_step,
        agree: report.agree,
        report,
    })
}

/// The same over the in-process software device (`rttf_link::EvaluatorApp`
/// behind a loopback): no QEMU needed, for tests and a quick check.
pub fn replay_loopback(prepared: &Prepared, algorithm: &Algorithm) -> anyhow::Result<HilOutcome> {
    let app = rttf_link::EvaluatorApp::<REPLAY_CLEARANCES>::default();
    let report = replay_prepared(
        rttf_link::Loopback::new(app),
        prepared,
        Some(algorithm),
        &HilOptions {
            fires_on_predictor: false,
            ..HilOptions::default()
        },
        0x5254_2001,
    )?;
    Ok(HilOutcome {
        device_fire_step: report.device_sensor_fire_step,
        host_fire_step: report.host_sensor_fire_step,
        agree: report.agree,
        report,
    })
}

#[cfg(test)]
mod tests {
    //! The mirror and the link's software device run one fire rule (core's
    //! `FireLogic`): with the predictor in the policy both fire at the step
    //! the core alone flags, and agree after every frame.

    use super::*;
    use rttf_core::Config;
    use rttf_link::{EvaluatorApp, Loopback};

    fn replay(policy: FirePolicy, algorithm: Option<&Algorithm>) -> (Status, DeviceMirror, bool) {
        let samples = vec![-20.0_f32; 800]; // 20 g, 80 ms at 10 kHz
        let mut link = LinkConfig::from_config(&Config::<2>::new(1.0e-4))
            .expect("carried")
            .with_fire_policy(policy);
        if let Some(a) = algorithm {
            link = link.with_algorithm(a);
        }
        let mut mirror = DeviceMirror::new(&link, algorithm).expect("mirror");
        let app = EvaluatorApp::<REPLAY_CLEARANCES>::new();
        let mut session = HostSession::new(Loopback::new(app), SessionPolicy::default(), 3);
        let (mut applied, mut agree) = (0usize, true);
        let last = session
            .replay(&link, &samples, &ReplayOptions::default(), |_, status| {
                for &x in &samples[applied..status.next_sample as usize] {
                    mirror.step(x);
                }
                applied = status.next_sample as usize;
                agree &= mirror.agrees(status);
            })
            .expect("replay");
        (last, mirror, agree)
    }

    fn predictor_step() -> u32 {
        let mut ev = Evaluator::new(&Config::<1>::new(1.0e-4)).expect("config");
        for _ in 0..800 {
            ev.step(-20.0);
        }
        ev.clearance(0)
            .and_then(|c| c.fire_required_step)
            .expect("flags")
    }

    #[test]
    fn mirror_and_software_device_fire_on_the_predictor_alike() {
        let (device, mirror, agree) = replay(FirePolicy::default(), None);
        assert!(agree);
        assert_eq!(device.fire_step, Some(predictor_step()));
        assert_eq!(mirror.status().fire_step, device.fire_step);
        assert_eq!(device.fire_pulses, 1);
    }

    #[test]
    fn mirror_and_software_device_leave_the_predictor_out_alike() {
        let policy = FirePolicy {
            on_predictor: false,
            on_command: true,
        };
        let (device, mirror, agree) = replay(policy, None);
        assert!(agree);
        assert_eq!(device.fire_step, None);
        assert_eq!(mirror.status().fire_step, None);
        // With an algorithm: its step (dv = 1.0 m/s at 20 g: step 51).
        let a: Algorithm = "window:window=0.01,threshold=1.0".parse().expect("spec");
        let (device, _, agree) = replay(policy, Some(&a));
        assert!(agree);
        assert_eq!(device.fire_step, Some(51));
    }
}
