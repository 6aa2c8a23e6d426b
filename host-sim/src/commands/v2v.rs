//! `rttf-sim v2v`: two vehicles head-on, each front a Kelvin element
//! (docs/method.md section 7), each vehicle's pulse and RTTF.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use rttf_core::models::{Kelvin, PulseModel, V2v, V2vPulse};
use rttf_core::units::G0;

use crate::args::{CriterionArgs, TextOrJson};
use crate::evaluate::EvalOptions;
use crate::quantity::{Duration, Frequency, Length, Mass, Speed};
use crate::report::OutputFormat;
pub use crate::v2v::{ClearanceReport, ResultantReport, V2vReport, VehicleReport};

/// How one vehicle's front is given.
#[derive(Clone, Copy, Debug)]
pub enum Front {
    /// Identified from its rigid barrier test: speed (m/s), dynamic crush
    /// (m), its time (s).
    BarrierTest {
        /// Barrier test speed, m/s.
        speed_mps: f64,
        /// Dynamic crush, m.
        crush_m: f64,
        /// Time of dynamic crush, s.
        tm_s: f64,
    },
    /// Damping ratio and natural frequency (Hz).
    Kelvin {
        /// Damping ratio z.
        damping: f64,
        /// Natural frequency, Hz.
        frequency_hz: f64,
    },
}

/// The `v2v` inputs, in SI units.
#[derive(Clone, Debug)]
pub struct V2vArgs {
    /// Masses, kg.
    pub masses_kg: [f64; 2],
    /// Fronts.
    pub fronts: [Front; 2],
    /// Closing speed, m/s.
    pub closing_speed_mps: f64,
    /// Clearances, m.
    pub clearances_m: Vec<f64>,
    /// Inflation time, s.
    pub inflation_s: f64,
    /// Sample rate of the written pulses, Hz.
    pub rate_hz: f64,
    /// Folder for the pulses.
    pub output: Option<PathBuf>,
    /// Output format.
    pub format: OutputFormat,
    /// Folder for `v2v.svg`.
    pub plot: Option<PathBuf>,
    /// The HTML review report to write.
    pub html: Option<PathBuf>,
}

fn front(f: Front, n: usize) -> anyhow::Result<Kelvin> {
    match f {
        Front::BarrierTest {
            speed_mps,
            crush_m,
            tm_s,
        } => Kelvin::from_barrier_test(speed_mps, crush_m, tm_s)
            .map_err(|e| anyhow::anyhow!("vehicle {n}'s barrier test: {e}")),
        Front::Kelvin {
            damping,
            frequency_hz,
        } => Kelvin::new(10.0, damping, frequency_hz)
            .map_err(|e| anyhow::anyhow!("vehicle {n}'s front: {e}")),
    }
}

fn write_pulse(
    dir: &Path,
    n: usize,
    p: &V2vPulse,
    mass: f64,
    rate: f64,
) -> anyhow::Result<PathBuf> {
    let period = 1.0 / rate;
    let last = ((p.duration() + 0.05) / period).ceil() as i64;
    let mut s = String::new();
    s.push_str("# rttf-sim v2v: vehicle pulse F/m, SAE J211 sign (deceleration negative)\n");
    let _ = writeln!(
        s,
        "# vehicle: {n}\n# mass_kg: {mass}\n# v0_mps: {}",
        p.impact_speed()
    );
    s.push_str("time_s,accel_g\n");
    for i in 0..=last {
        let t = i as f64 * period;
        let _ = writeln!(s, "{},{}", t, -p.decel(t) / G0 + 0.0);
    }
    fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join(format!("vehicle{n}.csv"));
    fs::write(&path, s).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

/// `rttf-sim v2v` options.
#[derive(Debug, clap::Args)]
pub struct V2vCli {
    /// Mass of vehicle 1 (e.g. 1500kg, 3300lb).
    #[arg(long, value_name = "M")]
    pub mass1: Mass,
    /// Mass of vehicle 2.
    #[arg(long, value_name = "M")]
    pub mass2: Mass,
    /// Closing speed.
    #[arg(long, value_name = "SPEED")]
    pub closing_speed: Speed,
    /// Vehicle 1's barrier test: dynamic crush.
    #[arg(long, value_name = "LEN", requires_all = ["tm1", "test_speed1"], conflicts_with_all = ["damping1", "frequency1"])]
    pub crush1: Option<Length>,
    /// Vehicle 1's barrier test: time of dynamic crush.
    #[arg(long, value_name = "DUR")]
    pub tm1: Option<Duration>,
    /// Vehicle 1's barrier test: speed.
    #[arg(long, value_name = "SPEED")]
    pub test_speed1: Option<Speed>,
    /// Vehicle 1's front: damping ratio z (instead of a barrier test).
    #[arg(long, value_name = "Z", requires = "frequency1")]
    pub damping1: Option<f64>,
    /// Vehicle 1's front: natural frequency.
    #[arg(long, value_name = "FREQ")]
    pub frequency1: Option<Frequency>,
    /// Vehicle 2's barrier test: dynamic crush.
    #[arg(long, value_name = "LEN", requires_all = ["tm2", "test_speed2"], conflicts_with_all = ["damping2", "frequency2"])]
    pub crush2: Option<Length>,
    /// Vehicle 2's barrier test: time of dynamic crush.
    #[arg(long, value_name = "DUR")]
    pub tm2: Option<Duration>,
    /// Vehicle 2's barrier test: speed.
    #[arg(long, value_name = "SPEED")]
    pub test_speed2: Option<Speed>,
    /// Vehicle 2's front: damping ratio z.
    #[arg(long, value_name = "Z", requires = "frequency2")]
    pub damping2: Option<f64>,
    /// Vehicle 2's front: natural frequency.
    #[arg(long, value_name = "FREQ")]
    pub frequency2: Option<Frequency>,
    /// Clearances and inflation time.
    #[command(flatten)]
    pub criterion: CriterionArgs,
    /// Sample rate of the written pulses.
    #[arg(long, value_name = "FREQ", default_value = "10kHz")]
    pub rate: Frequency,
    /// Write each vehicle's pulse (vehicle1.csv, vehicle2.csv) here.
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = TextOrJson::Text)]
    pub format: TextOrJson,
    /// Vehicle 1's front from its recorded barrier test: v0, C, tm of the
    /// pulse summary, Kelvin identification (as `fit --model kelvin`).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["crush1", "damping1"])]
    pub vehicle1_from: Option<PathBuf>,
    /// The impact speed of --vehicle1-from's test (default: the file's).
    #[arg(long, value_name = "SPEED", requires = "vehicle1_from")]
    pub vehicle1_v0: Option<Speed>,
    /// Vehicle 2's front from its recorded barrier test.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["crush2", "damping2"])]
    pub vehicle2_from: Option<PathBuf>,
    /// The impact speed of --vehicle2-from's test (default: the file's).
    #[arg(long, value_name = "SPEED", requires = "vehicle2_from")]
    pub vehicle2_v0: Option<Speed>,
    /// Write `v2v.svg` (both pulses, dv and occupant travel) here.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Write the crash's HTML review report (one self-contained page).
    #[arg(long, value_name = "OUT.html")]
    pub html: Option<PathBuf>,
}

/// Largest difference between a front's implied barrier restitution and
/// its record's that `v2v` accepts without a warning.
pub const RESTITUTION_TOLERANCE: f64 = 0.05;

/// The warning for vehicle `n`'s front whose implied barrier restitution
/// `e_model` is more than [`RESTITUTION_TOLERANCE`] from its record's
/// `e_record`; `None` within it.
pub fn restitution_warning(n: usize, e_model: f64, e_record: f64) -> Option<String> {
    ((e_model - e_record).abs() > RESTITUTION_TOLERANCE).then(|| {
        format!(
            "vehicle {n}: the front rebounds from a barrier with e {e_model:.3}, its record with {e_record:.3} (more than {RESTITUTION_TOLERANCE} apart): its dv in this crash is off by up to that share of (1 + e)"
        )
    })
}

/// The Kelvin front of a recorded barrier test (`v2v --vehicleN-from`):
/// the restitution-aware fit ([`crate::fit::kelvin_front`]).
fn front_from_record(n: usize, file: &std::path::Path, v0: Option<Speed>) -> anyhow::Result<Front> {
    let options = EvalOptions {
        v0_mps: v0.map(Speed::si),
        ..EvalOptions::default()
    };
    let (record, _) =
        crate::fit::read_record(file, &crate::input::ReadOptions::default(), &options)
            .map_err(|e| anyhow::anyhow!("--vehicle{n}-from: {e}"))?;
    if let Some(w) = crate::fit::v0_warning(file, &record) {
        eprintln!("rttf-sim: warning: --vehicle{n}-from {w}");
    }
    let (k, fit) = crate::fit::kelvin_front(&record)
        .map_err(|e| anyhow::anyhow!("--vehicle{n}-from {}: {e}", file.display()))?;
    let e_model = k.restitution().unwrap_or(0.0);
    eprintln!(
        "rttf-sim: vehicle {n} from {}: v0 {:.3} m/s, C {:.1} mm, tm {:.2} ms, e {:.3} -> z {:.4}, f {:.3} Hz, barrier e {:.3} ({})",
        file.display(),
        record.v0,
        record.crush * 1e3,
        record.tm * 1e3,
        record.restitution,
        k.damping_ratio(),
        k.frequency_hz(),
        e_model,
        fit.method
    );
    if let Some(w) = restitution_warning(n, e_model, record.restitution) {
        eprintln!("rttf-sim: warning: {w}");
    }
    if !fit.converged {
        eprintln!(
            "rttf-sim: warning: vehicle {n}: the least squares did not converge; its best point is used"
        );
    }
    Ok(Front::Kelvin {
        damping: k.damping_ratio(),
        frequency_hz: k.frequency_hz(),
    })
}

impl V2vCli {
    /// The plain options of [`run`].
    pub fn to_args(&self) -> anyhow::Result<V2vArgs> {
        use {Front, V2vArgs};
        let front = |n: usize,
                     test: (Option<Length>, Option<Duration>, Option<Speed>),
                     kelvin: (Option<f64>, Option<Frequency>)|
         -> anyhow::Result<Front> {
            match (test, kelvin) {
                _ if n == 1 && self.vehicle1_from.is_some() => front_from_record(
                    1,
                    self.vehicle1_from
                        .as_deref()
                        .unwrap_or(std::path::Path::new("")),
                    self.vehicle1_v0,
                ),
                _ if n == 2 && self.vehicle2_from.is_some() => front_from_record(
                    2,
                    self.vehicle2_from
                        .as_deref()
                        .unwrap_or(std::path::Path::new("")),
                    self.vehicle2_v0,
                ),
                ((Some(c), Some(tm), Some(v)), _) => Ok(Front::BarrierTest {
                    speed_mps: v.si(),
                    crush_m: c.si(),
                    tm_s: tm.si(),
                }),
                (_, (Some(z), Some(f))) => Ok(Front::Kelvin {
                    damping: z,
                    frequency_hz: f.si(),
                }),
                _ => anyhow::bail!(
                    "vehicle {n}: give --crush{n} --tm{n} --test-speed{n}, --damping{n} --frequency{n}, or --vehicle{n}-from FILE"
                ),
            }
        };
        Ok(V2vArgs {
            masses_kg: [self.mass1.si(), self.mass2.si()],
            fronts: [
                front(
                    1,
                    (self.crush1, self.tm1, self.test_speed1),
                    (self.damping1, self.frequency1),
                )?,
                front(
                    2,
                    (self.crush2, self.tm2, self.test_speed2),
                    (self.damping2, self.frequency2),
                )?,
            ],
            closing_speed_mps: self.closing_speed.si(),
            clearances_m: self.criterion.clearances_m(),
            inflation_s: self.criterion.inflation.si(),
            rate_hz: self.rate.si(),
            output: self.output.clone(),
            format: self.format.into(),
            plot: self.plot.clone(),
            html: self.html.clone(),
        })
    }
}

impl V2vCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        run(&self.to_args()?)
    }
}

/// The `v2v` report and the two vehicles' pulses (what `run` prints and
/// writes; the Python package's `models.v2v` returns the same report).
/// `args`' output, format and plot are not used here.
pub fn solve(args: &V2vArgs) -> anyhow::Result<(V2vReport, [V2vPulse; 2])> {
    let [f1, f2] = args.fronts;
    let (k1, k2) = (front(f1, 1)?, front(f2, 2)?);
    let [m1, m2] = args.masses_kg;
    let crash = V2v::new(m1, &k1, m2, &k2, args.closing_speed_mps)
        .map_err(|e| anyhow::anyhow!("v2v: {e}"))?;
    if !(args.rate_hz.is_finite() && (1_000.0..=100_000.0).contains(&args.rate_hz)) {
        anyhow::bail!("--rate must be 1 kHz to 100 kHz, not {} Hz", args.rate_hz);
    }
    let default = [f64::from(rttf_core::config::DEFAULT_CLEARANCE_M)];
    let clearances: &[f64] = if args.clearances_m.is_empty() {
        &default
    } else {
        &args.clearances_m
    };
    let pulses = [crash.pulse1(), crash.pulse2()];
    let vehicle = |i: usize, k: &Kelvin| {
        let v = crash.vehicles()[i];
        let p = &pulses[i];
        VehicleReport {
            mass_kg: v.mass_kg,
            damping_ratio: k.damping_ratio(),
            frequency_hz: k.frequency_hz(),
            barrier_restitution: k.restitution(),
            delta_v_mps: v.delta_v_mps,
            peak_decel_mps2: v.peak_decel_mps2,
            t_peak_s: v.t_peak_s,
            crush_m: v.crush_m,
            crush_share: v.crush_share,
            energy_j: v.energy_j,
            ebs_mps: v.ebs_mps,
            clearances: clearances
                .iter()
                .map(|&c| ClearanceReport {
                    clearance_m: c,
                    t_clearance_s: p.time_to_travel(c),
                    rttf_s: p.required_time_to_fire(c, args.inflation_s),
                })
                .collect(),
        }
    };
    let report = V2vReport {
        closing_speed_mps: crash.closing_speed(),
        restitution: crash.restitution(),
        t_separation_s: crash.separation_time(),
        max_approach_m: crash.max_approach(),
        t_max_approach_s: crash.t_max_approach(),
        vehicles: [vehicle(0, &k1), vehicle(1, &k2)],
        resultant: crash.resultant().map(|r| ResultantReport {
            restitution: r.restitution,
            restitution_error: r.restitution_error,
            delta_v_mps: r.delta_v_mps,
            delta_v_error_mps: r.delta_v_error_mps,
        }),
    };
    Ok((report, pulses))
}

/// Computes and prints the `v2v` report, writing the pulses with `-o`.
pub fn run(args: &V2vArgs) -> anyhow::Result<ExitCode> {
    let (report, pulses) = solve(args)?;
    let default = [f64::from(rttf_core::config::DEFAULT_CLEARANCE_M)];
    let clearances: &[f64] = if args.clearances_m.is_empty() {
        &default
    } else {
        &args.clearances_m
    };
    if let Some(dir) = &args.output {
        for (i, p) in pulses.iter().enumerate() {
            let path = write_pulse(dir, i + 1, p, args.masses_kg[i], args.rate_hz)?;
            eprintln!("rttf-sim: wrote {}", path.display());
        }
    }
    if let Some(dir) = &args.plot {
        let what = format!(
            "m1 {:.0} kg, m2 {:.0} kg, closing speed {:.2} m/s ({:.1} km/h)",
            args.masses_kg[0],
            args.masses_kg[1],
            args.closing_speed_mps,
            args.closing_speed_mps / rttf_core::units::KMH
        );
        let path = crate::plot::write_v2v_svg(dir, &pulses, clearances, args.inflation_s, &what)?;
        eprintln!("rttf-sim: wrote {}", path.display());
    }
    if let Some(path) = &args.html {
        let command = crate::review::command_line();
        let html = crate::review::v2v::page(&report, &pulses, args.inflation_s, &command);
        std::fs::write(path, html)
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
        eprintln!("rttf-sim: wrote {}", path.display());
    }
    match args.format {
        OutputFormat::Json => println!("{}", serde_json::to_string(&report)?),
        OutputFormat::Text | OutputFormat::Csv => print_text(&report),
    }
    Ok(ExitCode::SUCCESS)
}

fn ms(t: Option<f64>) -> String {
    t.map_or_else(|| "-".to_string(), |t| format!("{:.2} ms", t * 1e3))
}

fn print_text(r: &V2vReport) {
    println!(
        "head-on at {:.2} m/s: e = {:.4}, separation {:.1} ms, max approach {:.1} mm at {:.1} ms",
        r.closing_speed_mps,
        r.restitution,
        r.t_separation_s * 1e3,
        r.max_approach_m * 1e3,
        r.t_max_approach_s * 1e3
    );
    for (i, v) in r.vehicles.iter().enumerate() {
        println!(
            "vehicle {} ({:.0} kg, z {:.4}, f {:.3} Hz): dv {:.2} m/s, peak {:.1} m/s^2 ({:.1} g) at {:.1} ms, crush {:.1} mm ({:.0} %), energy {:.1} kJ, EBS {:.2} m/s",
            i + 1,
            v.mass_kg,
            v.damping_ratio,
            v.frequency_hz,
            v.delta_v_mps,
            v.peak_decel_mps2,
            v.peak_decel_mps2 / G0,
            v.t_peak_s * 1e3,
            v.crush_m * 1e3,
            v.crush_share * 100.0,
            v.energy_j / 1e3,
            v.ebs_mps
        );
        for c in &v.clearances {
            println!(
                "  clearance {:.1} mm: reached at {}, RTTF {}",
                c.clearance_m * 1e3,
                ms(c.t_clearance_s),
                ms(c.rttf_s)
            );
        }
    }
    if let Some(res) = &r.resultant {
        println!(
            "resultant Kelvin element: e = {:.4} (error {:+.2e}), dv {:.2} / {:.2} m/s (errors {:+.2e} / {:+.2e} m/s)",
            res.restitution,
            res.restitution_error,
            res.delta_v_mps[0],
            res.delta_v_mps[1],
            res.delta_v_error_mps[0],
            res.delta_v_error_mps[1]
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_front_whose_barrier_restitution_strays_is_warned_about() {
        // Issue 19: a dv-only Camry front rebounds at 0.95 against its
        // record's 0.158.
        let w = restitution_warning(1, 0.95, 0.158).unwrap();
        assert!(w.contains("e 0.950") && w.contains("0.158"), "{w}");
        assert!(restitution_warning(2, 0.20, 0.158).is_none());
        assert!(restitution_warning(2, 0.158 + 0.049, 0.158).is_none());
        assert!(restitution_warning(2, 0.158 + 0.051, 0.158).is_some());
    }
}
