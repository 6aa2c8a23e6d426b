//! The sensing requirement of one event: what its RTTF is computed for.
//!
//! A matrix row may give its own `clearance_m` (m), `inflation_s` (s) and
//! `occupant` (the one [`OccupantSpec`] syntax of `--occupant`:
//! `unbelted`, `belted:slack=LEN,frequency=FREQ[,damping=Z]`,
//! `dummy:driver|passenger[:segment]`); a blank cell (or no column) takes
//! the command's `--clearance` / `--inflation` / `--occupant`.
//!
//! The ranges are the core's ([`rttf_core::Config::validate`],
//! [`rttf_core::occupant::Restraint::new`]): a value it refuses is an error
//! naming the matrix, the line and the column. A `dummy:` is resolved
//! against the event's own file when the events are loaded
//! ([`super::run::load_events`]); a file without that dummy is an error
//! naming the line and the column `occupant`, except for a no-fire event,
//! which has no requirement: its dummy is not resolved and it has no RTTF.

use serde::{Serialize, Serializer};

use crate::occupant_spec::OccupantSpec;

/// What a row asks, `None` where its cell is blank.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Requirement {
    /// Clearance, m (`clearance_m`).
    pub clearance_m: Option<f64>,
    /// Inflation time, s (`inflation_s`).
    pub inflation_s: Option<f64>,
    /// The occupant (`occupant`).
    pub occupant: Option<OccupantSpec>,
}

/// Where a value of an applied requirement came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Source {
    /// The row's own cell.
    Matrix,
    /// The command's option (or its default).
    Options,
}

impl Source {
    /// `matrix` or `options`.
    pub const fn name(self) -> &'static str {
        match self {
            Source::Matrix => "matrix",
            Source::Options => "options",
        }
    }
}

/// The requirement an event was judged by.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Applied {
    /// Clearance, m.
    pub clearance_m: f64,
    /// Where it came from.
    pub clearance_source: Source,
    /// Inflation time, s.
    pub inflation_s: f64,
    /// Where it came from.
    pub inflation_source: Source,
    /// The occupant, as `--occupant` writes it (`unbelted`,
    /// `belted:slack=0m,frequency=7.85Hz,damping=0`, `dummy:driver:chest`).
    #[serde(serialize_with = "as_text")]
    pub occupant: OccupantSpec,
    /// Where it came from.
    pub occupant_source: Source,
}

fn as_text<S: Serializer>(spec: &OccupantSpec, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(spec)
}

impl Applied {
    /// Whether any value came from the matrix.
    pub fn from_matrix(&self) -> bool {
        self.clearance_source == Source::Matrix
            || self.inflation_source == Source::Matrix
            || self.occupant_source == Source::Matrix
    }

    /// `127mm 30ms unbelted`, a value from the matrix marked `*`.
    pub fn text(&self) -> String {
        self.text_with(&self.occupant)
    }

    /// [`Applied::text`] with the occupant written as `occupant` (a
    /// shorter name where the full spec is given elsewhere).
    pub fn text_with(&self, occupant: &dyn std::fmt::Display) -> String {
        let mark = |s: Source| if s == Source::Matrix { "*" } else { "" };
        format!(
            "{}mm{} {}ms{} {occupant}{}",
            crate::quantity::readable(self.clearance_m * 1e3),
            mark(self.clearance_source),
            crate::quantity::readable(self.inflation_s * 1e3),
            mark(self.inflation_source),
            mark(self.occupant_source)
        )
    }
}

impl Requirement {
    /// The row's values over the command's `clearance_m`, `inflation_s`
    /// and `occupant`.
    pub fn apply(&self, clearance_m: f64, inflation_s: f64, occupant: OccupantSpec) -> Applied {
        fn pick<T>(own: Option<T>, option: T) -> (T, Source) {
            match own {
                Some(v) => (v, Source::Matrix),
                None => (option, Source::Options),
            }
        }
        let (clearance_m, clearance_source) = pick(self.clearance_m, clearance_m);
        let (inflation_s, inflation_source) = pick(self.inflation_s, inflation_s);
        let (occupant, occupant_source) = pick(self.occupant, occupant);
        Applied {
            clearance_m,
            clearance_source,
            inflation_s,
            inflation_source,
            occupant,
            occupant_source,
        }
    }
}

/// An `occupant` cell, parsed by [`OccupantSpec`]'s `FromStr` (the
/// `--occupant` syntax): `Ok(None)` when blank; the error is the parser's
/// (the caller names the file, line and column). A `dummy:` is resolved
/// later, against the event's file.
pub fn read_occupant(cell: &str) -> Result<Option<OccupantSpec>, String> {
    let cell = cell.trim();
    if cell.is_empty() {
        return Ok(None);
    }
    cell.parse().map(Some)
}

/// A `clearance_m` cell: `Ok(None)` when blank; the error says what is
/// wrong (the caller names the file, line and column).
pub fn read_clearance(cell: &str) -> Result<Option<f64>, String> {
    read(cell, "a clearance in m", |v| {
        rttf_core::Config::<1>::new(1e-4)
            .with_clearances(&[v as f32])
            .validate()
    })
}

/// An `inflation_s` cell (see [`read_clearance`]).
pub fn read_inflation(cell: &str) -> Result<Option<f64>, String> {
    read(cell, "an inflation time in s", |v| {
        rttf_core::Config::<1>::new(1e-4)
            .with_inflation(v as f32)
            .validate()
    })
}

fn read(
    cell: &str,
    what: &str,
    check: impl Fn(f64) -> Result<(), rttf_core::ConfigError>,
) -> Result<Option<f64>, String> {
    let cell = cell.trim();
    if cell.is_empty() {
        return Ok(None);
    }
    let v: f64 = cell
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| format!("{cell:?} is not {what} (blank for the command's option)"))?;
    check(v).map_err(|e| format!("{cell}: {e}"))?;
    Ok(Some(v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blank_cells_take_the_options_and_bad_ones_are_refused() {
        assert_eq!(read_clearance(" "), Ok(None));
        assert_eq!(read_clearance("0.1"), Ok(Some(0.1)));
        assert!(
            read_clearance("5in")
                .unwrap_err()
                .contains("is not a clearance in m")
        );
        assert!(read_clearance("-0.1").unwrap_err().contains("at most 10 m"));
        assert!(read_inflation("2").unwrap_err().contains("0 to 1 s"));
        let r = Requirement {
            clearance_m: Some(0.1),
            inflation_s: None,
            occupant: None,
        };
        let a = r.apply(0.127, 0.030, OccupantSpec::Unbelted);
        assert_eq!((a.clearance_m, a.inflation_s), (0.1, 0.030));
        assert_eq!(a.text(), "100mm* 30ms unbelted");
        assert!(a.from_matrix());
        assert!(
            !Requirement::default()
                .apply(0.127, 0.03, OccupantSpec::Unbelted)
                .from_matrix()
        );
    }

    #[test]
    fn occupant_cells_use_the_occupant_parser() {
        assert_eq!(read_occupant(""), Ok(None));
        let belted = read_occupant(" belted:slack=0mm,frequency=7.85Hz ").unwrap();
        assert_eq!(
            belted,
            Some("belted:slack=0m,frequency=7.85Hz".parse().unwrap())
        );
        assert!(
            read_occupant("strapped")
                .unwrap_err()
                .contains("expected `unbelted`")
        );
        assert!(
            read_occupant("belted:slack=5mm")
                .unwrap_err()
                .contains("required")
        );
        let r = Requirement {
            occupant: belted,
            ..Requirement::default()
        };
        let a = r.apply(0.127, 0.030, OccupantSpec::Unbelted);
        assert_eq!(a.occupant_source, Source::Matrix);
        assert_eq!(
            a.text(),
            "127mm 30ms belted:slack=0m,frequency=7.85Hz,damping=0*"
        );
        let json = serde_json::to_value(a).unwrap();
        assert_eq!(
            json["occupant"],
            "belted:slack=0m,frequency=7.85Hz,damping=0"
        );
        assert_eq!(json["occupant_source"], "matrix");
    }
}
