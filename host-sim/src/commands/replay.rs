//! `rttf-sim replay`: hardware-in-loop replay of recorded pulses.
//!
//! Each file is prepared exactly as `evaluate` prepares it (bias, filter,
//! `v0`, configuration), then streamed over the `rttf-link` protocol to a
//! device: QEMU running the firmware (`--qemu ELF`, over its UART0 on a
//! loopback TCP port), a serial port, a TCP address, or an in-process
//! software device (`--loopback`, the core behind the same link code).
//! `--algorithm NAME[:k=v,...]` configures the device's fire algorithm
//! (its latched decision drives the fire line) and runs the same
//! `Sensor<Algorithm>` on the host. The host runs its own `rttf-core`
//! evaluator over the same frames and compares the device's status with its
//! own after every frame: `agree` is true only when every status matched
//! (steps, travel to the bit, clearances, RTTF, flags, fault counters, the
//! algorithm's fire step) and the link counted no fault. The replay itself
//! is [`crate::hil`], which the scorecard calls too.
//!
//! `--lockstep` (the default) sends a frame and waits for its status;
//! `--realtime` also paces the frames at the file's sample rate, as a bench
//! with a real ECU needs.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context as _;
use rttf_core::sensing::Algorithm;
use rttf_link::{EvaluatorApp, IoTransport, Loopback, Transport};

use crate::args::{EvalArgs, TextOrJson};
use crate::evaluate::{EvalPlan, prepare};
use crate::hil::{HilOptions, connect_tcp, replay_prepared, start_qemu};
pub use crate::hil::{REPLAY_CLEARANCES, ReplayReport};
use crate::report::OutputFormat;

/// Where `replay` streams to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Device {
    /// The firmware ELF booted in QEMU (mps2-an386), over its UART.
    Qemu(PathBuf),
    /// A serial port at a baud rate.
    Serial {
        /// The port.
        port: String,
        /// Its baud rate.
        baud: u32,
    },
    /// A device listening on a TCP address.
    Tcp(String),
    /// The in-process software device (the core behind the link).
    Loopback,
}

/// Options of `replay` (plain: `cli.rs` builds them).
#[derive(Clone, Debug)]
pub struct ReplayArgs {
    /// Pulse files.
    pub files: Vec<PathBuf>,
    /// The device.
    pub device: Device,
    /// Pace the frames at the file's sample rate (else lockstep).
    pub realtime: bool,
    /// Samples per frame (1 to 32).
    pub block: usize,
    /// How each file is read and prepared (as `evaluate`).
    pub plan: EvalPlan,
    /// Output format (text or json).
    pub format: OutputFormat,
    /// The fire algorithm the device runs (and the host beside it).
    pub algorithm: Option<Algorithm>,
}

/// Loads and prepares one file, then replays it over `transport`.
fn replay_one<T: Transport>(
    transport: T,
    file: &Path,
    args: &ReplayArgs,
    algorithm: Option<&Algorithm>,
    session_id: u32,
    fires_on_predictor: bool,
) -> anyhow::Result<ReplayReport>
where
    T::Error: std::fmt::Debug,
{
    let pulse = crate::evaluate::load(file, &args.plan.read)?;
    let prepared = prepare(pulse, &args.plan.options)?;
    replay_prepared(
        transport,
        &prepared,
        algorithm,
        &HilOptions {
            block: args.block,
            realtime: args.realtime,
            fires_on_predictor,
        },
        session_id,
    )
}

fn print(r: &ReplayReport, format: OutputFormat) -> anyhow::Result<()> {
    if format == OutputFormat::Json {
        println!("{}", serde_json::to_string(r)?);
        return Ok(());
    }
    let ms = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{:.4} ms", v * 1e3));
    let step = |x: Option<u32>| x.map_or("-".to_string(), |v| format!("step {v}"));
    let algorithm = r.algorithm.as_ref().map_or(String::new(), |a| {
        format!(
            "; {a} fire host {} / device {}",
            step(r.host_sensor_fire_step),
            step(r.device_sensor_fire_step)
        )
    });
    println!(
        "{}: {} samples in {} frames; RTTF host {} / device {}; fire host {} / device {}{}{}; {}",
        r.file,
        r.samples,
        r.frames,
        ms(r.host_rttf_s),
        ms(r.device_rttf_s),
        step(r.host_fire_step),
        step(r.device_fire_step),
        algorithm,
        if r.device_fired {
            " (fire line driven)"
        } else {
            ""
        },
        if r.agree {
            "AGREE step for step".to_string()
        } else {
            format!(
                "DISAGREE (first at frame {:?}, {} link faults)",
                r.first_mismatch_frame, r.device_link_faults
            )
        }
    );
    Ok(())
}

/// `rttf-sim replay` options.
#[derive(Debug, clap::Args)]
pub struct ReplayCli {
    /// Pulse files.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Boot this firmware ELF in QEMU (mps2-an386) and replay over its UART.
    #[arg(long, value_name = "FIRMWARE_ELF", group = "device")]
    pub qemu: Option<PathBuf>,
    /// Replay over this serial port.
    #[arg(long, value_name = "PORT", group = "device")]
    pub serial: Option<String>,
    /// Serial baud rate.
    #[arg(long, default_value_t = 115_200)]
    pub baud: u32,
    /// Replay to a device listening on this TCP address.
    #[arg(long, value_name = "ADDR", group = "device")]
    pub tcp: Option<String>,
    /// Replay to an in-process software device (the core behind the link).
    #[arg(long, group = "device")]
    pub loopback: bool,
    /// Send a frame, wait for its status (deterministic; the default).
    #[arg(long, conflicts_with = "realtime")]
    pub lockstep: bool,
    /// Pace the frames at the file's sample rate.
    #[arg(long)]
    pub realtime: bool,
    /// Samples per frame (1 to 32).
    #[arg(long, default_value_t = 16)]
    pub block: usize,
    /// Evaluation options.
    #[command(flatten)]
    pub eval: EvalArgs,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = TextOrJson::Text)]
    pub format: TextOrJson,
    /// The fire algorithm the device runs (and the host beside it):
    /// `NAME[:k=v,...]`, NAME one of dv-gate, window, predicted, immunity,
    /// vt-boundary, combined, values with units
    /// (`window:window=10ms,threshold=1.5m/s`). Its
    /// latched decision drives the device's fire line.
    #[arg(long, value_name = "NAME[:k=v,...]")]
    pub algorithm: Option<String>,
}

impl ReplayCli {
    /// The plain options of [`run`].
    pub fn to_args(&self) -> anyhow::Result<ReplayArgs> {
        let device = match (&self.qemu, &self.serial, &self.tcp, self.loopback) {
            (Some(elf), _, _, _) => Device::Qemu(elf.clone()),
            (_, Some(port), _, _) => Device::Serial {
                port: port.clone(),
                baud: self.baud,
            },
            (_, _, Some(addr), _) => Device::Tcp(addr.clone()),
            (_, _, _, true) => Device::Loopback,
            _ => anyhow::bail!(
                "replay needs a device: --qemu ELF, --serial PORT, --tcp ADDR or --loopback"
            ),
        };
        let algorithm = match &self.algorithm {
            Some(spec) => Some(
                crate::hil::parse_algorithm(spec)
                    .map_err(|e| anyhow::anyhow!("--algorithm: {e}"))?,
            ),
            None => None,
        };
        Ok(ReplayArgs {
            files: self.files.clone(),
            device,
            realtime: self.realtime,
            block: self.block,
            plan: self.eval.plan(),
            format: self.format.into(),
            algorithm,
        })
    }

    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        run(&self.to_args()?)
    }
}

/// Runs the replay; exit 1 when a device disagrees with the host.
pub fn run(args: &ReplayArgs) -> anyhow::Result<ExitCode> {
    let algorithm = args.algorithm.as_ref();
    let mut disagree = 0usize;
    for (n, file) in args.files.iter().enumerate() {
        let session = u32::try_from(n)
            .unwrap_or(u32::MAX)
            .wrapping_add(0x5254_0001);
        let report = match &args.device {
            Device::Qemu(elf) => {
                // A fresh QEMU per file: every replay starts from reset.
                let (qemu, addr) = start_qemu(elf)?;
                let t = connect_tcp(&addr, Duration::from_secs(20))?;
                let r = replay_one(t, file, args, algorithm, session, true);
                drop(qemu);
                r?
            }
            Device::Tcp(addr) => replay_one(
                connect_tcp(addr, Duration::from_secs(5))?,
                file,
                args,
                algorithm,
                session,
                true,
            )?,
            Device::Serial { port, baud } => {
                let p = serialport::new(port, *baud)
                    .timeout(Duration::from_millis(200))
                    .open()
                    .with_context(|| format!("cannot open serial port {port}"))?;
                replay_one(IoTransport(p), file, args, algorithm, session, true)?
            }
            Device::Loopback => {
                let app = EvaluatorApp::<REPLAY_CLEARANCES>::default();
                replay_one(Loopback::new(app), file, args, algorithm, session, false)?
            }
        };
        if !report.agree {
            disagree += 1;
        }
        print(&report, args.format)?;
    }
    Ok(if disagree > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
