//! A test's section of the review report, and the page over many tests
//! (`rttf-sim report`).
//!
//! Each section: provenance (file, format, test, channel and the rule that
//! chose it, rate, filters, bias window, time zero, `v0` and its source,
//! padding cut), the summary with units (the peak deceleration at CFC 60 as
//! SAE J211 practice reports it beside the unfiltered and the evaluated
//! one), the data-quality flags, the RTTF table per clearance with the
//! closed-form estimates and the occupant contact figures, and five plots:
//! the pulse with its CFC 60 trace, dv, occupant travel scaled to the
//! clearances (with each clearance, its t_clearance and its RTTF), vehicle
//! displacement, and the normalized view `x/c` against `t/tc`.
//!
//! On paper a section is two pages: the tables, then the plots; with a
//! belted occupant (`--occupant`) the RTTF tables are a page of their own.

use std::fmt::Write as _;

use rttf_core::models::{Esw, PulseModel, SpringMass};
use rttf_core::units::G0;

use super::format::{Quantity as Q, esc, opt};
use super::svg::{Chart, Line, Rule, range_of};
use super::{Page, figure, generator};
use std::path::Path;

use crate::RecordedPulse;
use crate::evaluate::{
    EvalOptions, Evaluation, OccupantReport, Traces, V0Source, as_written, compare_redundant,
    evaluate_file, evaluate_with_traces,
};
use crate::input::{Format, InputError, ReadOptions};
use crate::occupant_spec::OccupantSpec;
use crate::quality::{Code, Severity};

/// One file's outcome, as the report shows it.
#[derive(Debug)]
pub enum Outcome {
    /// Evaluated.
    Evaluated {
        /// The evaluation.
        evaluation: Box<Evaluation>,
        /// Its traces.
        traces: Box<Traces>,
        /// The file's format, where it was detected.
        format: Option<Format>,
    },
    /// Not evaluated: the error names the file (and the line).
    Failed {
        /// The file, as given.
        file: String,
        /// The error.
        error: String,
    },
}

impl Outcome {
    /// A file's outcome as `rttf-sim report` makes it: read with `read` (or
    /// the error listing its vehicles gave), evaluated with its traces and
    /// compared with the test's redundant channel
    /// ([`crate::evaluate::evaluate_file`]); any error is a failed section.
    pub fn of_file(
        file: &Path,
        read: Result<ReadOptions, InputError>,
        options: &EvalOptions,
    ) -> Self {
        let result = read
            .map_err(anyhow::Error::from)
            .and_then(|read| evaluate_file(file, &read, options, true));
        match result {
            Ok((e, tr)) => Self::Evaluated {
                evaluation: Box::new(e),
                traces: Box::new(tr),
                format: crate::input::detect_format(file).ok(),
            },
            Err(err) => Self::failed(file, &err.to_string()),
        }
    }

    /// The outcome of a pulse already read (or made from arrays), evaluated
    /// as [`Outcome::of_file`] evaluates a file: `origin` is the file and
    /// the reader options it was read with (for the format and the
    /// redundant-channel comparison), `None` for a pulse from memory.
    pub fn of_pulse(
        pulse: RecordedPulse,
        origin: Option<(&Path, &ReadOptions)>,
        options: &EvalOptions,
    ) -> Self {
        let file = pulse.source.clone();
        match evaluate_with_traces(pulse, options, true) {
            Ok((mut e, tr)) => {
                if let Some((path, read)) = origin {
                    compare_redundant(&mut e, path, read, options);
                }
                Self::Evaluated {
                    evaluation: Box::new(e),
                    traces: Box::new(tr),
                    format: origin.and_then(|(path, _)| crate::input::detect_format(path).ok()),
                }
            }
            Err(err) => Self::failed(&file, &err.to_string()),
        }
    }

    fn failed(file: &Path, error: &str) -> Self {
        Self::Failed {
            file: file.display().to_string(),
            error: error.to_string(),
        }
    }

    /// Whether the file could not be evaluated.
    pub const fn is_failed(&self) -> bool {
        matches!(self, Self::Failed { .. })
    }
}

/// How the report names a format.
pub const fn format_name(f: Format) -> &'static str {
    match f {
        Format::Csv => "CSV",
        Format::IsoMme => "ISO 13499 (ISO-MME)",
        Format::Ev5 => "NHTSA EV5 ASCII",
        Format::NhtsaTsv => "NHTSA per-curve TSV",
    }
}

fn cell(q: Q, v: f64) -> String {
    format!("<td class=\"n\">{}</td>", q.text(v))
}

/// A step number's cell (`–` when there is none).
fn cell_step(n: Option<u32>) -> String {
    cell_opt(Q::Count, n.map(f64::from))
}

fn cell_opt(q: Q, v: Option<f64>) -> String {
    format!("<td class=\"n\">{}</td>", opt(q, v))
}

/// A summary row: quantity, value, unit, and a remark.
fn row(s: &mut String, name: &str, q: Q, v: Option<f64>, remark: &str, void: bool) {
    let value = opt(q, v);
    let value = if void && v.is_some() {
        format!("<s class=\"void\">{value}</s>")
    } else {
        value
    };
    let _ = write!(
        s,
        "<tr><th>{}</th><td class=\"n\">{value}</td><td>{}</td><td class=\"w\">{}</td></tr>",
        esc(name),
        q.unit(),
        esc(remark)
    );
}

fn kv(s: &mut String, name: &str, html: &str) {
    let _ = write!(
        s,
        "<tr><th>{}</th><td class=\"w\">{html}</td></tr>",
        esc(name)
    );
}

/// The section's anchor.
fn anchor(n: usize) -> String {
    format!("test-{n}")
}

fn severity_counts(e: &Evaluation) -> [usize; 3] {
    let mut c = [0; 3];
    for f in &e.quality {
        c[f.severity as usize] += 1;
    }
    c
}

fn badges(e: &Evaluation) -> String {
    let [info, warning, error] = severity_counts(e);
    let mut s = String::new();
    if error > 0 {
        let _ = write!(s, "<span class=\"badge sev-error\">{error} error</span>");
    }
    if warning > 0 {
        let _ = write!(
            s,
            "<span class=\"badge sev-warning\">{warning} warning</span>"
        );
    }
    if info > 0 {
        let _ = write!(s, "<span class=\"badge sev-info\">{info} info</span>");
    }
    if e.quality.is_empty() {
        s.push_str("<span class=\"badge sev-ok\">no data-quality flag</span>");
    }
    s
}

/// A restraint's parameters in words: `slack 5.0 mm, frequency 8.000 Hz,
/// damping ratio 0.000` (slack `None`: infinite).
fn restraint_words(slack_m: Option<f64>, frequency_hz: f64, damping: f64) -> String {
    format!(
        "slack {}, frequency {} Hz, damping ratio {}",
        slack_m.map_or_else(
            || "infinite".to_string(),
            |s| format!("{} mm", Q::Length.text(s))
        ),
        Q::Frequency.text(frequency_hz),
        Q::Ratio.text(damping)
    )
}

/// How the plot and the tables name the belted occupant: `belted occupant`,
/// or `belted occupant (dummy:driver:chest)` for an identified one.
fn belted_name(o: &OccupantReport) -> String {
    if o.model == "belted" {
        "belted occupant".to_string()
    } else {
        format!("belted occupant ({})", o.model)
    }
}

/// The occupant's provenance rows: its model and parameters, and for
/// `dummy:` where they came from (the identification on this test, as
/// `rttf-sim occupant` prints it).
fn occupant_provenance(s: &mut String, e: &Evaluation, o: &OccupantReport) {
    kv(
        s,
        "occupant",
        &format!(
            "--occupant {}: {}; the core's RTTF is this occupant's",
            esc(&o.model),
            restraint_words(o.slack_m, o.frequency_hz, o.damping)
        ),
    );
    let Some(r) = &o.identification else {
        return;
    };
    let text = format!(
        "identified from the {} dummy's {} channel {} against the vehicle pulse {}: fitted from 0 to {} ms, RMS {} mm{}, standard errors: slack {} mm, frequency {} Hz ({})",
        r.seat,
        r.segment,
        esc(&r.channel),
        esc(&r.vehicle_channel),
        Q::Time.text(r.until_s),
        Q::Length.text(r.rms_m),
        if r.slack_at_bound {
            ", the slack at its bound 0"
        } else {
            ""
        },
        opt(Q::Length, r.slack_se_m),
        opt(Q::Frequency, r.frequency_se_hz),
        esc(&format!(
            "rttf-sim occupant {} --seat {} --segment {}",
            e.file, r.seat, r.segment
        ))
    );
    kv(s, "occupant's parameters", &text);
}

fn provenance(e: &Evaluation, format: Option<Format>) -> String {
    let mut s = String::from("<table class=\"kv\">");
    kv(&mut s, "file", &esc(&e.file));
    kv(&mut s, "format", format.map_or("–", format_name));
    if let Some(t) = &e.test {
        kv(&mut s, "test", &esc(t));
    }
    if let Some(t) = &e.title {
        kv(&mut s, "title", &esc(t));
    }
    kv(
        &mut s,
        "vehicle",
        &e.vehicle.map_or_else(|| "–".to_string(), |v| v.to_string()),
    );
    let mut ch = esc(&e.channel);
    if let Some(d) = &e.channel_description {
        let _ = write!(ch, " ({})", esc(d));
    }
    kv(&mut s, "channel", &ch);
    let rule = match e.channel_place {
        Some(p) => format!(
            "the vehicle-pulse rule: {} ({})",
            p.name(),
            crate::input::channel_rule::RULE
        ),
        None if e.quality.iter().any(|f| f.code == Code::ChannelNotVehicle) => {
            "asked for with --channel; the rule would never choose it".to_string()
        }
        None => "asked for with --channel, or the file's only acceleration".to_string(),
    };
    kv(&mut s, "chosen by", &esc(&rule));
    if let Some(r) = &e.redundant_channel {
        kv(
            &mut s,
            "redundant partner",
            &format!("{} (compared)", esc(r)),
        );
    }
    kv(
        &mut s,
        "sample rate (Hz)",
        &format!(
            "{} ({} samples, {} to {} ms)",
            Q::Rate.text(e.sample_rate_hz),
            Q::Count.text(e.samples as f64),
            Q::Time.text(e.t_first_s),
            Q::Time.text(e.t_last_s)
        ),
    );
    kv(
        &mut s,
        "filter",
        &format!(
            "evaluated with {}; the file says {}",
            esc(&e.filter),
            esc(&e.file_filter)
        ),
    );
    kv(
        &mut s,
        "bias window",
        &if e.pre_trigger_samples == 0 {
            "no pre-trigger samples".to_string()
        } else {
            format!(
                "{} pre-trigger samples, {} to 0 ms: {}",
                Q::Count.text(e.pre_trigger_samples as f64),
                Q::Time.text(e.t_first_s),
                if e.bias_removed {
                    "their mean subtracted (--remove-bias)"
                } else {
                    "not subtracted"
                }
            )
        },
    );
    kv(
        &mut s,
        "time zero",
        "the file's time zero; every time is from it, and the core is fed from the sample at t = 0",
    );
    let source = match e.v0_source {
        V0Source::Option => "given with --v0",
        V0Source::File => "the file's impact speed",
        V0Source::FileGuess => "guessed: the file's, which says it was guessed",
        V0Source::MaxDeltaV => "guessed: the largest velocity change (no impact speed in the file)",
    };
    kv(
        &mut s,
        "v0 (m/s)",
        &format!("{}, {source}", Q::Speed.text(e.v0_mps)),
    );
    kv(
        &mut s,
        "padding cut",
        &e.padding_cut.map_or_else(
            || "none".to_string(),
            |p| {
                format!(
                    "from {} ms: {} samples ({} not zero)",
                    Q::Time.text(p.at_s),
                    Q::Count.text(p.samples as f64),
                    Q::Count.text(p.not_zero as f64)
                )
            },
        ),
    );
    let f = &e.faults;
    kv(
        &mut s,
        "input faults",
        &format!(
            "{} NaN, {} infinite, {} saturated, {} gaps ({} samples missing){}",
            f.nan,
            f.infinite,
            f.saturated,
            f.gaps,
            f.missing_samples,
            if e.degraded { ": DEGRADED" } else { "" }
        ),
    );
    if let Some(o) = &e.occupant {
        occupant_provenance(&mut s, e, o);
    }
    s.push_str("</table>");
    s
}

fn summary(e: &Evaluation) -> String {
    let struck = e.quality.iter().any(|f| f.code == Code::StruckVehicle);
    let void = if struck {
        "meaningless: v0 is a guess (struck vehicle)"
    } else {
        ""
    };
    let mut s = String::from(
        "<table class=\"sum\"><colgroup><col class=\"q\"><col class=\"v\"><col class=\"u\"><col></colgroup><tr><th>quantity</th><th class=\"n\">value</th><th>unit</th><th>at / remark</th></tr>",
    );
    let at = |t: f64| format!("at {} ms", Q::Time.text(t));
    row(
        &mut s,
        "impact speed v0",
        Q::Speed,
        Some(e.v0_mps),
        "",
        false,
    );
    row(
        &mut s,
        "velocity change dv (largest)",
        Q::Speed,
        Some(e.delta_v_mps),
        &at(e.t_delta_v_s),
        false,
    );
    let tm = e.t_dynamic_crush_s.map_or_else(
        || "the vehicle does not come to rest in the record".into(),
        |t| format!("at tm = {} ms", Q::Time.text(t)),
    );
    row(
        &mut s,
        "dynamic crush c",
        Q::Length,
        e.dynamic_crush_m,
        if struck { void } else { &tm },
        struck,
    );
    row(
        &mut s,
        "time of dynamic crush tm",
        Q::Time,
        e.t_dynamic_crush_s,
        void,
        struck,
    );
    row(
        &mut s,
        "centroid time tc = c/v0",
        Q::Time,
        e.t_centroid_s,
        void,
        struck,
    );
    row(&mut s, "tc/tm", Q::Ratio, e.centroid_ratio, void, struck);
    row(
        &mut s,
        "rebound velocity",
        Q::Speed,
        Some(e.rebound_velocity_mps),
        void,
        struck,
    );
    row(
        &mut s,
        "restitution e",
        Q::Ratio,
        Some(e.restitution),
        void,
        struck,
    );
    row(
        &mut s,
        "mean deceleration v0/tm",
        Q::Accel,
        e.mean_decel_mps2,
        void,
        struck,
    );
    row(
        &mut s,
        "static crush (from the file)",
        Q::Length,
        e.static_crush_m,
        "",
        false,
    );
    row(
        &mut s,
        "OLC",
        Q::AccelG,
        e.olc_g,
        if e.olc_g.is_none() {
            "the record ends first"
        } else {
            void
        },
        struck,
    );
    match e.peak_decel_cfc60 {
        Some(p) => row(
            &mut s,
            "peak deceleration, CFC 60 (SAE J211)",
            Q::Accel,
            Some(p.decel_mps2),
            &at(p.t_s),
            false,
        ),
        None => row(
            &mut s,
            "peak deceleration, CFC 60 (SAE J211)",
            Q::Accel,
            None,
            "CFC 60 cannot run at this rate",
            false,
        ),
    }
    row(
        &mut s,
        "peak deceleration, unfiltered",
        Q::Accel,
        Some(e.peak_decel_unfiltered.decel_mps2),
        &at(e.peak_decel_unfiltered.t_s),
        false,
    );
    row(
        &mut s,
        &format!("peak deceleration, as evaluated ({})", e.filter),
        Q::Accel,
        Some(e.peak_decel_mps2),
        &at(e.t_peak_decel_s),
        false,
    );
    row(
        &mut s,
        "inflation time",
        Q::Time,
        Some(e.inflation_s),
        "",
        false,
    );
    if e.fire_at_s.is_some() {
        row(
            &mut s,
            "fire command (--fire-at)",
            Q::Time,
            e.fire_at_s,
            "",
            false,
        );
    }
    if let Some(o) = &e.occupant {
        row(
            &mut s,
            "belted occupant: slack taken up at",
            Q::Time,
            o.t_contact_s,
            if o.t_contact_s.is_none() {
                "never in the record"
            } else {
                ""
            },
            false,
        );
        row(
            &mut s,
            "belted occupant: peak deceleration (model chest)",
            Q::Accel,
            Some(o.peak_decel_mps2),
            &at(o.t_peak_s),
            false,
        );
        row(
            &mut s,
            "belted occupant: ridedown efficiency",
            Q::Ratio,
            o.ridedown_efficiency,
            if struck {
                void
            } else {
                "the restraint's work over v0²/2"
            },
            struck,
        );
    }
    s.push_str("</table>");
    s
}

fn flags(e: &Evaluation) -> String {
    if e.quality.is_empty() {
        return "<p class=\"fine\">No data-quality flag: every check of the record passed (docs/report.md lists them with their thresholds).</p>".to_string();
    }
    let mut s = String::from(
        "<table><tr><th>severity</th><th>code</th><th>what was found</th><th class=\"n\">value</th><th class=\"n\">threshold</th><th>unit</th></tr>",
    );
    let mut sorted: Vec<_> = e.quality.iter().collect();
    sorted.sort_by_key(|f| std::cmp::Reverse(f.severity));
    for f in sorted {
        let q = Q::of_unit(f.unit);
        let _ = write!(
            s,
            "<tr class=\"sev-{}\"><td>{}</td><td>{}</td><td class=\"w\">{}</td>{}{}<td>{}</td></tr>",
            f.severity.name(),
            f.severity.name(),
            f.code.name(),
            esc(&f.message),
            cell_opt(q, f.value),
            cell_opt(q, f.threshold),
            q.unit()
        );
    }
    s.push_str("</table>");
    s
}

fn rttf_tables(e: &Evaluation) -> String {
    let mut s = String::from(
        "<div class=\"rttf\"><div><h4>The record: RTTF and the reference predictor</h4><table><tr><th class=\"n\">clearance (mm)</th><th class=\"n\">t_clearance (ms)</th><th class=\"n\">RTTF (ms)</th><th class=\"n\">RTTF known at (step)</th><th class=\"n\">reference fire flag (step)</th><th class=\"n\">reference fire flag (ms)</th><th class=\"n\">margin to <span class=\"nw\">--fire-at</span> (ms)</th></tr>",
    );
    for c in &e.clearances {
        let _ = write!(
            s,
            "<tr>{}{}{}{}{}{}{}</tr>",
            cell(Q::Length, c.clearance_m),
            cell_opt(Q::Time, c.t_clearance_s),
            cell_opt(Q::Time, c.rttf_s),
            cell_step(c.rttf_known_step),
            cell_step(c.fire_required_step),
            cell_opt(Q::Time, c.fire_required_s),
            cell_opt(Q::Time, c.margin_s)
        );
    }
    s.push_str(
        "</table></div><div><h4>Occupant contact</h4><table><tr><th class=\"n\">clearance (mm)</th><th class=\"n\">V* = dv(t_clearance) (m/s)</th><th class=\"n\">V*/v0</th><th class=\"n\">clearance/c</th></tr>",
    );
    for c in &e.clearances {
        let _ = write!(
            s,
            "<tr>{}{}{}{}</tr>",
            cell(Q::Length, c.clearance_m),
            cell_opt(Q::Speed, c.v_contact_mps),
            cell_opt(Q::Ratio, c.v_contact_ratio),
            cell_opt(Q::Ratio, c.clearance_crush_ratio)
        );
    }
    s.push_str(
        "</table></div><div><h4>Closed forms from v0 and c</h4><table><tr><th class=\"n\" rowspan=\"2\">clearance (mm)</th><th colspan=\"3\">sine (spring-mass)</th><th colspan=\"3\">ESW</th></tr><tr><th class=\"n\">t_clearance (ms)</th><th class=\"n\">RTTF (ms)</th><th class=\"n\">minus record (ms)</th><th class=\"n\">t_clearance (ms)</th><th class=\"n\">RTTF (ms)</th><th class=\"n\">minus record (ms)</th></tr>",
    );
    for c in &e.clearances {
        let (a, b) = (&c.closed_form.sine, &c.closed_form.esw);
        let _ = write!(
            s,
            "<tr>{}{}{}{}{}{}{}</tr>",
            cell(Q::Length, c.clearance_m),
            cell_opt(Q::Time, a.t_clearance_s),
            cell_opt(Q::Time, a.rttf_s),
            cell_opt(Q::Time, a.difference_s),
            cell_opt(Q::Time, b.t_clearance_s),
            cell_opt(Q::Time, b.rttf_s),
            cell_opt(Q::Time, b.difference_s)
        );
    }
    s.push_str("</table></div>");
    if let Some(o) = &e.occupant {
        belted_table(&mut s, e, o);
    }
    s.push_str("</div>");
    s
}

/// The belted occupant's crossings beside free flight's, per clearance.
fn belted_table(s: &mut String, e: &Evaluation, o: &OccupantReport) {
    let _ = write!(
        s,
        "<div><h4>The {} beside free flight</h4><table><tr><th class=\"n\" rowspan=\"2\">clearance (mm)</th><th colspan=\"2\">t_clearance (ms)</th><th colspan=\"2\">RTTF (ms)</th><th class=\"n\" rowspan=\"2\">belted RTTF known at (step)</th><th class=\"n\" rowspan=\"2\">belted margin to <span class=\"nw\">--fire-at</span> (ms)</th><th colspan=\"2\">contact velocity (m/s)</th></tr><tr><th class=\"n\">free flight</th><th class=\"n\">belted</th><th class=\"n\">free flight</th><th class=\"n\">belted (the core's)</th><th class=\"n\">free flight V*</th><th class=\"n\">belted</th></tr>",
        esc(&belted_name(o))
    );
    for c in &e.clearances {
        let Some(b) = &c.belted else { continue };
        let cells = [
            cell(Q::Length, c.clearance_m),
            cell_opt(Q::Time, c.t_clearance_s),
            cell_opt(Q::Time, b.t_belted_s),
            cell_opt(Q::Time, c.rttf_s),
            cell_opt(Q::Time, b.rttf_belted_s),
            cell_step(b.rttf_belted_known_step),
            cell_opt(Q::Time, b.margin_belted_s),
            cell_opt(Q::Speed, c.v_contact_mps),
            cell_opt(Q::Speed, b.contact_velocity_mps),
        ];
        s.push_str("<tr>");
        s.extend(cells);
        s.push_str("</tr>");
    }
    s.push_str("</table></div>");
}

/// Time samples and a trace as chart points, times in ms.
fn pts(t: &[f64], y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    t.iter()
        .zip(y)
        .map(|(&t, &y)| (t * 1e3, y * scale))
        .collect()
}

/// The time span the plots show, s: to 1.25 tm (or the record's end).
fn view_end(e: &Evaluation) -> f64 {
    let mut end = e.t_dynamic_crush_s.map_or(e.t_last_s, |tm| 1.25 * tm);
    for c in &e.clearances {
        if let Some(t) = c.t_clearance_s {
            end = end.max(1.2 * t);
        }
    }
    end.min(e.t_last_s).max(1e-3)
}

/// A travel plot's point.
type Point = (f64, f64, String, &'static str);

/// One occupant's marks at a clearance `at` (m) on the travel plot: its
/// crossing at `t` (s, a dot) and its RTTF (s, a line), their labels after
/// `prefix` (dot's, line's).
fn marks(
    points: &mut Vec<Point>,
    vertical: &mut Vec<Rule>,
    at: f64,
    t: Option<f64>,
    rttf: Option<f64>,
    prefix: (&str, &str),
    class: &'static str,
) {
    if let Some(t) = t {
        points.push((
            t * 1e3,
            at * 1e3,
            format!("{}{} ms", prefix.0, Q::Time.text(t)),
            class,
        ));
    }
    if let Some(r) = rttf {
        vertical.push(Rule {
            at: r * 1e3,
            label: format!("{}RTTF {} ms", prefix.1, Q::Time.text(r)),
            class,
        });
    }
}

fn plots(e: &Evaluation, tr: &Traces, n: usize) -> String {
    let mut s = String::from("<div class=\"plots\">");
    let end_ms = view_end(e) * 1e3;
    let in_view = |t: &f64| *t * 1e3 <= end_ms;
    let view_n = tr.t_s.iter().filter(|t| in_view(t)).count();
    let struck = e.quality.iter().any(|f| f.code == Code::StruckVehicle);

    // 1. The pulse, scaled to its CFC 60 trace.
    let cfc60 = if tr.accel_cfc60_g.len() == tr.t_s.len() {
        &tr.accel_cfc60_g
    } else {
        &tr.accel_g
    };
    let (lo, hi) = range_of(cfc60[..view_n].iter().map(|g| -g), true, 0.25);
    let peak_eval = e.peak_decel_mps2 / G0;
    let clipped = peak_eval > hi;
    let chart = Chart {
        x_label: "time (ms)".into(),
        y_label: "deceleration (g)".into(),
        x: (0.0, end_ms),
        y: (lo, hi),
        lines: vec![
            Line {
                label: format!("as evaluated ({})", e.filter),
                class: "raw",
                points: pts(&tr.t_s, &tr.accel_g, -1.0),
            },
            Line {
                label: "CFC 60".into(),
                class: "s0",
                points: pts(&tr.t_s, cfc60, -1.0),
            },
        ],
        vertical: e
            .peak_decel_cfc60
            .map(|p| Rule {
                at: p.t_s * 1e3,
                label: format!("CFC 60 peak {} g", Q::Accel.text(p.decel_mps2)),
                class: "ref2",
            })
            .into_iter()
            .collect(),
        note: clipped.then(|| {
            format!(
                "scaled to CFC 60: the evaluated trace is clipped (its peak {} g at {} ms)",
                Q::Accel.text(e.peak_decel_mps2),
                Q::Time.text(e.t_peak_decel_s)
            )
        }),
        ..Chart::default()
    };
    s.push_str(&figure(
        "Pulse: deceleration (SAE J211 sign reversed), with its CFC 60 trace",
        &chart,
        &format!("p{n}a"),
    ));

    // 2. dv.
    let (lo, hi) = range_of(
        tr.delta_v_mps[..view_n].iter().copied().chain([e.v0_mps]),
        true,
        0.08,
    );
    let mut vertical = Vec::new();
    if let Some(tm) = e.t_dynamic_crush_s {
        vertical.push(Rule {
            at: tm * 1e3,
            label: format!("tm {} ms", Q::Time.text(tm)),
            class: "ref",
        });
    }
    for (i, c) in e.clearances.iter().enumerate().take(4) {
        if let Some(t) = c.t_clearance_s {
            vertical.push(Rule {
                at: t * 1e3,
                label: format!(
                    "t({} mm) {} ms",
                    Q::Length.text(c.clearance_m),
                    Q::Time.text(t)
                ),
                class: CLEARANCE_CLASS[i],
            });
        }
    }
    let chart = Chart {
        x_label: "time (ms)".into(),
        y_label: "velocity change dv (m/s)".into(),
        x: (0.0, end_ms),
        y: (lo, hi),
        lines: vec![Line {
            label: "dv".into(),
            class: "s0",
            points: pts(&tr.t_s, &tr.delta_v_mps, 1.0),
        }],
        horizontal: vec![Rule {
            at: e.v0_mps,
            label: format!("v0 {} m/s", Q::Speed.text(e.v0_mps)),
            class: "ref",
        }],
        vertical,
        ..Chart::default()
    };
    s.push_str(&figure(
        "Velocity change dv (occupant velocity relative to the vehicle)",
        &chart,
        &format!("p{n}b"),
    ));

    // 3. Travel, scaled to the clearances.
    let c_max = e
        .clearances
        .iter()
        .map(|c| c.clearance_m)
        .fold(0.0, f64::max);
    let t_end = e
        .clearances
        .iter()
        .flat_map(|c| [c.t_clearance_s, c.belted.and_then(|b| b.t_belted_s)])
        .flatten()
        .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.max(t))))
        .map_or(end_ms, |t| (1.3 * t * 1e3).min(e.t_last_s * 1e3));
    let mut lines = vec![Line {
        label: if e.occupant.is_some() {
            "free flight (record)".into()
        } else {
            "occupant travel (record)".into()
        },
        class: "s0",
        points: pts(&tr.t_s, &tr.travel_m, 1e3),
    }];
    if let Some(o) = &e.occupant {
        lines.push(Line {
            label: belted_name(o),
            class: "s2",
            points: pts(&tr.t_s, &tr.belted_travel_m, 1e3),
        });
    }
    if let (Some(c), false) = (e.dynamic_crush_m, struck) {
        let model_line = |m: &dyn PulseModel, label: &str, class: &'static str| Line {
            label: label.into(),
            class,
            points: (0..=400)
                .map(|k| {
                    let t = t_end * 1e-3 * f64::from(k) / 400.0;
                    (t * 1e3, m.sled_displacement(t) * 1e3)
                })
                .collect(),
        };
        if let Ok(m) = SpringMass::new(e.v0_mps, c) {
            lines.push(model_line(&m, "sine model (v0, c)", "ref"));
        }
        if let Ok(m) = Esw::new(e.v0_mps, c) {
            lines.push(model_line(&m, "ESW model (v0, c)", "ref2"));
        }
    }
    let mut vertical = Vec::new();
    let mut horizontal = Vec::new();
    let mut points = Vec::new();
    let mut points_above = Vec::new();
    for (i, c) in e.clearances.iter().enumerate().take(4) {
        let class = CLEARANCE_CLASS[i];
        horizontal.push(Rule {
            at: c.clearance_m * 1e3,
            label: format!("clearance {} mm", Q::Length.text(c.clearance_m)),
            class,
        });
        let at = c.clearance_m;
        marks(
            &mut points,
            &mut vertical,
            at,
            c.t_clearance_s,
            c.rttf_s,
            ("t_clearance ", ""),
            class,
        );
        if let Some(b) = c.belted {
            let (t, r) = (b.t_belted_s, b.rttf_belted_s);
            marks(
                &mut points_above,
                &mut vertical,
                at,
                t,
                r,
                ("belted ", "belted "),
                class,
            );
        }
    }
    let chart = Chart {
        x_label: "time (ms)".into(),
        y_label: "occupant travel (mm)".into(),
        x: (0.0, t_end),
        y: (0.0, (1.6 * c_max * 1e3).max(10.0)),
        lines,
        vertical,
        horizontal,
        points,
        points_above,
        ..Chart::default()
    };
    let caption = match &e.occupant {
        None => "Unbelted occupant's travel relative to the vehicle, to the clearances: t_clearance (dot) and RTTF = t_clearance - inflation (line)".to_string(),
        Some(o) => format!(
            "Occupant travel relative to the vehicle, free flight and the {}, to the clearances: t_clearance (dot) and RTTF = t_clearance - inflation (line)",
            belted_name(o)
        ),
    };
    s.push_str(&figure(&caption, &chart, &format!("p{n}c")));

    // 4. Vehicle displacement.
    let (lo, hi) = range_of(
        tr.crush_m[..view_n]
            .iter()
            .map(|x| x * 1e3)
            .chain(e.static_crush_m.map(|c| c * 1e3)),
        true,
        0.08,
    );
    let mut horizontal = Vec::new();
    if let Some(c) = e.dynamic_crush_m {
        horizontal.push(Rule {
            at: c * 1e3,
            label: format!("c {} mm", Q::Length.text(c)),
            class: "ref",
        });
    }
    if let Some(c) = e.static_crush_m {
        horizontal.push(Rule {
            at: c * 1e3,
            label: format!("static crush {} mm", Q::Length.text(c)),
            class: "ref2",
        });
    }
    let chart = Chart {
        x_label: "time (ms)".into(),
        y_label: "vehicle displacement x = v0 t - s (mm)".into(),
        x: (0.0, end_ms),
        y: (lo, hi),
        lines: vec![Line {
            label: "vehicle displacement".into(),
            class: "s2",
            points: pts(&tr.t_s, &tr.crush_m, 1e3),
        }],
        horizontal,
        vertical: e
            .t_dynamic_crush_s
            .map(|tm| Rule {
                at: tm * 1e3,
                label: format!("tm {} ms", Q::Time.text(tm)),
                class: "ref",
            })
            .into_iter()
            .collect(),
        note: struck.then(|| "v0 is a guess (struck vehicle): this curve means nothing".into()),
        ..Chart::default()
    };
    s.push_str(&figure(
        "Vehicle displacement (dynamic crush)",
        &chart,
        &format!("p{n}d"),
    ));

    // 5. Normalized view.
    if let (Some(c), Some(tc), Some(tm)) = (e.dynamic_crush_m, e.t_centroid_s, e.t_dynamic_crush_s)
    {
        let p_end = (1.15 * tm / tc).max(2.1);
        let measured: Vec<(f64, f64)> = tr
            .t_s
            .iter()
            .zip(&tr.crush_m)
            .map(|(&t, &x)| (t / tc, x / c))
            .filter(|(p, _)| *p <= p_end)
            .collect();
        let sine: Vec<(f64, f64)> = (0..=200)
            .map(|k| {
                let p = std::f64::consts::FRAC_PI_2 * f64::from(k) / 200.0;
                (p, p.sin())
            })
            .collect();
        let esw: Vec<(f64, f64)> = (0..=200)
            .map(|k| {
                let p = 2.0 * f64::from(k) / 200.0;
                (p, p - p * p / 4.0)
            })
            .collect();
        let chart = Chart {
            x_label: "p = t/tc".into(),
            y_label: "x/c".into(),
            x: (0.0, p_end),
            y: (0.0, 1.1),
            lines: vec![
                Line {
                    label: "record".into(),
                    class: "s2",
                    points: measured,
                },
                Line {
                    label: "sine: x/c = sin p".into(),
                    class: "ref",
                    points: sine,
                },
                Line {
                    label: "ESW: x/c = p - p²/4".into(),
                    class: "ref2",
                    points: esw,
                },
            ],
            vertical: vec![Rule {
                at: tm / tc,
                label: format!("tm/tc {}", Q::Ratio.text(tm / tc)),
                class: "ref",
            }],
            note: struck.then(|| "v0 is a guess (struck vehicle): this view means nothing".into()),
            ..Chart::default()
        };
        s.push_str(&figure(
            "Normalized view: x/c against t/tc, with the sine and ESW shapes",
            &chart,
            &format!("p{n}e"),
        ));
    } else {
        s.push_str("<figure><figcaption>Normalized view</figcaption><p class=\"fine\">No dynamic crush in the record: there is no c or tc to normalize by.</p></figure>");
    }
    s.push_str("</div>");
    s
}

/// Classes of the first four clearances' markers.
const CLEARANCE_CLASS: [&str; 4] = ["c0", "c1", "c2", "c3"];

/// The heading of a test: file and channel.
fn heading(n: usize, e: &Evaluation) -> String {
    format!("{n}. {} — channel {}", e.file, e.channel)
}

/// One test's section (`n` from 1); a `dummy:` occupant's provenance
/// names where its parameters came from (the evaluation's identification).
pub fn section(n: usize, e: &Evaluation, tr: &Traces, format: Option<Format>) -> String {
    // On paper, with a belted occupant the RTTF tables are a page of their
    // own (they and the occupant's rows are more than one page holds).
    let (own_page, end_page) = if e.occupant.is_some() {
        ("<div class=\"page2\">", "</div>")
    } else {
        ("", "")
    };
    let mut s = String::new();
    let _ = write!(
        s,
        "<section class=\"test\" id=\"{}\"><details open><summary><h2>{}</h2>{}</summary><div class=\"page1\"><div class=\"grid2\"><div><h3>Provenance</h3>{}</div><div><h3>Summary</h3>{}</div></div><h3>Data quality</h3>{}{own_page}<h3>Required time to fire per clearance</h3>{}",
        anchor(n),
        esc(&heading(n, e)),
        badges(e),
        provenance(e, format),
        summary(e),
        flags(e),
        rttf_tables(e)
    );
    if !e.warnings.is_empty() {
        s.push_str("<h3>Notes from the reader and the evaluation</h3><ul class=\"fine\">");
        for w in &e.warnings {
            let _ = write!(s, "<li>{}</li>", esc(w));
        }
        s.push_str("</ul>");
    }
    let _ = write!(
        s,
        "{end_page}</div><div class=\"page2\"><h3>Plots: {}</h3>{}</div></details></section>",
        esc(&heading(n, e)),
        plots(e, tr, n)
    );
    s
}

/// A failed file's section: the error names the file and the line.
pub fn failed_section(n: usize, file: &str, error: &str) -> String {
    format!(
        "<section class=\"test failed\" id=\"{}\"><details open><summary><h2>{}</h2><span class=\"badge sev-error\">not evaluated</span></summary><p>This file could not be evaluated; the other files are reported as usual.</p><pre class=\"error\">{}</pre></details></section>",
        anchor(n),
        esc(&format!("{n}. {file}")),
        esc(error)
    )
}

fn toc(outcomes: &[Outcome]) -> String {
    let mut s = String::from(
        "<nav class=\"toc\"><h3>Contents</h3><table><tr><th class=\"n\">#</th><th>file — channel</th><th class=\"n\">v0 (m/s)</th><th class=\"n\">dv (m/s)</th><th class=\"n\">c (mm)</th><th class=\"n\">peak CFC 60 (g)</th><th class=\"n\">t_clearance (ms)</th><th class=\"n\">RTTF (ms)</th><th>data quality</th></tr>",
    );
    for (i, o) in outcomes.iter().enumerate() {
        let n = i + 1;
        match o {
            Outcome::Evaluated { evaluation: e, .. } => {
                let first = e.clearances.first();
                let _ = write!(
                    s,
                    "<tr><td class=\"n\">{n}</td><td class=\"w\"><a href=\"#{}\">{} — {}</a></td>{}{}{}{}{}{}<td>{}</td></tr>",
                    anchor(n),
                    esc(&e.file),
                    esc(&e.channel),
                    cell(Q::Speed, e.v0_mps),
                    cell(Q::Speed, e.delta_v_mps),
                    cell_opt(Q::Length, e.dynamic_crush_m),
                    cell_opt(Q::Accel, e.peak_decel_cfc60.map(|p| p.decel_mps2)),
                    cell_opt(Q::Time, first.and_then(|c| c.t_clearance_s)),
                    cell_opt(Q::Time, first.and_then(|c| c.rttf_s)),
                    badges(e)
                );
            }
            Outcome::Failed { file, .. } => {
                let _ = write!(
                    s,
                    "<tr><td class=\"n\">{n}</td><td class=\"w\"><a href=\"#{}\">{}</a></td><td colspan=\"6\">not evaluated</td><td><span class=\"badge sev-error\">error</span></td></tr>",
                    anchor(n),
                    esc(file)
                );
            }
        }
    }
    s.push_str("</table></nav>");
    s
}

/// The whole page over `outcomes`, evaluated with `options`; `command` is
/// the command line that made it (shown in the head).
pub fn page(outcomes: &[Outcome], options: &EvalOptions, command: &str) -> String {
    let mut page = Page::new("RTTF review report");
    let failed = outcomes
        .iter()
        .filter(|o| matches!(o, Outcome::Failed { .. }))
        .count();
    let flagged = outcomes
        .iter()
        .filter(|o| match o {
            Outcome::Evaluated { evaluation, .. } => evaluation
                .quality
                .iter()
                .any(|f| f.severity >= Severity::Warning),
            Outcome::Failed { .. } => false,
        })
        .count();
    page.meta(format!(
        "{}: {} evaluated, {failed} not; {flagged} with a data-quality warning or error.",
        super::format::count(outcomes.len(), "test", "tests"),
        outcomes.len() - failed
    ));
    let criterion = match &options.occupant {
        OccupantSpec::Unbelted => "The classic criterion: RTTF = t(clearance) - inflation time, the unbelted occupant's free-flight travel relative to the vehicle.".to_string(),
        spec => {
            let which = match spec {
                OccupantSpec::Belted(r) => format!(
                    "belted: {}",
                    restraint_words(
                        Some(as_written(r.slack_m())).filter(|s| s.is_finite()),
                        as_written(r.frequency_hz()),
                        as_written(r.damping())
                    )
                ),
                _ => format!(
                    "{}: the restraint identified from each test's own dummy, its parameters in the test's provenance",
                    spec.model_name().unwrap_or_default()
                ),
            };
            format!(
                "The criterion: RTTF = t(clearance) - inflation time, the belted occupant's travel relative to the vehicle (--occupant {which}), the requirement the core computes; the unbelted occupant's free flight is shown beside it."
            )
        }
    };
    page.meta(format!(
        "Clearances {} mm, inflation time {} ms, filter {}. {criterion}",
        options
            .clearances_m
            .iter()
            .map(|c| Q::Length.text(*c))
            .collect::<Vec<_>>()
            .join(", "),
        Q::Time.text(options.inflation_s),
        crate::evaluate::filter_name(options.cfc)
    ));
    page.meta(format!("Command: {command}"));
    page.meta(generator());
    page.toc(toc(outcomes));
    for (i, o) in outcomes.iter().enumerate() {
        page.section(match o {
            Outcome::Evaluated {
                evaluation,
                traces,
                format,
            } => section(i + 1, evaluation, traces, *format),
            Outcome::Failed { file, error } => failed_section(i + 1, file, error),
        });
    }
    page.html()
}
