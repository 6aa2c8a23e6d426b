//! `rttf-sim ridedown`: the restrained occupant under an ESW pulse.

use std::process::ExitCode;

use rttf_core::models::PulseModel;
use rttf_core::ridedown::Ridedown;
use rttf_core::units::G0;
use serde::Serialize;

use crate::report::OutputFormat;

/// The `ridedown` report (SI units; JSON keys are a contract).
#[derive(Debug, Serialize)]
pub struct RidedownReport {
    /// Impact speed v0 (the ESW's velocity change), m/s.
    pub v0_mps: f64,
    /// ESW duration tm, s.
    pub duration_s: f64,
    /// ESW deceleration A, m/s^2.
    pub a_vehicle_mps2: f64,
    /// Dynamic crush c, m.
    pub dynamic_crush_m: f64,
    /// Restraint slack, m.
    pub slack_m: f64,
    /// Restraint natural frequency, Hz.
    pub frequency_hz: f64,
    /// Contact (slack taken up), s.
    pub t_contact_s: f64,
    /// Relative contact velocity V*, m/s.
    pub v_contact_mps: f64,
    /// V*/v0 (= sqrt(slack/c) while contact is before the stop).
    pub contact_ratio: f64,
    /// Whether ridedown exists: slack smaller than the crush.
    pub ridedown_exists: bool,
    /// Time of the peak occupant deceleration, s.
    pub t_peak_s: f64,
    /// Peak occupant deceleration, m/s^2.
    pub a_peak_mps2: f64,
    /// Ridedown efficiency (share of the initial kinetic energy ridden down).
    pub ridedown_efficiency: f64,
}

/// `rttf-sim ridedown`: the restrained occupant under an ESW pulse.
#[derive(Debug, clap::Args)]
pub struct RidedownCli {
    /// Velocity change (the impact speed v0).
    #[arg(long, value_name = "SPEED")]
    pub delta_v: crate::quantity::Speed,
    /// ESW duration tm.
    #[arg(long, value_name = "DUR")]
    pub duration: crate::quantity::Duration,
    /// Restraint slack (free travel before the restraint acts).
    #[arg(long, value_name = "LEN")]
    pub slack: crate::quantity::Length,
    /// Restraint natural frequency.
    #[arg(long, value_name = "FREQ")]
    pub frequency: crate::quantity::Frequency,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = crate::args::TextOrJson::Text)]
    pub format: crate::args::TextOrJson,
}

impl RidedownCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        run(
            self.delta_v.si(),
            self.duration.si(),
            self.slack.si(),
            self.frequency.si(),
            self.format.into(),
        )
    }
}

/// Computes and prints the ridedown report.
pub fn run(
    v0: f64,
    duration: f64,
    slack: f64,
    frequency: f64,
    format: OutputFormat,
) -> anyhow::Result<ExitCode> {
    let r = Ridedown::from_duration(v0, duration, slack, frequency)
        .map_err(|e| anyhow::anyhow!("ridedown: {e}"))?;
    let esw = r.pulse();
    let peak = r.peak();
    let report = RidedownReport {
        v0_mps: v0,
        duration_s: duration,
        a_vehicle_mps2: esw.peak_decel(),
        dynamic_crush_m: esw.dynamic_crush().unwrap_or(f64::NAN),
        slack_m: slack,
        frequency_hz: frequency,
        t_contact_s: r.contact_time(),
        v_contact_mps: r.contact_velocity(),
        contact_ratio: r.contact_ratio(),
        ridedown_exists: r.ridedown_exists(),
        t_peak_s: peak.time_s,
        a_peak_mps2: peak.decel_mps2,
        ridedown_efficiency: r.efficiency(),
    };
    match format {
        OutputFormat::Json => println!("{}", serde_json::to_string(&report)?),
        OutputFormat::Text | OutputFormat::Csv => {
            println!(
                "ESW pulse: v0 {:.3} m/s over tm = {:.1} ms: A = {:.2} g, c = {:.1} mm",
                report.v0_mps,
                report.duration_s * 1e3,
                report.a_vehicle_mps2 / G0,
                report.dynamic_crush_m * 1e3
            );
            println!(
                "restraint: slack {:.1} mm, natural frequency {:.2} Hz",
                report.slack_m * 1e3,
                report.frequency_hz
            );
            println!(
                "  contact time t*           {:.2} ms",
                report.t_contact_s * 1e3
            );
            println!(
                "  contact velocity V*       {:.3} m/s",
                report.v_contact_mps
            );
            println!(
                "  contact ratio V*/v0       {:.3} ({})",
                report.contact_ratio,
                if report.ridedown_exists {
                    "ridedown exists: slack < crush"
                } else {
                    "no ridedown: slack >= crush"
                }
            );
            println!(
                "  peak occupant decel       {:.2} g at {:.2} ms",
                report.a_peak_mps2 / G0,
                report.t_peak_s * 1e3
            );
            println!(
                "  ridedown efficiency       {:.3}",
                report.ridedown_efficiency
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
