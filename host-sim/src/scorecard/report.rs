//! Scorecard reports: a text table for a review, one JSON object per event
//! then a summary line, or CSV.

use std::fmt::Write as _;

use serde::Serialize;

use super::class::Class;
use super::misuse::{MAX_FACTOR, WARN_BELOW};
use super::run::EventScore;
use super::verdict::Verdict;
use crate::occupant_spec::OccupantSpec;

/// The worst margin (`rttf - fire`, s) of each class, over its events that
/// fired; `null` when none did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct WorstMargins {
    /// Must-fire.
    pub must: Option<f64>,
    /// No-fire (a fire there is a false fire whatever its margin).
    pub no: Option<f64>,
    /// May-fire.
    pub may: Option<f64>,
}

/// Lateness bands of the must-fire events that fired after their RTTF
/// (`fire - rttf`, ms).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct LatenessBands {
    /// Over 0, at most 2 ms.
    #[serde(rename = "0-2ms")]
    pub up_to_2ms: usize,
    /// Over 2, at most 5 ms.
    #[serde(rename = "2-5ms")]
    pub from_2_to_5ms: usize,
    /// Over 5 ms.
    #[serde(rename = "over-5ms")]
    pub over_5ms: usize,
}

/// The matrix's totals.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Events.
    pub events: usize,
    /// Must-fire events.
    pub must_fire: usize,
    /// ... on time.
    pub on_time: usize,
    /// ... late.
    pub late: usize,
    /// ... missed.
    pub missed: usize,
    /// No-fire events.
    pub no_fire: usize,
    /// ... that fired.
    pub false_fire: usize,
    /// May-fire events.
    pub may_fire: usize,
    /// ... that fired after the RTTF.
    pub late_fire: usize,
    /// Worst margin per class, s.
    pub worst_margin_s: WorstMargins,
    /// Lateness bands of must-fire events.
    pub lateness_bands: LatenessBands,
    /// The smallest misuse margin of the no-fire events (the factor the
    /// hardest-pressed one could grow by before a fire; `null` where none
    /// was computed, [`super::misuse`]).
    pub misuse_margin: Option<f64>,
    /// The no-fire event of that margin (its `file` cell).
    pub misuse_margin_event: Option<String>,
    /// Runs in all (events times perturbations).
    pub runs: usize,
    /// Whether any event is `false-fire`, `missed` or `late` (exit 1).
    pub failed: bool,
    /// Where the fire times came from.
    pub source: String,
}

impl Summary {
    /// Totals of `scores`.
    pub fn of(scores: &[EventScore], source: &str) -> Self {
        let mut s = Summary {
            events: scores.len(),
            source: source.to_string(),
            ..Summary::default()
        };
        for e in scores {
            s.runs += e.runs;
            match e.class {
                Class::Must => s.must_fire += 1,
                Class::No => s.no_fire += 1,
                Class::May => s.may_fire += 1,
            }
            match e.verdict {
                Verdict::OnTime => s.on_time += 1,
                Verdict::Late => s.late += 1,
                Verdict::Missed => s.missed += 1,
                Verdict::FalseFire => s.false_fire += 1,
                Verdict::LateFire => s.late_fire += 1,
                Verdict::Ok => {}
            }
            s.failed |= e.verdict.fails();
            if let Some(m) = e.misuse_margin
                && s.misuse_margin.is_none_or(|w| m < w)
            {
                s.misuse_margin = Some(m);
                s.misuse_margin_event = Some(e.file.clone());
            }
            if let Some(m) = e.margin_s {
                let slot = match e.class {
                    Class::Must => &mut s.worst_margin_s.must,
                    Class::No => &mut s.worst_margin_s.no,
                    Class::May => &mut s.worst_margin_s.may,
                };
                *slot = Some(slot.map_or(m, |w: f64| w.min(m)));
                if e.class == Class::Must && m < 0.0 {
                    let late_ms = -m * 1e3;
                    if late_ms <= 2.0 {
                        s.lateness_bands.up_to_2ms += 1;
                    } else if late_ms <= 5.0 {
                        s.lateness_bands.from_2_to_5ms += 1;
                    } else {
                        s.lateness_bands.over_5ms += 1;
                    }
                }
            }
        }
        s
    }
}

fn ms(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |x| format!("{:.2}", x * 1e3))
}

/// `worst margin 1.54 ms`, or what there is instead when no event of the
/// class has a margin (none fired, or the class is empty).
fn worst_margin(m: Option<f64>, none: &str) -> String {
    m.map_or_else(
        || format!("worst margin: none ({none})"),
        |m| format!("worst margin {:.2} ms", m * 1e3),
    )
}

/// The text report: one row per event, then the totals.
pub fn text(scores: &[EventScore], summary: &Summary, title: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{title}");
    let _ = writeln!(out, "fire times: {}", summary.source);
    let wide = scores
        .iter()
        .map(|e| e.file.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let perturbed = scores.iter().any(|e| e.runs > 1);
    let misuse = scores.iter().any(|e| e.misuse_margin.is_some());
    let own = scores
        .iter()
        .any(|e| e.requirement.from_matrix() || e.requirement.occupant != OccupantSpec::Unbelted);
    // Padded only when the worst-case column follows it.
    let req_wide = if perturbed {
        scores
            .iter()
            .map(|e| e.requirement.text().len())
            .max()
            .unwrap_or(0)
    } else {
        0
    };
    if own {
        let _ = writeln!(
            out,
            "requirement per event (column requirement: clearance, inflation time, occupant; \
             * from the matrix's clearance_m / inflation_s / occupant, the others from the \
             command's options)"
        );
    }
    let _ = write!(
        out,
        "\n{:<wide$}  {:<8}  {:>6}  {:>7}  {:<5}  {:>7}  {:>8}  {:>8}  {:>8}  {:<10}",
        "file", "mode", "mph", "km/h", "class", "dv m/s", "RTTF ms", "fire ms", "margin", "verdict"
    );
    if misuse {
        let _ = write!(out, "  {:>7}", "misuse");
    }
    if own {
        let _ = write!(out, "  {:<req_wide$}", "requirement");
    }
    if perturbed {
        let _ = write!(out, "  worst case");
    }
    out.push('\n');
    for e in scores {
        let mph = e.impact_speed_mps / rttf_core::units::MPH;
        let kmh = e.impact_speed_mps / rttf_core::units::KMH;
        let _ = write!(
            out,
            "{:<wide$}  {:<8}  {:>6.1}  {:>7.1}  {:<5}  {:>7.2}  {:>8}  {:>8}  {:>8}  {:<10}",
            e.file,
            e.mode,
            mph,
            kmh,
            e.class.name(),
            e.delta_v_mps,
            ms(e.rttf_s),
            ms(e.fire_s),
            ms(e.margin_s),
            e.verdict.name()
        );
        if misuse {
            let _ = write!(out, "  {:>7}", misuse_text(e));
        }
        if own {
            let _ = write!(out, "  {:<req_wide$}", e.requirement.text());
        }
        if perturbed {
            let _ = write!(out, "  {}", e.worst_case.as_deref().unwrap_or("nominal"));
        }
        out.push('\n');
    }
    let s = summary;
    let _ = writeln!(
        out,
        "\nmust-fire {}: {} on time, {} late, {} missed; {}",
        s.must_fire,
        s.on_time,
        s.late,
        s.missed,
        worst_margin(s.worst_margin_s.must, "no must-fire event fired")
    );
    let b = s.lateness_bands;
    let _ = writeln!(
        out,
        "  lateness: {} within 2 ms, {} 2 to 5 ms, {} over 5 ms",
        b.up_to_2ms, b.from_2_to_5ms, b.over_5ms
    );
    let _ = writeln!(
        out,
        "no-fire {}: {} false fires{}",
        s.no_fire,
        s.false_fire,
        s.worst_margin_s.no.map_or(String::new(), |m| format!(
            "; earliest margin {:.2} ms",
            m * 1e3
        ))
    );
    if let Some(m) = s.misuse_margin {
        let _ = writeln!(
            out,
            "  smallest misuse margin x{m:.2} ({}){}",
            s.misuse_margin_event.as_deref().unwrap_or("-"),
            if m < WARN_BELOW {
                if m < 1.0 {
                    format!(": LOW, below x{WARN_BELOW}: that event fires as recorded")
                } else {
                    format!(
                        ": LOW, below x{WARN_BELOW}: {:.0} % more amplitude fires that event",
                        (m - 1.0) * 100.0
                    )
                }
            } else {
                String::new()
            }
        );
    }
    let _ = writeln!(
        out,
        "may-fire {}: {} late fires; {}",
        s.may_fire,
        s.late_fire,
        worst_margin(s.worst_margin_s.may, "no may-fire event fired")
    );
    let _ = writeln!(
        out,
        "{} runs; {}",
        s.runs,
        if s.failed {
            "FAILED (a false fire, a miss or a late fire of a must-fire event)"
        } else {
            "passed"
        }
    );
    out
}

/// A no-fire event's misuse margin as the table shows it: `x1.23`,
/// `>=x100` (quiet at the largest factor searched), `-` (not a no-fire
/// event, or not computed).
pub fn misuse_text(e: &EventScore) -> String {
    match e.misuse_margin {
        Some(m) if m >= MAX_FACTOR => format!(">=x{MAX_FACTOR}"),
        Some(m) => format!("x{m:.2}"),
        None => "-".into(),
    }
}

/// The JSON report: one object per event per line, then `{"summary": ...}`.
pub fn json(scores: &[EventScore], summary: &Summary) -> String {
    let mut out = String::new();
    for e in scores {
        let _ = writeln!(
            out,
            "{}",
            serde_json::to_string(e).unwrap_or_else(|_| "{}".into())
        );
    }
    let _ = writeln!(out, "{}", serde_json::json!({ "summary": summary }));
    out
}

/// The CSV header of [`csv()`].
pub const CSV_HEADER: &str = "file,line,mode,impact_speed_mps,class,class_source,delta_v_mps,t_clearance_s,rttf_s,fire_s,margin_s,verdict,nominal_fire_s,worst_case,runs,misuse_margin,clearance_m,clearance_source,inflation_s,inflation_source,occupant,occupant_source";

/// The CSV report: a header and one row per event (SI, empty where a
/// value does not exist).
pub fn csv(scores: &[EventScore]) -> String {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(CSV_HEADER.split(','));
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
    for e in scores {
        let _ = w.write_record([
            e.file.clone(),
            e.line.to_string(),
            e.mode.clone(),
            format!("{}", e.impact_speed_mps),
            e.class.name().to_string(),
            e.class_source.to_string(),
            format!("{}", e.delta_v_mps),
            opt(e.t_clearance_s),
            opt(e.rttf_s),
            opt(e.fire_s),
            opt(e.margin_s),
            e.verdict.name().to_string(),
            opt(e.nominal_fire_s),
            e.worst_case.clone().unwrap_or_default(),
            e.runs.to_string(),
            opt(e.misuse_margin),
            format!("{}", e.requirement.clearance_m),
            e.requirement.clearance_source.name().to_string(),
            format!("{}", e.requirement.inflation_s),
            e.requirement.inflation_source.name().to_string(),
            e.requirement.occupant.to_string(),
            e.requirement.occupant_source.name().to_string(),
        ]);
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}
