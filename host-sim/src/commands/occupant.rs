//! `rttf-sim occupant`: a test's dummy identified as core's restrained
//! occupant ([`crate::occupant`]): the measured and the model's time to
//! each clearance beside free flight, the restraint's parameters with
//! their standard errors, the RMS error, the peak deceleration and the
//! ridedown efficiency; `--plot` the travels.

use std::path::PathBuf;
use std::process::ExitCode;

use rttf_core::units::G0;

use crate::args::{CriterionArgs, TextOrJson};
use crate::input::dummy_rule::{Seat, Segment};
use crate::occupant::{IdentifyOptions, OccupantReport, identify};
use crate::quantity::{Duration, Speed};

/// `rttf-sim occupant` options.
#[derive(Debug, clap::Args)]
pub struct OccupantCli {
    /// The crash test (EV5 or ISO-MME: its header, folder or zip).
    pub file: PathBuf,
    /// The dummy's seat: driver or passenger.
    #[arg(long, value_name = "SEAT", default_value = "driver")]
    pub seat: Seat,
    /// The body segment whose x acceleration is used: chest, pelvis or head.
    #[arg(long, value_name = "SEGMENT", default_value = "chest")]
    pub segment: Segment,
    /// End of the fit window (default: the first of the measured travel's
    /// maximum and 100 ms).
    #[arg(long, value_name = "DUR")]
    pub until: Option<Duration>,
    /// Fit the restraint's damping ratio too (else it is 0).
    #[arg(long)]
    pub fit_damping: bool,
    /// Impact speed, for the ridedown efficiency (default: the file's).
    #[arg(long, value_name = "SPEED")]
    pub v0: Option<Speed>,
    /// Clearances and inflation time.
    #[command(flatten)]
    pub criterion: CriterionArgs,
    /// Write `<stem>_occupant.svg` (measured and model travel, clearance
    /// lines) here.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = TextOrJson::Text)]
    pub format: TextOrJson,
}

impl OccupantCli {
    /// Runs the command; an error (exit 2) when the test cannot be
    /// identified.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let options = IdentifyOptions {
            seat: self.seat,
            segment: self.segment,
            until_s: self.until.map(Duration::si),
            fit_damping: self.fit_damping,
            clearances_m: self.criterion.clearances_m(),
            inflation_s: self.criterion.inflation.si(),
            v0_mps: self.v0.map(Speed::si),
        };
        let id = identify(&self.file, &options)?;
        for w in &id.report.warnings {
            eprintln!("rttf-sim: warning: {w}");
        }
        match self.format {
            TextOrJson::Json => println!("{}", serde_json::to_string(&id.report)?),
            TextOrJson::Text => print_text(&id.report),
        }
        if let Some(dir) = &self.plot {
            let path = crate::plot::write_occupant_svg(dir, &id.report, &id.traces)?;
            eprintln!("rttf-sim: wrote {}", path.display());
        }
        Ok(ExitCode::SUCCESS)
    }
}

fn ms(t: Option<f64>) -> String {
    t.map_or("-".into(), |t| format!("{:.2} ms", t * 1e3))
}

fn se(v: Option<f64>, scale: f64, unit: &str) -> String {
    v.map_or(String::new(), |v| format!(" (SE {:.3}{unit})", v * scale))
}

fn print_text(r: &OccupantReport) {
    println!(
        "{}: {} {}, channel {}",
        r.file, r.seat, r.segment, r.channel
    );
    println!("  vehicle pulse {}", r.vehicle_channel);
    println!(
        "  restraint fitted to the measured travel up to {:.1} ms ({}):",
        r.until_s * 1e3,
        r.termination
    );
    println!(
        "    slack {:.2} mm{}{}",
        r.slack_m * 1e3,
        se(r.slack_se_m, 1e3, " mm"),
        if r.slack_at_bound {
            ", at its bound 0: taken up at time zero (pretensioner)"
        } else {
            ""
        }
    );
    println!(
        "    frequency {:.3} Hz{}",
        r.frequency_hz,
        se(r.frequency_se_hz, 1.0, " Hz")
    );
    if r.damping_fitted {
        println!("    damping {:.4}{}", r.damping, se(r.damping_se, 1.0, ""));
    } else {
        println!("    damping 0 (not fitted; --fit-damping fits it)");
    }
    println!("    RMS error {:.2} mm", r.rms_m * 1e3);
    println!(
        "  {:>10} {:>11} {:>11} {:>12} {:>14} {:>12}",
        "clearance", "measured", "model", "free flight", "RTTF measured", "RTTF model"
    );
    for c in &r.clearances {
        println!(
            "  {:>7.1} mm {:>11} {:>11} {:>12} {:>14} {:>12}",
            c.clearance_m * 1e3,
            ms(c.t_measured_s),
            ms(c.t_model_s),
            ms(c.t_free_flight_s),
            ms(c.rttf_measured_s),
            ms(c.rttf_model_s)
        );
    }
    match (r.peak_decel_measured_mps2, r.t_peak_decel_measured_s) {
        (Some(p), Some(t)) => println!(
            "  peak {} deceleration: measured {:.2} g at {:.2} ms (CFC 180), model {:.2} g at {:.2} ms",
            r.segment,
            p / G0,
            t * 1e3,
            r.peak_decel_model_mps2 / G0,
            r.t_peak_decel_model_s * 1e3
        ),
        _ => println!(
            "  peak {} deceleration: model {:.2} g at {:.2} ms",
            r.segment,
            r.peak_decel_model_mps2 / G0,
            r.t_peak_decel_model_s * 1e3
        ),
    }
    if let (Some(e), Some(v0)) = (r.ridedown_efficiency, r.v0_mps) {
        println!("  ridedown efficiency (model, v0 {v0:.3} m/s): {e:.4}");
    }
}
