//! `cargo xtask`: the one command that builds and tests all of rttf.
//!
//! * `cargo xtask test`: formatting, clippy, docs and unused dependencies on
//!   every workspace (`scripts/lint.sh`), the host workspace's tests, the
//!   Python package's pytest suite in a fresh virtual environment
//!   (`scripts/python.sh`), the
//!   freestanding `no_std`/panic-freedom proof, the firmware (host tests,
//!   Cortex-M build, QEMU self-test and hardware-in-loop replays) and the C
//!   interface (host and bare-metal C programs). Installs the cross toolchain
//!   and the review report's headless browser (`scripts/browser.sh`)
//!   where it is missing and it can (root, Debian), otherwise says exactly
//!   what is missing. Ends with a line `N passed, N failed`.
//! * `cargo xtask test --host-only`: the host workspace (the browser and the
//!   Python package included) and the freestanding
//!   proof only (no cross toolchain needed).
//! * `cargo xtask bench`: the benchmarks whose figures docs/performance.md quotes.
//! * `cargo xtask soak [--samples N]`: 10^10 samples (11.6 days of 10 kHz)
//!   through one evaluator, events spread through it, every result and
//!   counter checked (`tests/src/bin/soak.rs`); the test command runs a
//!   shorter soak that still passes 2^32 samples without a reset.
//! * `cargo xtask soak --firmware [--seconds N]`: the replay firmware in
//!   QEMU for N s (default 1800) under link faults at 1 in 10^4 bytes each
//!   way, every status checked (`tests/src/bin/soak_firmware.rs`, through
//!   `scripts/firmware-toolchain.sh soak`); the test command runs 20 s.
//! * `cargo xtask fuzz [SECONDS]`: every fuzz target of `fuzz/` for SECONDS
//!   (default 60) each (`scripts/fuzz.sh`); the test command builds them,
//!   replays the committed seeds and fuzzes each for 8 s.

#![forbid(unsafe_code)]
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// One step of a run: a name and the command that performs it.
struct Step {
    name: &'static str,
    command: Command,
}

/// Name of the step whose failure makes the later ones pointless.
const TOOLCHAIN_STEP: &str = "cross toolchain (installed where missing)";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

fn cargo(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(dir).args(args);
    c
}

fn script(dir: &Path, path: &str, args: &[&str]) -> Command {
    let mut c = Command::new("bash");
    c.current_dir(dir).arg(path).args(args);
    c
}

/// The test command's soak: past 2^32 (4.29e9) samples in its first epoch.
const SHORT_SOAK_SAMPLES: &str = "4.4e9";

fn soak(root: &Path, samples: &str) -> Command {
    cargo(
        root,
        &[
            "run",
            "--release",
            "--quiet",
            "-p",
            "rttf-tests",
            "--bin",
            "soak",
            "--",
            "--samples",
            samples,
        ],
    )
}

fn host_steps(root: &Path) -> Vec<Step> {
    vec![
        Step {
            name: "format, every workspace (cargo fmt --check)",
            command: script(root, "scripts/lint.sh", &["fmt"]),
        },
        Step {
            name: "lint, every workspace (cargo clippy -D warnings)",
            command: script(root, "scripts/lint.sh", &["clippy"]),
        },
        Step {
            name: "docs, every workspace (cargo doc, warnings and broken links denied)",
            command: script(root, "scripts/lint.sh", &["doc"]),
        },
        Step {
            name: "unused dependencies (cargo machete)",
            command: script(root, "scripts/lint.sh", &["deps"]),
        },
        Step {
            name: "headless browser for the review report's tests (chromium, installed where missing)",
            command: script(root, "scripts/browser.sh", &["check"]),
        },
        Step {
            name: "host workspace tests",
            command: cargo(root, &["test", "--workspace", "--no-fail-fast"]),
        },
        Step {
            name: "Python package: pip install ./python into a fresh venv, pytest (python/tests)",
            command: script(root, "scripts/python.sh", &[]),
        },
        Step {
            name: "generated docs are current (docs/scorecard.txt)",
            command: script(root, "scripts/scorecard.sh", &["--check"]),
        },
        Step {
            name: "soak, short: 4.4e9 samples (past 2^32 without a reset), results and counters checked",
            command: soak(root, SHORT_SOAK_SAMPLES),
        },
        Step {
            name: "freestanding no_std + panic-freedom link proof",
            command: script(root, "scripts/freestanding.sh", &[]),
        },
    ]
}

fn target_steps(root: &Path) -> Vec<Step> {
    vec![
        Step {
            name: "fuzz: build every target, replay the seeds, 8 s of fuzzing each",
            command: script(root, "scripts/fuzz.sh", &["test"]),
        },
        Step {
            name: TOOLCHAIN_STEP,
            command: script(root, "scripts/firmware-toolchain.sh", &["check"]),
        },
        Step {
            name: "firmware: host tests, Cortex-M build, QEMU self-test (plain and defmt, decoded), replays, sizes",
            command: script(root, "scripts/firmware-toolchain.sh", &["test"]),
        },
        Step {
            name: "C interface: header, host and bare-metal C programs",
            command: script(root, "ffi/scripts/test.sh", &[]),
        },
    ]
}

fn run(steps: Vec<Step>) -> ExitCode {
    let (mut passed, mut failed) = (0u32, 0u32);
    let mut failures = Vec::new();
    let mut no_toolchain = false;
    for mut step in steps {
        if no_toolchain {
            eprintln!(
                "\n==> SKIPPED (counted as failed): {}: the cross toolchain is missing",
                step.name
            );
            failed += 1;
            failures.push(step.name);
            continue;
        }
        eprintln!("\n==> {}", step.name);
        let start = Instant::now();
        let ok = match step.command.status() {
            Ok(status) => status.success(),
            Err(e) => {
                eprintln!(
                    "xtask: cannot run {}: {e}",
                    step.command.get_program().display()
                );
                false
            }
        };
        let secs = start.elapsed().as_secs_f64();
        if ok {
            passed += 1;
            eprintln!("==> ok: {} ({secs:.1} s)", step.name);
        } else {
            failed += 1;
            eprintln!("==> FAILED: {} ({secs:.1} s)", step.name);
            failures.push(step.name);
            no_toolchain |= step.name == TOOLCHAIN_STEP;
        }
    }
    println!();
    for f in &failures {
        println!("failed step: {f}");
    }
    println!("xtask: {passed} passed, {failed} failed");
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = root();
    match args.first().map(String::as_str) {
        Some("test") => {
            let mut steps = host_steps(&root);
            if !args.iter().any(|a| a == "--host-only") {
                steps.extend(target_steps(&root));
            }
            run(steps)
        }
        Some("bench") => run(vec![Step {
            name: "benchmarks",
            command: script(&root, "scripts/bench.sh", &[]),
        }]),
        Some("fuzz") => {
            let secs = args.get(1).map_or("60", String::as_str);
            if args.len() > 2 || secs.parse::<u32>().is_err() {
                eprintln!("usage: cargo xtask fuzz [SECONDS]");
                return ExitCode::from(2);
            }
            run(vec![Step {
                name: "fuzz: every target of fuzz/",
                command: script(&root, "scripts/fuzz.sh", &["run", secs]),
            }])
        }
        Some("soak") if args.get(1).map(String::as_str) == Some("--firmware") => {
            let secs = match args.get(2).map(String::as_str) {
                None => "1800",
                Some("--seconds") if args.len() == 4 && args[3].parse::<u32>().is_ok() => {
                    args[3].as_str()
                }
                Some(_) => {
                    eprintln!("usage: cargo xtask soak --firmware [--seconds N]");
                    return ExitCode::from(2);
                }
            };
            run(vec![Step {
                name: "soak: the replay firmware in QEMU under link faults, every status checked",
                command: script(&root, "scripts/firmware-toolchain.sh", &["soak", secs]),
            }])
        }
        Some("soak") => {
            let samples = match args.get(1).map(String::as_str) {
                None => "1e10",
                Some("--samples") if args.len() == 3 => args[2].as_str(),
                Some(_) => {
                    eprintln!("usage: cargo xtask soak [--samples N] | --firmware [--seconds N]");
                    return ExitCode::from(2);
                }
            };
            run(vec![Step {
                name: "soak: samples through one evaluator, every result and counter checked",
                command: soak(&root, samples),
            }])
        }
        _ => {
            eprintln!(
                "usage: cargo xtask test [--host-only]   build and test everything\n       cargo xtask bench                 run the benchmarks docs/performance.md quotes\n       cargo xtask soak [--samples N]    the soak (default 1e10 samples)\n       cargo xtask soak --firmware [--seconds N]  the firmware in QEMU under link faults (default 1800 s)\n       cargo xtask fuzz [SECONDS]        every fuzz target for SECONDS each (default 60)"
            );
            ExitCode::from(2)
        }
    }
}
