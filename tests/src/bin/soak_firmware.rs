//! `soak-firmware`: the replay firmware in QEMU under a link fault campaign.
//!
//! ```text
//! soak-firmware ELF [--seconds N] [--one-in N] [--seed S]
//!     N seconds of streaming (default 1800), faults at 1 in N bytes each
//!     way (default 10^4), generator seed S (default 1)
//! ```
//!
//! Boots `ELF` (the `replay` firmware for `mps2-an386`) in QEMU once and
//! streams random sessions to it over its UART, through an
//! [`rttf_link::inject::FaultInjector`] that flips a bit of, drops or
//! duplicates 1 in N bytes in each direction. A session is a `Configure`
//! (one or two clearances, a fire algorithm: none, the predictor's fire line
//! or a built-in with its defaults) and then 5 to 40 events, each after
//! 30-100 ms of road noise: must-fire halfsines (20-45 g, 50-110 ms), no-fire
//! halfsines (2-6 g), misuse knocks (30-120 g for 1-4 ms) and rough road
//! (+-4 g noise); a fifth of the events carry a NaN, an infinite or a
//! saturated sample, a fifth a skipped run of sample indices (a gap), a fifth
//! a `Fire` command. An event that latched (reached a clearance) is re-armed
//! by a `Reset` before the next, as an ECU does. A session ends with a
//! `Reset` (the next goes on in the same session) or a new `Configure`.
//! Blocks are 1 to 32 samples.
//!
//! Checked after every status the host accepts, exiting 1 on the first
//! failure with both sides printed (a first canary session proves the
//! digest check fails when the host's record of one sample is one bit off):
//! * **no wrong sample accepted**: the status's sample digest and index
//!   equal those of the samples the host sent ([`rttf_link::SampleDigest`]);
//! * **device and host agree**: the evaluator's state to the bit, the
//!   clearances, the fault counters and the sensor's fire step equal the
//!   host's [`DeviceMirror`];
//! * **every fault counted**: the device's link counters equal those a
//!   reference [`DeviceLink`] reported for the same request when fed the
//!   very bytes the device was given (after injection); a lost UART byte
//!   (an overrun) would show here.
//!
//! And at the end: the device counted exactly the gaps sent, and no lost or
//! out-of-order frame and no overrun (a lockstep host never skips a
//! request).
//!
//! At the end: the tallies of what was injected and what each end counted.

#![forbid(unsafe_code)]

use std::collections::VecDeque;
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use rand::rngs::SmallRng;
use rand::{Rng as _, SeedableRng as _};
use rttf_core::sensing::{Algorithm, AlgorithmKind};
use rttf_core::{AccelUnit, Config, SignConvention, TimeOrigin};
use rttf_link::inject::{FaultInjector, FaultTally};
use rttf_link::{
    DeviceLink, EvaluatorApp, FirePolicy, HostSession, HostStats, IoTransport, LinkConfig,
    LinkPhase, LinkStats, MAX_CLEARANCES, MAX_WIRE_LEN, Message, SessionPolicy, Status, Transport,
    decode_wire,
};
use rttf_sim::hil::{DeviceMirror, connect_tcp, start_qemu};

const PERIOD_S: f32 = 1.0e-4;
/// Sensor full scale, g (ADXL375): beyond it a sample is saturated.
const FULL_SCALE_G: f32 = 200.0;
/// Replies of the reference link kept for matching (recent requests).
const KEEP_REPLIES: usize = 64;

/// The transport to QEMU with a reference device link beside it, fed every
/// byte the device is given.
struct Tap {
    inner: IoTransport<TcpStream>,
    link: DeviceLink,
    app: EvaluatorApp<MAX_CLEARANCES>,
    replies: VecDeque<Status>,
}

impl Transport for Tap {
    type Error = std::io::Error;

    fn write_all(&mut self, bytes: &[u8]) -> Result<(), Self::Error> {
        let mut reply = [0u8; MAX_WIRE_LEN];
        for &b in bytes {
            let n = self.link.push_byte(b, &mut self.app, &mut reply);
            if let Ok((_, Message::Status(s))) = decode_wire(&reply[..n]) {
                if self.replies.len() == KEEP_REPLIES {
                    self.replies.pop_front();
                }
                self.replies.push_back(s);
            }
        }
        self.inner.write_all(bytes)
    }

    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        self.inner.read(buf)
    }
}

type Link = FaultInjector<Tap, SmallRng>;

#[derive(Default)]
struct Totals {
    samples: u64,
    statuses: u64,
    sessions: u64,
    resets: u64,
    rearms: u64,
    events_sent: u64,
    events_seen: u64,
    fires_sent: u64,
    sample_faults_sent: u64,
    gaps_sent: u64,
    /// The device's link counters, summed over sessions.
    device: LinkSum,
    /// The host's, summed over sessions.
    host: LinkSum,
    retransmits: u64,
    stale_replies: u64,
}

#[derive(Default)]
struct LinkSum {
    frames: u64,
    corrupt: u64,
    cobs: u64,
    crc: u64,
    length: u64,
    malformed: u64,
    lost: u64,
    out_of_order: u64,
    duplicates: u64,
    gaps: u64,
    overruns: u64,
}

impl LinkSum {
    fn add(&mut self, s: &LinkStats) {
        self.frames += u64::from(s.frames);
        self.corrupt += u64::from(s.corrupt());
        self.cobs += u64::from(s.cobs_errors);
        self.crc += u64::from(s.crc_errors);
        self.length += u64::from(s.length_errors);
        self.malformed += u64::from(s.malformed);
        self.lost += u64::from(s.lost_frames);
        self.out_of_order += u64::from(s.out_of_order);
        self.duplicates += u64::from(s.duplicates);
        self.gaps += u64::from(s.sample_gaps);
        self.overruns += u64::from(s.overruns);
    }
}

/// A check that failed.
struct Failure(String);

impl<E: std::fmt::Debug> From<rttf_link::SessionError<E>> for Failure {
    fn from(e: rttf_link::SessionError<E>) -> Self {
        Failure(format!("the session failed: {e:?}"))
    }
}

struct Soak {
    session: Option<HostSession<Link>>,
    mirror: Option<DeviceMirror>,
    /// The last status accepted in the current session.
    last: Option<Status>,
    rng: SmallRng,
    session_id: u32,
    totals: Totals,
}

impl Soak {
    fn session(&mut self) -> &mut HostSession<Link> {
        self.session.as_mut().expect("a session is open")
    }

    fn mirror(&mut self) -> &mut DeviceMirror {
        self.mirror.as_mut().expect("a session is configured")
    }

    /// The checks on a status accepted.
    fn check(&mut self, what: &str, s: &Status) -> Result<(), Failure> {
        self.totals.statuses += 1;
        let mirror = self.mirror.as_ref().expect("configured");
        let want = mirror.status();
        if (s.next_sample, s.sample_digest) != (want.next_sample, want.sample_digest) {
            return Err(Failure(format!(
                "WRONG SAMPLES ACCEPTED after {what}: device index {} digest {:#010x}, host sent up to {} digest {:#010x}",
                s.next_sample, s.sample_digest, want.next_sample, want.sample_digest
            )));
        }
        if !mirror.agrees(s) {
            return Err(Failure(format!(
                "device and host disagree after {what}:\n device {s:?}\n host   {want:?}"
            )));
        }
        let tap = self
            .session
            .as_ref()
            .expect("a session is open")
            .transport()
            .inner();
        let matched = tap.replies.iter().any(|r| {
            r.ack_seq == s.ack_seq
                && r.session == s.session
                && r.link == s.link
                && r.next_sample == s.next_sample
                && r.sample_digest == s.sample_digest
        });
        if !matched {
            let theirs: Vec<_> = tap
                .replies
                .iter()
                .filter(|r| r.ack_seq == s.ack_seq)
                .map(|r| r.link)
                .collect();
            return Err(Failure(format!(
                "the device's link counters are not the reference link's after {what} (request {}):\n device    {:?}\n reference {theirs:?}",
                s.ack_seq, s.link
            )));
        }
        self.last = Some(*s);
        Ok(())
    }

    /// Ends the open session: its counters into the totals.
    fn close(&mut self) -> Option<Link> {
        let session = self.session.take()?;
        let HostStats {
            link,
            retransmits,
            stale_replies,
        } = *session.stats();
        self.totals.host.add(&link);
        self.totals.retransmits += u64::from(retransmits);
        self.totals.stale_replies += u64::from(stale_replies);
        if let Some(last) = self.last.take() {
            self.totals.device.add(&last.link);
            self.totals.events_seen += u64::from(last.events);
        }
        Some(session.into_transport())
    }

    /// A new session on `link` with a random configuration.
    fn configure(&mut self, link: Link) -> Result<(), Failure> {
        self.session_id = self.session_id.wrapping_add(1);
        let policy = SessionPolicy {
            idle_polls: 15,
            retries: 100,
        };
        self.session = Some(HostSession::new(link, policy, self.session_id));
        let clearances: &[f32] = if self.rng.random_bool(0.5) {
            &[0.127]
        } else {
            &[0.127, 0.2]
        };
        let config = Config::<MAX_CLEARANCES>::new(PERIOD_S)
            .with_unit(AccelUnit::G)
            .with_sign(SignConvention::SaeJ211)
            .with_origin(TimeOrigin::Threshold)
            .with_full_scale(FULL_SCALE_G)
            .with_clearances(clearances);
        let algorithm = match self.rng.random_range(0..=AlgorithmKind::ALL.len()) {
            0 => None,
            k => Some(Algorithm::new(AlgorithmKind::ALL[k - 1])),
        };
        let on_predictor = algorithm.is_none() && self.rng.random_bool(0.5);
        let mut lc = LinkConfig::from_config(&config)
            .map_err(|e| Failure(format!("the configuration: {e:?}")))?
            .with_fire_policy(FirePolicy {
                on_predictor,
                on_command: true,
            });
        if let Some(a) = &algorithm {
            lc = lc.with_algorithm(a);
        }
        self.mirror = Some(
            DeviceMirror::new(&lc, algorithm.as_ref())
                .map_err(|e| Failure(format!("the mirror: {e}")))?,
        );
        let s = self.session().configure(&lc)?;
        self.totals.sessions += 1;
        self.check("Configure", &s)
    }

    /// Proves that the checks can fail: a session in which the mirror is
    /// told a sample one bit away from the one sent must fail the digest
    /// check. Returns the link for the soak's first real session.
    fn canary(&mut self, link: Link) -> Result<Link, Failure> {
        self.configure(link)?;
        let sent = [-1.0_f32, -2.0, -3.0];
        let s = self.session().samples(0, &sent)?;
        for (i, &x) in sent.iter().enumerate() {
            let told = if i == 1 {
                f32::from_bits(x.to_bits() ^ 1)
            } else {
                x
            };
            self.mirror().step(told);
        }
        let caught = matches!(self.check("the canary", &s), Err(Failure(e)) if e.starts_with("WRONG SAMPLES"));
        if !caught {
            return Err(Failure(
                "the canary: a sample one bit off was not caught by the digest check".into(),
            ));
        }
        println!("  canary: a sample one bit off (the host's side) is caught by the digest check");
        self.last = None;
        self.totals.samples += sent.len() as u64;
        self.close()
            .ok_or_else(|| Failure("the canary: no session".into()))
    }

    /// Streams `xs` in random blocks, then sends `Fire` after sample
    /// `fire_after` when given.
    fn send(&mut self, xs: &[f32], fire_after: Option<usize>) -> Result<(), Failure> {
        let mut i = 0;
        while i < xs.len() {
            let mut len = self.rng.random_range(1..=32).min(xs.len() - i);
            if let Some(f) = fire_after
                && f >= i
                && f < i + len
            {
                len = f - i + 1;
            }
            let block = &xs[i..i + len];
            let first = self.mirror().next_sample();
            let s = self.session().samples(first, block)?;
            for &x in block {
                self.mirror().step(x);
            }
            self.totals.samples += len as u64;
            self.check("Samples", &s)?;
            i += len;
            if fire_after == Some(i - 1) {
                let s = self.session().fire()?;
                self.mirror().fire();
                self.totals.fires_sent += 1;
                self.check("Fire", &s)?;
            }
        }
        Ok(())
    }

    /// Skips `n` sample indices: the next block is sent that far ahead.
    fn gap(&mut self, n: u32) {
        self.mirror().gap(n);
        self.totals.gaps_sent += 1;
    }

    fn reset(&mut self) -> Result<(), Failure> {
        // The device's event counter starts over.
        self.totals.events_seen += self.last.map_or(0, |l| u64::from(l.events));
        let s = self.session().reset()?;
        self.mirror().reset();
        self.totals.resets += 1;
        self.check("Reset", &s)
    }

    fn noise(&mut self, n: usize, amplitude_g: f32) -> Vec<f32> {
        (0..n)
            .map(|_| self.rng.random_range(-amplitude_g..=amplitude_g))
            .collect()
    }

    /// One random event after road noise.
    fn event(&mut self) -> Result<(), Failure> {
        let quiet = self.rng.random_range(300..=1000);
        let road = self.noise(quiet, 0.3);
        self.send(&road, None)?;
        // A latched event (a clearance reached) is re-armed, as an ECU does.
        if self.last.is_some_and(|l| l.phase == LinkPhase::Latched) {
            self.reset()?;
            self.totals.rearms += 1;
        }
        let halfsine = |peak_g: f32, n: usize| -> Vec<f32> {
            (0..n)
                .map(|i| -peak_g * (std::f32::consts::PI * i as f32 / n as f32).sin())
                .collect()
        };
        let mut xs = match self.rng.random_range(0..4) {
            0 => {
                let (a, n) = (
                    self.rng.random_range(20.0..45.0),
                    self.rng.random_range(500..1100),
                );
                halfsine(a, n)
            }
            1 => {
                let (a, n) = (
                    self.rng.random_range(2.0..6.0),
                    self.rng.random_range(600..1500),
                );
                halfsine(a, n)
            }
            2 => {
                let (a, n) = (
                    self.rng.random_range(30.0..120.0),
                    self.rng.random_range(10..40),
                );
                halfsine(a, n)
            }
            _ => {
                let n = self.rng.random_range(1000..3000);
                self.noise(n, 4.0)
            }
        };
        if self.rng.random_bool(0.2) {
            let at = self.rng.random_range(0..xs.len());
            xs[at] = match self.rng.random_range(0..3) {
                0 => f32::NAN,
                1 => f32::NEG_INFINITY,
                _ => -1.5 * FULL_SCALE_G,
            };
            self.totals.sample_faults_sent += 1;
        }
        let fire_after = self
            .rng
            .random_bool(0.2)
            .then(|| self.rng.random_range(0..xs.len()));
        self.totals.events_sent += 1;
        if self.rng.random_bool(0.2) {
            let cut = self.rng.random_range(1..xs.len().max(2));
            let cut = cut.min(xs.len());
            let (head, tail) = xs.split_at(cut);
            let fire_head = fire_after.filter(|&f| f < cut);
            self.send(head, fire_head)?;
            let n = self.rng.random_range(1..=50);
            self.gap(n);
            self.send(tail, fire_after.and_then(|f| f.checked_sub(cut)))
        } else {
            self.send(&xs, fire_after)
        }
    }
}

/// `soak-firmware`: the replay firmware in QEMU under a link fault
/// campaign, every status checked against the host's mirror.
#[derive(clap::Parser)]
#[command(name = "soak-firmware")]
struct Args {
    /// The `replay` firmware ELF for `mps2-an386`.
    elf: PathBuf,
    /// Seconds of streaming.
    #[arg(long, default_value_t = 1800)]
    seconds: u64,
    /// Faults at 1 in N bytes, each way (0: none).
    #[arg(long, default_value_t = 10_000)]
    one_in: u32,
    /// Seed of the session generator and of the fault injector.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

fn print_tally(way: &str, t: &FaultTally) {
    println!(
        "  injected {way}: {} bytes, {} faults ({} bit flips, {} drops, {} duplicates) in {} frames",
        t.bytes,
        t.faults(),
        t.flips,
        t.drops,
        t.duplicates,
        t.frames_hit
    );
}

fn print_link(who: &str, l: &LinkSum) {
    println!(
        "  counted by the {who}: {} frames; {} corrupt ({} COBS, {} CRC, {} length, {} malformed), {} lost, {} out of order, {} duplicates, {} sample gaps, {} overruns",
        l.frames,
        l.corrupt,
        l.cobs,
        l.crc,
        l.length,
        l.malformed,
        l.lost,
        l.out_of_order,
        l.duplicates,
        l.gaps,
        l.overruns
    );
}

fn main() -> ExitCode {
    let args = <Args as clap::Parser>::parse();
    let (qemu, addr) = match start_qemu(&args.elf) {
        Ok(q) => q,
        Err(e) => {
            eprintln!("soak-firmware: {e:#}");
            return ExitCode::FAILURE;
        }
    };
    let io = match connect_tcp(&addr, Duration::from_secs(20)) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("soak-firmware: {e:#}");
            return ExitCode::FAILURE;
        }
    };
    // A request is sent again after 15 empty polls of 2 ms.
    if let Err(e) = io.0.set_read_timeout(Some(Duration::from_millis(2))) {
        eprintln!("soak-firmware: {e}");
        return ExitCode::FAILURE;
    }
    let tap = Tap {
        inner: io,
        link: DeviceLink::new(),
        app: EvaluatorApp::new(),
        replies: VecDeque::new(),
    };
    let mut rng = SmallRng::seed_from_u64(args.seed);
    let injector = FaultInjector::new(tap, SmallRng::seed_from_u64(rng.random()), args.one_in);
    let mut soak = Soak {
        session: None,
        mirror: None,
        last: None,
        rng,
        session_id: 0x534f_0000,
        totals: Totals::default(),
    };
    println!(
        "soak-firmware: {} for {} s, faults at 1 in {} bytes each way, seed {}",
        args.elf.display(),
        args.seconds,
        args.one_in,
        args.seed
    );
    let start = Instant::now();
    let deadline = start + Duration::from_secs(args.seconds);
    let mut next_report = start + Duration::from_mins(1);
    let mut link = Some(injector);
    let result = (|| -> Result<(), Failure> {
        link = Some(soak.canary(link.take().expect("the link"))?);
        while Instant::now() < deadline {
            if let Some(l) = link.take() {
                soak.configure(l)?;
            }
            let events = soak.rng.random_range(5..=40);
            for _ in 0..events {
                if Instant::now() >= deadline {
                    break;
                }
                soak.event()?;
                if Instant::now() >= next_report {
                    next_report += Duration::from_mins(1);
                    let injected = soak.session().transport().to_device().faults()
                        + soak.session().transport().from_device().faults();
                    println!(
                        "  {:>5.0} s: {} samples, {} events, {} faults injected",
                        start.elapsed().as_secs_f64(),
                        soak.totals.samples,
                        soak.totals.events_sent,
                        injected
                    );
                }
            }
            if soak.rng.random_bool(0.3) {
                soak.reset()?;
            } else {
                link = soak.close();
            }
        }
        Ok(())
    })();
    let wall = start.elapsed().as_secs_f64();
    let injector = soak.close().or(link);
    drop(qemu);
    let t = &soak.totals;
    println!(
        "soak-firmware: {wall:.0} s, {} samples ({:.0} s of 10 kHz), {} statuses checked, {} sessions, {} resets ({} re-arms of a latched event)",
        t.samples,
        t.samples as f64 * f64::from(PERIOD_S),
        t.statuses,
        t.sessions,
        t.resets,
        t.rearms
    );
    println!(
        "  sent: {} events ({} seen by the device), {} NaN/infinite/saturated samples, {} gaps, {} fire commands",
        t.events_sent, t.events_seen, t.sample_faults_sent, t.gaps_sent, t.fires_sent
    );
    if let Some(inj) = &injector {
        print_tally("host to device", inj.to_device());
        print_tally("device to host", inj.from_device());
    }
    print_link("device", &t.device);
    print_link("host", &t.host);
    println!(
        "  host retransmissions {}, stale replies {}",
        t.retransmits, t.stale_replies
    );
    // The tallies that must come out exactly: the link is lockstep, so no
    // request is ever skipped, and every gap sent is a gap counted.
    let result = result.and_then(|()| {
        let d = &t.device;
        if d.gaps != t.gaps_sent || d.lost != 0 || d.out_of_order != 0 || d.overruns != 0 {
            return Err(Failure(format!(
                "the device counted {} sample gaps of the {} sent, {} lost frames, {} out of order, {} overruns (all but the gaps must be 0)",
                d.gaps, t.gaps_sent, d.lost, d.out_of_order, d.overruns
            )));
        }
        Ok(())
    });
    match result {
        Ok(()) => {
            println!(
                "soak-firmware: PASS: 0 wrong samples accepted, device and host agreed on every status, the device counted every fault as the reference link"
            );
            ExitCode::SUCCESS
        }
        Err(Failure(e)) => {
            eprintln!("soak-firmware: FAILED: {e}");
            ExitCode::FAILURE
        }
    }
}
