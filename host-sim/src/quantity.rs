//! Quantities with units: `127mm`, `5in`, `30ms`, `14mph`, `22.5km/h`,
//! `10kHz`, `0.5g`. Each parses to SI (m, s, m/s, Hz, m/s^2); on the command
//! line a number without a unit is an error that lists the units.
//!
//! The unit tables here are the only ones: the file readers look the units
//! of their headers up in the same tables ([`UnitTable::factor`]), and split
//! a value from its unit with the same [`split`].

use std::fmt;
use std::str::FromStr;

use rttf_core::units::{G0, INCH, KMH, MPH};

/// A quantity that failed to parse: what was given, what kind was expected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{given:?} is not a {kind}: expected a number and one of {units}, e.g. {example}")]
pub struct QuantityError {
    given: String,
    kind: &'static str,
    units: &'static str,
    example: &'static str,
}

/// Units of one dimension: `(name, SI per unit)`, names lower case.
#[derive(Clone, Copy, Debug)]
pub struct UnitTable(pub &'static [(&'static str, f64)]);

impl UnitTable {
    /// SI per unit of `unit` (case and white space ignored), if the table
    /// has it.
    pub fn factor(&self, unit: &str) -> Option<f64> {
        let u: String = unit
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect::<String>()
            .to_lowercase();
        self.0.iter().find(|(name, _)| *name == u).map(|&(_, f)| f)
    }
}

/// Lengths, m.
pub const LENGTH: UnitTable = UnitTable(&[
    ("mm", 1e-3),
    ("cm", 1e-2),
    ("m", 1.0),
    ("in", INCH),
    ("\"", INCH),
    ("ft", 12.0 * INCH),
]);
/// Durations, s (`sec`, `msec` as EV5 headers write them).
pub const TIME: UnitTable = UnitTable(&[
    ("s", 1.0),
    ("sec", 1.0),
    ("secs", 1.0),
    ("second", 1.0),
    ("seconds", 1.0),
    ("ms", 1e-3),
    ("msec", 1e-3),
    ("msecs", 1e-3),
    ("millisecond", 1e-3),
    ("milliseconds", 1e-3),
    ("us", 1e-6),
    ("µs", 1e-6),
]);
/// Speeds, m/s.
pub const SPEED: UnitTable = UnitTable(&[
    ("m/s", 1.0),
    ("mps", 1.0),
    ("ms-1", 1.0),
    ("m/sec", 1.0),
    ("km/h", KMH),
    ("kph", KMH),
    ("kmh", KMH),
    ("kmph", KMH),
    ("mph", MPH),
]);
/// Masses, kg (1 lb = 0.45359237 kg exactly).
pub const MASS: UnitTable = UnitTable(&[
    ("kg", 1.0),
    ("t", 1000.0),
    ("lb", 0.453_592_37),
    ("lbs", 0.453_592_37),
]);
/// Stiffnesses, N/m (1 lbf/in = 4.4482216152605 N / 0.0254 m).
pub const STIFFNESS: UnitTable = UnitTable(&[
    ("n/m", 1.0),
    ("kn/m", 1e3),
    ("n/mm", 1e3),
    ("kn/mm", 1e6),
    ("lbf/in", 4.448_221_615_260_5 / INCH),
]);
/// Damping coefficients, N s/m.
pub const DAMPING: UnitTable = UnitTable(&[
    ("ns/m", 1.0),
    ("n*s/m", 1.0),
    ("n.s/m", 1.0),
    ("kns/m", 1e3),
    ("kn*s/m", 1e3),
    ("kn.s/m", 1e3),
]);
/// Frequencies, Hz.
pub const FREQUENCY: UnitTable = UnitTable(&[("hz", 1.0), ("khz", 1e3)]);
/// Accelerations, m/s^2: `g` and its spellings (`g's` as NHTSA writes it),
/// and m/s^2 as labs write it (`m/s**2`, `m/(s*s)`, ...).
pub const ACCELERATION: UnitTable = UnitTable(&[
    ("g", G0),
    ("gs", G0),
    ("g's", G0),
    ("g’s", G0),
    ("gn", G0),
    ("g0", G0),
    ("mps2", 1.0),
    ("m/s2", 1.0),
    ("m/s^2", 1.0),
    ("m/s**2", 1.0),
    ("m/s²", 1.0),
    ("ms2", 1.0),
    ("ms-2", 1.0),
    ("ms^-2", 1.0),
    ("m/sec2", 1.0),
    ("m/sec^2", 1.0),
    ("m/sec**2", 1.0),
    ("m/ss", 1.0),
    ("m/(s*s)", 1.0),
    ("m/(s^2)", 1.0),
    ("m/(s**2)", 1.0),
    ("m/s/s", 1.0),
]);

/// Splits `"22.5km/h"` into `(22.5, "km/h")`; the unit is lower-cased and
/// trimmed (possibly empty). An `e` starts an exponent only when a digit or
/// sign follows it; the number must be finite.
pub fn split(s: &str) -> Option<(f64, String)> {
    let s = s.trim();
    let end = s
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || ((c == '-' || c == '+')
                    && (i == 0 || matches!(s.as_bytes()[i - 1], b'e' | b'E')))
                || ((c == 'e' || c == 'E')
                    && i > 0
                    && s[i + 1..]
                        .starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+')))
        })
        .map_or(s.len(), |(i, _)| i);
    let value: f64 = s[..end].parse().ok()?;
    if !value.is_finite() {
        return None;
    }
    Some((value, s[end..].trim().to_ascii_lowercase()))
}

macro_rules! quantity {
    ($(#[$doc:meta])* $name:ident, $kind:literal, $units:literal, $example:literal, $table:expr) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
        pub struct $name(pub f64);

        impl $name {
            /// The value in SI units.
            pub const fn si(self) -> f64 {
                self.0
            }
        }

        impl FromStr for $name {
            type Err = QuantityError;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                let err = || QuantityError {
                    given: s.to_string(),
                    kind: $kind,
                    units: $units,
                    example: $example,
                };
                let (value, unit) = split(s).ok_or_else(err)?;
                let factor = $table.factor(&unit).ok_or_else(err)?;
                Ok(Self(value * factor))
            }
        }
    };
}

quantity!(
    /// A length, m.
    Length, "length", "mm, cm, m, in, ft", "127mm or 5in", LENGTH
);
quantity!(
    /// A duration, s.
    Duration, "duration", "s, ms, us", "30ms", TIME
);
quantity!(
    /// A speed, m/s.
    Speed, "speed", "m/s, km/h, kph, mph", "14mph or 22.5km/h", SPEED
);
quantity!(
    /// A frequency, Hz.
    Frequency, "frequency", "Hz, kHz", "10kHz", FREQUENCY
);
quantity!(
    /// An acceleration, m/s^2.
    Acceleration, "acceleration", "g, m/s2, m/s^2", "0.5g", ACCELERATION
);

quantity!(
    /// A mass, kg.
    Mass, "mass", "kg, t, lb", "1500kg or 3300lb", MASS
);

quantity!(
    /// A stiffness, N/m.
    Stiffness, "stiffness", "N/m, kN/m, N/mm, kN/mm, lbf/in", "800kN/m", STIFFNESS
);
quantity!(
    /// A damping coefficient, N s/m.
    DampingCoefficient, "damping coefficient", "Ns/m, N*s/m, kNs/m, kN*s/m", "20kNs/m", DAMPING
);

/// A number as text output shows it to people: at most 6 significant
/// digits, no trailing zeros, no exponent, no `-0` (`12500`, not
/// `12500.000000000002`; `0.0002`, not `0.0001999999999999988`). The one
/// formatting rule for numbers the text reports print without a fixed
/// precision.
pub fn readable(x: f64) -> String {
    const DIGITS: i32 = 6;
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = usize::try_from(DIGITS - 1 - magnitude).unwrap_or(0);
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s.as_str()
    };
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

impl fmt::Display for Length {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}mm", readable(self.0 * 1e3))
    }
}

impl fmt::Display for Duration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}ms", readable(self.0 * 1e3))
    }
}

impl fmt::Display for Speed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}m/s", readable(self.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_convert_to_si() {
        assert_eq!("127mm".parse::<Length>().unwrap().si(), 0.127);
        assert!(("5in".parse::<Length>().unwrap().si() - 0.127).abs() < 1e-15);
        assert!(("10 in".parse::<Length>().unwrap().si() - 0.254).abs() < 1e-15);
        assert_eq!("30ms".parse::<Duration>().unwrap().si(), 0.030);
        assert!(("14mph".parse::<Speed>().unwrap().si() - 6.258_56).abs() < 1e-12);
        assert!(("22.5km/h".parse::<Speed>().unwrap().si() - 6.25).abs() < 1e-12);
        assert_eq!("10kHz".parse::<Frequency>().unwrap().si(), 10_000.0);
        assert_eq!("1e4Hz".parse::<Frequency>().unwrap().si(), 10_000.0);
        assert!(("0.5g".parse::<Acceleration>().unwrap().si() - 4.903_325).abs() < 1e-12);
        assert_eq!("-2.5e-1m".parse::<Length>().unwrap().si(), -0.25);
        assert_eq!("1500kg".parse::<Mass>().unwrap().si(), 1500.0);
        assert!(("3300lb".parse::<Mass>().unwrap().si() - 1_496.854_821).abs() < 1e-6);
        assert_eq!("800kN/m".parse::<Stiffness>().unwrap().si(), 800e3);
        assert_eq!("1.5 N/mm".parse::<Stiffness>().unwrap().si(), 1500.0);
        // 1 lbf/in = 175.126835... N/m (4.4482216152605 N over 0.0254 m).
        assert!(("1lbf/in".parse::<Stiffness>().unwrap().si() - 175.126_835_246_476).abs() < 1e-9);
        assert_eq!("20kNs/m".parse::<DampingCoefficient>().unwrap().si(), 20e3);
        assert_eq!(
            "300 N*s/m".parse::<DampingCoefficient>().unwrap().si(),
            300.0
        );
    }

    /// Rounding noise is gone and the value reads back (independent values
    /// written out by hand).
    #[test]
    fn readable_numbers_and_displays_that_parse_back() {
        assert_eq!(readable(1.0 / 8.0e-5), "12500");
        assert_eq!(readable(0.0001999999999999988), "0.0002");
        assert_eq!(readable(-0.0), "0");
        assert_eq!(readable(-1.0e-12), "-0.000000000001");
        assert_eq!(readable(18.2391234), "18.2391");
        assert_eq!(readable(1234567.0), "1234567");
        let c = Length(f64::from(0.127_f32));
        assert_eq!(c.to_string(), "127mm");
        assert_eq!(c.to_string().parse::<Length>().unwrap().si(), 0.127);
        assert_eq!(Duration(f64::from(0.030_f32)).to_string(), "30ms");
        assert_eq!(Speed(f64::from(3.7_f32)).to_string(), "3.7m/s");
        assert_eq!("3.7m/s".parse::<Speed>().unwrap().si(), 3.7);
    }

    #[test]
    fn missing_or_wrong_units_are_errors_that_list_the_units() {
        let e = "127".parse::<Length>().unwrap_err().to_string();
        assert!(
            e.contains("\"127\" is not a length") && e.contains("mm, cm, m, in, ft"),
            "{e}"
        );
        assert!("30mph".parse::<Duration>().is_err());
        assert!("fast".parse::<Speed>().is_err());
        assert!("inf m".parse::<Length>().is_err());
        assert!("".parse::<Frequency>().is_err());
    }
}
