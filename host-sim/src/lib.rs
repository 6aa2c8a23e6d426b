//! # rttf-sim
//!
//! The host side of rttf: crash-test files in, checked RTTF timing out.
//!
//! * [`input`]: readers for CSV, ISO 13499 (ISO-MME) and NHTSA EV5 ASCII
//!   crash-test files, each giving a [`RecordedPulse`] in m/s^2 with SAE
//!   J211-1 signs, and errors that name the file, the line and the problem.
//! * [`filter`]: the phaseless SAE J211-1 / ISO 6487 CFC filter for
//!   recorded data (forward and backward over the record, padded ends).
//! * [`pulse`]: the recorded pulse type.
//! * [`evaluate`]: one pulse through `rttf-core` (the same evaluator the
//!   firmware runs), with the pulse summary and closed-form estimates.
//! * [`fit`]: the models fitted to a recorded pulse (`rttf-sim fit`,
//!   `v2v --vehicle1-from`); [`least_squares`]: the Levenberg–Marquardt
//!   solve and standard errors they use; [`rating`]: the ISO/TS 18571
//!   rating of a model's curve against the record's.
//! * [`quality`]: data-quality flags of a record (codes, thresholds).
//! * [`report`], [`plot`]: text, JSON and CSV reports; SVG plots.
//! * [`review`]: the self-contained HTML review report (`rttf-sim report`,
//!   `score --html`).
//! * [`hil`]: hardware-in-loop replay of a prepared file with a fire
//!   algorithm (QEMU, serial, TCP, loopback), device against host.
//! * [`plugin`]: fire algorithms from C shared libraries
//!   (`ffi/include/rttf_algorithm.h`), as [`rttf_core::sensing::FireAlgorithm`].
//! * [`output`]: the pulse files the host writes (CSV, ISO-MME, EV5) and
//!   the model parameters recorded in them.
//! * [`cli`], [`commands`], [`args`]: the `rttf-sim` command line: the
//!   `Command` enum, one module per subcommand with its arguments, and the
//!   argument groups they share; [`quantity`]: values with units (`127mm`,
//!   `14mph`) and numbers for people ([`quantity::readable`]).

pub mod args;
pub mod cli;
pub mod commands;
pub mod evaluate;
pub mod filter;
pub mod fit;
pub mod hil;
pub mod input;
pub mod least_squares;
pub mod occupant;
pub mod occupant_spec;
pub mod output;
pub mod plot;
pub mod plugin;
pub mod pulse;
pub mod quality;
pub mod quantity;
pub mod rating;
pub mod report;
pub mod review;
pub mod scorecard;
pub mod v2v;

pub use filter::{CfcFilter, apply_cfc, filter_phaseless, filter_pulse, parse_cfc};
pub use input::{Format, InputError, InputErrorKind, ReadOptions, detect_format, read_pulse};
pub use pulse::{BiasRemoval, RecordedPulse, RecordedUnit, TimeAxisError};
