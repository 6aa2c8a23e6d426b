//! Event classes (docs/method.md section 8) and the rules that give a class to
//! an event whose matrix row has none.
//!
//! A row's own `class` wins. Without one, the impact speed decides:
//! at or below `--no-fire-below` is `no`, at or above `--must-fire-above`
//! is `must`, strictly between the two is `may`. A speed that no rule
//! covers (a rule not given, or only one given and the speed on its far
//! side) is an error that names the row.

use serde::Serialize;

/// A matrix event's class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    /// Must fire at or before the RTTF.
    Must,
    /// Must never fire.
    No,
    /// Either; a fire after the RTTF is still flagged.
    May,
}

impl Class {
    /// Every class, in report order.
    pub const ALL: [Class; 3] = [Class::Must, Class::No, Class::May];

    /// The matrix's word: `must`, `no` or `may`.
    pub const fn name(self) -> &'static str {
        match self {
            Class::Must => "must",
            Class::No => "no",
            Class::May => "may",
        }
    }

    /// Reads a matrix `class` cell: `must`, `no`, `may` (also `must-fire`,
    /// `no-fire`, `may-fire`, any case). `None` for anything else.
    pub fn parse(text: &str) -> Option<Self> {
        let t = text.trim().to_ascii_lowercase();
        let t = t
            .strip_suffix("-fire")
            .or_else(|| t.strip_suffix("_fire"))
            .unwrap_or(&t);
        match t {
            "must" => Some(Class::Must),
            "no" => Some(Class::No),
            "may" => Some(Class::May),
            _ => None,
        }
    }
}

impl std::fmt::Display for Class {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Speeds are compared with this slack (m/s), so that `8mph` on the
/// command line and the 3.57632 m/s a matrix row prints for it agree.
const SPEED_SLACK_MPS: f64 = 1e-6;

/// The speed rules (`--no-fire-below`, `--must-fire-above`), m/s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClassRules {
    /// At or below this impact speed an event is `no`.
    pub no_fire_below_mps: Option<f64>,
    /// At or above this impact speed an event is `must`.
    pub must_fire_above_mps: Option<f64>,
}

impl ClassRules {
    /// Checks that the rules do not overlap.
    pub fn validate(&self) -> Result<(), String> {
        for v in [self.no_fire_below_mps, self.must_fire_above_mps]
            .into_iter()
            .flatten()
        {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!(
                    "a class rule's speed must be finite and >= 0, not {v} m/s"
                ));
            }
        }
        if let (Some(no), Some(must)) = (self.no_fire_below_mps, self.must_fire_above_mps)
            && !(no < must)
        {
            return Err(format!(
                "--no-fire-below ({no} m/s) must be below --must-fire-above ({must} m/s)"
            ));
        }
        Ok(())
    }

    /// The class the rules give an impact speed (m/s); `None` when no rule
    /// covers it.
    pub fn classify(&self, speed_mps: f64) -> Option<Class> {
        if let Some(no) = self.no_fire_below_mps
            && speed_mps <= no + SPEED_SLACK_MPS
        {
            return Some(Class::No);
        }
        if let Some(must) = self.must_fire_above_mps
            && speed_mps >= must - SPEED_SLACK_MPS
        {
            return Some(Class::Must);
        }
        match (self.no_fire_below_mps, self.must_fire_above_mps) {
            (Some(_), Some(_)) => Some(Class::May),
            _ => None,
        }
    }

    /// What the rules are, for an error message.
    pub fn describe(&self) -> String {
        let mph = |v: f64| v / rttf_core::units::MPH;
        match (self.no_fire_below_mps, self.must_fire_above_mps) {
            (None, None) => "no --no-fire-below or --must-fire-above was given".into(),
            (Some(n), None) => format!(
                "only --no-fire-below {n:.3} m/s ({:.1} mph) was given",
                mph(n)
            ),
            (None, Some(m)) => format!(
                "only --must-fire-above {m:.3} m/s ({:.1} mph) was given",
                mph(m)
            ),
            (Some(n), Some(m)) => {
                format!("--no-fire-below {n:.3} m/s, --must-fire-above {m:.3} m/s")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rttf_core::units::MPH;

    fn rules(no: Option<f64>, must: Option<f64>) -> ClassRules {
        ClassRules {
            no_fire_below_mps: no.map(|v| v * MPH),
            must_fire_above_mps: must.map(|v| v * MPH),
        }
    }

    #[test]
    fn both_rules_give_no_may_and_must_with_inclusive_edges() {
        let r = rules(Some(8.0), Some(14.0));
        assert_eq!(r.classify(0.0), Some(Class::No));
        assert_eq!(r.classify(8.0 * MPH), Some(Class::No));
        assert_eq!(r.classify(3.57632), Some(Class::No)); // 8 mph as a matrix prints it
        assert_eq!(r.classify(8.01 * MPH), Some(Class::May));
        assert_eq!(r.classify(13.99 * MPH), Some(Class::May));
        assert_eq!(r.classify(14.0 * MPH), Some(Class::Must));
        assert_eq!(r.classify(35.0 * MPH), Some(Class::Must));
    }

    #[test]
    fn one_rule_covers_only_its_side() {
        let r = rules(Some(8.0), None);
        assert_eq!(r.classify(7.0 * MPH), Some(Class::No));
        assert_eq!(r.classify(9.0 * MPH), None);
        let r = rules(None, Some(14.0));
        assert_eq!(r.classify(20.0 * MPH), Some(Class::Must));
        assert_eq!(r.classify(9.0 * MPH), None);
        assert_eq!(rules(None, None).classify(9.0 * MPH), None);
    }

    #[test]
    fn overlapping_rules_are_refused() {
        assert!(rules(Some(14.0), Some(8.0)).validate().is_err());
        assert!(rules(Some(8.0), Some(8.0)).validate().is_err());
        assert!(rules(Some(8.0), Some(14.0)).validate().is_ok());
    }

    #[test]
    fn class_words() {
        assert_eq!(Class::parse("must"), Some(Class::Must));
        assert_eq!(Class::parse(" No-Fire "), Some(Class::No));
        assert_eq!(Class::parse("may_fire"), Some(Class::May));
        assert_eq!(Class::parse("maybe"), None);
        assert_eq!(Class::parse(""), None);
    }
}
