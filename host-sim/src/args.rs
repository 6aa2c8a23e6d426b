//! The argument groups several subcommands share, declared once and
//! flattened into each command's own `#[derive(Args)]` struct
//! (`commands/*.rs`). Defaults come from the core's constants.
//!
//! | group | options | used by |
//! |---|---|---|
//! | [`CriterionArgs`] | `--clearance` (repeatable), `--inflation` | every command that computes an RTTF |
//! | [`FilterArgs`] | `--cfc` | every command that reads a record, the scorecard |
//! | [`RecordArgs`] | `--cfc`, `--v0`, `--channel`, `--vehicle`, `--keep-padding`, `--remove-bias` | every command that reads a record |
//! | [`FireArgs`] | `--fire-at`, `--fire-gate` | `evaluate`, `check`, `batch`, `replay` |
//! | [`OccupantArgs`] | `--occupant` | every command that evaluates a record for its RTTF (through `EvalArgs` and `ScorecardArgs`) |
//! | [`EvalArgs`] | all of the above | `evaluate`, `check`, `batch`, `replay`, `report` |
//! | [`ScorecardArgs`] | the matrix, class rules, perturbations, criterion, filter, occupant, tolerance, format, plot | `score`, `calibrate` |
//!
//! The clearance count is not checked here: the core's configuration check
//! is the one validator, and its error names the file.

use std::path::PathBuf;

use clap::Args;
use rttf_core::config::{DEFAULT_CLEARANCE_M, DEFAULT_FIRE_GATE_MPS, DEFAULT_INFLATION_S};
use rttf_core::models::ModelKind;

use crate::evaluate::{EvalOptions, EvalPlan};
use crate::filter::{CfcFilter, parse_cfc};
use crate::occupant_spec::OccupantSpec;
use crate::quantity::{Duration, Length, Speed};
use crate::report::OutputFormat;

/// The RTTF criterion: clearances and the bag's inflation time.
#[derive(Debug, Clone, Args)]
pub struct CriterionArgs {
    /// Clearance (free travel to the deployed bag); repeat for several.
    #[arg(long = "clearance", value_name = "LEN",
          default_values_t = [Length(f64::from(DEFAULT_CLEARANCE_M))])]
    pub clearances: Vec<Length>,
    /// Bag inflation time.
    #[arg(long, value_name = "DUR", default_value_t = Duration(f64::from(DEFAULT_INFLATION_S)))]
    pub inflation: Duration,
}

impl CriterionArgs {
    /// Clearances, m.
    pub fn clearances_m(&self) -> Vec<f64> {
        self.clearances.iter().map(|c| c.si()).collect()
    }
}

/// The CFC filter applied to a record before evaluation.
#[derive(Debug, Clone, Args)]
pub struct FilterArgs {
    /// CFC filter before evaluation: 60, 180, 600, 1000 (the classes SAE
    /// J211-1 defines; another frequency in Hz is filtered with a warning),
    /// `iso:180` for the ISO 6487 variant, or `none`.
    #[arg(long, value_name = "CLASS", default_value = "none", value_parser = parse_cfc_arg)]
    pub cfc: CfcChoice,
}

/// How a record is read and prepared: filter, impact speed, channel,
/// vehicle, padding, bias.
#[derive(Debug, Clone, Args)]
pub struct RecordArgs {
    /// The filter.
    #[command(flatten)]
    pub filter: FilterArgs,
    /// Impact speed (default: the file's, else the largest velocity change).
    #[arg(long, value_name = "SPEED")]
    pub v0: Option<Speed>,
    /// Channel: ISO-MME channel code pattern, EV5 curve number or words,
    /// CSV column.
    #[arg(long, value_name = "CODE")]
    pub channel: Option<String>,
    /// Vehicle of a test with several (EV5 `VEHNO`, ISO-MME test object):
    /// a number (default 1), or `all` for each vehicle as its own result.
    #[arg(long, value_name = "N|all", value_parser = parse_vehicle)]
    pub vehicle: Option<VehicleArg>,
    /// Keep trailing zero padding (NHTSA files) instead of cutting it.
    #[arg(long)]
    pub keep_padding: bool,
    /// Subtract the mean of the pre-trigger samples first.
    #[arg(long)]
    pub remove_bias: bool,
}

/// The fire time judged against the RTTF, and the reference predictor's
/// gate.
#[derive(Debug, Clone, Args)]
pub struct FireArgs {
    /// The sensing algorithm's fire time, for its timing margin.
    #[arg(long, value_name = "DUR")]
    pub fire_at: Option<Duration>,
    /// The reference predictor's velocity-change gate.
    #[arg(long, value_name = "SPEED", default_value_t = Speed(f64::from(DEFAULT_FIRE_GATE_MPS)))]
    pub fire_gate: Speed,
}

/// The occupant whose travel gives the requirement.
#[derive(Debug, Clone, Args)]
pub struct OccupantArgs {
    /// The occupant: `unbelted` (free flight), or
    /// `belted:slack=LEN,frequency=FREQ[,damping=Z]` (e.g.
    /// `belted:slack=5mm,frequency=7.8Hz`), or
    /// `dummy:driver|passenger[:chest|pelvis|head]` (identified from the
    /// test's dummy).
    #[arg(long, value_name = "SPEC", default_value = "unbelted",
          value_parser = parse_occupant_arg)]
    pub occupant: OccupantSpec,
}

fn parse_occupant_arg(s: &str) -> Result<OccupantSpec, String> {
    s.parse()
}

/// Everything a file command (`evaluate`, `check`, `batch`, `replay`,
/// `report`) evaluates with.
#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    /// Clearances and inflation time.
    #[command(flatten)]
    pub criterion: CriterionArgs,
    /// The occupant.
    #[command(flatten)]
    pub occupant: OccupantArgs,
    /// How the record is read.
    #[command(flatten)]
    pub record: RecordArgs,
    /// The fire time and gate.
    #[command(flatten)]
    pub fire: FireArgs,
}

impl EvalArgs {
    /// The plan of a file command.
    pub fn plan(&self) -> EvalPlan {
        let mut plan = self.record.plan(Some(&self.criterion), Some(&self.fire));
        plan.options.occupant = self.occupant.occupant;
        plan
    }
}

impl RecordArgs {
    /// The plan every file command takes: the evaluation options, the
    /// reader options, and whether each vehicle of a test is its own
    /// result; what a command does not take keeps [`EvalOptions`]'s
    /// default.
    pub fn plan(&self, criterion: Option<&CriterionArgs>, fire: Option<&FireArgs>) -> EvalPlan {
        let defaults = EvalOptions::default();
        EvalPlan {
            options: EvalOptions {
                clearances_m: criterion.map_or(defaults.clearances_m, CriterionArgs::clearances_m),
                inflation_s: criterion.map_or(defaults.inflation_s, |c| c.inflation.si()),
                cfc: self.filter.cfc.0,
                v0_mps: self.v0.map(Speed::si),
                remove_bias: self.remove_bias,
                fire_at_s: fire.and_then(|f| f.fire_at).map(Duration::si),
                fire_gate_mps: fire.map_or(defaults.fire_gate_mps, |f| f.fire_gate.si()),
                occupant: defaults.occupant,
            },
            read: self.read_options(),
            every_vehicle: self.vehicle == Some(VehicleArg::All),
        }
    }

    /// The options given that say how to read a file (all but `--v0`), as
    /// flags: what a command without a file would not use.
    pub fn reading_flags(&self) -> Vec<&'static str> {
        let given = [
            (self.filter.cfc.0.is_some(), "--cfc"),
            (self.channel.is_some(), "--channel"),
            (self.vehicle.is_some(), "--vehicle"),
            (self.keep_padding, "--keep-padding"),
            (self.remove_bias, "--remove-bias"),
        ];
        given.iter().filter(|g| g.0).map(|g| g.1).collect()
    }

    /// Refuses `--vehicle all` for a command that reads one record.
    pub fn one_vehicle(&self, command: &str) -> anyhow::Result<()> {
        if self.vehicle == Some(VehicleArg::All) {
            anyhow::bail!("{command} reads one record: give --vehicle N, not all");
        }
        Ok(())
    }

    /// The reader options (for `--vehicle all`, those of vehicle 1: see
    /// [`EvalPlan::jobs`]).
    pub fn read_options(&self) -> crate::input::ReadOptions {
        crate::input::ReadOptions {
            channel: self.channel.clone(),
            vehicle: match self.vehicle {
                Some(VehicleArg::One(n)) => Some(n),
                _ => None,
            },
            keep_padding: self.keep_padding,
        }
    }
}

/// The matrix and the options `score` and `calibrate` share.
#[derive(Debug, Clone, Args)]
pub struct ScorecardArgs {
    /// The matrix: a CSV with columns file, mode, impact_speed_mps and
    /// optionally class and fire_s.
    pub matrix: PathBuf,
    /// Events with no class at or below this impact speed are no-fire.
    #[arg(long, value_name = "SPEED")]
    pub no_fire_below: Option<Speed>,
    /// Events with no class at or above this impact speed are must-fire.
    #[arg(long, value_name = "SPEED")]
    pub must_fire_above: Option<Speed>,
    /// Repeat every event under perturbations and score its worst case,
    /// e.g. `gain=0.9..1.1,noise=0.5g,seeds=10` (keys: gain, offset, noise,
    /// rate, saturation, drop, wake, seeds, seed); repeatable.
    #[arg(long = "perturb", value_name = "SPEC")]
    pub perturb: Vec<String>,
    /// Clearance (one: a scorecard judges one RTTF per event) and
    /// inflation time.
    #[command(flatten)]
    pub criterion: CriterionArgs,
    /// CFC filter before evaluation (as for `evaluate`).
    #[command(flatten)]
    pub filter: FilterArgs,
    /// The occupant whose requirement each event is judged by.
    #[command(flatten)]
    pub occupant: OccupantArgs,
    /// A must-fire event is on time up to this long after its RTTF.
    #[arg(long, value_name = "DUR", default_value = "0ms")]
    pub tolerance: Duration,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    pub format: FormatArg,
    /// Write the scatter of fire time against RTTF as DIR/scorecard.svg.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Write the scorecard's HTML review report (one self-contained page).
    #[arg(long, value_name = "OUT.html")]
    pub html: Option<PathBuf>,
}

impl ScorecardArgs {
    /// The scoring options.
    pub fn options(&self) -> anyhow::Result<crate::scorecard::ScoreOptions> {
        let perturbations =
            crate::scorecard::perturb::expand(&self.perturb).map_err(|e| anyhow::anyhow!(e))?;
        let tolerance = self.tolerance.si();
        if !(tolerance >= 0.0) {
            anyhow::bail!("--tolerance must not be negative");
        }
        if self.criterion.clearances.len() > 1 {
            anyhow::bail!(
                "--clearance given {} times: a scorecard judges one RTTF per event, give one clearance",
                self.criterion.clearances.len()
            );
        }
        Ok(crate::scorecard::ScoreOptions {
            clearance_m: self
                .criterion
                .clearances
                .first()
                .map_or(f64::from(DEFAULT_CLEARANCE_M), |c| c.si()),
            inflation_s: self.criterion.inflation.si(),
            cfc: self.filter.cfc.0,
            tolerance_s: tolerance,
            rules: crate::scorecard::ClassRules {
                no_fire_below_mps: self.no_fire_below.map(Speed::si),
                must_fire_above_mps: self.must_fire_above.map(Speed::si),
            },
            perturbations,
            occupant: self.occupant.occupant,
        })
    }
}

/// Parses `--algorithm NAME[:k=v,...]`.
pub fn parse_algorithm_arg(s: &str) -> Result<rttf_core::sensing::Algorithm, String> {
    crate::scorecard::parse_algorithm(s).map_err(|e| e.to_string())
}

/// `--format` of a command that writes text, JSON and CSV: the command
/// line's face of [`OutputFormat`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// A readable table.
    Text,
    /// One JSON object per line.
    Json,
    /// CSV.
    Csv,
}

impl From<FormatArg> for OutputFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Text => OutputFormat::Text,
            FormatArg::Json => OutputFormat::Json,
            FormatArg::Csv => OutputFormat::Csv,
        }
    }
}

/// `--format` of a command that writes text and JSON only (CSV is refused
/// by the command line, not printed as text).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TextOrJson {
    /// A readable table.
    Text,
    /// JSON.
    Json,
}

impl From<TextOrJson> for OutputFormat {
    fn from(f: TextOrJson) -> Self {
        match f {
            TextOrJson::Text => OutputFormat::Text,
            TextOrJson::Json => OutputFormat::Json,
        }
    }
}

/// A parsed `--vehicle` value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleArg {
    /// One vehicle, numbered from 1.
    One(u32),
    /// Every vehicle of the test.
    All,
}

fn parse_vehicle(s: &str) -> Result<VehicleArg, String> {
    if s.eq_ignore_ascii_case("all") {
        return Ok(VehicleArg::All);
    }
    match s.parse::<u32>() {
        Ok(n) if n >= 1 => Ok(VehicleArg::One(n)),
        _ => Err(format!("{s:?}: a vehicle number from 1, or `all`")),
    }
}

/// A parsed `--cfc` value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CfcChoice(pub Option<CfcFilter>);

fn parse_cfc_arg(s: &str) -> Result<CfcChoice, String> {
    parse_cfc(s).map(CfcChoice)
}

/// Parses a model name (`--model`).
pub fn parse_model(s: &str) -> Result<ModelKind, String> {
    ModelKind::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = ModelKind::ALL
            .iter()
            .chain(&ModelKind::IMPACT)
            .map(|k| k.name())
            .collect();
        format!("unknown model {s:?}: one of {}", names.join(", "))
    })
}
