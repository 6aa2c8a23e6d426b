//! The fit's page (`fit --html`): per file, the record's v0, c, tm and RTTF,
//! each model's parameters with their standard errors, RMS errors to tm,
//! ISO/TS 18571 ratings and RTTF beside the record's,
//! and the record with every fit (dv; occupant travel with the clearances).

use std::fmt::Write as _;

use rttf_core::models::PulseModel;

use super::format::{Quantity as Q, esc, opt};
use super::svg::{Chart, Line, Rule, range_of};
use super::{Page, figure, generator};
use crate::fit::Fitted;

/// Line classes of the fits, in turn (distinct colours, then dashed).
const FIT_CLASS: [&str; 9] = ["s0", "s1", "s2", "s3", "s4", "s5", "ref", "ref2", "raw"];

fn section(n: usize, f: &Fitted) -> String {
    let r = &f.report;
    let mut s = format!(
        "<section class=\"test\" id=\"fit-{n}\"><details open><summary><h2>{}</h2></summary><p>v0 {} m/s{}, dynamic crush c {} mm at tm {} ms, tc/tm {}, e {}; the record's RTTF: {}.</p>",
        esc(&format!("{n}. {}", r.file)),
        Q::Speed.text(r.v0_mps),
        if r.v0_guessed {
            " (guessed: give the test's --v0)"
        } else {
            ""
        },
        Q::Length.text(r.dynamic_crush_m),
        Q::Time.text(r.t_dynamic_crush_s),
        Q::Ratio.text(r.centroid_ratio),
        Q::Ratio.text(r.restitution),
        r.recorded
            .iter()
            .map(|(c, t)| format!("{} ms at {} mm", opt(Q::Time, *t), Q::Length.text(*c)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    s.push_str("<table><tr><th>model</th><th>method</th><th>parameters</th><th class=\"n\">RMS dv to tm (m/s)</th><th class=\"n\">RMS travel to tm (mm)</th><th class=\"n\">tc/tm</th><th class=\"n\">e</th><th class=\"n\">ISO 18571 pulse</th><th class=\"n\">ISO 18571 dv</th>");
    for (c, _) in &r.recorded {
        let _ = write!(
            s,
            "<th class=\"n\">RTTF at {} mm (ms)</th><th class=\"n\">minus record (ms)</th>",
            Q::Length.text(*c)
        );
    }
    s.push_str("</tr>");
    for fit in &r.fits {
        let params = fit
            .parameters
            .iter()
            .map(|(k, v)| {
                let se = fit
                    .standard_errors
                    .get(k)
                    .and_then(serde_json::Value::as_f64)
                    .map_or(String::new(), |e| format!(" ± {e:.3e}"));
                match v.as_f64() {
                    Some(x) => format!("{k} = {x:.5}{se}"),
                    None => format!("{k} = {v}"),
                }
            })
            .collect::<Vec<_>>()
            .join(", ");
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td class=\"w\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>",
            fit.model,
            fit.method,
            esc(&params),
            Q::Speed.text(fit.rms_delta_v_mps),
            Q::Length.text(fit.rms_sled_m),
            opt(Q::Ratio, fit.centroid_ratio),
            opt(Q::Ratio, fit.restitution),
            fit.rating
                .pulse
                .map_or("-".into(), |r| format!("{:.3} {}", r.overall, r.grade)),
            fit.rating
                .delta_v
                .map_or("-".into(), |r| format!("{:.3} {}", r.overall, r.grade))
        );
        for c in &fit.clearances {
            let _ = write!(
                s,
                "<td class=\"n\">{}</td><td class=\"n\">{}</td>",
                opt(Q::Time, c.rttf_s),
                opt(Q::Time, c.error_s)
            );
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>");
    if !r.not_fitted.is_empty() {
        let _ = write!(
            s,
            "<p class=\"fine\">Not fitted: {}</p>",
            esc(&r.not_fitted.join("; "))
        );
    }
    let rec = &f.record;
    let h = rec.period_s;
    let n_view = ((1.3 * rec.tm / h) as usize + 1).min(rec.delta_v.len());
    let t_end = (n_view.max(2) - 1) as f64 * h;
    let t = |k: usize| k as f64 * h;
    let curves = |scale: f64, of: fn(&dyn PulseModel, f64) -> f64, record: &[f64]| {
        let mut lines = vec![Line {
            label: "record".into(),
            class: "s0",
            points: (0..n_view)
                .map(|k| (t(k) * 1e3, record[k] * scale))
                .collect(),
        }];
        lines[0].class = "axis-record";
        for (j, fit) in f.fits.iter().enumerate() {
            lines.push(Line {
                label: fit.model.kind().name().to_string(),
                class: FIT_CLASS[j % FIT_CLASS.len()],
                points: (0..=300)
                    .map(|i| {
                        let x = t_end * f64::from(i) / 300.0;
                        (x * 1e3, of(&fit.model, x))
                    })
                    .collect(),
            });
        }
        lines
    };
    let dv_lines = curves(1.0, |m, x| m.delta_v(x), &rec.delta_v);
    let (lo, hi) = range_of(dv_lines[0].points.iter().map(|p| p.1), true, 0.08);
    let dv = Chart {
        x_label: "time (ms)".into(),
        y_label: "dv (m/s)".into(),
        x: (0.0, t_end * 1e3),
        y: (lo, hi),
        lines: dv_lines,
        vertical: vec![Rule {
            at: rec.tm * 1e3,
            label: format!("tm {} ms", Q::Time.text(rec.tm)),
            class: "ref",
        }],
        ..Chart::default()
    };
    let c_max = r.recorded.iter().map(|(c, _)| *c).fold(0.0, f64::max);
    let travel = Chart {
        x_label: "time (ms)".into(),
        y_label: "occupant travel (mm)".into(),
        x: (0.0, t_end * 1e3),
        y: (0.0, 1.6 * c_max * 1e3),
        lines: curves(1e3, |m, x| m.sled_displacement(x) * 1e3, &rec.sled),
        horizontal: r
            .recorded
            .iter()
            .map(|(c, _)| Rule {
                at: c * 1e3,
                label: format!("clearance {} mm", Q::Length.text(*c)),
                class: "c0",
            })
            .collect(),
        vertical: r
            .recorded
            .iter()
            .filter_map(|(_, t)| *t)
            .map(|t| Rule {
                at: t * 1e3,
                label: format!("record RTTF {} ms", Q::Time.text(t)),
                class: "c0",
            })
            .collect(),
        ..Chart::default()
    };
    let _ = write!(
        s,
        "<div class=\"plots\">{}{}</div></details></section>",
        figure(
            "Velocity change: record (black) and fits",
            &dv,
            &format!("f{n}a")
        ),
        figure(
            "Occupant travel to the clearances: record (black) and fits",
            &travel,
            &format!("f{n}b")
        )
    );
    s
}

/// The page over `fitted` files (`failed`: files that could not be
/// fitted, with their errors).
pub fn page(fitted: &[Fitted], failed: &[(String, String)], command: &str) -> String {
    let mut page = Page::new("Model fits");
    page.meta(format!(
        "{} fitted, {} not. Each model fitted to the record's v0, c and tm or by least squares on dv to tm.",
        super::format::count(fitted.len(), "file", "files"),
        failed.len()
    ));
    page.meta(format!("Command: {command}"));
    page.meta(generator());
    let mut toc = String::from(
        "<style>svg path.axis-record { stroke: #111; stroke-width: 2.2; }</style><nav class=\"toc\"><h3>Contents</h3><ul>",
    );
    for (i, f) in fitted.iter().enumerate() {
        let _ = write!(
            toc,
            "<li><a href=\"#fit-{}\">{}</a></li>",
            i + 1,
            esc(&f.report.file)
        );
    }
    toc.push_str("</ul></nav>");
    page.toc(toc);
    for (i, f) in fitted.iter().enumerate() {
        page.section(section(i + 1, f));
    }
    for (i, (file, error)) in failed.iter().enumerate() {
        page.section(super::test::failed_section(
            fitted.len() + i + 1,
            file,
            error,
        ));
    }
    page.html()
}
