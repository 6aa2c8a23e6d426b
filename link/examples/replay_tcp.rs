//! Replays a pulse to a device over TCP (QEMU's UART with
//! `-serial tcp:127.0.0.1:PORT,server=on,wait=on`, or a serial-to-TCP
//! bridge) and checks the device's result against the host evaluator, bit
//! for bit.
//!
//! ```text
//! cargo run -p rttf-link --features std --example replay-tcp -- 127.0.0.1:PORT [samples.txt]
//! ```
//!
//! Without a file it replays the 14 mph, c = 10 in spring-mass pulse of
//! `docs/method.md` (section 4) at 10 kHz (RTTF 30.8 ms at 5 in, 34.9 ms at
//! 6 in); a file holds one sample in g per line (SAE J211 signs, 10 kHz).
//! Exit status 0 only when the device and the host agree.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use rttf_core::{Config, Evaluator};
use rttf_link::{HostSession, IoTransport, LinkConfig, ReplayOptions, SessionPolicy, Status};

fn spring_mass_pulse() -> Vec<f32> {
    let v0 = 14.0 * 0.447_04_f64;
    let w = v0 / 0.254;
    (0..1600)
        .map(|i| {
            let t = f64::from(i) * 1.0e-4;
            let d = if w * t <= std::f64::consts::PI {
                v0 * w * (w * t).sin()
            } else {
                0.0
            };
            (-d / 9.806_65) as f32
        })
        .collect()
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let Some(addr) = args.next() else {
        eprintln!("usage: replay-tcp HOST:PORT [samples.txt]");
        return ExitCode::from(2);
    };
    let samples = match args.next() {
        Some(path) => match std::fs::read_to_string(&path) {
            Ok(text) => text
                .lines()
                .filter_map(|l| l.trim().parse::<f32>().ok())
                .collect(),
            Err(e) => {
                eprintln!("{path}: {e}");
                return ExitCode::from(2);
            }
        },
        None => spring_mass_pulse(),
    };

    // QEMU may still be starting: retry the connection for a while.
    let deadline = Instant::now() + Duration::from_secs(20);
    let transport = loop {
        match IoTransport::connect_tcp(addr.as_str(), Duration::from_millis(200)) {
            Ok(t) => break t,
            Err(e) if Instant::now() < deadline => {
                let _ = e;
                std::thread::sleep(Duration::from_millis(100));
            }
            Err(e) => {
                eprintln!("connect {addr}: {e}");
                return ExitCode::from(2);
            }
        }
    };

    let core = Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.1524]);
    let config = LinkConfig::from_config(&core).expect("two clearances");
    let session_id = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.subsec_nanos() | 1);
    let mut session = HostSession::new(transport, SessionPolicy::default(), session_id);
    let started = Instant::now();
    let got = match session.replay(&config, &samples, &ReplayOptions::default(), |_, _| {}) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("replay failed: {e}");
            return ExitCode::FAILURE;
        }
    };
    let elapsed = started.elapsed();

    let mut ev = Evaluator::new(&core).expect("valid configuration");
    for &x in &samples {
        ev.step(x);
    }
    let want = Status::from_evaluator(&ev);

    println!(
        "replayed {} samples in {:.2} s; device step {}, phase {:?}",
        samples.len(),
        elapsed.as_secs_f64(),
        got.step_index,
        got.phase
    );
    for (i, c) in got.clearances().iter().enumerate() {
        println!(
            "clearance {i}: t_clearance {:?} s, RTTF {:?} s, fire required at step {:?}",
            c.t_clearance_s, c.rttf_s, c.fire_required_step
        );
    }
    println!(
        "device: fire line pulses {}, fire step {:?}, link {:?}",
        got.fire_pulses, got.fire_step, got.link
    );
    println!("host: {:?}", session.stats());

    let same = got.clearances() == want.clearances()
        && got.travel_m.to_bits() == want.travel_m.to_bits()
        && got.step_index == want.step_index
        && got.faults == want.faults;
    if same {
        println!("device and host evaluator agree bit for bit");
        ExitCode::SUCCESS
    } else {
        eprintln!("MISMATCH: host evaluator {want:?}");
        ExitCode::FAILURE
    }
}
