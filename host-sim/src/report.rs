//! Formatting evaluations: a readable text table, JSON lines, CSV rows.
//!
//! Text shows times in ms and lengths in mm; JSON and CSV are SI (s, m,
//! m/s), and a value that does not exist is `null` in JSON and empty in
//! CSV, never a made-up number.

use std::fmt::Write as _;

use rttf_core::units::{G0, MPH};

use serde::Serialize;

use crate::evaluate::{Evaluation, ModelEstimate, V0Source};

/// Output format of `evaluate` and `batch`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    /// A readable table.
    Text,
    /// One JSON object per file, on its own line.
    Json,
    /// CSV, one row per file and clearance.
    Csv,
}

fn ms(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{:.2} ms", v * 1e3))
}

fn estimate(e: &ModelEstimate) -> String {
    match (e.t_clearance_s, e.difference_s) {
        (Some(t), Some(d)) => format!("{:.2} ms ({:+.2})", t * 1e3, d * 1e3),
        (Some(t), None) => format!("{:.2} ms", t * 1e3),
        _ => "-".to_string(),
    }
}

/// The readable report of one file.
pub fn text(e: &Evaluation) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}  (channel {}, {:.0} Hz, {} samples from {:.4} s to {:.4} s, filter {})",
        e.file, e.channel, e.sample_rate_hz, e.samples, e.t_first_s, e.t_last_s, e.filter
    );
    if e.channel_description.is_some() || e.channel_place.is_some() || e.vehicle.is_some() {
        let mut line = format!("  channel            {}", e.channel);
        if let Some(d) = &e.channel_description {
            let _ = write!(line, ": {d}");
        }
        if let Some(v) = e.vehicle {
            let _ = write!(line, ", vehicle {v}");
        }
        if let Some(p) = e.channel_place {
            let _ = write!(line, " (the vehicle pulse by the rule: {p})");
        }
        let _ = writeln!(s, "{line}");
    }
    let source = e.v0_source.describe();
    let _ = writeln!(
        s,
        "  impact speed v0    {:.3} m/s ({:.2} mph), {source}",
        e.v0_mps,
        e.v0_mps / MPH
    );
    let _ = writeln!(
        s,
        "  velocity change    {:.3} m/s at {:.2} ms",
        e.delta_v_mps,
        e.t_delta_v_s * 1e3
    );
    match (e.dynamic_crush_m, e.t_dynamic_crush_s) {
        (Some(c), Some(tm)) => {
            let _ = writeln!(
                s,
                "  dynamic crush c    {:.1} mm at tm = {:.2} ms; tc = {}, tc/tm = {}",
                c * 1e3,
                tm * 1e3,
                ms(e.t_centroid_s),
                e.centroid_ratio.map_or("-".into(), |r| format!("{r:.3}"))
            );
        }
        _ => {
            let _ = writeln!(
                s,
                "  dynamic crush c    - (the vehicle does not come to rest in the record)"
            );
        }
    }
    let _ = writeln!(
        s,
        "  peak deceleration  {:.1} g at {:.2} ms",
        e.peak_decel_mps2 / G0,
        e.t_peak_decel_s * 1e3
    );
    let _ = writeln!(
        s,
        "  rebound            {:.3} m/s, restitution e = {:.3}",
        e.rebound_velocity_mps, e.restitution
    );
    if let Some(a) = e.mean_decel_mps2 {
        let _ = writeln!(s, "  mean deceleration  v0/tm = {:.1} g", a / G0);
    }
    if let Some(c) = e.static_crush_m {
        let _ = writeln!(s, "  static crush       {:.0} mm (from the file)", c * 1e3);
    }
    let _ = writeln!(
        s,
        "  OLC                {}",
        e.olc_g
            .map_or("- (the record ends first)".into(), |g| format!("{g:.1} g"))
    );
    let _ = writeln!(s, "  inflation time     {:.1} ms", e.inflation_s * 1e3);
    if let Some(t) = e.fire_at_s {
        let _ = writeln!(s, "  fire command at    {:.2} ms", t * 1e3);
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "  {:>10}  {:>12}  {:>10}  {:>9}  {:>11}  {:>10}  {:>20}  {:>20}",
        "clearance",
        "t_clearance",
        "RTTF",
        "known at",
        "ref. flag",
        "margin",
        "sine model (diff)",
        "ESW model (diff)"
    );
    for c in &e.clearances {
        let _ = writeln!(
            s,
            "  {:>7.1} mm  {:>12}  {:>10}  {:>9}  {:>11}  {:>10}  {:>20}  {:>20}",
            c.clearance_m * 1e3,
            ms(c.t_clearance_s),
            ms(c.rttf_s),
            c.rttf_known_step
                .map_or("-".into(), |n| format!("step {n}")),
            ms(c.fire_required_s),
            ms(c.margin_s),
            estimate(&c.closed_form.sine),
            estimate(&c.closed_form.esw),
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "  {:>10}  {:>28}  {:>8}  {:>8}",
        "clearance", "contact V* = dv(t_clearance)", "V*/v0", "delta/c"
    );
    let ratio = |x: Option<f64>| x.map_or_else(|| "-".to_string(), |r| format!("{r:.3}"));
    for c in &e.clearances {
        let _ = writeln!(
            s,
            "  {:>7.1} mm  {:>28}  {:>8}  {:>8}",
            c.clearance_m * 1e3,
            c.v_contact_mps
                .map_or_else(|| "-".to_string(), |v| format!("{v:.3} m/s")),
            ratio(c.v_contact_ratio),
            ratio(c.clearance_crush_ratio),
        );
    }
    if let Some(o) = &e.occupant {
        belted_text(&mut s, e, o);
    }
    if e.degraded {
        let f = &e.faults;
        let _ = writeln!(
            s,
            "  DEGRADED: {} NaN, {} infinite, {} saturated samples, {} gaps ({} samples missing)",
            f.nan, f.infinite, f.saturated, f.gaps, f.missing_samples
        );
    }
    for w in &e.warnings {
        let _ = writeln!(s, "  warning: {w}");
    }
    for f in &e.quality {
        let _ = writeln!(
            s,
            "  quality {} {}: {}",
            f.severity.name(),
            f.code.name(),
            f.message
        );
    }
    s
}

/// The belted occupant's section of the text report: the restraint, the
/// requirement per clearance beside free flight's, the occupant's peak
/// deceleration and the ridedown efficiency.
fn belted_text(s: &mut String, e: &Evaluation, o: &crate::evaluate::OccupantReport) {
    let _ = writeln!(s);
    let slack = o
        .slack_m
        .map_or_else(|| "infinite".to_string(), |d| format!("{:.1} mm", d * 1e3));
    let _ = writeln!(
        s,
        "  occupant           {}: slack {slack}, frequency {} Hz, damping {}",
        o.model,
        crate::quantity::readable(o.frequency_hz),
        crate::quantity::readable(o.damping)
    );
    let _ = writeln!(
        s,
        "  {:>10}  {:>12}  {:>12}  {:>12}  {:>10}  {:>16}",
        "clearance", "t_belted", "RTTF belted", "t free", "margin", "contact velocity"
    );
    for c in &e.clearances {
        let Some(b) = &c.belted else { continue };
        let _ = writeln!(
            s,
            "  {:>7.1} mm  {:>12}  {:>12}  {:>12}  {:>10}  {:>16}",
            c.clearance_m * 1e3,
            ms(b.t_belted_s),
            ms(b.rttf_belted_s),
            ms(c.t_clearance_s),
            ms(b.margin_belted_s),
            b.contact_velocity_mps
                .map_or_else(|| "-".to_string(), |v| format!("{v:.3} m/s")),
        );
    }
    let _ = writeln!(
        s,
        "  slack taken up     {}; peak occupant deceleration {:.1} g at {:.2} ms; ridedown efficiency {}",
        ms(o.t_contact_s),
        o.peak_decel_mps2 / G0,
        o.t_peak_s * 1e3,
        o.ridedown_efficiency
            .map_or_else(|| "-".to_string(), |r| format!("{r:.3}"))
    );
}

/// One JSON object on one line: every field of [`Evaluation`], its data-quality
/// flags included (`quality: [{code, severity, message, value, threshold,
/// unit}]`, [`crate::quality`]).
pub fn json_line(e: &Evaluation) -> String {
    serde_json::to_string(e).unwrap_or_else(|err| format!("{{\"error\":\"{err}\"}}"))
}

/// One CSV row: a file and one clearance. The field names are the CSV
/// header ([`CSV_HEADER`], checked by a test); columns are SI, a value that
/// does not exist is empty. New columns go at the end.
#[derive(Serialize)]
struct CsvRow<'a> {
    file: &'a str,
    channel: &'a str,
    samples: usize,
    sample_rate_hz: f64,
    v0_mps: f64,
    v0_source: V0Source,
    delta_v_mps: f64,
    dynamic_crush_m: Option<f64>,
    t_dynamic_crush_s: Option<f64>,
    t_centroid_s: Option<f64>,
    olc_g: Option<f64>,
    inflation_s: f64,
    clearance_m: f64,
    t_clearance_s: Option<f64>,
    rttf_s: Option<f64>,
    fire_required_s: Option<f64>,
    margin_s: Option<f64>,
    sine_t_clearance_s: Option<f64>,
    esw_t_clearance_s: Option<f64>,
    degraded: bool,
    channel_description: Option<&'a str>,
    vehicle: Option<u32>,
    peak_decel_mps2: f64,
    t_peak_decel_s: f64,
    rebound_velocity_mps: f64,
    restitution: f64,
    mean_decel_mps2: Option<f64>,
    static_crush_m: Option<f64>,
    v_contact_mps: Option<f64>,
    v_contact_ratio: Option<f64>,
    clearance_crush_ratio: Option<f64>,
    quality_flags: usize,
    quality_codes: String,
}

/// The CSV header of [`csv_rows`]: the names of its row type's fields, in order.
pub const CSV_HEADER: &str = "file,channel,samples,sample_rate_hz,v0_mps,v0_source,delta_v_mps,dynamic_crush_m,t_dynamic_crush_s,t_centroid_s,olc_g,inflation_s,clearance_m,t_clearance_s,rttf_s,fire_required_s,margin_s,sine_t_clearance_s,esw_t_clearance_s,degraded,channel_description,vehicle,peak_decel_mps2,t_peak_decel_s,rebound_velocity_mps,restitution,mean_decel_mps2,static_crush_m,v_contact_mps,v_contact_ratio,clearance_crush_ratio,quality_flags,quality_codes";

/// A CSV field, quoted where it must be (RFC 4180: a delimiter, a quote,
/// CR or LF), by the `csv` crate's own rule.
pub(crate) fn quote(s: &str) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    if w.write_record([s]).is_err() {
        return String::new();
    }
    let mut bytes = w.into_inner().unwrap_or_default();
    bytes.pop();
    // A lone empty field is written as `""`; as a field among others it is
    // nothing.
    if bytes == b"\"\"" {
        bytes.clear();
    }
    String::from_utf8(bytes).unwrap_or_default()
}

/// The codes of an evaluation's quality flags, `;`-separated, in order.
pub fn quality_codes(e: &Evaluation) -> String {
    e.quality
        .iter()
        .map(|f| f.code.name())
        .collect::<Vec<_>>()
        .join(";")
}

/// CSV rows, one per clearance, LF-terminated.
pub fn csv_rows(e: &Evaluation) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    for c in &e.clearances {
        let row = CsvRow {
            file: &e.file,
            channel: &e.channel,
            samples: e.samples,
            sample_rate_hz: e.sample_rate_hz,
            v0_mps: e.v0_mps,
            v0_source: e.v0_source,
            delta_v_mps: e.delta_v_mps,
            dynamic_crush_m: e.dynamic_crush_m,
            t_dynamic_crush_s: e.t_dynamic_crush_s,
            t_centroid_s: e.t_centroid_s,
            olc_g: e.olc_g,
            inflation_s: e.inflation_s,
            clearance_m: c.clearance_m,
            t_clearance_s: c.t_clearance_s,
            rttf_s: c.rttf_s,
            fire_required_s: c.fire_required_s,
            margin_s: c.margin_s,
            sine_t_clearance_s: c.closed_form.sine.t_clearance_s,
            esw_t_clearance_s: c.closed_form.esw.t_clearance_s,
            degraded: e.degraded,
            channel_description: e.channel_description.as_deref(),
            vehicle: e.vehicle,
            peak_decel_mps2: e.peak_decel_mps2,
            t_peak_decel_s: e.t_peak_decel_s,
            rebound_velocity_mps: e.rebound_velocity_mps,
            restitution: e.restitution,
            mean_decel_mps2: e.mean_decel_mps2,
            static_crush_m: e.static_crush_m,
            v_contact_mps: c.v_contact_mps,
            v_contact_ratio: c.v_contact_ratio,
            clearance_crush_ratio: c.clearance_crush_ratio,
            quality_flags: e.quality.len(),
            quality_codes: quality_codes(e),
        };
        // Writing to memory fails only on a serialisation bug.
        let _ = w.serialize(row);
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_the_rows_field_names() {
        let mut w = csv::Writer::from_writer(Vec::new());
        let row = CsvRow {
            file: "a",
            channel: "b",
            samples: 0,
            sample_rate_hz: 0.0,
            v0_mps: 0.0,
            v0_source: V0Source::File,
            delta_v_mps: 0.0,
            dynamic_crush_m: None,
            t_dynamic_crush_s: None,
            t_centroid_s: None,
            olc_g: None,
            inflation_s: 0.0,
            clearance_m: 0.0,
            t_clearance_s: None,
            rttf_s: None,
            fire_required_s: None,
            margin_s: None,
            sine_t_clearance_s: None,
            esw_t_clearance_s: None,
            degraded: false,
            channel_description: None,
            vehicle: None,
            peak_decel_mps2: 0.0,
            t_peak_decel_s: 0.0,
            rebound_velocity_mps: 0.0,
            restitution: 0.0,
            mean_decel_mps2: None,
            static_crush_m: None,
            v_contact_mps: None,
            v_contact_ratio: None,
            clearance_crush_ratio: None,
            quality_flags: 0,
            quality_codes: String::new(),
        };
        w.serialize(row).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(text.lines().next(), Some(CSV_HEADER));
    }

    #[test]
    fn quoting() {
        assert_eq!(quote("a.csv"), "a.csv");
        assert_eq!(quote("a,b"), "\"a,b\"");
        assert_eq!(quote("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(quote("line\rbreak"), "\"line\rbreak\"");
        assert_eq!(quote(""), "");
    }
}
