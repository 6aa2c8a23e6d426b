//! The scorecard's scatter (SVG, plotters): fire time against RTTF, one
//! point per event, the diagonal `fire = RTTF` drawn (on time is on or
//! below it), coloured by class. A no-fire event that fired is a cross, a
//! missed must-fire event a triangle on the top edge at its RTTF.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use plotters::prelude::*;

use super::class::Class;
use super::run::EventScore;
use super::verdict::Verdict;

const MUST: RGBColor = RGBColor(200, 30, 30);
const NO: RGBColor = RGBColor(20, 60, 200);
const MAY: RGBColor = RGBColor(220, 140, 0);

fn colour(c: Class) -> RGBColor {
    match c {
        Class::Must => MUST,
        Class::No => NO,
        Class::May => MAY,
    }
}

/// The scatter's axis range, ms (the same on both axes): over what is
/// drawn, the RTTF and fire time of every event that fired and the RTTF of
/// every must-fire event. A no-fire event that did not fire is not drawn,
/// so its "RTTF" (a door slam's can be 221 ms) does not stretch the axes.
pub fn axis_range_ms(scores: &[EventScore]) -> (f64, f64) {
    let ms = |v: f64| v * 1e3;
    let drawn = scores
        .iter()
        .filter(|e| e.fire_s.is_some() || e.class == Class::Must)
        .flat_map(|e| [e.rttf_s, e.fire_s])
        .flatten()
        .map(ms);
    let (lo, hi) = drawn.fold((0.0_f64, 10.0_f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    (lo - 5.0, hi + 10.0)
}

/// Writes `DIR/scorecard.svg`; returns its path.
pub fn write_scatter(dir: &Path, scores: &[EventScore], title: &str) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join("scorecard.svg");
    let ms = |v: f64| v * 1e3;
    let (lo, hi) = axis_range_ms(scores);
    {
        let root = SVGBackend::new(&path, (900, 800)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .caption(title, ("sans-serif", 18))
            .build_cartesian_2d(lo..hi, lo..hi)?;
        chart
            .configure_mesh()
            .x_desc("RTTF, ms from time zero")
            .y_desc("fire time, ms from time zero")
            .draw()?;
        chart
            .draw_series(LineSeries::new([(lo, lo), (hi, hi)], BLACK.stroke_width(1)))?
            .label("fire = RTTF (on time on or below)")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
        for class in Class::ALL {
            let c = colour(class);
            let pts: Vec<(f64, f64)> = scores
                .iter()
                .filter(|e| e.class == class && e.verdict != Verdict::FalseFire)
                .filter_map(|e| Some((ms(e.rttf_s?), ms(e.fire_s?))))
                .collect();
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 5, c.filled())))?
                .label(format!("{class}-fire"))
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
        }
        let false_fires: Vec<(f64, f64)> = scores
            .iter()
            .filter(|e| e.verdict == Verdict::FalseFire)
            .filter_map(|e| Some((ms(e.rttf_s.unwrap_or(lo + 2.0)), ms(e.fire_s?))))
            .collect();
        chart
            .draw_series(
                false_fires
                    .iter()
                    .map(|&p| Cross::new(p, 8, NO.stroke_width(3))),
            )?
            .label("no-fire event that fired")
            .legend(|(x, y)| Cross::new((x + 10, y), 6, NO.stroke_width(3)));
        let misses: Vec<(f64, f64)> = scores
            .iter()
            .filter(|e| e.verdict == Verdict::Missed)
            .map(|e| (e.rttf_s.map_or(lo + 2.0, ms), hi - 3.0))
            .collect();
        chart
            .draw_series(
                misses
                    .iter()
                    .map(|&p| TriangleMarker::new(p, 8, MUST.stroke_width(2))),
            )?
            .label("must-fire missed (at its RTTF)")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, MUST.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(path)
}
