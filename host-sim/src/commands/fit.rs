//! `rttf-sim fit`: the models fitted to recorded pulses ([`crate::fit`]),
//! each fit's parameters, RMS errors on `dv` and `s` up to `tm` and RTTF
//! beside the record's; `--normalized` the chapter's normalized view
//! (`x/c`, `s/c` against `p = t/tc`) of several tests and how far their
//! curves lie apart; `--plot` the overlays.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use rttf_core::models::{ModelKind, PulseModel};

use crate::args::{CriterionArgs, RecordArgs, TextOrJson, parse_model};
use crate::evaluate::{EvalOptions, EvalPlan};
use crate::fit::{
    FIT_KINDS, FileFit, FitClearance, FitReport, Fitted, NormalizedPoint, fit, normalized,
    normalized_spread, read_record,
};
use crate::rating::Rating;
use crate::report::OutputFormat;

/// The `fit` inputs.
#[derive(Clone, Debug)]
pub struct FitArgs {
    /// Recorded pulse files.
    pub files: Vec<PathBuf>,
    /// Models to fit (empty: all of [`FIT_KINDS`]).
    pub models: Vec<ModelKind>,
    /// Print the normalized view's spread across the files.
    pub normalized: bool,
    /// Folder for the SVG plots.
    pub plot: Option<PathBuf>,
    /// The HTML review report to write.
    pub html: Option<PathBuf>,
    /// Output format.
    pub format: OutputFormat,
}

/// Fits the models to one file.
pub fn fit_file(
    file: &Path,
    read: &crate::input::ReadOptions,
    options: &EvalOptions,
    kinds: &[ModelKind],
) -> anyhow::Result<Fitted> {
    let (record, recorded) = read_record(file, read, options)?;
    let mut fits = Vec::new();
    let mut reports = Vec::new();
    let mut not_fitted = Vec::new();
    let mut warnings: Vec<String> = crate::fit::v0_warning(file, &record).into_iter().collect();
    for &kind in kinds {
        match fit(&record, kind) {
            Ok(f) => {
                if !f.converged {
                    warnings.push(format!(
                        "{}: {kind}: the least squares did not converge; the best point found is reported",
                        file.display()
                    ));
                }
                reports.push(FitReport {
                    model: kind.name(),
                    method: f.method,
                    parameters: crate::fit::parameters(&f.model)
                        .into_iter()
                        .map(|(k, v)| (k.to_string(), serde_json::json!(v)))
                        .collect(),
                    rms_delta_v_mps: f.rms_delta_v_mps,
                    rms_sled_m: f.rms_sled_m,
                    centroid_ratio: f.model.centroid_ratio(),
                    restitution: f.model.restitution(),
                    standard_errors: f
                        .standard_errors
                        .iter()
                        .map(|(k, v)| (k.to_string(), serde_json::json!(v)))
                        .collect(),
                    evaluations: f.evaluations,
                    converged: f.converged,
                    rating: f.rating,
                    clearances: recorded
                        .iter()
                        .map(|&(c, rec)| {
                            let r = f.model.required_time_to_fire(c, options.inflation_s);
                            FitClearance {
                                clearance_m: c,
                                rttf_s: r,
                                error_s: r.zip(rec).map(|(a, b)| a - b),
                            }
                        })
                        .collect(),
                });
                fits.push(f);
            }
            Err(e) => not_fitted.push(e.to_string()),
        }
    }
    Ok(Fitted {
        report: FileFit {
            file: file.display().to_string(),
            v0_mps: record.v0,
            dynamic_crush_m: record.crush,
            t_dynamic_crush_s: record.tm,
            v0_source: record.v0_source,
            v0_guessed: record.v0_source.is_guess(),
            centroid_ratio: record.centroid_ratio(),
            restitution: record.restitution,
            warnings,
            recorded,
            fits: reports,
            not_fitted,
        },
        record,
        fits,
    })
}

/// `rttf-sim fit` options.
#[derive(Debug, clap::Args)]
pub struct FitCli {
    /// Recorded pulse files (several tests of one vehicle for
    /// `--normalized`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Model to fit; repeat for several (default: sine, esw, tesw, kelvin,
    /// maxwell, halfsine, haversine, front-triangle, rear-triangle).
    #[arg(long, value_name = "MODEL", value_parser = parse_model)]
    pub model: Vec<ModelKind>,
    /// The chapter's normalized view: x/c against p = t/tc per file, and
    /// the largest spread between the files' curves.
    #[arg(long)]
    pub normalized: bool,
    /// Write `<stem>_fit.svg` per file (and `normalized.svg`) here.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Write the fits' HTML review report (one self-contained page).
    #[arg(long, value_name = "OUT.html")]
    pub html: Option<PathBuf>,
    /// Clearances and inflation time.
    #[command(flatten)]
    pub criterion: CriterionArgs,
    /// How each record is read (v0, channel, filter, ...).
    #[command(flatten)]
    pub record: RecordArgs,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = TextOrJson::Text)]
    pub format: TextOrJson,
}

impl FitCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let plan = self.record.plan(Some(&self.criterion), None);
        run(
            &FitArgs {
                files: self.files,
                models: self.model,
                normalized: self.normalized,
                plot: self.plot,
                html: self.html,
                format: self.format.into(),
            },
            &plan,
        )
    }
}

/// Runs `fit`; exit 2 when a file cannot be read or fitted.
pub fn run(args: &FitArgs, plan: &EvalPlan) -> anyhow::Result<ExitCode> {
    let options = plan.options.clone();
    let kinds: &[ModelKind] = if args.models.is_empty() {
        &FIT_KINDS
    } else {
        &args.models
    };
    let mut failed = 0usize;
    let mut curves: Vec<(String, Vec<NormalizedPoint>)> = Vec::new();
    let (mut pages, mut page_failed) = (Vec::new(), Vec::new());
    for (n, (file, read)) in plan.jobs(&args.files).into_iter().enumerate() {
        let result = read
            .map_err(anyhow::Error::from)
            .and_then(|read| fit_file(file, &read, &options, kinds));
        match result {
            Ok(f) => {
                for w in &f.report.warnings {
                    eprintln!("rttf-sim: warning: {w}");
                }
                match args.format {
                    OutputFormat::Json => println!("{}", serde_json::to_string(&f.report)?),
                    OutputFormat::Text | OutputFormat::Csv => {
                        if n > 0 {
                            println!();
                        }
                        print_text(&f.report);
                    }
                }
                if let Some(dir) = &args.plot {
                    let path = crate::plot::write_fit_svg(
                        dir,
                        &f.report.file,
                        &f.record,
                        &f.fits,
                        &plan.options.clearances_m,
                    )?;
                    eprintln!("rttf-sim: wrote {}", path.display());
                }
                curves.push((f.report.file.clone(), normalized(&f.record)));
                if args.html.is_some() {
                    pages.push(f);
                }
            }
            Err(e) => {
                eprintln!("rttf-sim: {e}");
                page_failed.push((file.display().to_string(), e.to_string()));
                failed += 1;
            }
        }
    }
    if let Some(path) = &args.html {
        let command = crate::review::command_line();
        std::fs::write(
            path,
            crate::review::fit::page(&pages, &page_failed, &command),
        )
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
        eprintln!("rttf-sim: wrote {}", path.display());
    }
    if args.normalized {
        let only: Vec<Vec<NormalizedPoint>> = curves.iter().map(|(_, c)| c.clone()).collect();
        let spread = normalized_spread(&only);
        match args.format {
            OutputFormat::Json => println!(
                "{}",
                serde_json::json!({
                    "normalized": {
                        "files": curves.iter().map(|(f, _)| f).collect::<Vec<_>>(),
                        "x_over_c_spread": spread,
                        "x_over_c_at_p1": curves.iter()
                            .map(|(_, c)| crate::fit::x_over_c_at(c, 1.0))
                            .collect::<Vec<_>>(),
                    }
                })
            ),
            OutputFormat::Text | OutputFormat::Csv => {
                println!();
                println!(
                    "normalized view (x/c and s/c against p = t/tc; spring-mass: sin p, p - sin p):"
                );
                for (file, c) in &curves {
                    let at = |p: f64| {
                        crate::fit::x_over_c_at(c, p).map_or("-".into(), |x| format!("{x:.3}"))
                    };
                    println!(
                        "  {file}: x/c at p = 0.5, 1.0, 1.5: {}, {}, {} (sin p: 0.479, 0.841, 0.997)",
                        at(0.5),
                        at(1.0),
                        at(1.5)
                    );
                }
                match spread {
                    Some(s) => println!(
                        "  largest spread of x/c between the curves: {s:.4} (0 when the structure is speed invariant)"
                    ),
                    None => {
                        println!("  (give several tests of one vehicle to compare their curves)");
                    }
                }
            }
        }
        if let Some(dir) = &args.plot {
            let path = crate::plot::write_normalized_svg(dir, &curves)?;
            eprintln!("rttf-sim: wrote {}", path.display());
        }
    }
    if failed > 0 {
        Ok(ExitCode::from(2))
    } else {
        Ok(ExitCode::SUCCESS)
    }
}

/// One parameter's value in the text table (`z 0.2835`, `f 2.840 Hz`).
fn parameter_text(k: &str, v: f64) -> String {
    match k {
        "damping_ratio" => format!("z {v:.4}"),
        "frequency_hz" => format!("f {v:.3} Hz"),
        "omega_rad_s" => format!("w {v:.2} rad/s"),
        "level_mps2" => format!("A {:.1} g", v / rttf_core::units::G0),
        "d0_mps2" => format!("d0 {:.1} g", v / rttf_core::units::G0),
        "d1_mps2" => format!("d1 {:.1} g", v / rttf_core::units::G0),
        "ratio" => format!("r {v:.3}"),
        "delta_v_mps" => format!("dv {v:.2} m/s"),
        "duration_s" => format!("T {:.2} ms", v * 1e3),
        "k1_n_per_m" => format!("k1/m {v:.1} 1/s^2"),
        "k2_n_per_m" => format!("k2/m {v:.1} 1/s^2"),
        "damper_n_s_per_m" => format!("c/m {v:.3} 1/s"),
        _ => format!("{k} {}", crate::quantity::readable(v)),
    }
}

/// A standard error in the parameter's text unit (`0.0012`, `0.004 Hz`;
/// `k1/m -` where there is none).
fn error_text(k: &str, v: Option<f64>) -> String {
    let t = parameter_text(k, v.unwrap_or(0.0));
    match (t.split_once(' '), v) {
        // Keep the unit, drop the symbol: "f 0.004 Hz" -> "0.004 Hz".
        (Some((_, rest)), Some(_)) => rest.to_string(),
        (Some((symbol, _)), None) => format!("{symbol} -"),
        (None, _) => t,
    }
}

/// The text table's order of parameters (JSON objects are sorted by key).
const TEXT_ORDER: [&str; 12] = [
    "omega_rad_s",
    "level_mps2",
    "d0_mps2",
    "d1_mps2",
    "ratio",
    "damping_ratio",
    "frequency_hz",
    "delta_v_mps",
    "duration_s",
    "k1_n_per_m",
    "k2_n_per_m",
    "damper_n_s_per_m",
];

/// A parameter map's entries in [`TEXT_ORDER`] (`v0_mps` and the fitted
/// standard solid's unit `mass_kg` left out).
fn in_text_order(
    map: &serde_json::Map<String, serde_json::Value>,
) -> impl Iterator<Item = (&'static str, Option<f64>)> + '_ {
    TEXT_ORDER
        .iter()
        .filter_map(move |&k| map.get(k).map(|v| (k, v.as_f64())))
}

/// `0.62 (Z 0.55, P 0.90, M 0.41, S 0.60)`, or `-`.
fn rating_text(r: Option<&Rating>) -> String {
    r.map_or("-".into(), |r| {
        format!(
            "{:.3} {} (Z {:.3}, P {:.3}, M {:.3}, S {:.3})",
            r.overall, r.grade, r.corridor, r.phase, r.magnitude, r.slope
        )
    })
}

fn print_text(r: &FileFit) {
    println!(
        "{}: v0 {:.2} m/s{}, C {:.1} mm, tm {:.2} ms, tc/tm {:.3}, e {:.3}",
        r.file,
        r.v0_mps,
        if r.v0_guessed { " (guessed)" } else { "" },
        r.dynamic_crush_m * 1e3,
        r.t_dynamic_crush_s * 1e3,
        r.centroid_ratio,
        r.restitution
    );
    for (c, rttf) in &r.recorded {
        println!(
            "  recorded RTTF at {:.1} mm: {}",
            c * 1e3,
            rttf.map_or("-".into(), |t| format!("{:.2} ms", t * 1e3))
        );
    }
    println!(
        "  {:<15} {:<48} {:>9} {:>8}  RTTF per clearance (fit - record)",
        "model", "parameters", "RMS dv", "RMS s"
    );
    for f in &r.fits {
        let params: Vec<String> = in_text_order(&f.parameters)
            .map(|(k, v)| parameter_text(k, v.unwrap_or(f64::NAN)))
            .collect();
        let rttf: Vec<String> = f
            .clearances
            .iter()
            .map(|c| match (c.rttf_s, c.error_s) {
                (Some(t), Some(e)) => {
                    // Rounded first, so that a tiny negative error prints +0.00.
                    let e = (e * 1e5).round() / 100.0 + 0.0;
                    format!("{:.2} ms ({e:+.2})", t * 1e3)
                }
                (Some(t), None) => format!("{:.2} ms", t * 1e3),
                _ => "-".into(),
            })
            .collect();
        println!(
            "  {:<15} {:<48} {:>5.3} m/s {:>5.1} mm  {}",
            f.model,
            params.join(", "),
            f.rms_delta_v_mps,
            f.rms_sled_m * 1e3,
            rttf.join(", ")
        );
        if f.method.starts_with("least squares (") || f.method.contains("outside") {
            println!("  {:<15} ({})", "", f.method);
        }
        let errors: Vec<String> = in_text_order(&f.standard_errors)
            .map(|(k, v)| error_text(k, v))
            .collect();
        println!(
            "  {:<15} +/- {}; e {}; ISO 18571 pulse {}, dv {}",
            "",
            errors.join(", "),
            f.restitution.map_or("-".into(), |e| format!("{e:.3}")),
            rating_text(f.rating.pulse.as_ref()),
            rating_text(f.rating.delta_v.as_ref())
        );
    }
    for why in &r.not_fitted {
        println!("  not fitted: {why}");
    }
}
