//! The vehicle-to-vehicle page (`v2v --html`): the crash (masses, closing
//! speed, restitution, separation), each vehicle's front (with its barrier
//! restitution), velocity change,
//! peak, crush and RTTF per clearance, and both pulses, dv and occupant
//! travel with the clearances and each vehicle's RTTF.

use std::fmt::Write as _;

use rttf_core::models::{PulseModel, V2vPulse};
use rttf_core::units::G0;

use super::format::{Quantity as Q, opt};
use super::svg::{Chart, Line, Rule, range_of};
use super::{Page, figure, generator};
use crate::v2v::V2vReport;

/// The page of `report`, whose pulses are `pulses`.
pub fn page(report: &V2vReport, pulses: &[V2vPulse; 2], inflation_s: f64, command: &str) -> String {
    let v = &report.vehicles;
    let mut page = Page::new(format!(
        "Two vehicles head-on: {} kg and {} kg at {} m/s closing",
        Q::Count.text(v[0].mass_kg),
        Q::Count.text(v[1].mass_kg),
        Q::Speed.text(report.closing_speed_mps)
    ));
    page.meta(format!("Command: {command}"));
    page.meta(generator());
    let mut s = String::from("<section id=\"v2v\"><h3>The crash</h3><table class=\"kv\">");
    for (name, q, x) in [
        ("closing speed (m/s)", Q::Speed, report.closing_speed_mps),
        ("restitution", Q::Ratio, report.restitution),
        ("separation (ms)", Q::Time, report.t_separation_s),
        ("largest approach (mm)", Q::Length, report.max_approach_m),
        ("at (ms)", Q::Time, report.t_max_approach_s),
        ("inflation time (ms)", Q::Time, inflation_s),
    ] {
        let _ = write!(
            s,
            "<tr><th>{name}</th><td class=\"n\">{}</td></tr>",
            q.text(x)
        );
    }
    s.push_str("</table><h3>Each vehicle</h3><table><tr><th>vehicle</th><th class=\"n\">mass (kg)</th><th class=\"n\">damping ratio</th><th class=\"n\">frequency (Hz)</th><th class=\"n\">barrier e</th><th class=\"n\">dv (m/s)</th><th class=\"n\">peak deceleration (g)</th><th class=\"n\">at (ms)</th><th class=\"n\">crush (mm)</th><th class=\"n\">crush share</th><th class=\"n\">energy (kJ)</th><th class=\"n\">EBS (m/s)</th><th>RTTF per clearance (ms)</th></tr>");
    for (i, x) in v.iter().enumerate() {
        let rttf = x
            .clearances
            .iter()
            .map(|c| {
                format!(
                    "{} mm: t {} ms, RTTF {}",
                    Q::Length.text(c.clearance_m),
                    opt(Q::Time, c.t_clearance_s),
                    opt(Q::Time, c.rttf_s)
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        let _ = write!(
            s,
            "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{:.1}</td><td class=\"n\">{}</td><td>{rttf}</td></tr>",
            i + 1,
            Q::Count.text(x.mass_kg),
            Q::Ratio.text(x.damping_ratio),
            Q::Frequency.text(x.frequency_hz),
            opt(Q::Ratio, x.barrier_restitution),
            Q::Speed.text(x.delta_v_mps),
            Q::Accel.text(x.peak_decel_mps2),
            Q::Time.text(x.t_peak_s),
            Q::Length.text(x.crush_m),
            Q::Ratio.text(x.crush_share),
            x.energy_j / 1e3,
            Q::Speed.text(x.ebs_mps)
        );
    }
    s.push_str("</table>");
    let t_end = 1.2 * pulses.iter().map(PulseModel::duration).fold(0.0, f64::max);
    let ts: Vec<f64> = (0..=600).map(|k| t_end * f64::from(k) / 600.0).collect();
    let lines = |of: &dyn Fn(&V2vPulse, f64) -> f64| -> Vec<Line> {
        pulses
            .iter()
            .enumerate()
            .map(|(i, p)| Line {
                label: format!("vehicle {} ({} kg)", i + 1, Q::Count.text(v[i].mass_kg)),
                class: ["s0", "s1"][i],
                points: ts.iter().map(|&t| (t * 1e3, of(p, t))).collect(),
            })
            .collect()
    };
    let chart = |y_label: &str, lines: Vec<Line>, y: (f64, f64)| Chart {
        x_label: "time (ms)".into(),
        y_label: y_label.into(),
        x: (0.0, t_end * 1e3),
        y,
        lines,
        ..Chart::default()
    };
    let accel = lines(&|p, t| p.decel(t) / G0);
    let a_range = range_of(
        accel.iter().flat_map(|l| l.points.iter().map(|q| q.1)),
        true,
        0.08,
    );
    let dv = lines(&|p, t| p.delta_v(t));
    let dv_range = range_of(
        dv.iter().flat_map(|l| l.points.iter().map(|q| q.1)),
        true,
        0.08,
    );
    let c_max = v[0]
        .clearances
        .iter()
        .map(|c| c.clearance_m)
        .fold(0.0, f64::max);
    let mut travel = chart(
        "occupant travel (mm)",
        lines(&|p, t| p.sled_displacement(t) * 1e3),
        (0.0, 1.6 * c_max * 1e3),
    );
    for (i, x) in v.iter().enumerate() {
        for c in &x.clearances {
            if i == 0 {
                travel.horizontal.push(Rule {
                    at: c.clearance_m * 1e3,
                    label: format!("clearance {} mm", Q::Length.text(c.clearance_m)),
                    class: "ref",
                });
            }
            if let Some(r) = c.rttf_s {
                travel.vertical.push(Rule {
                    at: r * 1e3,
                    label: format!("vehicle {} RTTF {} ms", i + 1, Q::Time.text(r)),
                    // The vehicle's own colour (its lines are s0, s1).
                    class: ["v0", "v1"][i],
                });
            }
        }
    }
    // A negative RTTF (too late even at time zero) stays in view.
    let earliest = travel.vertical.iter().map(|r| r.at).fold(0.0, f64::min);
    travel.x.0 = if earliest < 0.0 { earliest - 2.0 } else { 0.0 };
    let _ = write!(
        s,
        "<div class=\"plots\">{}{}{}</div></section>",
        figure(
            "Deceleration of each vehicle",
            &chart("deceleration (g)", accel, a_range),
            "va"
        ),
        figure(
            "Velocity change of each vehicle",
            &chart("dv (m/s)", dv, dv_range),
            "vb"
        ),
        figure(
            "Unbelted occupant travel in each vehicle, to the clearances, with each RTTF",
            &travel,
            "vc"
        )
    );
    page.section(s);
    page.html()
}
