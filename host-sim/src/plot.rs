//! One SVG per evaluated file (plotters): the pulse in g; the velocity
//! change; and the vehicle crush and sled displacement (the barrier and sled
//! views of the same event) with each clearance, time to clearance and RTTF
//! marked, and the closed-form sine and ESW curves fitted to the same `v0`
//! and `c` overlaid.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use rttf_core::models::{Esw, PulseModel, SpringMass};
use rttf_core::units::G0;

use crate::evaluate::{Evaluation, Traces};

const W: u32 = 1000;
const H: u32 = 1100;
const SINE: RGBColor = RGBColor(200, 80, 0);
const ESW: RGBColor = RGBColor(0, 140, 70);
const SLED: RGBColor = RGBColor(20, 60, 200);
const CRUSH: RGBColor = RGBColor(120, 120, 120);

/// The SVG's file name for a result: the file's whole name (extension
/// included, so `v10146.093` and `v10146.094` differ), the channel's first
/// word and the vehicle, made safe, with `.svg`.
fn svg_name(file: &str, channel: &str, vehicle: Option<u32>) -> String {
    let name = Path::new(file)
        .file_name()
        .and_then(|s| s.to_str())
        .unwrap_or("pulse");
    let channel = channel.split_whitespace().next().unwrap_or("");
    let safe = |s: &str| -> String {
        s.chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect()
    };
    let mut out = safe(name);
    if !channel.is_empty() {
        out.push('_');
        out.push_str(&safe(channel));
    }
    match vehicle {
        Some(v) if v > 1 => format!("{out}_vehicle{v}.svg"),
        _ => format!("{out}.svg"),
    }
}

/// The plot paths written by this process: a second result that would
/// take a path already written (the same file name in two folders) gets
/// `-2`, `-3`, ... instead of overwriting the first.
static WRITTEN: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// A path in `dir` for `name` that no earlier plot of this process took.
pub fn unique_path(dir: &Path, name: &str) -> PathBuf {
    let mut written = WRITTEN
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let (stem, ext) = name.rsplit_once('.').unwrap_or((name, "svg"));
    let mut path = dir.join(name);
    let mut k = 2;
    while written.contains(&path) {
        path = dir.join(format!("{stem}-{k}.{ext}"));
        k += 1;
    }
    written.push(path.clone());
    path
}

fn range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = (hi - lo).max(1e-9);
    (lo - pad * span, hi + pad * span)
}

type Area<'b> = DrawingArea<SVGBackend<'b>, plotters::coord::Shift>;
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One panel: time in ms on x, `y_desc` over `lo..hi` on y, with a mesh.
fn panel<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    y_desc: &str,
    x_max: f64,
    (lo, hi): (f64, f64),
) -> anyhow::Result<Chart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .caption(caption, ("sans-serif", 16))
        .build_cartesian_2d(0.0..x_max, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("time, ms")
        .y_desc(y_desc)
        .draw()?;
    Ok(chart)
}

/// The panel's legend box at `position`.
fn legend<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    position: SeriesLabelPosition,
) -> anyhow::Result<()> {
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .position(position)
        .draw()?;
    Ok(())
}

/// A line through `points` in `colour`, `width` px; with a label, in the
/// legend too.
fn line<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    points: impl IntoIterator<Item = (f64, f64)>,
    colour: RGBColor,
    width: u32,
    label: Option<&str>,
) -> anyhow::Result<()> {
    let series = chart.draw_series(LineSeries::new(points, colour.stroke_width(width)))?;
    if let Some(label) = label {
        series
            .label(label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
    }
    Ok(())
}

/// The fitted sine and ESW models' curves `f(model, t in s)` over the
/// times `fine_ms`, in their colours; with `labelled`, in the legend too.
fn overlay<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    models: Option<&(SpringMass, Esw)>,
    fine_ms: &[f64],
    labelled: bool,
    f: impl Fn(&dyn PulseModel, f64) -> f64,
) -> anyhow::Result<()> {
    let Some((sine, esw)) = models else {
        return Ok(());
    };
    let curves: [(&dyn PulseModel, RGBColor, &str); 2] =
        [(sine, SINE, "sine model"), (esw, ESW, "ESW")];
    for (model, colour, name) in curves {
        let points = fine_ms.iter().map(|&t| (t, f(model, t / 1e3)));
        line(chart, points, colour, 1, labelled.then_some(name))?;
    }
    Ok(())
}

/// Writes `DIR/<stem>.svg` and returns its path.
#[allow(clippy::too_many_lines)]
pub fn write_svg(dir: &Path, e: &Evaluation, tr: &Traces) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = unique_path(dir, &svg_name(&e.file, &e.channel, e.vehicle));
    let t_ms: Vec<f64> = tr.t_s.iter().map(|t| t * 1e3).collect();
    let t_end = t_ms.last().copied().unwrap_or(1.0);
    // Plot up to a little past the last time of interest.
    let last_event = e
        .clearances
        .iter()
        .filter_map(|c| c.t_clearance_s)
        .chain(e.t_dynamic_crush_s)
        .reduce(f64::max)
        .unwrap_or(e.t_delta_v_s);
    let x_max = (last_event * 1e3 * 1.5 + 5.0).min(t_end).max(1.0);
    let n = t_ms.iter().take_while(|&&t| t <= x_max).count().max(1);
    let models: Option<(SpringMass, Esw)> = e.dynamic_crush_m.and_then(|c| {
        Some((
            SpringMass::new(e.v0_mps, c).ok()?,
            Esw::new(e.v0_mps, c).ok()?,
        ))
    });
    let fine: Vec<f64> = (0..=400).map(|i| x_max * f64::from(i) / 400.0).collect();

    let root = SVGBackend::new(&path, (W, H)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(50);
    title.titled(
        &format!(
            "{} - v0 {:.2} m/s, dv {:.2} m/s, filter {}",
            e.file, e.v0_mps, e.delta_v_mps, e.filter
        ),
        ("sans-serif", 20),
    )?;
    let panels = body.split_evenly((3, 1));

    // 1. The pulse, g.
    {
        // The fitted models' curves are part of the picture: range over them too.
        let model_g = models.iter().flat_map(|(s, w)| {
            fine.iter()
                .flat_map(move |&t| [-s.decel(t / 1e3) / G0, -w.decel(t / 1e3) / G0])
        });
        // Scaled to the CFC 60 trace (SAE J211 practice) and the models:
        // an unfiltered record's spikes would swamp both; they are clipped.
        let cfc60 = (tr.accel_cfc60_g.len() == tr.accel_g.len()).then_some(&tr.accel_cfc60_g);
        let scale_on = cfc60.unwrap_or(&tr.accel_g);
        let (lo, hi) = range(scale_on[..n].iter().copied().chain(model_g), 0.08);
        let clipped = tr.accel_g[..n].iter().any(|&g| g < lo || g > hi);
        let mut chart = panel(
            &panels[0],
            &if clipped {
                format!(
                    "Vehicle x acceleration (SAE J211: deceleration negative), scaled to CFC 60; the {} trace is clipped (peak {:.1} g)",
                    if e.filter == "none" {
                        "unfiltered"
                    } else {
                        &e.filter
                    },
                    e.peak_decel_mps2 / G0
                )
            } else {
                "Vehicle x acceleration (SAE J211: deceleration negative)".to_string()
            },
            "acceleration, g",
            x_max,
            (lo, hi),
        )?;
        let recorded = t_ms[..n]
            .iter()
            .copied()
            .zip(tr.accel_g[..n].iter().copied().map(|g| g.clamp(lo, hi)));
        let grey = RGBColor(160, 160, 160);
        line(
            &mut chart,
            recorded,
            if cfc60.is_some() { grey } else { BLACK },
            1,
            Some("as evaluated"),
        )?;
        if let Some(f) = cfc60 {
            let filtered = t_ms[..n].iter().copied().zip(f[..n].iter().copied());
            line(&mut chart, filtered, BLACK, 2, Some("CFC 60"))?;
        }
        overlay(&mut chart, models.as_ref(), &fine, true, |m, t| {
            -m.decel(t) / G0
        })?;
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }

    // 2. Velocity change, m/s.
    {
        let (lo, hi) = range(
            tr.delta_v_mps[..n]
                .iter()
                .copied()
                .chain([0.0, e.v0_mps])
                .chain(models.iter().flat_map(|(s, w)| {
                    fine.iter()
                        .flat_map(move |&t| [s.delta_v(t / 1e3), w.delta_v(t / 1e3)])
                })),
            0.08,
        );
        let mut chart = panel(
            &panels[1],
            "Velocity change (occupant speed relative to the vehicle)",
            "dv, m/s",
            x_max,
            (lo, hi),
        )?;
        let streamed = t_ms[..n]
            .iter()
            .copied()
            .zip(tr.delta_v_mps[..n].iter().copied());
        line(&mut chart, streamed, BLACK, 2, Some("streamed"))?;
        let v0 = [(0.0, e.v0_mps), (x_max, e.v0_mps)];
        line(&mut chart, v0, CRUSH, 1, Some("v0"))?;
        overlay(&mut chart, models.as_ref(), &fine, false, |m, t| {
            m.delta_v(t)
        })?;
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }

    // 3. Displacements, mm: sled (occupant travel) and vehicle crush.
    {
        let clear_mm: Vec<f64> = e.clearances.iter().map(|c| c.clearance_m * 1e3).collect();
        // Up to 1.6 times the largest clearance: the region of interest
        // (the free-flight travel grows without bound after it, and the
        // vehicle's crush runs on past the top, clipped).
        let top = clear_mm.iter().copied().fold(0.0, f64::max) * 1.6;
        let (lo, hi) = (0.0, top);
        let mut chart = panel(
            &panels[2],
            "Unbelted occupant travel (sled displacement) and vehicle crush; clearance reached (o), RTTF (|)",
            "displacement, mm",
            x_max,
            (lo, hi),
        )?;
        let t = &t_ms[..n];
        let travel = t.iter().zip(&tr.travel_m[..n]).map(|(&t, &s)| (t, s * 1e3));
        line(&mut chart, travel, SLED, 2, Some("occupant travel s(t)"))?;
        let crush = t.iter().zip(&tr.crush_m[..n]).map(|(&t, &x)| (t, x * 1e3));
        line(&mut chart, crush, CRUSH, 2, Some("vehicle crush x(t)"))?;
        overlay(&mut chart, models.as_ref(), &fine, true, |m, t| {
            m.sled_displacement(t) * 1e3
        })?;
        for (k, c) in e.clearances.iter().enumerate() {
            let y = c.clearance_m * 1e3;
            let row = k as f64;
            chart.draw_series(DashedLineSeries::new(
                [(0.0, y), (x_max, y)],
                6,
                4,
                RED.stroke_width(1),
            ))?;
            chart.draw_series([Text::new(
                format!("{y:.1} mm"),
                (x_max * (0.45 + 0.1 * row), y),
                ("sans-serif", 13).into_font().color(&RED),
            )])?;
            if let Some(t) = c.t_clearance_s {
                chart.draw_series([Circle::new((t * 1e3, y), 5, RED.stroke_width(2))])?;
            }
            if let Some(r) = c.rttf_s {
                let r = r * 1e3;
                line(&mut chart, [(r, lo), (r, hi)], RED, 1, None)?;
                chart.draw_series([Text::new(
                    format!("RTTF {r:.1} ms"),
                    (r + x_max * 0.005, hi - (hi - lo) * (0.05 + 0.07 * row)),
                    ("sans-serif", 13).into_font().color(&RED),
                )])?;
            }
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.clone())
}

/// Colours of the fitted models' curves, in turn: the first nine (the fit
/// plot's nine models beside the record's black) at least 80 apart in RGB
/// (the former palette had two 64 apart).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(0, 0, 128),
    RGBColor(23, 190, 207),
];

/// One panel of the fit plot: caption, y label, the record's values, their
/// scale to the y unit, and a model's value at `t` in the y unit.
type Series<'r> = (
    &'static str,
    &'static str,
    &'r [f64],
    f64,
    fn(&dyn PulseModel, f64) -> f64,
);

/// A panel over `x0..x1` with `x_desc` on x.
fn panel_xy<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    (x_desc, y_desc): (&str, &str),
    (x0, x1): (f64, f64),
    (lo, hi): (f64, f64),
) -> anyhow::Result<Chart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .caption(caption, ("sans-serif", 16))
        .build_cartesian_2d(x0..x1, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()?;
    Ok(chart)
}

/// `rttf-sim fit --plot`: `DIR/<stem>_fit.svg`, the record's `dv` and `s`
/// up to `1.3 tm` with each fit overlaid, and the chapter's normalized view
/// (Figs. 4.9-4.10): `x/c` and `s/c` against `p = t/tc` with `sin p` and
/// `p - sin p`.
pub fn write_fit_svg(
    dir: &Path,
    file: &str,
    r: &crate::fit::Record,
    fits: &[crate::fit::Fit],
    clearances: &[f64],
) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    // `<stem>_fit.svg` (a second file of the same stem gets `-2`, ...).
    let stem = Path::new(file)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("pulse");
    let path = unique_path(dir, &svg_name(stem, "", None).replace(".svg", "_fit.svg"));
    let h = r.period_s;
    let n = ((1.3 * r.tm / h) as usize + 1).min(r.delta_v.len());
    let t_max = (n.max(2) - 1) as f64 * h * 1e3;
    let root = SVGBackend::new(&path, (W, H)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(50);
    title.titled(
        &format!(
            "{file} - v0 {:.2} m/s, C {:.1} mm, tm {:.1} ms, tc/tm {:.3}",
            r.v0,
            r.crush * 1e3,
            r.tm * 1e3,
            r.centroid_ratio()
        ),
        ("sans-serif", 20),
    )?;
    let panels = body.split_evenly((3, 1));
    let t_of = |k: usize| k as f64 * h;
    let series: [Series<'_>; 2] = [
        (
            "Velocity change: record and fits",
            "dv, m/s",
            &r.delta_v,
            1.0,
            |m, t| m.delta_v(t),
        ),
        (
            "Unbelted occupant travel (sled displacement): record and fits",
            "s, mm",
            &r.sled,
            1e3,
            |m, t| m.sled_displacement(t) * 1e3,
        ),
    ];
    for (i, (caption, y_desc, rec, scale, f)) in series.into_iter().enumerate() {
        let model_values = fits
            .iter()
            .flat_map(|fit| (0..n).step_by(10).map(move |k| f(&fit.model, t_of(k))));
        let (lo, hi) = range(rec[..n].iter().map(|v| v * scale).chain(model_values), 0.05);
        let mut chart = panel_xy(
            &panels[i],
            caption,
            ("time, ms", y_desc),
            (0.0, t_max),
            (lo, hi),
        )?;
        let points = (0..n).map(|k| (t_of(k) * 1e3, rec[k] * scale));
        line(&mut chart, points, BLACK, 2, Some("record"))?;
        for (j, fit) in fits.iter().enumerate() {
            let points = (0..n)
                .step_by(5)
                .map(|k| (t_of(k) * 1e3, f(&fit.model, t_of(k))));
            line(
                &mut chart,
                points,
                PALETTE[j % PALETTE.len()],
                1,
                Some(fit.model.kind().name()),
            )?;
        }
        if i == 1 {
            clearance_lines(&mut chart, clearances, t_max, hi)?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    }
    let curve = crate::fit::normalized(r);
    draw_normalized(&panels[2], &[(file.to_string(), curve)])?;
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.clone())
}

/// The clearances (m) as dashed lines across a travel panel in mm up to
/// `t_max` ms, those below `hi` mm: where the RTTF is read off.
fn clearance_lines<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    clearances: &[f64],
    t_max: f64,
    hi: f64,
) -> anyhow::Result<()> {
    for &c in clearances {
        let y = c * 1e3;
        if y > hi {
            continue;
        }
        chart.draw_series(DashedLineSeries::new(
            [(0.0, y), (t_max, y)],
            6,
            4,
            RED.stroke_width(1),
        ))?;
        chart.draw_series([Text::new(
            format!("clearance {y:.1} mm"),
            (t_max * 0.02, y),
            ("sans-serif", 13).into_font().color(&RED),
        )])?;
    }
    Ok(())
}

/// `rttf-sim occupant --plot`: `DIR/<name>_occupant.svg`, the measured
/// travel of the dummy segment relative to the vehicle, the fitted model's
/// and free flight's, with the clearance lines and the fit window's end,
/// up to 1.5 times the window (at most the record).
pub fn write_occupant_svg(
    dir: &Path,
    r: &crate::occupant::OccupantReport,
    tr: &crate::occupant::OccupantTraces,
) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = unique_path(
        dir,
        &svg_name(&r.file, "", None).replace(".svg", "_occupant.svg"),
    );
    let h = tr.period_s;
    let n = ((1.5 * r.until_s / h) as usize + 1)
        .min(tr.measured_m.len())
        .min(tr.model_m.len());
    let t_max = (n.max(2) - 1) as f64 * h * 1e3;
    let root = SVGBackend::new(&path, (W, H / 2)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(50);
    title.titled(
        &format!(
            "{} - {} {}: slack {:.1} mm, {:.2} Hz, damping {:.3}, RMS {:.1} mm",
            Path::new(&r.file)
                .file_name()
                .map_or(r.file.as_str(), |n| n.to_str().unwrap_or("")),
            r.seat,
            r.segment,
            r.slack_m * 1e3,
            r.frequency_hz,
            r.damping,
            r.rms_m * 1e3
        ),
        ("sans-serif", 18),
    )?;
    let mm = |v: &[f64]| -> Vec<(f64, f64)> {
        (0..n).map(|k| (k as f64 * h * 1e3, v[k] * 1e3)).collect()
    };
    let (measured, model) = (mm(&tr.measured_m), mm(&tr.model_m));
    let free: Vec<(f64, f64)> = mm(&tr.free_flight_m);
    let (lo, hi) = range(measured.iter().chain(&model).map(|p| p.1), 0.08);
    let mut chart = panel(
        &body,
        "Occupant travel relative to the vehicle",
        "travel, mm",
        t_max,
        (lo, hi),
    )?;
    line(
        &mut chart,
        measured,
        BLACK,
        2,
        Some("measured (dummy - vehicle)"),
    )?;
    line(&mut chart, model, SLED, 2, Some("restrained model (fit)"))?;
    line(
        &mut chart,
        free.into_iter().filter(|p| p.1 <= hi),
        CRUSH,
        1,
        Some("free flight (unbelted)"),
    )?;
    clearance_lines(
        &mut chart,
        &r.clearances
            .iter()
            .map(|c| c.clearance_m)
            .collect::<Vec<_>>(),
        t_max,
        hi,
    )?;
    let until = r.until_s * 1e3;
    chart.draw_series(DashedLineSeries::new(
        [(until, lo), (until, hi)],
        4,
        4,
        BLACK.stroke_width(1),
    ))?;
    chart.draw_series([Text::new(
        format!("fit window end {until:.1} ms"),
        (until, lo + 0.05 * (hi - lo)),
        ("sans-serif", 13).into_font(),
    )])?;
    legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.clone())
}

/// The normalized view of one or more records, with `sin p`, `p - sin p`.
fn draw_normalized(
    area: &Area<'_>,
    curves: &[(String, Vec<crate::fit::NormalizedPoint>)],
) -> anyhow::Result<()> {
    let p_max = curves
        .iter()
        .filter_map(|(_, c)| c.last().map(|q| q.p))
        .fold(std::f64::consts::FRAC_PI_2, f64::max);
    let mut chart = panel_xy(
        area,
        "Normalized: x/c (upper) and s/c (lower) against p = t/tc; spring-mass sin p, p - sin p (dashed)",
        ("p = t / tc", "x/c, s/c"),
        (0.0, p_max),
        (0.0, 1.1),
    )?;
    let ps: Vec<f64> = (0..=200).map(|i| p_max * f64::from(i) / 200.0).collect();
    chart
        .draw_series(DashedLineSeries::new(
            ps.iter().map(|&p| (p, p.sin())),
            6,
            4,
            BLACK.stroke_width(1),
        ))?
        .label("sin p, p - sin p")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
    chart.draw_series(DashedLineSeries::new(
        ps.iter().map(|&p| (p, p - p.sin())),
        6,
        4,
        BLACK.stroke_width(1),
    ))?;
    for (j, (name, c)) in curves.iter().enumerate() {
        let colour = PALETTE[j % PALETTE.len()];
        let label = Path::new(name)
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or(name);
        line(
            &mut chart,
            c.iter().map(|q| (q.p, q.x_over_c)),
            colour,
            2,
            Some(label),
        )?;
        line(
            &mut chart,
            c.iter().map(|q| (q.p, q.s_over_c)),
            colour,
            2,
            None,
        )?;
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

/// `rttf-sim fit --normalized --plot`: `DIR/normalized.svg`, every file's
/// normalized curves on one chart.
pub fn write_normalized_svg(
    dir: &Path,
    curves: &[(String, Vec<crate::fit::NormalizedPoint>)],
) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join("normalized.svg");
    let root = SVGBackend::new(&path, (W, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    draw_normalized(&root, curves)?;
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.clone())
}

/// A panel's caption, y label and a pulse's value at `t` in the y unit.
type Quantity = (&'static str, &'static str, fn(&dyn PulseModel, f64) -> f64);

/// `rttf-sim v2v --plot`: `DIR/v2v.svg`, each vehicle's pulse (g), velocity
/// change and occupant travel with each clearance and RTTF marked.
pub fn write_v2v_svg(
    dir: &Path,
    pulses: &[rttf_core::models::V2vPulse],
    clearances: &[f64],
    inflation_s: f64,
    what: &str,
) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join("v2v.svg");
    let end = pulses.iter().map(PulseModel::duration).fold(0.0, f64::max);
    let t_max = end * 1.2;
    let ts: Vec<f64> = (0..=600).map(|i| t_max * f64::from(i) / 600.0).collect();
    let root = SVGBackend::new(&path, (W, H)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(50);
    title.titled(
        &format!(
            "Two vehicles head-on: {what}; separation {:.1} ms",
            end * 1e3
        ),
        ("sans-serif", 20),
    )?;
    let panels = body.split_evenly((3, 1));
    let quantities: [Quantity; 3] = [
        (
            "Vehicle x acceleration (SAE J211)",
            "acceleration, g",
            |m, t| -m.decel(t) / G0,
        ),
        ("Velocity change", "dv, m/s", |m, t| m.delta_v(t)),
        (
            "Unbelted occupant travel; clearance reached (o), RTTF (|)",
            "s, mm",
            |m, t| m.sled_displacement(t) * 1e3,
        ),
    ];
    let top_mm = clearances.iter().copied().fold(0.0, f64::max) * 2.5e3;
    for (i, (caption, y_desc, q)) in quantities.into_iter().enumerate() {
        let values = pulses
            .iter()
            .flat_map(|p| ts.iter().map(move |&t| q(p, t)))
            .filter(|v| i < 2 || *v <= top_mm);
        let (lo, hi) = range(values.chain([0.0]), 0.05);
        let mut chart = panel_xy(
            &panels[i],
            caption,
            ("time, ms", y_desc),
            (0.0, t_max * 1e3),
            (lo, hi),
        )?;
        for (j, p) in pulses.iter().enumerate() {
            let colour = PALETTE[j % PALETTE.len()];
            let points = ts
                .iter()
                .map(|&t| (t * 1e3, q(p, t)))
                .filter(|(_, v)| i < 2 || *v <= hi);
            line(
                &mut chart,
                points,
                colour,
                2,
                Some(&format!("vehicle {}", j + 1)),
            )?;
            if i == 2 {
                for &c in clearances {
                    if let Some(t) = p.time_to_travel(c) {
                        let y = c * 1e3;
                        chart.draw_series([Circle::new(
                            (t * 1e3, y),
                            5,
                            colour.stroke_width(2),
                        )])?;
                        let r = (t - inflation_s) * 1e3;
                        line(&mut chart, [(r, lo), (r, hi)], colour, 1, None)?;
                        chart.draw_series([Text::new(
                            format!(
                                "vehicle {} RTTF {r:.1} ms ({y:.0} mm at {:.1} ms)",
                                j + 1,
                                t * 1e3
                            ),
                            (
                                r + t_max * 1e3 * 0.005,
                                hi - (hi - lo) * (0.06 + 0.08 * j as f64),
                            ),
                            ("sans-serif", 13).into_font().color(&colour),
                        )])?;
                    }
                }
            }
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.clone())
}
