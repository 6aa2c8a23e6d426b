//! Crash-test file readers: CSV, ISO 13499 (ISO-MME) and NHTSA EV5 ASCII.
//!
//! [`read_pulse`] picks the reader from the path (extension, folder
//! contents, `.zip` contents, and for other names the file's first bytes)
//! and returns one acceleration channel as a [`RecordedPulse`] in m/s^2 with
//! SAE J211-1 signs. Every error is an [`InputError`] whose message names
//! the file, the line where there is one, and what was wrong:
//!
//! ```text
//! pulses/a.csv:17: column accel_g: "abc" is not a number
//! tests/T01/Channel/T01.001:212: truncated: 200 values, but Number of samples is 300
//! ```
//!
//! Text encoding: CSV must be UTF-8 (a UTF-8 byte-order mark is skipped).
//! ISO-MME and EV5 files are often written in ISO 8859-1 (Latin-1): there,
//! text that is not UTF-8 is decoded as Latin-1. A file with a NUL byte, or
//! (for CSV) invalid UTF-8, or (otherwise) control characters, is reported
//! as binary.
//!
//! Files inside a `.zip` are named `archive.zip/inner/path` in messages.
//!
//! Resource limits: no file past [`MAX_FILE_BYTES`] (a zip entry as
//! inflated) is read, no record past [`MAX_SAMPLES`] is allocated, only
//! regular files are opened: see [Resource limits](#resource-limits).
//!
//! # Resource limits
//!
//! | limit | value | applies to | refused as |
//! |---|---|---|---|
//! | [`MAX_FILE_BYTES`] | 256 MiB | every file read: CSV, ISO-MME `.mme`/`.chn`/channel file, EV5 header and curve, NHTSA TSV, and every `.zip` entry *as inflated* | [`InputErrorKind::TooLarge`] (checked before reading and again while reading), [`InputErrorKind::InflatesPastLimit`] (zip: the declared size, then the bytes as they inflate) |
//! | [`MAX_SAMPLES`] | 2^25 = 33 554 432 | samples of one record: ISO-MME `Number of samples`, EV5 `NLP - NFP + 1` (checked before any value is read), CSV and TSV rows | [`InputErrorKind::TooManySamples`] |
//! | [`MAX_ZIP_ENTRIES`] | 65 536 | entries of one `.zip` | [`InputErrorKind::TooManyEntries`] |
//! | regular files only | | every file read (a FIFO or device would block or never end) | [`InputErrorKind::NotRegularFile`] |
//!
//! One file thus costs at most its bytes (a reused buffer per thread, kept
//! only up to 64 MiB) plus its samples (8 bytes each; a CSV reserves at
//! most one sample per 4 bytes of text, its shortest row `0,0\n`). 2^25
//! samples at 10 kHz are 56 minutes, far beyond any crash test.

pub mod channel_rule;
pub mod csv;
pub mod dummy_rule;
pub mod ev5;
pub mod isomme;
pub mod nhtsa_tsv;
pub mod padding;
pub mod walk;

mod bundle;
mod error;
mod fields;
mod limits;
mod text;

use std::path::{Path, PathBuf};

pub use error::{InputError, InputErrorKind};
pub(crate) use fields::{
    ACCEL_UNITS, TIME_UNITS, accel_unit, glob_match, number_and_unit, speed_unit, split_unit,
    time_unit, uniform_step,
};
pub use limits::{MAX_FILE_BYTES, MAX_SAMPLES, MAX_ZIP_ENTRIES};
pub(crate) use limits::{check_samples, open_regular, read_bounded};
pub(crate) use text::{decode_text, has_ext, is_zip, read_head, with_file_bytes};

use crate::pulse::RecordedPulse;

/// Options shared by the readers.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// Which channel to read; `None` for the default (the vehicle x
    /// acceleration at the CG where the format says where a sensor is).
    /// CSV: a column header. ISO-MME: a channel code pattern with `?`
    /// (one character) and `*` (any run) wildcards, or a channel number.
    /// EV5: a curve number, or words that must all match the sensor type,
    /// location, attachment or axis fields.
    pub channel: Option<String>,
    /// Which vehicle of a test with several (EV5 `VEHNO`); `None` for
    /// vehicle 1.
    pub vehicle: Option<u32>,
    /// Keep trailing zero padding instead of cutting it (see [`padding`]).
    pub keep_padding: bool,
}

impl ReadOptions {
    /// Options selecting `channel`.
    pub fn with_channel(channel: impl Into<String>) -> Self {
        Self {
            channel: Some(channel.into()),
            ..Self::default()
        }
    }
}

/// File formats [`read_pulse`] knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Delimited text with a header row (see [`csv`]).
    Csv,
    /// ISO/TS 13499 multimedia exchange: a test folder (see [`isomme`]).
    IsoMme,
    /// NHTSA EV5 ASCII: an `.EV5` header file and curve files (see [`ev5`]).
    Ev5,
    /// NHTSA's per-curve TSV download (see [`nhtsa_tsv`]).
    NhtsaTsv,
}

/// Reads one channel of a crash-test file; see the module docs and each
/// reader for the formats.
pub fn read_pulse(
    path: impl AsRef<Path>,
    options: &ReadOptions,
) -> Result<RecordedPulse, InputError> {
    let path = path.as_ref();
    if let Some(file) = lone_pulse_file(path) {
        return read_pulse(file, options);
    }
    match detect_format(path)? {
        Format::Csv => {
            if is_zip(path) {
                let mut b = bundle::Bundle::open(path)?;
                let name = b
                    .files()
                    .iter()
                    .find(|f| has_ext(f, "csv"))
                    .cloned()
                    .ok_or_else(|| InputError::file(path, InputErrorKind::UnknownFormat))?;
                let bytes = b.read(&name)?;
                csv::parse_csv(&b.display(&name), &bytes, options)
            } else {
                csv::read_csv(path, options)
            }
        }
        Format::IsoMme => isomme::read_isomme(path, options),
        Format::Ev5 => ev5::read_ev5(path, options),
        Format::NhtsaTsv => nhtsa_tsv::read_nhtsa_tsv(path, options),
    }
}

/// Reads one channel of a test held in memory (received over a network,
/// taken from an archive the caller opened, ...) exactly as [`read_pulse`]
/// reads the same files in a folder `root`: an ISO-MME test (`.mme`,
/// `Channel/*.chn`, channel files) or an EV5 test (`.EV5` header, curves).
///
/// `files` are `(name, bytes)`, `name` relative to the test's folder and
/// `/`-separated (`"Channel/T01.001"`); every file is seen whatever its
/// depth (a folder on disk is listed 3 levels deep). `root` is never
/// opened: it names the files in messages and in [`RecordedPulse::source`]
/// (`root/name`). The pulse (m/s^2, SAE J211-1 signs, [`ReadOptions`]) and
/// every error (file, line, kind; [`MAX_FILE_BYTES`] a file) are those of
/// the folder. Files that are neither test are
/// [`InputErrorKind::UnknownFormat`] at `root` (a lone CSV is read with
/// [`csv::parse_csv`]); a bad or repeated name is
/// [`InputErrorKind::Structure`] at `root`, naming it.
pub fn read_pulse_from_memory<N: Into<String>, B: Into<Vec<u8>>>(
    root: impl Into<PathBuf>,
    files: impl IntoIterator<Item = (N, B)>,
    options: &ReadOptions,
) -> Result<RecordedPulse, InputError> {
    let files = files
        .into_iter()
        .map(|(n, b)| (n.into(), b.into()))
        .collect();
    let b = bundle::Bundle::in_memory(root.into(), files)?;
    match format_of_bundle(&b, false)? {
        Format::IsoMme => isomme::read_bundle(b, options),
        _ => ev5::read_bundle(b, options),
    }
}

/// The vehicles of the test at `path`, for `--vehicle all`: EV5 `VEHNO`s
/// (`Some(n)` each), ISO-MME test objects with channels; `[None]` for a
/// format with one vehicle (CSV, a per-curve file).
pub fn vehicles(path: &Path) -> Result<Vec<Option<u32>>, InputError> {
    Ok(match detect_format(path)? {
        Format::Ev5 if ev5::header_of_curve(path).is_none() => {
            ev5::vehicles(path)?.into_iter().map(Some).collect()
        }
        Format::IsoMme => match isomme::test_objects(path)? {
            objects if objects.is_empty() => vec![None],
            objects => objects.into_iter().map(Some).collect(),
        },
        _ => vec![None],
    })
}

/// The one pulse file of a folder that is not an ISO-MME or EV5 test: a
/// folder whose regular files include exactly one `.csv` or `.tsv` file or
/// NHTSA per-curve TSV file (`vNNNNNtsv.CCC`), and no `.mme` or `.ev5`.
/// Such a folder reads as that file. `None` for anything else.
pub fn lone_pulse_file(path: &Path) -> Option<PathBuf> {
    if !path.is_dir() {
        return None;
    }
    let mut lone = None;
    for entry in std::fs::read_dir(path).ok()? {
        let p = entry.ok()?.path();
        let Some(name) = p.file_name().and_then(|n| n.to_str()) else {
            continue;
        };
        if has_ext(name, "mme") || has_ext(name, "ev5") {
            return None;
        }
        let pulse =
            has_ext(name, "csv") || has_ext(name, "tsv") || nhtsa_tsv::name_pattern(&p).is_some();
        if pulse && p.is_file() {
            if lone.is_some() {
                return None;
            }
            lone = Some(p);
        }
    }
    lone
}

/// The format of a folder, zip (`csv`: a `.csv` inside counts) or
/// in-memory test, by its files.
fn format_of_bundle(b: &bundle::Bundle, csv: bool) -> Result<Format, InputError> {
    let files = b.files();
    if files.iter().any(|f| has_ext(f, "mme")) {
        Ok(Format::IsoMme)
    } else if files.iter().any(|f| has_ext(f, "ev5")) {
        Ok(Format::Ev5)
    } else if csv && files.iter().any(|f| has_ext(f, "csv")) {
        Ok(Format::Csv)
    } else {
        Err(InputError::file(b.root(), InputErrorKind::UnknownFormat))
    }
}

/// Tells the format of `path`: by extension (`.csv`/`.tsv`/`.txt`,
/// `.mme`/`.chn`, `.ev5`), by folder or `.zip` contents (a `.mme` file, an
/// `.ev5` file, or a `.csv`), and otherwise by the name and first bytes
/// (`----- EV5` after `#` comments; NHTSA's `vNNNNNtsv.CCC` with
/// `time<TAB>value` lines; ISO-MME `Key :value` header lines; an EV5 curve
/// file `NAME.CCC` with its header `NAME.EV5` beside it; else CSV).
pub fn detect_format(path: &Path) -> Result<Format, InputError> {
    if let Some(file) = lone_pulse_file(path) {
        return detect_format(&file);
    }
    if path.is_dir() || is_zip(path) {
        return format_of_bundle(&bundle::Bundle::open(path)?, is_zip(path));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "csv" | "tsv" | "txt" => return Ok(Format::Csv),
        "mme" | "chn" => return Ok(Format::IsoMme),
        "ev5" => return Ok(Format::Ev5),
        _ => {}
    }
    let head = read_head(path, 4096)?;
    if head.contains(&0) {
        return Err(InputError::file(
            path,
            InputErrorKind::Binary("NUL bytes".into()),
        ));
    }
    let text = String::from_utf8_lossy(&head);
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("");
    if first.starts_with("----- EV5") || (first.starts_with('#') && text.contains("\n----- EV5")) {
        Ok(Format::Ev5)
    } else if nhtsa_tsv::name_pattern(path).is_some() && nhtsa_tsv::looks_like_tsv(&text) {
        Ok(Format::NhtsaTsv)
    } else if isomme::looks_like_channel_file(&text) {
        Ok(Format::IsoMme)
    } else if !ext.is_empty() && ext.bytes().all(|b| b.is_ascii_digit()) {
        // A numbered file that is not an ISO-MME channel: an EV5 curve file
        // is read through its header beside it; alone it cannot be read.
        if ev5::header_of_curve(path).is_some() {
            Ok(Format::Ev5)
        } else {
            Err(InputError::file(path, InputErrorKind::UnknownFormat))
        }
    } else {
        Ok(Format::Csv)
    }
}
