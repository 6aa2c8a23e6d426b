//! NHTSA's per-curve TSV download: one channel of a test in one file.
//!
//! ```text
//! v02320tsv.078             test 2320, curve 78
//! -0.02008<TAB>-0.116814    time (s) <TAB> value, CRLF, no header
//! ```
//!
//! Checked against a real download: NCAP test 2320 (1996 Dodge Neon),
//! curve 78, the left rear seat X at 12.5 kHz.
//!
//! * **Recognised** by its name, `v<test number>tsv.<curve number>`
//!   (ignoring case), and its content: the first non-blank line is two
//!   numbers separated by a tab.
//! * **Units, channel and impact speed** come from the test's EV5 header
//!   when it sits beside the file (`v<test number>.EV5`, else the one
//!   `.EV5` there): as [`super::ev5`] reads them for that curve. Without it
//!   the time is in s and the values in g (what NHTSA publishes for
//!   accelerations), the report says so in a warning, and `v0` is unknown
//!   (`--v0` gives it).
//! * The time axis is checked as for CSV (increasing, uniform within 1 %);
//!   signs are SAE J211 (NHTSA's x is forward). Trailing zero padding is
//!   cut (see [`super::padding`]): test 2320's curve 78 holds zeros and a
//!   block of other samples from 0.31 s.

use std::path::Path;

use super::ev5::{curve_info, parse_curve};
use super::{InputError, InputErrorKind, ReadOptions, has_ext, uniform_step, with_file_bytes};
use crate::pulse::{RecordedPulse, RecordedUnit};

/// `(test number, curve number)` of a file named `vNNNNNtsv.CCC`.
pub fn name_pattern(path: &Path) -> Option<(u32, u32)> {
    let name = path.file_name()?.to_str()?.to_ascii_lowercase();
    let (stem, ext) = name.rsplit_once('.')?;
    let test = stem.strip_prefix('v')?.strip_suffix("tsv")?;
    let all_digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if !(all_digits(test) && all_digits(ext)) {
        return None;
    }
    Some((test.parse().ok()?, ext.parse().ok()?))
}

/// Whether `head` (a file's first bytes) looks like a per-curve TSV file:
/// its first non-blank line is `number<TAB>number`.
pub fn looks_like_tsv(head: &str) -> bool {
    let Some(first) = head.lines().map(str::trim).find(|l| !l.is_empty()) else {
        return false;
    };
    let mut parts = first.split('\t');
    let (Some(a), Some(b), None) = (parts.next(), parts.next(), parts.next()) else {
        return false;
    };
    a.trim().parse::<f64>().is_ok() && b.trim().parse::<f64>().is_ok()
}

/// The EV5 header beside `path` for test `test`, if there is one.
fn header_beside(path: &Path, test: u32) -> Option<std::path::PathBuf> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut ev5s: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.to_str().is_some_and(|s| has_ext(s, "ev5")))
        .collect();
    ev5s.sort();
    let named = ev5s.iter().find(|p| {
        p.file_stem()
            .and_then(|s| s.to_str())
            .and_then(|s| s.strip_prefix(['v', 'V']))
            .and_then(|n| n.parse::<u32>().ok())
            == Some(test)
    });
    match (named, ev5s.as_slice()) {
        (Some(p), _) => Some(p.clone()),
        (None, [one]) => Some(one.clone()),
        _ => None,
    }
}

/// Reads an NHTSA per-curve TSV file (module docs).
pub fn read_nhtsa_tsv(path: &Path, options: &ReadOptions) -> Result<RecordedPulse, InputError> {
    let (test, curno) = name_pattern(path).ok_or_else(|| {
        InputError::file(
            path,
            InputErrorKind::Structure(
                "not named as an NHTSA per-curve file (v<test>tsv.<curve>)".into(),
            ),
        )
    })?;
    if let Some(want) = options.channel.as_deref().map(str::trim)
        && want.parse::<u32>().ok() != Some(curno)
    {
        return Err(InputError::file(
            path,
            InputErrorKind::Structure(format!(
                "this file holds curve {curno} only, not --channel {want:?}"
            )),
        ));
    }
    let info = match header_beside(path, test) {
        Some(h) => curve_info(&h, curno)?,
        None => None,
    };
    let time_scale = info.as_ref().map_or(1.0, |i| i.time_scale);
    let (times, values) = with_file_bytes(path, |bytes| parse_curve(path, bytes, time_scale))?;
    let (times, lines): (Vec<f64>, Vec<u64>) = times.into_iter().unzip();
    if times.len() < 2 {
        return Err(InputError::file(path, InputErrorKind::OneSample));
    }
    let period = uniform_step(&times).map_err(|(i, step, median)| {
        InputError::at(
            path,
            lines[i],
            InputErrorKind::NonUniformStep { step, median },
        )
    })?;
    let deviation = super::fields::step_deviation(&times, period);
    let unit = info.as_ref().map_or(RecordedUnit::G, |i| i.unit);
    let scale = unit.to_si();
    let label = info
        .as_ref()
        .map_or_else(|| format!("{curno:03}"), |i| i.label.clone());
    let mut pulse = RecordedPulse::new(
        path,
        label,
        period,
        times[0],
        values.iter().map(|v| v * scale).collect(),
        unit,
    );
    pulse.time_step_deviation = Some(deviation);
    pulse.metadata.push(("test".into(), test.to_string()));
    pulse.metadata.push(("curve".into(), curno.to_string()));
    match info {
        Some(i) => {
            pulse.v0_mps = i.v0_mps;
            pulse.channel_description = i.description;
            pulse.vehicle = i.vehicle;
            pulse.static_crush_m = i.static_crush_m;
            pulse
                .metadata
                .push(("header".into(), i.header_file.display().to_string()));
            pulse.metadata.extend(i.metadata);
        }
        None => pulse.warnings.push(format!(
            "no EV5 header of test {test} beside the file: time taken as s and values as g, no impact speed"
        )),
    }
    super::padding::cut_padding(&mut pulse, options.keep_padding);
    Ok(pulse)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(name_pattern(Path::new("a/v02320tsv.078")), Some((2320, 78)));
        assert_eq!(name_pattern(Path::new("V10146TSV.093")), Some((10146, 93)));
        assert_eq!(name_pattern(Path::new("v10146.093")), None);
        assert_eq!(name_pattern(Path::new("v02320tsv.csv")), None);
        assert_eq!(name_pattern(Path::new("vtsv.078")), None);
    }

    #[test]
    fn content() {
        assert!(looks_like_tsv("-0.02008\t-0.116814\r\n-0.02\t-0.1\r\n"));
        assert!(looks_like_tsv("\n0\t1\n"));
        assert!(!looks_like_tsv("time\tvalue\n0\t1\n"));
        assert!(!looks_like_tsv("0,1\n"));
        assert!(!looks_like_tsv("0\t1\t2\n"));
    }
}
