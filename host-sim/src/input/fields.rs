//! Header fields shared by the readers: column names with units, unit
//! names, numbers with units, channel-code globs and the time axis check.

use crate::pulse::RecordedUnit;

/// Splits a column header or key into a name and a unit: `time (s)`,
/// `Time [ms]` and `a_x [g]` by the brackets, `time_s` and `accel_x_g` at
/// the last `_` (or space). A last part that is an axis letter (`x`, `y`,
/// `z`) is part of the name, not a unit. Returns lower-case parts.
pub(crate) fn split_unit(header: &str) -> (String, Option<String>) {
    let h = header.trim().trim_matches('"').trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some(rest) = h.strip_suffix(close)
            && let Some(i) = rest.rfind(open)
        {
            let name = rest[..i].trim().trim_end_matches(['_', '/']).trim();
            let unit = rest[i + 1..].trim();
            return (name.to_ascii_lowercase(), Some(unit.to_ascii_lowercase()));
        }
    }
    if let Some(i) = h.rfind(['_', ' ']) {
        let (name, unit) = (h[..i].trim(), h[i + 1..].trim());
        let unit_l = unit.to_ascii_lowercase();
        if !name.is_empty() && !unit.is_empty() && !matches!(unit_l.as_str(), "x" | "y" | "z") {
            return (name.to_ascii_lowercase(), Some(unit_l));
        }
    }
    (h.to_ascii_lowercase(), None)
}

/// The unit of an acceleration header (`g`, `G'S`, `m/s**2`, ... as in
/// [`crate::quantity::ACCELERATION`]), case-insensitive.
pub(crate) fn accel_unit(unit: &str) -> Option<RecordedUnit> {
    let f = crate::quantity::ACCELERATION.factor(unit)?;
    Some(if f == 1.0 {
        RecordedUnit::MetrePerSecondSquared
    } else {
        RecordedUnit::G
    })
}

/// The accepted acceleration units, for messages.
pub(crate) const ACCEL_UNITS: &str = "g or m/s^2 (mps2, m/s2, m/s**2)";

/// Seconds per time unit ([`crate::quantity::TIME`]).
pub(crate) fn time_unit(unit: &str) -> Option<f64> {
    crate::quantity::TIME.factor(unit)
}

/// The accepted time units, for messages.
pub(crate) const TIME_UNITS: &str = "s or ms";

/// m/s per speed unit ([`crate::quantity::SPEED`]).
pub(crate) fn speed_unit(unit: &str) -> Option<f64> {
    crate::quantity::SPEED.factor(unit)
}

/// A number with an optional trailing unit, e.g. `56`, `56 km/h`,
/// `15.6m/s`: [`crate::quantity::split`].
pub(crate) fn number_and_unit(text: &str) -> Option<(f64, String)> {
    crate::quantity::split(text)
}

/// Glob match, ASCII case-insensitive: `?` is any one character, `*` any run.
pub(crate) fn glob_match(pattern: &str, text: &str) -> bool {
    let p: Vec<char> = pattern.chars().map(|c| c.to_ascii_uppercase()).collect();
    let t: Vec<char> = text.chars().map(|c| c.to_ascii_uppercase()).collect();
    let (mut pi, mut ti) = (0, 0);
    let (mut star, mut mark) = (None, 0);
    while ti < t.len() {
        if pi < p.len() && (p[pi] == '?' || p[pi] == t[ti]) {
            pi += 1;
            ti += 1;
        } else if pi < p.len() && p[pi] == '*' {
            star = Some(pi);
            pi += 1;
            mark = ti;
        } else if let Some(s) = star {
            pi = s + 1;
            mark += 1;
            ti = mark;
        } else {
            return false;
        }
    }
    while pi < p.len() && p[pi] == '*' {
        pi += 1;
    }
    pi == p.len()
}

/// Checks a strictly increasing, uniform time axis: every step within 1 %
/// of the median step. Returns the sample period, the mean step
/// `(t_last - t_first) / (n - 1)`, or `(i, step, median)` for the first
/// sample `i` whose step `t[i] - t[i-1]` is off.
pub(crate) fn uniform_step(times: &[f64]) -> Result<f64, (usize, f64, f64)> {
    let n = times.len();
    debug_assert!(n >= 2);
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = steps.len() / 2;
    let median = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
    let tol = 0.01 * median;
    for i in 1..n {
        let step = times[i] - times[i - 1];
        if (step - median).abs() > tol {
            return Err((i, step, median));
        }
    }
    Ok((times[n - 1] - times[0]) / (n - 1) as f64)
}

/// The largest deviation of one step of `times` from `period`, as a
/// fraction of `period` (0 for a perfectly uniform axis).
pub(crate) fn step_deviation(times: &[f64], period: f64) -> f64 {
    times
        .windows(2)
        .map(|w| ((w[1] - w[0]) - period).abs())
        .fold(0.0, f64::max)
        / period
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_units() {
        let s = |h: &str| split_unit(h);
        assert_eq!(s("time_s"), ("time".into(), Some("s".into())));
        assert_eq!(s("Time [ms]"), ("time".into(), Some("ms".into())));
        assert_eq!(s("time (s)"), ("time".into(), Some("s".into())));
        assert_eq!(s("a_x [g]"), ("a_x".into(), Some("g".into())));
        assert_eq!(s("accel_x_g"), ("accel_x".into(), Some("g".into())));
        assert_eq!(s("accel_m/s2"), ("accel".into(), Some("m/s2".into())));
        assert_eq!(s("accel_x"), ("accel_x".into(), None));
        assert_eq!(s("time"), ("time".into(), None));
    }

    #[test]
    fn units() {
        assert_eq!(accel_unit("G"), Some(RecordedUnit::G));
        assert_eq!(
            accel_unit("m/s**2"),
            Some(RecordedUnit::MetrePerSecondSquared)
        );
        assert_eq!(accel_unit("N"), None);
        assert_eq!(time_unit("MS"), Some(1e-3));
        assert_eq!(speed_unit("km/h"), Some(1.0 / 3.6));
        assert_eq!(number_and_unit("56 km/h"), Some((56.0, "km/h".into())));
        assert_eq!(number_and_unit("15.6m/s"), Some((15.6, "m/s".into())));
        assert_eq!(number_and_unit("-1.5e-2"), Some((-0.015, String::new())));
        assert_eq!(number_and_unit("x"), None);
    }

    #[test]
    fn globs() {
        assert!(glob_match("10VEHCCG0000ACX?", "10vehccg0000acxp"));
        assert!(glob_match("??VEHC*ACX?", "11VEHCLE0000ACXD"));
        assert!(!glob_match("??VEHC*ACX?", "11HEAD0000H3ACXP"));
        assert!(glob_match("*", ""));
        assert!(!glob_match("A?", "A"));
    }

    #[test]
    fn step_check() {
        assert!((uniform_step(&[0.0, 0.1, 0.2, 0.3]).unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(uniform_step(&[0.0, 0.1, 0.25, 0.3]).unwrap_err().0, 2);
        // The odd step is found wherever it is, even first.
        assert_eq!(uniform_step(&[0.0, 0.2, 0.3, 0.4, 0.5]).unwrap_err().0, 1);
    }
}
