//! The occupant a command evaluates (`--occupant`): its syntax, and its
//! resolution to the core's restraint (`rttf_core::occupant::Restraint`).
//!
//! | spec | occupant |
//! |---|---|
//! | `unbelted` (default) | free flight, the classic criterion: no restraint |
//! | `belted:slack=LEN,frequency=FREQ[,damping=Z]` | the restrained occupant of docs/method.md section 5.1 with these parameters (`slack=5mm,frequency=7.8Hz`; damping ratio default 0) |
//! | `dummy:driver\|passenger[:chest\|pelvis\|head]` | the restraint identified from the same test's dummy (segment default `chest`) |
//!
//! Lengths and frequencies are parsed by [`crate::quantity`] (units
//! required); the ranges are the core's ([`Restraint::new`]), whose error
//! texts are quoted.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use rttf_core::occupant::Restraint;

use crate::input::dummy_rule::{Seat, Segment};
use crate::quantity::{Frequency, Length};

/// A parsed `--occupant` value.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum OccupantSpec {
    /// Free flight (no restraint).
    #[default]
    Unbelted,
    /// A restraint given by its parameters (validated by the core when
    /// parsed).
    Belted(Restraint),
    /// The restraint identified from the test's own dummy.
    Dummy {
        /// Which seat's dummy.
        seat: Seat,
        /// Which segment's accelerometer.
        segment: Segment,
    },
}

/// The syntax, for error texts.
const SYNTAX: &str = "`unbelted`, `belted:slack=LEN,frequency=FREQ[,damping=Z]` (e.g. `belted:slack=5mm,frequency=7.8Hz`) or `dummy:driver|passenger[:chest|pelvis|head]`";

impl FromStr for OccupantSpec {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        let (kind, rest) = s.split_once(':').unwrap_or((s, ""));
        match kind.to_ascii_lowercase().as_str() {
            "unbelted" if rest.is_empty() => Ok(OccupantSpec::Unbelted),
            "belted" => parse_belted(rest).map(OccupantSpec::Belted),
            "dummy" => parse_dummy(rest),
            _ => Err(format!("occupant {s:?}: expected {SYNTAX}")),
        }
    }
}

fn parse_belted(rest: &str) -> Result<Restraint, String> {
    let (mut slack, mut frequency, mut damping) = (None, None, 0.0_f64);
    for part in rest.split(',').filter(|p| !p.trim().is_empty()) {
        let (key, value) = part.split_once('=').ok_or_else(|| {
            format!("occupant belted: {part:?} is not KEY=VALUE; expected {SYNTAX}")
        })?;
        let value = value.trim();
        match key.trim().to_ascii_lowercase().as_str() {
            "slack" => slack = Some(value.parse::<Length>().map_err(|e| e.to_string())?.si()),
            "frequency" => {
                frequency = Some(value.parse::<Frequency>().map_err(|e| e.to_string())?.si());
            }
            "damping" => {
                damping = value.parse::<f64>().map_err(|_| {
                    format!(
                        "occupant belted: damping {value:?} is not a number (a ratio, e.g. 0.2)"
                    )
                })?;
            }
            other => {
                return Err(format!(
                    "occupant belted: unknown key {other:?}: the keys are slack, frequency, damping"
                ));
            }
        }
    }
    let (Some(slack), Some(frequency)) = (slack, frequency) else {
        return Err(format!(
            "occupant belted: slack and frequency are required; expected {SYNTAX}"
        ));
    };
    Restraint::new(slack as f32, frequency as f32, damping as f32)
        .map_err(|e| format!("occupant belted: {e}"))
}

fn parse_dummy(rest: &str) -> Result<OccupantSpec, String> {
    let mut parts = rest.split(':');
    let seat = match parts.next().filter(|p| !p.trim().is_empty()) {
        Some(p) => p
            .parse::<Seat>()
            .map_err(|e| format!("occupant dummy: {e}; expected {SYNTAX}"))?,
        None => {
            return Err(format!(
                "occupant dummy: expected a seat, driver or passenger: {SYNTAX}"
            ));
        }
    };
    let segment = match parts.next() {
        None => Segment::Chest,
        Some(p) => p
            .parse::<Segment>()
            .map_err(|e| format!("occupant dummy: {e}"))?,
    };
    if parts.next().is_some() {
        return Err(format!("occupant dummy: too many parts; expected {SYNTAX}"));
    }
    Ok(OccupantSpec::Dummy { seat, segment })
}

impl fmt::Display for OccupantSpec {
    /// The spec as it is written (`belted` with SI units).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OccupantSpec::Unbelted => f.write_str("unbelted"),
            OccupantSpec::Belted(r) => write!(
                f,
                "belted:slack={}m,frequency={}Hz,damping={}",
                crate::quantity::readable(f64::from(r.slack_m())),
                crate::quantity::readable(f64::from(r.frequency_hz())),
                crate::quantity::readable(f64::from(r.damping()))
            ),
            OccupantSpec::Dummy { seat, segment } => {
                write!(f, "dummy:{}:{}", seat.name(), segment.name())
            }
        }
    }
}

impl OccupantSpec {
    /// The core's restraint for the test at `file`: `None` for free flight.
    /// Errors name what is wrong (the file is named by the caller).
    pub fn resolve(&self, file: &Path) -> Result<Option<Restraint>, String> {
        match *self {
            OccupantSpec::Unbelted => Ok(None),
            OccupantSpec::Belted(r) => Ok(Some(r)),
            OccupantSpec::Dummy { seat, segment } => {
                identify_dummy(file, seat, segment).map(|id| Some(id.restraint))
            }
        }
    }

    /// For `dummy:`, the identification on the test at `file` that
    /// [`OccupantSpec::resolve`] takes the restraint from (its channels,
    /// fit window and residual: where the parameters came from); `None`
    /// for the other occupants.
    pub fn identification(
        &self,
        file: &Path,
    ) -> Option<Result<crate::occupant::Identified, String>> {
        match *self {
            OccupantSpec::Dummy { seat, segment } => Some(identify_dummy(file, seat, segment)),
            _ => None,
        }
    }

    /// The model's name in reports: `belted` or `dummy:SEAT:SEGMENT`;
    /// `None` for free flight.
    pub fn model_name(&self) -> Option<String> {
        match self {
            OccupantSpec::Unbelted => None,
            OccupantSpec::Belted(_) => Some("belted".to_string()),
            OccupantSpec::Dummy { .. } => Some(self.to_string()),
        }
    }
}

/// The identification of the dummy of `seat` in the test at `file`, at
/// `segment`: the one place `dummy:` is resolved, by
/// [`crate::occupant::identify`] with its default window (the fit `rttf-sim
/// occupant FILE --seat SEAT --segment SEGMENT` prints).
fn identify_dummy(
    file: &Path,
    seat: Seat,
    segment: Segment,
) -> Result<crate::occupant::Identified, String> {
    let options = crate::occupant::IdentifyOptions {
        seat,
        segment,
        ..Default::default()
    };
    crate::occupant::identify(file, &options)
        .map_err(|e| format!("occupant dummy:{}:{}: {e}", seat.name(), segment.name()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_with_units() {
        assert_eq!("unbelted".parse(), Ok(OccupantSpec::Unbelted));
        let b: OccupantSpec = "belted:slack=5mm,frequency=7.8Hz".parse().unwrap();
        let OccupantSpec::Belted(r) = b else {
            panic!("{b:?}")
        };
        assert_eq!(r.slack_m(), 0.005);
        assert_eq!(r.frequency_hz(), 7.8);
        assert_eq!(r.damping(), 0.0);
        let b: OccupantSpec = "belted:frequency=0.01kHz,slack=1in,damping=0.3"
            .parse()
            .unwrap();
        assert_eq!(
            b,
            OccupantSpec::Belted(Restraint::new(0.0254, 10.0, 0.3).unwrap())
        );
        assert_eq!(
            "dummy:passenger:head".parse(),
            Ok(OccupantSpec::Dummy {
                seat: Seat::Passenger,
                segment: Segment::Head
            })
        );
        assert_eq!(
            "dummy:driver".parse(),
            Ok(OccupantSpec::Dummy {
                seat: Seat::Driver,
                segment: Segment::Chest
            })
        );
        assert_eq!(
            b.to_string(),
            "belted:slack=0.0254m,frequency=10Hz,damping=0.3"
        );
    }

    #[test]
    fn bad_specs_say_what_is_wrong() {
        let err = |s: &str| s.parse::<OccupantSpec>().unwrap_err();
        assert!(err("belted").contains("slack and frequency are required"));
        assert!(err("belted:slack=5,frequency=7.8Hz").contains("is not a length"));
        assert!(err("belted:slack=5mm,frequency=7.8").contains("is not a frequency"));
        assert!(err("belted:slack=5mm,frequency=200Hz").contains("0.5 to 100 Hz"));
        assert!(err("belted:slack=-5mm,frequency=8Hz").contains("slack must be"));
        assert!(err("belted:slack=5mm,frequency=8Hz,damping=3").contains("below 2"));
        assert!(err("belted:slack=5mm,frequency=8Hz,stiffness=3").contains("unknown key"));
        assert!(err("dummy:rear").contains("expected driver, passenger"));
        assert!(err("dummy:driver:knee").contains("unknown segment"));
        assert!(err("strapped").contains("expected `unbelted`"));
    }

    #[test]
    fn dummy_resolves_through_the_identification() {
        // A file that is no test: the identification's error, named.
        let spec: OccupantSpec = "dummy:driver".parse().unwrap();
        let e = spec.resolve(Path::new("no-such-test.EV5")).unwrap_err();
        assert!(e.starts_with("occupant dummy:driver:chest: "), "{e}");
        assert!(e.contains("no-such-test.EV5"), "{e}");
        assert_eq!(OccupantSpec::Unbelted.resolve(Path::new("x")), Ok(None));
    }
}
