//! The sensing requirement of one event: what its RTTF is computed for.
//!
//! A matrix row may give its own `clearance_m` (m) and `inflation_s` (s);
//! a blank cell (or no column) takes the command's `--clearance` /
//! `--inflation`. The occupant the requirement protects (`occupant`,
//! unbelted or belted) is to join this type as a third field; until then
//! every event is judged for the unbelted occupant's free flight.
//!
//! The ranges are the core's ([`rttf_core::Config::validate`]): a value it
//! refuses is an error naming the matrix, the line and the column.

use serde::Serialize;

/// What a row asks, `None` where its cell is blank.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Requirement {
    /// Clearance, m (`clearance_m`).
    pub clearance_m: Option<f64>,
    /// Inflation time, s (`inflation_s`).
    pub inflation_s: Option<f64>,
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
}

impl Applied {
    /// Whether any value came from the matrix.
    pub fn from_matrix(&self) -> bool {
        self.clearance_source == Source::Matrix || self.inflation_source == Source::Matrix
    }

    /// `127mm 30ms`, a value from the matrix marked `*`.
    pub fn text(&self) -> String {
        let mark = |s: Source| if s == Source::Matrix { "*" } else { "" };
        format!(
            "{}mm{} {}ms{}",
            crate::quantity::readable(self.clearance_m * 1e3),
            mark(self.clearance_source),
            crate::quantity::readable(self.inflation_s * 1e3),
            mark(self.inflation_source)
        )
    }
}

impl Requirement {
    /// The row's values over the command's `clearance_m` and `inflation_s`.
    pub fn apply(&self, clearance_m: f64, inflation_s: f64) -> Applied {
        let pick = |own: Option<f64>, option: f64| match own {
            Some(v) => (v, Source::Matrix),
            None => (option, Source::Options),
        };
        let (clearance_m, clearance_source) = pick(self.clearance_m, clearance_m);
        let (inflation_s, inflation_source) = pick(self.inflation_s, inflation_s);
        Applied {
            clearance_m,
            clearance_source,
            inflation_s,
            inflation_source,
        }
    }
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
        };
        let a = r.apply(0.127, 0.030);
        assert_eq!((a.clearance_m, a.inflation_s), (0.1, 0.030));
        assert_eq!(a.text(), "100mm* 30ms");
        assert!(a.from_matrix());
        assert!(!Requirement::default().apply(0.127, 0.03).from_matrix());
    }
}
