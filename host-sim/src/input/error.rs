//! The readers' one error type: the file, the line, and what was wrong.

use std::fmt;
use std::path::PathBuf;

/// A reader error: the file, the line (1-based) where there is one, and
/// what was wrong. Displayed as `file:line: problem` or `file: problem`.
#[derive(Debug)]
pub struct InputError {
    /// The file (as given, or `archive.zip/inner/path`).
    pub path: PathBuf,
    /// The line, 1-based, where the problem is.
    pub line: Option<u64>,
    /// What was wrong.
    pub kind: InputErrorKind,
}

impl InputError {
    /// An error at a line of a file.
    pub fn at(path: impl Into<PathBuf>, line: u64, kind: InputErrorKind) -> Self {
        Self {
            path: path.into(),
            line: Some(line),
            kind,
        }
    }

    /// An error about a whole file.
    pub fn file(path: impl Into<PathBuf>, kind: InputErrorKind) -> Self {
        Self {
            path: path.into(),
            line: None,
            kind,
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.path.display(), line, self.kind),
            None => write!(f, "{}: {}", self.path.display(), self.kind),
        }
    }
}

impl std::error::Error for InputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            InputErrorKind::Io(e) => Some(e),
            _ => None,
        }
    }
}

/// What was wrong with an input file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InputErrorKind {
    /// The file could not be read.
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
    /// NUL bytes or text that is not valid in the expected encoding.
    #[error("binary file, not text ({0})")]
    Binary(String),
    /// Nothing in the file.
    #[error("file is empty")]
    Empty,
    /// A CSV file with only comments and blank lines.
    #[error("no header row: the file has only comments and blank lines")]
    NoHeader,
    /// The first non-comment line is data, not a header.
    #[error("the first line {0:?} is data, not a header: name the columns, e.g. time_s,accel_g")]
    MissingHeader(String),
    /// A header but no sample rows.
    #[error("header but no samples")]
    NoSamples,
    /// One sample only: no sample period.
    #[error("only one sample: at least two are needed for the sample period")]
    OneSample,
    /// No time column in a CSV header.
    #[error(
        "no time column: expected one of time_s, time_ms, t_s, \"time (s)\", \"Time [ms]\"...; columns are {0}"
    )]
    NoTimeColumn(String),
    /// No acceleration column in a CSV header.
    #[error(
        "no acceleration column: expected e.g. accel_g, accel_x_g, acc_g, accel_mps2, \"a_x [g]\"; columns are {0}"
    )]
    NoAccelColumn(String),
    /// A time or acceleration column without a unit.
    #[error("column {0}: no unit: write it as e.g. {0}_s / {0}_ms or {0}_g / {0}_mps2")]
    MissingUnit(String),
    /// A unit the reader does not know.
    #[error("column {column}: unknown unit {unit:?} (expected {expected})")]
    UnknownUnit {
        /// Column, header field or channel.
        column: String,
        /// The unit as written.
        unit: String,
        /// The units accepted there.
        expected: &'static str,
    },
    /// Text where a number was expected.
    #[error("{what}: {text:?} is not a number")]
    NotANumber {
        /// Where: `column accel_g`, `value 12`, `time`...
        what: String,
        /// The text found.
        text: String,
    },
    /// NaN or infinity.
    #[error("{what}: {text:?} is not a finite number")]
    NonFinite {
        /// Where: `column accel_g`, `value 12`, `time`...
        what: String,
        /// The text found.
        text: String,
    },
    /// Time going backwards.
    #[error("time {time} s is before the previous sample's {previous} s (time must increase)")]
    NonMonotonicTime {
        /// This row's time, s.
        time: f64,
        /// The previous row's time, s.
        previous: f64,
    },
    /// The same time twice.
    #[error("duplicate time {0} s (same as the previous sample)")]
    DuplicateTime(f64),
    /// A time step away from the mean step by more than 1 %.
    #[error("non-uniform time step: {step} s, but the median step is {median} s (tolerance 1 %)")]
    NonUniformStep {
        /// This step, s.
        step: f64,
        /// The median step over the record, s.
        median: f64,
    },
    /// A row with another number of fields than the header.
    #[error("{found} fields, but the header has {expected}")]
    FieldCount {
        /// Fields in the header.
        expected: u64,
        /// Fields in this row.
        found: u64,
    },
    /// Any other CSV syntax error.
    #[error("CSV: {0}")]
    Csv(String),
    /// A `# key: value` metadata line that cannot be used.
    #[error("{key}: {value:?}: {reason}")]
    BadMetadata {
        /// The key.
        key: String,
        /// The value.
        value: String,
        /// Why it was refused.
        reason: String,
    },
    /// No channel matches the `--channel` selector.
    #[error("no channel matches {requested:?}; the channels here:{}", one_a_line(.available))]
    UnknownChannel {
        /// The selector.
        requested: String,
        /// The channels in the file.
        available: Vec<String>,
    },
    /// No channel qualifies as the vehicle pulse by
    /// [`super::channel_rule`].
    #[error(
        "no channel is the vehicle pulse by the rule ({rule}); choose one with --channel. {}",
        candidate_list(.candidates)
    )]
    NoVehiclePulse {
        /// The rule, in one line.
        rule: &'static str,
        /// The acceleration channels that were considered, one line each
        /// with its description.
        candidates: Vec<String>,
    },
    /// No channel is the seat's dummy segment x acceleration by
    /// [`super::dummy_rule`].
    #[error(
        "no {seat} {segment} x acceleration by the dummy rule ({rule}). {}",
        dummy_list(.candidates)
    )]
    NoDummyChannel {
        /// The seat asked for (`driver`, `passenger`).
        seat: &'static str,
        /// The body segment asked for (`chest`, `pelvis`, `head`).
        segment: &'static str,
        /// The rule, in one line.
        rule: &'static str,
        /// The dummy channels the test has, one line each with its
        /// description.
        candidates: Vec<String>,
    },
    /// `--vehicle N` for a vehicle the test does not have.
    #[error("no vehicle {vehicle} in this test (its vehicles: {})", list_numbers(.vehicles))]
    NoSuchVehicle {
        /// The vehicle asked for.
        vehicle: u32,
        /// The test's vehicles.
        vehicles: Vec<u32>,
    },
    /// A header's time field disagrees with the time column of the data
    /// file it describes.
    #[error("header field {field}: {detail}")]
    HeaderDisagrees {
        /// The header field (`DELT`, `NFP`, `NLP`).
        field: &'static str,
        /// What the header gives, with its unit, and what the data file's
        /// time column gives: `100 us (0.000100 s), but the curve file
        /// v1.093 steps by 0.000080 s (80.000 us)`.
        detail: String,
    },
    /// Fewer values than the header announces.
    #[error("truncated: {found} values, but {field} is {expected}")]
    Truncated {
        /// Values announced.
        expected: u64,
        /// Values found.
        found: u64,
        /// The header field announcing them.
        field: &'static str,
    },
    /// More values than the header announces.
    #[error("more values than {field} ({expected})")]
    ExtraValues {
        /// Values announced.
        expected: u64,
        /// The header field announcing them.
        field: &'static str,
    },
    /// A file named by this one is missing.
    #[error("names {what} {}, which does not exist", .file.display())]
    MissingFile {
        /// What kind of file.
        what: &'static str,
        /// The missing file.
        file: PathBuf,
    },
    /// A required header field is missing.
    #[error("missing header field {0:?}")]
    MissingHeaderField(&'static str),
    /// A header line that is not `Key :value`.
    #[error("not a `Key :value` header line: {0:?}")]
    BadHeaderLine(String),
    /// A header field with an unusable value.
    #[error("header field {field:?}: {value:?} is not {expected}")]
    BadHeaderValue {
        /// The field.
        field: String,
        /// The value.
        value: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A channel whose unit is not an acceleration.
    #[error("channel {channel} has unit {unit:?}, not an acceleration (g or m/s^2)")]
    NotAcceleration {
        /// The channel.
        channel: String,
        /// Its unit.
        unit: String,
    },
    /// An EV5 record with too few fields.
    #[error("{section} record has {found} fields, expected at least {expected}")]
    ShortRecord {
        /// The section, e.g. `INSTRUMENTATION`.
        section: &'static str,
        /// Fields found.
        found: usize,
        /// Fields needed.
        expected: usize,
    },
    /// A required section or file is missing or found more than once.
    #[error("{0}")]
    Structure(String),
    /// The format could not be told.
    #[error(
        "unknown format: expected a .csv file, an ISO-MME test folder (or its .mme), an NHTSA .EV5 file or per-curve TSV file (vNNNNNtsv.CCC), or a .zip of one"
    )]
    UnknownFormat,
    /// A zip archive error.
    #[error("zip: {0}")]
    Zip(String),
    /// A file larger than [`super::MAX_FILE_BYTES`].
    #[error("{size} bytes, more than the limit of {limit} bytes a file (refused, not read)")]
    TooLarge {
        /// Its size (on disk, or as far as it was read), bytes.
        size: u64,
        /// The limit, bytes.
        limit: u64,
    },
    /// A zip entry that declares or inflates to more than
    /// [`super::MAX_FILE_BYTES`] (a zip bomb, or a file too large).
    #[error(
        "zip entry inflates past the limit of {limit} bytes{} (refused, not truncated)",
        .declared.map(|d| format!(" (it declares {d} bytes)")).unwrap_or_default()
    )]
    InflatesPastLimit {
        /// The inflated size the archive declares, when that is past the
        /// limit.
        declared: Option<u64>,
        /// The limit, bytes.
        limit: u64,
    },
    /// A record with more samples than [`super::MAX_SAMPLES`].
    #[error("{field} is {count}, more than the limit of {limit} samples a record")]
    TooManySamples {
        /// What announces or counts them (`Number of samples`, `rows`...).
        field: &'static str,
        /// How many.
        count: u64,
        /// The limit.
        limit: u64,
    },
    /// A zip archive with more entries than [`super::MAX_ZIP_ENTRIES`].
    #[error("{count} entries, more than the limit of {limit} a zip archive")]
    TooManyEntries {
        /// Entries in the archive.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// A path that is not a regular file (a FIFO, a device, a socket...).
    #[error("{0}, not a regular file: not read")]
    NotRegularFile(&'static str),
    /// A folder reached a second time while walking (a symlink loop, or a
    /// second link to a folder already walked): not walked again.
    #[error("the same folder as {}, already walked (a symlink loop or a second link): not walked again", .0.display())]
    FolderLoop(PathBuf),
}

fn candidate_list(c: &[String]) -> String {
    if c.is_empty() {
        return "The test has no acceleration channel.".into();
    }
    let mut s = String::from("Acceleration channels:");
    for l in c {
        s.push_str("\n  ");
        s.push_str(l);
    }
    s
}

fn dummy_list(c: &[String]) -> String {
    if c.is_empty() {
        return "The test has no dummy channel.".into();
    }
    format!("The test's dummy channels:{}", one_a_line(c))
}

/// Each item on its own indented line.
fn one_a_line(items: &[String]) -> String {
    if items.is_empty() {
        return " none".into();
    }
    let mut s = String::new();
    for l in items {
        s.push_str("\n  ");
        s.push_str(l);
    }
    s
}

fn list_numbers(v: &[u32]) -> String {
    if v.is_empty() {
        return "none listed".into();
    }
    v.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_display_file_and_line() {
        let e = InputError::at(
            "pulses/a.csv",
            17,
            InputErrorKind::NotANumber {
                what: "column accel_g".into(),
                text: "abc".into(),
            },
        );
        assert_eq!(
            e.to_string(),
            "pulses/a.csv:17: column accel_g: \"abc\" is not a number"
        );
        let e = InputError::file("b.csv", InputErrorKind::Empty);
        assert_eq!(e.to_string(), "b.csv: file is empty");
    }
}
