//! `rttf-sim`: the rttf host simulator's command line.
//!
//! Exit status: 0 on success, 1 when a check fails or a file of a batch
//! fails, 2 on a usage or input error (clap's own errors also exit 2).

use std::process::ExitCode;

use clap::Parser;

use rttf_sim::cli::{Cli, run};

fn main() -> ExitCode {
    end_quietly_when_stdout_closes();
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("rttf-sim: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// A reader that closes the output early (`rttf-sim evaluate ... | head`)
/// ends the run quietly with status 141 (128 + SIGPIPE, what a shell reports
/// for a C tool stopped by that signal), instead of the panic that
/// `println!` raises on a broken pipe. Every other panic is reported as usual.
fn end_quietly_when_stdout_closes() {
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(141);
        }
        report(info);
    }));
}
