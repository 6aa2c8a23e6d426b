//! The scorecard: a sensing algorithm judged over a vehicle's test matrix
//! (docs/method.md section 8).
//!
//! * [`matrix`]: the matrix CSV reader (errors name the file, line and
//!   column);
//! * [`class`]: must / no / may, and the speed rules for rows without one;
//! * [`verdict`]: on time, late, missed, ok, false fire, late fire;
//! * [`run`]: each event through the core, the fire sources;
//! * [`perturb`]: sensor errors, every event at its worst case;
//! * [`calibrate`]: an algorithm's thresholds chosen over a matrix;
//! * [`standard`]: the synthetic standard matrix of one vehicle;
//! * [`report`], [`plot`]: text / JSON / CSV, and the SVG scatter.

pub mod calibrate;
pub mod class;
pub mod matrix;
pub mod misuse;
pub mod perturb;
pub mod plot;
pub mod report;
pub mod requirement;
pub mod run;
pub mod sensed;
pub mod standard;
pub mod verdict;

use rttf_core::sensing::{Algorithm, Param, ParamError, Unit};

pub use class::{Class, ClassRules};
pub use matrix::{Matrix, MatrixError, MatrixRow, read_matrix};
pub use perturb::Perturbation;
pub use run::{Event, EventScore, FireSource, ScoreOptions};
pub use verdict::{Outcome, Verdict, judge};

/// Reads one parameter value as the command line writes it: with its unit
/// (`10ms`, `127mm`, `1.2m/s`, `4mph`), or a plain number in the
/// parameter's SI unit.
pub fn read_param(param: &Param, text: &str) -> Option<f32> {
    use crate::quantity::{Duration, Length, Speed};
    let text = text.trim();
    if let Ok(x) = text.parse::<f64>() {
        return x.is_finite().then_some(x as f32);
    }
    let si = match param.unit {
        Unit::Second => text.parse::<Duration>().ok().map(Duration::si),
        Unit::Metre => text.parse::<Length>().ok().map(Length::si),
        Unit::MetrePerSecond => text.parse::<Speed>().ok().map(Speed::si),
    };
    si.map(|x| x as f32)
}

/// `--algorithm NAME[:k=v,...]` with the unit-aware reader.
pub fn parse_algorithm(spec: &str) -> Result<Algorithm, ParamError> {
    Algorithm::from_spec(spec, read_param)
}

/// An algorithm as a specification that `--algorithm` reads back:
/// durations in ms, lengths in mm, velocities in m/s.
pub fn spec_text(a: &Algorithm) -> String {
    let kind = a.kind();
    let items: Vec<String> = kind
        .params()
        .iter()
        .map(|p| {
            let v = a.get(p.name).unwrap_or(p.default);
            match p.unit {
                Unit::Second => format!("{}={}ms", p.name, trim(f64::from(v) * 1e3)),
                Unit::Metre => format!("{}={}mm", p.name, trim(f64::from(v) * 1e3)),
                // f32's shortest form reads back to the same value.
                Unit::MetrePerSecond => format!("{}={v}m/s", p.name),
            }
        })
        .collect();
    format!("{kind}:{}", items.join(","))
}

/// A value with at most 4 decimals, without trailing zeros.
fn trim(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0');
    s.strip_suffix('.').unwrap_or(s).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn algorithm_specs_take_units_and_print_back() {
        let a = parse_algorithm("window:window=8ms,threshold=1.25m/s").unwrap();
        assert!((a.get("window").unwrap() - 0.008).abs() < 1e-9);
        assert_eq!(spec_text(&a), "window:window=8ms,threshold=1.25m/s");
        let b = parse_algorithm(&spec_text(&a)).unwrap();
        assert_eq!(spec_text(&a), spec_text(&b));
        let p = parse_algorithm("predicted:clearance=5in,severity=2mph").unwrap();
        assert!((p.get("clearance").unwrap() - 0.127).abs() < 1e-6);
        assert!(parse_algorithm("window:window=fast").is_err());
    }
}
