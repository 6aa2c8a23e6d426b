//! Prints the reference predictor's timing table (docs/core.md): for every pulse
//! family, how late its fire-required flag comes against the true RTTF over
//! the grid of velocity changes, durations and clearances.
//!
//! `cargo run --release -p rttf-tests --bin timing-table [-- GATE_MPS...]`
//! (default: the default gate, then 2, 1 and 0 m/s, to show the trade-off).

use rttf_core::models::ModelKind;
use rttf_tests::{GRID_CLEARANCE, GRID_DELTA_V, GRID_DURATION, predictor_case};

fn main() {
    let mut gates: Vec<f32> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    if gates.is_empty() {
        gates = vec![rttf_core::config::DEFAULT_FIRE_GATE_MPS, 2.0, 1.0, 0.0];
    }
    for gate in gates {
        table(gate);
        println!();
    }
}

fn table(gate: f32) {
    println!("Reference predictor, fire gate {gate} m/s, 10 kHz, inflation 30 ms.");
    println!(
        "Lateness = flag time - max(RTTF, 0), ms (negative: early). Grid: dv {:?} m/s, T {:?} ms, clearance {:?} mm.\n",
        GRID_DELTA_V,
        GRID_DURATION.map(|t| t * 1e3),
        GRID_CLEARANCE.map(|c| c * 1e3)
    );
    println!(
        "| family | must-fire cases | flagged within 1 ms | worst late, ms (case) | median, ms | no-fire (dv <= 3.6 m/s) flagged |"
    );
    println!("|---|---|---|---|---|---|");
    for kind in ModelKind::ALL {
        let mut lateness = Vec::new();
        let mut worst: Option<(f64, String)> = None;
        let (mut late, mut nofire_flagged, mut nofire_total, mut missed) = (0, 0, 0, 0);
        for &dv in &GRID_DELTA_V {
            for &t in &GRID_DURATION {
                for &c in &GRID_CLEARANCE {
                    let case = predictor_case(kind, dv, t, c, gate);
                    if dv <= 3.6 + 1e-9 {
                        nofire_total += 1;
                        if case.flag_s.is_some() {
                            nofire_flagged += 1;
                        }
                        continue;
                    }
                    if case.rttf_s.is_none() {
                        continue;
                    }
                    let Some(l) = case.lateness_s() else {
                        missed += 1;
                        continue;
                    };
                    lateness.push(l);
                    if l > 1.0e-3 {
                        late += 1;
                    }
                    if worst.as_ref().is_none_or(|(w, _)| l > *w) {
                        worst = Some((
                            l,
                            format!("dv {dv} m/s, T {:.0} ms, {:.1} mm", t * 1e3, c * 1e3),
                        ));
                    }
                }
            }
        }
        lateness.sort_by(f64::total_cmp);
        let median = lateness
            .get(lateness.len() / 2)
            .copied()
            .unwrap_or(f64::NAN);
        let (w, wcase) = worst.unwrap_or((f64::NAN, String::new()));
        println!(
            "| {kind} | {} | {}{} | {:.2} ({wcase}) | {:.2} | {nofire_flagged} of {nofire_total} |",
            lateness.len() + missed,
            lateness.len() - late,
            if missed > 0 {
                format!(" ({missed} never flagged)")
            } else {
                String::new()
            },
            w * 1e3,
            median * 1e3,
        );
    }
}
