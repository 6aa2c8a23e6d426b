//! The scorecard's page (`score --html`, `calibrate --html`): the fire
//! source and its parameters, the options and perturbations, the summary
//! counts, the matrix coloured by verdict with its margins, the margin
//! against impact speed by class, one small panel per event (occupant
//! travel with the clearance, the RTTF and the fire time; dv), and for
//! `calibrate` the search: the settings tried, ranked, and why the chosen
//! one won.

use std::fmt::Write as _;
use std::path::Path;

use super::format::{Quantity as Q, esc, opt};
use super::svg::{Chart, Line, Rule, range_of};
use super::{Page, figure, generator};
use crate::evaluate::{EvalOptions, Traces, evaluate_with_traces, load};
use crate::occupant_spec::OccupantSpec;
use crate::scorecard::calibrate::Calibration;
use crate::scorecard::report::Summary;
use crate::scorecard::{Class, EventScore, ScoreOptions};

/// What the page shows.
#[derive(Debug)]
pub struct Scorecard<'a> {
    /// The matrix file.
    pub matrix: &'a Path,
    /// Its scores.
    pub scores: &'a [EventScore],
    /// Their totals.
    pub summary: &'a Summary,
    /// How they were scored.
    pub options: &'a ScoreOptions,
    /// The calibration that chose the algorithm (`calibrate`).
    pub calibration: Option<&'a Calibration>,
    /// The command line.
    pub command: &'a str,
}

fn td(q: Q, v: Option<f64>) -> String {
    format!("<td class=\"n\">{}</td>", opt(q, v))
}

/// The CSS class of a verdict's row.
fn verdict_class(e: &EventScore) -> &'static str {
    if e.verdict.fails() {
        "v-fail"
    } else if e.class == Class::Must {
        "v-ok"
    } else {
        "v-quiet"
    }
}

const CSS: &str = "<style>td.f, td.cl { white-space: nowrap; } .req { font-size: 11px; color: #555; } table.matrix .fine { font-size: inherit; } @media print { table.matrix { font-size: 8px; } table.matrix td, table.matrix th { padding: 1px 3px; } table.matrix th { white-space: nowrap; } } tr.v-fail td { background: #fbe3e1; } tr.v-fail td.verdict { color: #b3261e; font-weight: 700; } tr.v-ok td.verdict { color: #2e7d32; font-weight: 700; } tr.v-quiet td.verdict { color: #555; } .events { display: grid; grid-template-columns: repeat(4, 1fr); gap: 4px 10px; } .events figcaption { font-size: 11px; } @media screen and (max-width: 900px) { .events { grid-template-columns: 1fr 1fr; } table.matrix, table.matrix .req { font-size: 10px; } table.matrix td, table.matrix th { padding: 1px 3px; } td.f, td.cl { white-space: normal; } td.f, th .req { overflow-wrap: anywhere; } } @media print { .events { grid-template-columns: repeat(4, 1fr); } .events figure { break-inside: avoid; } }</style>";

fn summary_table(s: &Summary) -> String {
    let mut h = String::from("<table><tr><th>count</th><th class=\"n\">events</th></tr>");
    for (name, n) in [
        ("events", s.events),
        ("must-fire", s.must_fire),
        ("on time", s.on_time),
        ("late", s.late),
        ("missed", s.missed),
        ("no-fire", s.no_fire),
        ("false fires", s.false_fire),
        ("may-fire", s.may_fire),
        ("late fires (may-fire)", s.late_fire),
        ("runs (events x perturbations)", s.runs),
        ("must-fire late by up to 2 ms", s.lateness_bands.up_to_2ms),
        (
            "must-fire late by 2 to 5 ms",
            s.lateness_bands.from_2_to_5ms,
        ),
        ("must-fire late by over 5 ms", s.lateness_bands.over_5ms),
    ] {
        let _ = write!(
            h,
            "<tr><th>{name}</th><td class=\"n\">{}</td></tr>",
            Q::Count.text(n as f64)
        );
    }
    h.push_str("</table><table><tr><th>worst margin rttf - fire, by class</th><th class=\"n\">(ms)</th></tr>");
    for (name, m) in [
        ("must-fire", s.worst_margin_s.must),
        ("no-fire", s.worst_margin_s.no),
        ("may-fire", s.worst_margin_s.may),
    ] {
        let _ = write!(h, "<tr><th>{name}</th>{}</tr>", td(Q::Time, m));
    }
    if let Some(m) = s.misuse_margin {
        let _ = write!(
            h,
            "<tr><th>smallest misuse margin (x), {}</th><td class=\"n\">{m:.2}</td></tr>",
            esc(s.misuse_margin_event.as_deref().unwrap_or("-"))
        );
    }
    let _ = write!(
        h,
        "</table><p><b>{}</b></p>",
        if s.failed {
            "FAILED: a false fire, a miss or a late must-fire"
        } else {
            "PASSED: no false fire, no miss, no late must-fire"
        }
    );
    h
}

/// A no-fire event's misuse margin, highlighted below
/// [`crate::scorecard::misuse::WARN_BELOW`].
fn misuse_cell(e: &EventScore) -> String {
    use crate::scorecard::misuse::WARN_BELOW;
    let text = esc(&crate::scorecard::report::misuse_text(e));
    match e.misuse_margin {
        Some(m) if m < WARN_BELOW => format!(
            "<td class=\"n misuse-low\" style=\"color:#b3261e;font-weight:700\" title=\"below x{WARN_BELOW}: close to a false fire\">{text}</td>"
        ),
        _ => format!("<td class=\"n\">{text}</td>"),
    }
}

fn matrix_table(scores: &[EventScore]) -> String {
    let mut h = String::from(
        "<div class=\"wide\"><table class=\"matrix\"><tr><th class=\"n\">line</th><th>event file, <span class=\"req\">requirement</span></th><th>mode</th><th class=\"n\">impact speed (m/s)</th><th>class</th><th class=\"n\">dv (m/s)</th><th class=\"n\">t_clearance (ms)</th><th class=\"n\">RTTF (ms)</th><th class=\"n\">fire (ms)</th><th class=\"n\">margin (ms)</th><th>verdict</th><th class=\"n\">nominal fire (ms)</th><th>worst case</th><th class=\"n\">runs</th><th class=\"n\">misuse margin (x)</th></tr>",
    );
    for e in scores {
        let name = Path::new(&e.file)
            .file_name()
            .map_or_else(|| e.file.clone(), |n| n.to_string_lossy().into_owned());
        let _ = write!(
            h,
            "<tr class=\"{}\"><td class=\"n\">{}</td><td class=\"f\">{}<br>{}</td><td>{}</td>{}<td class=\"cl\">{} <span class=\"fine\">({})</span></td>{}{}{}{}{}<td class=\"verdict\">{}</td>{}<td class=\"w\">{}</td><td class=\"n\">{}</td>{}</tr>",
            verdict_class(e),
            Q::Count.text(e.line as f64),
            esc(&name),
            requirement_cell(e),
            esc(&e.mode),
            td(Q::Speed, Some(e.impact_speed_mps)),
            e.class.name(),
            esc(e.class_source),
            td(Q::Speed, Some(e.delta_v_mps)),
            td(Q::Time, e.t_clearance_s),
            td(Q::Time, e.rttf_s),
            td(Q::Time, e.fire_s),
            td(Q::Time, e.margin_s),
            e.verdict.name(),
            td(Q::Time, e.nominal_fire_s),
            esc(e.worst_case.as_deref().unwrap_or("–")),
            Q::Count.text(e.runs as f64),
            misuse_cell(e)
        );
    }
    h.push_str("</table></div>");
    h.push_str(&requirement_legend(scores));
    h
}

/// An event's requirement, under its file name: clearance and inflation
/// time, then the occupant's kind (its parameters in
/// [`requirement_legend`]); `*` from the matrix.
fn requirement_cell(e: &EventScore) -> String {
    let r = &e.requirement;
    format!(
        "<span class=\"req\">{}</span>",
        esc(&r.text_with(&occupant_kind(&r.occupant)))
    )
}

/// `unbelted`, `belted`, `dummy:SEAT`.
fn occupant_kind(o: &OccupantSpec) -> String {
    match o {
        OccupantSpec::Unbelted => "unbelted".into(),
        OccupantSpec::Belted(_) => "belted".into(),
        OccupantSpec::Dummy { seat, .. } => format!("dummy:{}", seat.name()),
    }
}

/// Under the matrix: what the requirement column says, and each occupant
/// other than free flight in full with the matrix lines it applies to.
fn requirement_legend(scores: &[EventScore]) -> String {
    let mut specs: Vec<(String, Vec<String>)> = Vec::new();
    for e in scores {
        if e.requirement.occupant == OccupantSpec::Unbelted {
            continue;
        }
        let spec = e.requirement.occupant.to_string();
        let line = e.line.to_string();
        match specs.iter_mut().find(|(s, _)| *s == spec) {
            Some((_, lines)) => lines.push(line),
            None => specs.push((spec, vec![line])),
        }
    }
    let mut h = String::from(
        "<p class=\"fine\">Requirement: clearance, inflation time, occupant; * from the matrix's <code>clearance_m</code> / <code>inflation_s</code> / <code>occupant</code>, the others from the command's options.",
    );
    for (spec, lines) in specs {
        let _ = write!(
            h,
            " <code>{}</code> (lines {}).",
            esc(&spec),
            lines.join(", ")
        );
    }
    h.push_str("</p>");
    h
}

fn class_style(c: Class) -> &'static str {
    match c {
        Class::Must => "c0",
        Class::No => "c3",
        Class::May => "c2",
    }
}

/// Margin against impact speed, by class: the events that fired.
fn margin_plot(scores: &[EventScore]) -> String {
    let fired: Vec<&EventScore> = scores.iter().filter(|e| e.margin_s.is_some()).collect();
    let (x0, x1) = range_of(scores.iter().map(|e| e.impact_speed_mps), true, 0.05);
    let (y0, y1) = range_of(
        fired.iter().filter_map(|e| e.margin_s.map(|m| m * 1e3)),
        true,
        0.1,
    );
    let chart = Chart {
        x_label: "impact speed (m/s)".into(),
        y_label: "margin rttf - fire (ms)".into(),
        x: (x0, x1),
        y: (y0, y1),
        lines: [Class::Must, Class::May, Class::No]
            .into_iter()
            .filter(|c| fired.iter().any(|e| e.class == *c))
            .map(|c| Line {
                label: format!("{} (dot)", c.name()),
                class: match c {
                    Class::Must => "s1",
                    Class::No => "s5",
                    Class::May => "s4",
                },
                points: Vec::new(),
            })
            .collect(),
        horizontal: vec![Rule {
            at: 0.0,
            label: "on time above, late below".into(),
            class: "ref",
        }],
        points: fired
            .iter()
            .map(|e| {
                (
                    e.impact_speed_mps,
                    e.margin_s.unwrap_or(0.0) * 1e3,
                    String::new(),
                    class_style(e.class),
                )
            })
            .collect(),
        ..Chart::default()
    };
    // The count goes in the caption: a note inside the chart would sit on
    // the zero line's label.
    figure(
        &format!(
            "Margin against impact speed, by class ({} of {} events fired; those that did not have no margin)",
            fired.len(),
            scores.len()
        ),
        &chart,
        "margin",
    )
}

/// An event panel's size in SVG units: four panels share the page's width,
/// so a smaller chart keeps its 10-unit text readable.
const PANEL: (f64, f64) = (300.0, 210.0);

/// The small panels of one event: travel (with the clearance, the RTTF and
/// the fire time) and dv.
fn event_panels(n: usize, e: &EventScore, tr: &Traces, clearance_m: f64) -> String {
    let t_end = e
        .t_clearance_s
        .map_or_else(
            || tr.t_s.last().copied().unwrap_or(0.1).min(0.15),
            |t| 1.4 * t,
        )
        .max(e.fire_s.unwrap_or(0.0) * 1.2)
        * 1e3;
    let pts = |y: &[f64], k: f64| -> Vec<(f64, f64)> {
        tr.t_s
            .iter()
            .zip(y)
            .map(|(&t, &v)| (t * 1e3, v * k))
            .collect()
    };
    let mut vertical = Vec::new();
    if let Some(r) = e.rttf_s {
        vertical.push(Rule {
            at: r * 1e3,
            label: format!("RTTF {}", Q::Time.text(r)),
            class: "c0",
        });
    }
    if let Some(f) = e.fire_s {
        vertical.push(Rule {
            at: f * 1e3,
            label: format!("fire {}", Q::Time.text(f)),
            class: "c3",
        });
    }
    let travel = Chart {
        size: PANEL,
        x_label: "time (ms)".into(),
        y_label: "travel (mm)".into(),
        x: (0.0, t_end),
        y: (0.0, 1.6 * clearance_m * 1e3),
        lines: vec![Line {
            label: String::new(),
            class: "s0",
            points: pts(&tr.travel_m, 1e3),
        }],
        horizontal: vec![Rule {
            at: clearance_m * 1e3,
            label: format!("{} mm", Q::Length.text(clearance_m)),
            class: "ref",
        }],
        vertical: vertical.clone(),
        ..Chart::default()
    };
    let view = tr.t_s.iter().filter(|t| **t * 1e3 <= t_end).count();
    let (lo, hi) = range_of(tr.delta_v_mps[..view].iter().copied(), true, 0.08);
    let dv = Chart {
        size: PANEL,
        x_label: "time (ms)".into(),
        y_label: "dv (m/s)".into(),
        x: (0.0, t_end),
        y: (lo, hi),
        lines: vec![Line {
            label: String::new(),
            class: "s2",
            points: pts(&tr.delta_v_mps, 1.0),
        }],
        vertical,
        ..Chart::default()
    };
    let name = Path::new(&e.file)
        .file_name()
        .map_or_else(|| e.file.clone(), |n| n.to_string_lossy().into_owned());
    let belted = if e.requirement.occupant == OccupantSpec::Unbelted {
        ""
    } else {
        " (travel drawn: free flight; the RTTF is the belted occupant's)"
    };
    let caption = format!(
        "{name}: {}, {} m/s, {}; requirement {}{belted}",
        e.class.name(),
        Q::Speed.text(e.impact_speed_mps),
        e.verdict.name(),
        e.requirement.text()
    );
    format!(
        "{}{}",
        figure(&caption, &travel, &format!("e{n}a")),
        figure(&format!("{name}: dv"), &dv, &format!("e{n}b"))
    )
}

fn calibration_section(c: &Calibration) -> String {
    let mut h = format!(
        "<section id=\"search\"><h2>The search</h2><p>{} settings searched, {} event runs. For each setting of the other parameters the threshold is the lowest that fires no no-fire event (bisection); the settings are then ranked by false fires, misses and late must-fires (fewest first), then by the largest worst must-fire margin. The chosen one is first.</p><table><tr><th class=\"n\">rank</th><th>setting</th><th class=\"n\">false fires</th><th class=\"n\">missed</th><th class=\"n\">late</th><th class=\"n\">worst must-fire margin (ms)</th></tr>",
        Q::Count.text(c.settings as f64),
        Q::Count.text(c.runs as f64)
    );
    for (i, t) in c.tried.iter().enumerate().take(25) {
        let _ = write!(
            h,
            "<tr class=\"{}\"><td class=\"n\">{}</td><td class=\"w\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>{}</tr>",
            if i == 0 { "v-ok" } else { "" },
            i + 1,
            esc(&t.spec),
            t.false_fires,
            t.missed,
            t.late,
            td(Q::Time, t.worst_must_margin_s)
        );
    }
    if c.tried.len() > 25 {
        let _ = write!(
            h,
            "<tr><td colspan=\"6\">… {} more</td></tr>",
            c.tried.len() - 25
        );
    }
    h.push_str("</table></section>");
    h
}

/// The scorecard page.
pub fn page(card: &Scorecard<'_>) -> String {
    let mut page = Page::new(if card.calibration.is_some() {
        "Calibration and scorecard"
    } else {
        "Scorecard"
    });
    let o = card.options;
    page.meta(format!("Matrix: {}", card.matrix.display()));
    page.meta(format!("Fire times: {}", card.summary.source));
    page.meta(format!(
        "Clearance {} mm, inflation time {} ms, occupant {} (where a matrix row gives none), filter {}, tolerance {} ms; perturbations: {}.",
        Q::Length.text(o.clearance_m),
        Q::Time.text(o.inflation_s),
        esc(&o.occupant.to_string()),
        crate::evaluate::filter_name(o.cfc),
        Q::Time.text(o.tolerance_s),
        if o.perturbations.len() > 1 {
            o.perturbations
                .iter()
                .map(crate::scorecard::Perturbation::label)
                .collect::<Vec<_>>()
                .join("; ")
        } else {
            "none".to_string()
        }
    ));
    page.meta(format!("Command: {}", card.command));
    page.meta(generator());
    let mut toc = String::from("<nav class=\"toc\"><h3>Contents</h3><ul>");
    toc.push_str("<li><a href=\"#summary\">Summary and matrix</a></li>");
    if card.calibration.is_some() {
        toc.push_str("<li><a href=\"#search\">The search</a></li>");
    }
    toc.push_str("<li><a href=\"#events\">One panel per event</a></li></ul></nav>");
    page.toc(format!("{CSS}{toc}"));
    let mut s = String::from(
        "<section id=\"summary\" class=\"first\"><details open><summary><h2>Summary and matrix</h2></summary>",
    );
    if let Some(c) = card.calibration {
        let _ = write!(
            s,
            "<p>Chosen: <b>--algorithm {}</b></p>",
            esc(&crate::scorecard::spec_text(&c.algorithm))
        );
    }
    let _ = write!(
        s,
        "<div class=\"grid2\"><div><h3>Counts</h3>{}</div><div>{}</div></div><h3>The matrix, coloured by verdict</h3>{}</details></section>",
        summary_table(card.summary),
        margin_plot(card.scores),
        matrix_table(card.scores)
    );
    page.section(s);
    if let Some(c) = card.calibration {
        page.section(calibration_section(c));
    }
    let mut s = String::from(
        "<section id=\"events\"><details open><summary><h2>One panel per event: travel (clearance, RTTF, fire) and dv</h2></summary><div class=\"events\">",
    );
    for (i, e) in card.scores.iter().enumerate() {
        // The matrix names its event files relative to itself.
        let file = Path::new(&e.file);
        let file = if file.is_relative() && !file.exists() {
            card.matrix.parent().unwrap_or(Path::new("")).join(file)
        } else {
            file.to_path_buf()
        };
        // The event's own clearance and inflation time (its requirement).
        let options = EvalOptions {
            clearances_m: vec![e.requirement.clearance_m],
            inflation_s: e.requirement.inflation_s,
            cfc: o.cfc,
            ..EvalOptions::default()
        };
        let traced = load(&file, &crate::input::ReadOptions::default())
            .map_err(anyhow::Error::from)
            .and_then(|p| Ok(evaluate_with_traces(p, &options, true)?));
        match traced {
            Ok((_, tr)) => s.push_str(&event_panels(i, e, &tr, e.requirement.clearance_m)),
            Err(err) => {
                let _ = write!(
                    s,
                    "<figure><pre class=\"error\">{}</pre></figure>",
                    esc(&err.to_string())
                );
            }
        }
    }
    s.push_str("</div></details></section>");
    page.section(s);
    page.html()
}
