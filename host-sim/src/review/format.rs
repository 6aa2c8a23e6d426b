//! How the review report writes each quantity: one function per kind, used
//! for every number on the page, so that a number of the JSON output can be
//! found on the page by formatting it the same way ([`Quantity::of_key`]).
//!
//! Tables carry the unit in their header; cells hold the bare number.

use crate::quality::Unit;

/// A kind of number and how the page writes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A time, given in s, written in ms with 2 decimals.
    Time,
    /// A length, given in m, written in mm with 1 decimal.
    Length,
    /// A speed, m/s with 3 decimals.
    Speed,
    /// An acceleration, given in m/s^2, written in g with 2 decimals.
    Accel,
    /// An acceleration given in g (OLC), written in g with 2 decimals.
    AccelG,
    /// A ratio, 3 decimals.
    Ratio,
    /// A rate (a sample rate), Hz with no decimals.
    Rate,
    /// A natural frequency (a restraint's, a structure's), Hz with 3
    /// decimals.
    Frequency,
    /// A count or a step number.
    Count,
}

impl Quantity {
    /// The unit the page shows it in.
    pub const fn unit(self) -> &'static str {
        match self {
            Quantity::Time => "ms",
            Quantity::Length => "mm",
            Quantity::Speed => "m/s",
            Quantity::Accel | Quantity::AccelG => "g",
            Quantity::Ratio | Quantity::Count => "",
            Quantity::Rate | Quantity::Frequency => "Hz",
        }
    }

    /// `v` (SI, or g for [`Quantity::AccelG`]) as the page writes it; a
    /// negative zero is written as zero.
    pub fn text(self, v: f64) -> String {
        let s = match self {
            Quantity::Time => format!("{:.2}", v * 1e3),
            Quantity::Length => format!("{:.1}", v * 1e3),
            Quantity::Speed | Quantity::Ratio | Quantity::Frequency => format!("{v:.3}"),
            Quantity::Accel => format!("{:.2}", v / rttf_core::units::G0),
            Quantity::AccelG => format!("{v:.2}"),
            Quantity::Rate | Quantity::Count => format!("{v:.0}"),
        };
        match s.strip_prefix('-') {
            Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
            _ => s,
        }
    }

    /// The kind of an evaluation's JSON key, by its unit suffix (`_s`, `_m`,
    /// `_mps`, `_mps2`, `_hz`, `_g`) or its name (`frequency_hz` a
    /// natural frequency; `damping`, `restitution`, `*ratio`,
    /// `*efficiency` ratios); keys of counts and steps are
    /// [`Quantity::Count`].
    pub fn of_key(key: &str) -> Quantity {
        if key == "frequency_hz" {
            Quantity::Frequency
        } else if key.ends_with("_mps2") {
            Quantity::Accel
        } else if key.ends_with("_mps") {
            Quantity::Speed
        } else if key.ends_with("_hz") {
            Quantity::Rate
        } else if key.ends_with("_s") {
            Quantity::Time
        } else if key.ends_with("_m") {
            Quantity::Length
        } else if key.ends_with("_g") {
            Quantity::AccelG
        } else if key.ends_with("ratio")
            || key.ends_with("efficiency")
            || key == "restitution"
            || key == "damping"
        {
            Quantity::Ratio
        } else {
            Quantity::Count
        }
    }

    /// The kind of a quality flag's value in `unit`.
    pub const fn of_unit(unit: Unit) -> Quantity {
        match unit {
            Unit::Mps2 => Quantity::Accel,
            Unit::Second => Quantity::Time,
            Unit::Metre => Quantity::Length,
            Unit::Mps => Quantity::Speed,
            Unit::One => Quantity::Ratio,
        }
    }
}

/// An optional value as the page writes it (`–` when there is none).
pub fn opt(q: Quantity, v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_string(), |v| q.text(v))
}

/// Text escaped for HTML (element content and quoted attributes).
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// `n` with its noun: `1 test`, `3 tests`.
pub fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_and_texts() {
        assert_eq!(Quantity::of_key("t_clearance_s").text(0.06077), "60.77");
        assert_eq!(Quantity::of_key("dynamic_crush_m").text(0.254), "254.0");
        assert_eq!(Quantity::of_key("v0_mps").text(6.2589), "6.259");
        assert_eq!(
            Quantity::of_key("peak_decel_mps2").text(15.7 * rttf_core::units::G0),
            "15.70"
        );
        assert_eq!(Quantity::of_key("olc_g").text(16.04), "16.04");
        assert_eq!(Quantity::of_key("sample_rate_hz").text(10_000.0), "10000");
        assert_eq!(Quantity::of_key("restitution").text(0.1581), "0.158");
        assert_eq!(Quantity::of_key("frequency_hz").text(7.379976), "7.380");
        assert_eq!(Quantity::of_key("damping").text(0.25), "0.250");
        assert_eq!(
            Quantity::of_key("ridedown_efficiency").text(0.55351),
            "0.554"
        );
        assert_eq!(Quantity::of_key("samples").text(1776.0), "1776");
        assert_eq!(Quantity::Time.text(-1e-9), "0.00");
        assert_eq!(Quantity::Time.text(-0.05), "-50.00");
        assert_eq!(esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
