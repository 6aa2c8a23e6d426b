//! The test matrix: a CSV file that lists a vehicle's events.
//!
//! ```text
//! file,mode,impact_speed_mps,class,fire_s
//! events/barrier_08mph.csv,barrier,3.57632,no,
//! events/barrier_35mph.csv,barrier,15.6464,must,0.0121
//! ```
//!
//! Columns (header names case-insensitive, any order, other columns
//! ignored; `#` lines and blank lines skipped):
//!
//! * `file` — the pulse file, relative to the matrix's folder (or
//!   absolute); any format `evaluate` reads. It must exist.
//! * `mode` — free text: `barrier`, `pole`, `odb`, `misuse`, ...
//! * `impact_speed_mps` — the impact speed, m/s (finite, >= 0). It classes
//!   the event and is the `v0` the core is given.
//! * `class` (optional column; a cell may be empty) — `must`, `no` or
//!   `may`; an empty cell takes its class from the speed rules.
//! * `fire_s` (optional column) — the fire time the device under test
//!   reported, s from the file's time zero; an empty cell means it did not
//!   fire. A time beyond the record's end is an error (a value in ms
//!   typed as s).
//! * `clearance_m`, `inflation_s`, `occupant` (optional columns) — this
//!   event's own requirement ([`super::requirement`]): a clearance in m, an
//!   inflation time in s, an occupant as `--occupant` writes it
//!   (`unbelted`, `belted:slack=LEN,frequency=FREQ[,damping=Z]`,
//!   `dummy:driver|passenger[:segment]`); a blank cell takes the command's
//!   `--clearance` / `--inflation` / `--occupant`.
//!
//! Every error names the matrix file, the line and the column:
//! `m/matrix.csv:4: column class: "maybe" is not must, no or may`.

use std::path::{Path, PathBuf};

use super::class::Class;
use super::requirement::{self, Requirement};

/// A matrix that cannot be used: the file, the line and the column.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{matrix}:{line}: column {column}: {what}")]
pub struct MatrixError {
    /// The matrix file, as given.
    pub matrix: String,
    /// The line (1-based; 1 for the header or the whole file).
    pub line: u64,
    /// The column's name.
    pub column: String,
    /// What is wrong.
    pub what: String,
}

/// One event of the matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixRow {
    /// Line in the matrix file.
    pub line: u64,
    /// The `file` cell as written.
    pub file: String,
    /// The file, resolved against the matrix's folder.
    pub path: PathBuf,
    /// `mode`.
    pub mode: String,
    /// `impact_speed_mps`, m/s.
    pub impact_speed_mps: f64,
    /// `class`, where the row gives one.
    pub class: Option<Class>,
    /// `fire_s`: `None` for an empty cell (did not fire) or no column.
    pub fire_s: Option<f64>,
    /// `clearance_m`, `inflation_s`, `occupant`: the row's own requirement.
    pub requirement: Requirement,
}

/// A read matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    /// The matrix file, as given.
    pub path: PathBuf,
    /// Whether it has a `fire_s` column.
    pub has_fire_column: bool,
    /// The events, in file order.
    pub rows: Vec<MatrixRow>,
}

impl Matrix {
    /// An error about `line`, `column` of this matrix.
    pub fn error(&self, line: u64, column: &str, what: impl Into<String>) -> MatrixError {
        error(&self.path, line, column, what)
    }
}

fn error(path: &Path, line: u64, column: &str, what: impl Into<String>) -> MatrixError {
    MatrixError {
        matrix: path.display().to_string(),
        line,
        column: column.to_string(),
        what: what.into(),
    }
}

const REQUIRED: [&str; 3] = ["file", "mode", "impact_speed_mps"];

/// Reads the matrix at `path` (see the module docs).
pub fn read_matrix(path: &Path) -> Result<Matrix, MatrixError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| error(path, 1, "file", format!("cannot read the matrix: {e}")))?;
    parse_matrix(path, &text)
}

/// Parses matrix text; `path` names it and resolves relative `file`s.
pub fn parse_matrix(path: &Path, text: &str) -> Result<Matrix, MatrixError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    // Skip leading comments and blanks by hand so the header's line is known.
    let mut header_line = 1u64;
    let mut offset = 0usize;
    for line in text.split_inclusive('\n') {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            header_line += 1;
            offset += line.len();
        } else {
            break;
        }
    }
    let body = &text[offset..];
    if body.trim().is_empty() {
        return Err(error(
            path,
            1,
            "file",
            "the matrix is empty: it needs a header row (file,mode,impact_speed_mps[,class][,fire_s])",
        ));
    }
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(false)
        .from_reader(body.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| {
            error(
                path,
                header_line,
                "file",
                format!("cannot read the header: {e}"),
            )
        })?
        .clone();
    let find = |name: &str| {
        headers
            .iter()
            .position(|h| h.trim().eq_ignore_ascii_case(name))
    };
    for name in REQUIRED {
        if find(name).is_none() {
            return Err(error(
                path,
                header_line,
                name,
                format!(
                    "missing from the header ({}): a matrix needs file, mode and impact_speed_mps",
                    headers.iter().collect::<Vec<_>>().join(",")
                ),
            ));
        }
    }
    let (c_file, c_mode, c_speed) = (
        find("file").unwrap_or(0),
        find("mode").unwrap_or(0),
        find("impact_speed_mps").unwrap_or(0),
    );
    let (c_class, c_fire) = (find("class"), find("fire_s"));
    let (c_clearance, c_inflation) = (find("clearance_m"), find("inflation_s"));
    let c_occupant = find("occupant");
    // The file line of the record at a byte offset into `body`: the csv
    // crate's position of a record after a comment line is the comment's.
    let line_at = |byte: u64| {
        let mut at = usize::try_from(byte).unwrap_or(usize::MAX).min(body.len());
        loop {
            let rest = &body[at..];
            let t = rest.trim_start_matches([' ', '\t']);
            let skip = t.starts_with('#') || t.starts_with('\n') || t.starts_with("\r\n");
            match rest.find('\n') {
                Some(n) if skip => at += n + 1,
                _ => break,
            }
        }
        header_line + memchr::memchr_iter(b'\n', &body.as_bytes()[..at]).count() as u64
    };
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(header_line, |p| line_at(p.byte()));
            let what = match e.kind() {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } if c_occupant.is_some() && len > expected_len => format!(
                    "{len} fields, the header has {expected_len}: a belted occupant's commas \
                     need its cell in double quotes (\"belted:slack=5mm,frequency=8Hz\")"
                ),
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => format!("{len} fields, the header has {expected_len}"),
                _ => e.to_string(),
            };
            error(path, line, "file", what)
        })?;
        let line = record.position().map_or(header_line, |p| line_at(p.byte()));
        let cell = |i: usize| record.get(i).unwrap_or("").trim();
        let file = cell(c_file).to_string();
        if file.is_empty() {
            return Err(error(
                path,
                line,
                "file",
                "empty: every event needs its pulse file",
            ));
        }
        let resolved = if Path::new(&file).is_absolute() {
            PathBuf::from(&file)
        } else {
            dir.join(&file)
        };
        if !resolved.exists() {
            return Err(error(
                path,
                line,
                "file",
                format!("{file}: no such file (looked for {})", resolved.display()),
            ));
        }
        let speed_text = cell(c_speed);
        let impact_speed_mps = match speed_text.parse::<f64>() {
            Ok(v) if v.is_finite() && v >= 0.0 => v,
            _ => {
                return Err(error(
                    path,
                    line,
                    "impact_speed_mps",
                    format!("{speed_text:?} is not a speed in m/s (a finite number >= 0)"),
                ));
            }
        };
        let class = match c_class.map(cell) {
            None | Some("") => None,
            Some(t) => Some(Class::parse(t).ok_or_else(|| {
                error(path, line, "class", format!("{t:?} is not must, no or may"))
            })?),
        };
        let fire_s = match c_fire.map(cell) {
            None | Some("") => None,
            Some(t) => match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Some(v),
                _ => {
                    return Err(error(
                        path,
                        line,
                        "fire_s",
                        format!("{t:?} is not a time in s (empty for no fire)"),
                    ));
                }
            },
        };
        let text = |i: usize| cell(i).to_string();
        let at = |name: &'static str| move |what| error(path, line, name, what);
        let requirement = Requirement {
            clearance_m: own(c_clearance, text, requirement::read_clearance)
                .map_err(at("clearance_m"))?,
            inflation_s: own(c_inflation, text, requirement::read_inflation)
                .map_err(at("inflation_s"))?,
            occupant: own(c_occupant, text, requirement::read_occupant).map_err(at("occupant"))?,
        };
        rows.push(MatrixRow {
            line,
            file,
            path: resolved,
            mode: cell(c_mode).to_string(),
            impact_speed_mps,
            class,
            fire_s,
            requirement,
        });
    }
    if rows.is_empty() {
        return Err(error(
            path,
            header_line,
            "file",
            "the matrix lists no event",
        ));
    }
    Ok(Matrix {
        path: path.to_path_buf(),
        has_fire_column: c_fire.is_some(),
        rows,
    })
}

/// An optional column's cell read by `read`: `Ok(None)` without the column.
fn own<T>(
    column: Option<usize>,
    cell: impl Fn(usize) -> String,
    read: fn(&str) -> Result<Option<T>, String>,
) -> Result<Option<T>, String> {
    column.map_or(Ok(None), |c| read(&cell(c)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_files(names: &[&str]) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        for n in names {
            std::fs::write(dir.path().join(n), "time_s,accel_g\n0,0\n").unwrap();
        }
        dir
    }

    #[test]
    fn reads_rows_with_optional_columns_and_comments() {
        let dir = with_files(&["a.csv", "b.csv"]);
        let m = dir.path().join("matrix.csv");
        let text = "# a vehicle\n\nfile,mode,impact_speed_mps,class,fire_s\na.csv,barrier,3.5,no,\n# skipped\nb.csv , pole , 8.9 ,, 0.0125\n";
        let matrix = parse_matrix(&m, text).unwrap();
        assert!(matrix.has_fire_column);
        assert_eq!(matrix.rows.len(), 2);
        let (a, b) = (&matrix.rows[0], &matrix.rows[1]);
        assert_eq!((a.line, a.class, a.fire_s), (4, Some(Class::No), None));
        assert_eq!((b.line, b.class, b.fire_s), (6, None, Some(0.0125)));
        assert_eq!(b.mode, "pole");
        assert_eq!(b.path, dir.path().join("b.csv"));
    }

    #[test]
    fn errors_name_the_matrix_the_line_and_the_column() {
        let dir = with_files(&["a.csv"]);
        let m = dir.path().join("matrix.csv");
        let name = m.display().to_string();
        let cases = [
            (
                "file,mode,impact_speed_mps\nmissing.csv,barrier,3\n",
                2,
                "file",
                "missing.csv: no such file",
            ),
            (
                "file,mode,impact_speed_mps,class\na.csv,barrier,3,maybe\n",
                2,
                "class",
                "\"maybe\" is not must, no or may",
            ),
            (
                "file,mode,impact_speed_mps,fire_s\na.csv,barrier,3,\na.csv,barrier,3,soon\n",
                3,
                "fire_s",
                "\"soon\" is not a time in s",
            ),
            (
                "file,mode,impact_speed_mps\na.csv,barrier,fast\n",
                2,
                "impact_speed_mps",
                "\"fast\" is not a speed",
            ),
            (
                "file,mode\na.csv,barrier\n",
                1,
                "impact_speed_mps",
                "missing from the header",
            ),
            (
                "file,mode,impact_speed_mps\na.csv,barrier\n",
                2,
                "file",
                "2 fields, the header has 3",
            ),
            (
                "file,mode,impact_speed_mps,clearance_m\na.csv,barrier,3,\na.csv,barrier,3,5in\n",
                3,
                "clearance_m",
                "\"5in\" is not a clearance in m",
            ),
            (
                "file,mode,impact_speed_mps,inflation_s,clearance_m\na.csv,barrier,3,30,0.1\n",
                2,
                "inflation_s",
                "30: inflation time must be 0 to 1 s",
            ),
            (
                "file,mode,impact_speed_mps,occupant\na.csv,barrier,3,belted:slack=5mm,frequency=8Hz\n",
                2,
                "file",
                "5 fields, the header has 4: a belted occupant's commas need its cell in double quotes",
            ),
            (
                "file,mode,impact_speed_mps,occupant\na.csv,barrier,3,unbelted\na.csv,barrier,3,\"belted:slack=5mm\"\n",
                3,
                "occupant",
                "occupant belted: slack and frequency are required",
            ),
            (
                "file,mode,impact_speed_mps,occupant\na.csv,barrier,3,strapped\n",
                2,
                "occupant",
                "occupant \"strapped\": expected `unbelted`",
            ),
            (
                "file,mode,impact_speed_mps,occupant\na.csv,barrier,3,\"belted:slack=5mm,frequency=200Hz\"\n",
                2,
                "occupant",
                "0.5 to 100 Hz",
            ),
        ];
        for (text, line, column, what) in cases {
            let e = parse_matrix(&m, text).unwrap_err();
            assert_eq!((e.line, e.column.as_str()), (line, column), "{e}");
            let s = e.to_string();
            assert!(
                s.starts_with(&format!("{name}:{line}: column {column}: ")),
                "{s}"
            );
            assert!(s.contains(what), "{s}");
        }
    }
}
