//! The `rttf-sim` command line: the [`Command`] enum and its dispatch.
//! Each subcommand's arguments live with it in [`crate::commands`]; the
//! groups several share in [`crate::args`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::commands::{
    batch::BatchCli, calibrate::CalibrateCli, check::CheckCli, evaluate::EvaluateCli, fit::FitCli,
    matrix::MatrixCli, occupant::OccupantCli, replay::ReplayCli, ridedown::RidedownCli,
    scale::ScaleCli, score::ScoreCli, sensitivity::SensitivityCli, synth::SynthCli, v2v::V2vCli,
};

/// The rttf host simulator: crash pulses in, checked required time to fire
/// (RTTF) out, through the same `rttf-core` the firmware runs.
///
/// Lengths, times and speeds take units: `127mm`, `5in`, `30ms`, `14mph`,
/// `22.5km/h`, `10kHz`. Input accelerations follow SAE J211-1 (frontal
/// deceleration negative); times are from the file's time zero.
#[derive(Debug, Parser)]
#[command(name = "rttf-sim", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate crash pulse files: RTTF per clearance, pulse summary,
    /// closed-form estimates.
    Evaluate(EvaluateCli),
    /// Write a closed-form pulse (any model of the core) as canonical CSV,
    /// ISO-MME or NHTSA EV5, with its parameters recorded in the file.
    Synth(SynthCli),
    /// Compare the streamed result with the closed form; for a file written
    /// by `synth` it knows the model and fails (exit 1) beyond tolerance.
    Check(CheckCli),
    /// Evaluate every pulse file under the paths, in parallel.
    Batch(BatchCli),
    /// The restrained occupant under an ESW pulse (docs/method.md section 5).
    Ridedown(RidedownCli),
    /// Write the HTML review report of pulse files: one self-contained page
    /// (provenance, summary with units, data-quality flags, RTTF table,
    /// plots), one section per test.
    Report(crate::commands::report::ReportArgs),
    /// Stream recorded pulses to a device (QEMU, serial port or TCP) and
    /// compare its results with the host's, step for step.
    Replay(ReplayCli),
    /// Two vehicles head-on, each front a Kelvin element (from its barrier
    /// test or its damping and frequency): each vehicle's pulse and RTTF.
    V2v(V2vCli),
    /// Fit the models to recorded pulses: each fit's parameters, RMS errors
    /// on dv and s up to tm, and RTTF beside the record's.
    Fit(FitCli),
    /// A test's dummy identified as the restrained occupant: measured
    /// travel relative to the vehicle, restraint slack and frequency fitted
    /// by Levenberg-Marquardt, time to each clearance beside free flight.
    Occupant(OccupantCli),
    /// The partial derivatives of the RTTF with respect to a model's
    /// parameters, the clearance and the inflation time (chapter 4.3.4).
    Sensitivity(SensitivityCli),
    /// Scale a recorded pulse to another test weight and/or speed (assumes
    /// a linear structure), written as canonical CSV.
    Scale(ScaleCli),
    /// Judge fire times over a vehicle's test matrix: each event's class,
    /// RTTF, fire time, margin and verdict (exit 1 on a false fire, a miss
    /// or a late must-fire).
    Score(ScoreCli),
    /// Choose a built-in algorithm's thresholds over a matrix: no no-fire
    /// violation first, then the largest worst must-fire margin; prints the
    /// parameters and their scorecard.
    Calibrate(CalibrateCli),
    /// Write a synthetic test matrix of one vehicle (barriers 8 to 35 mph,
    /// angle, pole, offset deformable barrier, misuse) with its matrix.csv.
    Matrix(MatrixCli),
}

/// Runs a parsed command line; `Err` is a usage or input error (exit 2).
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Evaluate(c) => c.run(),
        Command::Synth(c) => c.run(),
        Command::Check(c) => c.run(),
        Command::Batch(c) => c.run(),
        Command::Ridedown(c) => c.run(),
        Command::Replay(c) => c.run(),
        Command::Report(args) => crate::commands::report::run(&args),
        Command::V2v(c) => c.run(),
        Command::Fit(c) => c.run(),
        Command::Occupant(c) => c.run(),
        Command::Sensitivity(c) => c.run(),
        Command::Scale(c) => c.run(),
        Command::Score(c) => c.run(),
        Command::Calibrate(c) => c.run(),
        Command::Matrix(c) => c.run(),
    }
}
