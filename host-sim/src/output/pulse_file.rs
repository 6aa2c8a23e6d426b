//! Pulse files written by the host: canonical CSV, an ISO 13499 (ISO-MME)
//! test folder, an NHTSA EV5 test, each with its parameters recorded in the
//! file so that `rttf-sim check` can rebuild the model they came from.
//!
//! Samples are `(time text, acceleration in g)` with SAE J211 signs
//! (deceleration negative); times are written by [`time_text`], without
//! binary noise.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::Context as _;

/// Formats a time on the sample grid without binary noise (`0.0001`, not
/// `0.00010000000000000002`).
pub fn time_text(i: i64, period: f64) -> String {
    let t = i as f64 * period;
    let s = format!("{t:.9}");
    let s = s.trim_end_matches('0');
    let s = s.strip_suffix('.').unwrap_or(s);
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Writes the samples as the format `path`'s extension names: `.mme` an
/// ISO-MME test folder around it, `.ev5` an NHTSA EV5 header with its curve
/// file beside it, anything else canonical CSV; `first` is the index of the
/// first sample on the grid of `period` (s), `v0_mps` the impact speed the
/// EV5 header records. Returns the path written.
pub fn write_pulse(
    path: &Path,
    params: &[(&str, String)],
    samples: &[(String, f64)],
    (first, period): (i64, f64),
    v0_mps: f64,
) -> anyhow::Result<PathBuf> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("mme") => {
            write_isomme(path, params, samples, first, period)
        }
        Some(e) if e.eq_ignore_ascii_case("ev5") => {
            write_ev5(path, params, samples, (first, period), v0_mps)
        }
        _ => write_csv(path, params, samples),
    }
}

fn create_parent(path: &Path) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    Ok(())
}

/// Writes canonical CSV: the parameters as `# key: value` lines, then
/// `time_s,accel_g` rows.
pub fn write_csv(
    path: &Path,
    params: &[(&str, String)],
    samples: &[(String, f64)],
) -> anyhow::Result<PathBuf> {
    let mut s = String::with_capacity(samples.len() * 24 + 512);
    s.push_str(
        "# rttf-sim synth: closed-form crash pulse, SAE J211 sign (deceleration negative)\n",
    );
    for (k, v) in params {
        let _ = writeln!(s, "# {k}: {v}");
    }
    s.push_str("time_s,accel_g\n");
    for (t, a) in samples {
        let _ = writeln!(s, "{t},{a}");
    }
    create_parent(path)?;
    fs::write(path, s).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.to_path_buf())
}

/// Writes an NHTSA EV5 ASCII test: the header `NAME.EV5` at `path` and the
/// curve file `NAME.001` beside it, as NHTSA writes them: one channel, the
/// vehicle CG x acceleration (`AC`, `NA`, `VECG`, `XG`, primary) in g over
/// seconds, `NFP`/`NLP` the first and last sample numbers and `DELT` the
/// period in microseconds; the closing speed `CLSSPD` and the vehicle's
/// `VEHSPD` are `v0` in km/h, and the parameters go into the test title.
fn write_ev5(
    path: &Path,
    params: &[(&str, String)],
    samples: &[(String, f64)],
    (first, period): (i64, f64),
    v0_mps: f64,
) -> anyhow::Result<PathBuf> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .context("the .ev5 output needs a file name")?;
    create_parent(path)?;
    let title: Vec<String> = params.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let kmh = v0_mps * 3.6;
    let delt_us = period * 1.0e6;
    let n = samples.len() as i64;
    let mut h = String::new();
    h.push_str("----- EV5 -----\nEV5 ASCII|RTTF-SIM SYNTH\n");
    h.push_str("----- TEST -----\n");
    let _ = writeln!(
        h,
        "1|RTTF-SIM SYNTH {}|VEHICLE|||NONE|{name}|NCAP|VTB|CON|DRY|20|ACT|RIGID BARRIER|{kmh}|0|0|CENTER|1|CLOSED-FORM PULSE",
        title.join(" ")
    );
    h.push_str("----- VEHICLE -----\n");
    let _ = writeln!(h, "1{}|{kmh}|", "|".repeat(40));
    h.push_str("----- INSTRUMENTATION -----\n");
    let _ = writeln!(
        h,
        "1|1|AC|NA|VECG|XG|SEC|G'S||||||{kmh}|{first}|{}|{delt_us}|AM|P|VEHICLE CG X",
        first + n - 1
    );
    h.push_str("----- END -----\n");
    fs::write(path, h).with_context(|| format!("cannot write {}", path.display()))?;
    let mut curve = String::with_capacity(samples.len() * 24);
    for (t, a) in samples {
        let _ = writeln!(curve, "{t}\t{a}");
    }
    let curve_path = path.with_file_name(format!("{name}.001"));
    fs::write(&curve_path, curve)
        .with_context(|| format!("cannot write {}", curve_path.display()))?;
    Ok(path.to_path_buf())
}

/// Writes an ISO 13499 test folder: `NAME.mme` at `path`, and
/// `Channel/NAME.chn` and `Channel/NAME.001` beside it, one channel
/// `10VEHCCG0000ACX0` (vehicle CG, x acceleration, unfiltered) in g.
fn write_isomme(
    path: &Path,
    params: &[(&str, String)],
    samples: &[(String, f64)],
    first: i64,
    period: f64,
) -> anyhow::Result<PathBuf> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .context("the .mme output needs a file name")?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let channel_dir = dir.join("Channel");
    fs::create_dir_all(&channel_dir)
        .with_context(|| format!("cannot create {}", channel_dir.display()))?;
    let v0 = params
        .iter()
        .find(|(k, _)| *k == "v0_mps")
        .map_or("NOVALUE", |(_, v)| v.as_str());
    let mut mme = String::new();
    let field = |s: &mut String, k: &str, v: &str| {
        let _ = writeln!(s, "{k:<28}:{v}");
    };
    field(&mut mme, "Data format edition number", "1.6");
    field(&mut mme, "Laboratory name", "rttf-sim synth");
    field(&mut mme, "Title", "closed-form crash pulse");
    field(&mut mme, "Number of test objects", "1");
    field(&mut mme, "Velocity test object 1", &format!("{v0} m/s"));
    for (k, v) in params {
        field(&mut mme, k, v);
    }
    fs::write(path, mme).with_context(|| format!("cannot write {}", path.display()))?;
    let code = "10VEHCCG0000ACX0";
    let mut chn = String::new();
    field(&mut chn, "Instrumentation standard", "ISO 13499");
    field(&mut chn, "Number of channels", "1");
    field(
        &mut chn,
        "Name of channel 001",
        &format!("{code} / vehicle CG x acceleration"),
    );
    let chn_path = channel_dir.join(format!("{name}.chn"));
    fs::write(&chn_path, chn).with_context(|| format!("cannot write {}", chn_path.display()))?;
    let mut ch = String::with_capacity(samples.len() * 20 + 512);
    field(&mut ch, "Name of the channel", "vehicle CG x acceleration");
    field(&mut ch, "Channel code", code);
    field(&mut ch, "Unit", "g");
    field(&mut ch, "Time of first sample", &time_text(first, period));
    field(&mut ch, "Sampling interval", &format!("{period}"));
    field(&mut ch, "Number of samples", &samples.len().to_string());
    field(&mut ch, "Channel frequency class", "NOVALUE");
    for (_, a) in samples {
        let _ = writeln!(ch, "{a}");
    }
    let ch_path = channel_dir.join(format!("{name}.001"));
    fs::write(&ch_path, ch).with_context(|| format!("cannot write {}", ch_path.display()))?;
    Ok(path.to_path_buf())
}
