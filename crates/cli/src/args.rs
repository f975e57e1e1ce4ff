//! Command-line arguments (SPEC §7).
//!
//! Numeric options accept values that begin with '-' (`allow_hyphen_values`), so that a negative
//! number reaches the range check, whose message names the key and the allowed range, instead of
//! clap's "unexpected argument".

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use xwind_solver::{Options, Scenario};

/// xwind — crosswind safety boundaries of high-speed railway vehicles (Xiao et al. 2014 model).
#[derive(Debug, Parser)]
#[command(name = "xwind", version, about, long_about = None, arg_required_else_help = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one crosswind simulation and report the criteria.
    Simulate(SimulateArgs),
    /// Inspect the model.
    #[command(subcommand)]
    Model(ModelCmd),
    /// Measure performance (real-time factor on one thread), printed as JSON.
    Bench(BenchArgs),
    /// Map the critical wind speeds over a (V_T, α_w) grid (resumes from its journal).
    Sweep(SweepArgs),
    /// Merge the shards of a sweep (`sweep --shard K/N`) into its results.
    Merge(MergeArgs),
    /// Rank the criteria of a finished sweep by conservativeness.
    Compare(CompareArgs),
    /// (Re)draw the figures of simulation, sweep or study directories.
    Plot(PlotArgs),
    /// Run the paper's studies (Figs. 6–13) into results/paper/ and compare with its findings.
    Reproduce(ReproduceArgs),
    /// Print a shell completion script (e.g. `xwind completions bash > ~/.local/share/bash-completion/completions/xwind`).
    Completions(CompletionsArgs),
    /// EN 14067-6 characteristic wind curves (`--method quasi-static`).
    Cwc(CwcArgs),
    /// Speed restrictions per band of wind speed and direction from finished sweeps.
    Restrict(RestrictArgs),
    /// A self-contained report.html of a results directory (figures, tables, flags, links).
    Report(ReportArgs),
    /// Tidy exports of results for pandas, R or Matlab.
    #[command(subcommand)]
    Export(ExportCmd),
}

/// `xwind completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// `xwind cwc`.
#[derive(Debug, Args)]
pub struct CwcArgs {
    /// Method: `quasi-static`, the static balance of car body and bogies (milliseconds per point).
    #[arg(long, value_enum)]
    pub method: CwcMethod,
    /// Model file (JSON, as printed by `xwind model show`).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Vehicle speeds V_T, km/h, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [250.0, 300.0, 360.0])]
    pub speeds_kmh: Vec<f64>,
    /// Wind attack angles α_w, degrees, comma-separated (90 = from the left).
    #[arg(long, value_delimiter = ',', default_values_t = [90.0])]
    pub angles_deg: Vec<f64>,
    /// Uncompensated lateral acceleration a_q toward leeward, m/s² (0: tangent track).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub aq_ms2: f64,
    /// Limit of the running-gear unloading ΔQ/Q0 (EN 14067-6: 0.9).
    #[arg(long, default_value_t = 0.9)]
    pub limit: f64,
    /// Largest wind speed searched, m/s.
    #[arg(long, default_value_t = 60.0)]
    pub u_max_ms: f64,
    /// Write cwc_quasi_static.csv and manifest.json into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `xwind cwc --method`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum CwcMethod {
    /// EN 14067-6's quasi-static method.
    QuasiStatic,
}

/// `xwind export …`.
#[derive(Debug, Subcommand)]
pub enum ExportCmd {
    /// boundaries.csv: one row per grid point × criterion, with a status column.
    Boundaries(ExportArgs),
    /// cwc.csv: the characteristic wind curves of sweeps (gusts: ū and û; turbulent: median, 5 %
    /// and 95 % over the seeds) and of `xwind cwc --method quasi-static`, one row per point.
    Cwc(ExportCwcArgs),
}

/// `xwind export cwc`.
#[derive(Debug, Args)]
pub struct ExportCwcArgs {
    /// Results directories: sweeps (boundaries.json or seeds.json) and `xwind cwc --out` folders.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Criterion (default: each sweep's boundary criterion).
    #[arg(long)]
    pub criterion: Option<String>,
    /// Output file (default: cwc.csv in the first directory); the figure is written beside it
    /// with the extension .svg.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write the figure in the paper style (`*_paper.svg`, 85 mm, fonts 7–9 pt).
    #[arg(long = "paper")]
    pub style_paper: bool,
}

/// `xwind export boundaries`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Results directory of a sweep (holding boundaries.json); boundaries.csv is written there.
    pub dir: PathBuf,
}

/// `xwind restrict`.
#[derive(Debug, Args)]
pub struct RestrictArgs {
    /// Results directories of finished sweeps (each holding boundaries.json); with several (one
    /// per track case, say) the lowest limit of all counts.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Margin M: the boundary must stay at least this far above the measured wind, m/s (0 … 100).
    #[arg(long, default_value_t = 0.0)]
    pub margin_ms: f64,
    /// Boundary kept above the wind: B_W (default), B_D or a criterion key (e.g. axle_sum).
    #[arg(long, default_value = "B_W")]
    pub criterion: String,
    /// Permitted-speed steps, km/h, strictly decreasing (0 = stop).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "350,300,250,200,160,120,0"
    )]
    pub speed_steps: Vec<f64>,
    /// Edges of the wind-direction bands, degrees (default: every pair of neighbouring grid
    /// angles; e.g. 60,90,120 for the bands 60–90° and 90–120°; one value: that angle alone).
    #[arg(long, value_delimiter = ',')]
    pub angle_bands: Option<Vec<f64>>,
    /// Directory for restrict.csv, restrict.md, restrict.json and restrict.svg (default: the
    /// first DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `xwind reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Coarse version (3 grid values per axis, 1 m/s tolerance) into results/paper-quick/.
    #[arg(long)]
    pub quick: bool,
    /// Output directory (default results/paper or results/paper-quick).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads: 0 = one per CPU (default), at most 4 per CPU.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0)]
    pub jobs: usize,
    /// Start every sweep over instead of resuming.
    #[arg(long)]
    pub fresh: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
    /// Run nothing: rewrite FINDINGS.md, findings.json and REPORT.md from the files of a
    /// finished reproduce directory.
    #[arg(long)]
    pub report_only: bool,
}

/// `xwind plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Directories: a simulation (`simulate --out`), a folder of simulations (overlaid), a sweep
    /// or a study.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Layout: `screen` (1000 px, title, caption) or `paper` (adds `*_paper.svg`: 85 mm wide,
    /// fonts 7–9 pt, no title or caption; Fig. 12a/12b).
    #[arg(long, value_enum, default_value = "screen")]
    pub style: StyleArg,
    /// Wind axis of Fig. 12 and Fig. 13: `data` (to just above the highest U_cr found) or
    /// `search` (the whole search range up to U_max).
    #[arg(long, value_enum, default_value = "data")]
    pub wind_axis: WindAxisArg,
}

/// `--style` of `xwind plot`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum StyleArg {
    /// For the screen and reports.
    Screen,
    /// A journal's single column.
    Paper,
}

/// `--wind-axis` of `xwind plot`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum WindAxisArg {
    /// Scaled to the data.
    Data,
    /// The search range.
    Search,
}

/// `xwind sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep definition file (JSON; see sweeps/README.md).
    pub file: PathBuf,
    /// Worker threads: 0 = one per CPU (default), at most 4 per CPU.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0)]
    pub jobs: usize,
    /// Start over: move an existing journal aside instead of resuming it.
    #[arg(long, conflicts_with = "repair")]
    pub fresh: bool,
    /// Repair a damaged journal before resuming: damaged lines are moved to
    /// journal.damaged.jsonl, every valid record is kept.
    #[arg(long)]
    pub repair: bool,
    /// Results directory (default: `results/<name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Do not draw the figures at the end.
    #[arg(long)]
    pub no_plot: bool,
    /// No progress at all (without it: bars on a terminal, plain lines in a log file).
    #[arg(long)]
    pub quiet: bool,
    /// Run only shard K of N of the grid (e.g. `2/3`: the second third of its points), into
    /// `<out>/shards/K-of-N/`; `xwind merge <out>` then writes the sweep's results
    /// (scripts/slurm/README.md).
    #[arg(long, value_name = "K/N", conflicts_with = "shard_from_env")]
    pub shard: Option<String>,
    /// The shard of a Slurm array task: K = SLURM_ARRAY_TASK_ID (arrays 1-N), N =
    /// XWIND_SHARD_COUNT if set, else the array's size.
    #[arg(long)]
    pub shard_from_env: bool,
    /// Only validate the file and print the grid size and an estimate of the runs and the wall
    /// time; run nothing.
    #[arg(long, conflicts_with_all = ["fresh", "repair"])]
    pub check: bool,
}

/// `xwind merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Results directory of a sharded sweep (the `--out` of its shards; holding shards/K-of-N/).
    pub dir: PathBuf,
    /// Do not draw the figures.
    #[arg(long)]
    pub no_plot: bool,
}

/// `xwind report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Results directories (a sweep, a study, a set of runs); each gets its own report.html.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
}

/// `xwind compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Results directory of a sweep (holding boundaries.json).
    pub dir: PathBuf,
    /// A second sweep of the same grid to show beside the first (e.g. the same sweep with
    /// `criteria.filter`): mean and smallest U_cr of both and their differences, printed and
    /// written to `compare_against.md` in DIR.
    #[arg(long)]
    pub against: Option<PathBuf>,
}

/// Wind scenario on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum WindKindArg {
    /// The paper's steady wind with the ramp-in of Eq. 26.
    Steady,
    /// EN 14067-6's "Chinese hat" gust (constants recalled, flagged).
    ChineseHat,
    /// The double-exponential gust of Chinese practice (constants recalled, flagged).
    DoubleExponential,
    /// Seeded turbulence (von Kármán, Davenport; constants recalled, flagged); see --seed.
    Turbulent,
}

impl From<WindKindArg> for xwind_solver::WindScenario {
    fn from(k: WindKindArg) -> Self {
        match k {
            WindKindArg::Steady => xwind_solver::WindScenario::Steady,
            WindKindArg::ChineseHat => {
                xwind_solver::WindScenario::ChineseHat(xwind_solver::ChineseHat::default())
            }
            WindKindArg::DoubleExponential => xwind_solver::WindScenario::DoubleExponential(
                xwind_solver::DoubleExponential::default(),
            ),
            WindKindArg::Turbulent => {
                xwind_solver::WindScenario::Turbulent(xwind_solver::Turbulent::default())
            }
        }
    }
}

/// Axis of a wind series.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SeriesAxisArg {
    /// Time after the wind entry, s.
    Time,
    /// Track position from the edge of the wind, m.
    Position,
}

impl From<SeriesAxisArg> for xwind_solver::SeriesAxis {
    fn from(a: SeriesAxisArg) -> Self {
        match a {
            SeriesAxisArg::Time => xwind_solver::SeriesAxis::Time,
            SeriesAxisArg::Position => xwind_solver::SeriesAxis::Position,
        }
    }
}

/// Track kind on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum TrackArg {
    /// Flexible ballasted track (default).
    Ballasted,
    /// Rails fixed in space.
    Rigid,
}

impl From<TrackArg> for xwind_solver::TrackKind {
    fn from(t: TrackArg) -> Self {
        match t {
            TrackArg::Ballasted => xwind_solver::TrackKind::Ballasted,
            TrackArg::Rigid => xwind_solver::TrackKind::Rigid,
        }
    }
}

/// Evaluation of the criteria on the command line (`criteria.filter.kind` of the model).
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum CriteriaFilterArg {
    /// The paper's raw wheel forces of every step (default of the built-in model).
    None,
    /// 20 Hz low-pass of the wheel forces and a 2 m sliding mean of the L/V family (EN 14363
    /// practice, recalled; the model file's `criteria.filter` sets other constants).
    En14363,
}

impl From<CriteriaFilterArg> for xwind_solver::CriteriaFilterKind {
    fn from(k: CriteriaFilterArg) -> Self {
        match k {
            CriteriaFilterArg::None => xwind_solver::CriteriaFilterKind::None,
            CriteriaFilterArg::En14363 => xwind_solver::CriteriaFilterKind::En14363,
        }
    }
}

/// Time integration on the command line (`simulation.integrator`; SPEC §3.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum IntegratorArg {
    /// The paper's explicit two-step method for the whole system (Zhai; the reference, default).
    #[default]
    Zhai,
    /// Vehicle on Zhai's method, track on Newmark's average acceleration method at physical
    /// masses, the contact implicit in the rail (issue 21 stages 1 and 3; not yet accepted as
    /// default).
    NewmarkTrack,
    /// Zhai's method on the track at physical masses (the explicit reference of the
    /// physical-mass model; needs a very small step).
    ZhaiPhysical,
}

impl From<IntegratorArg> for xwind_solver::Integrator {
    fn from(i: IntegratorArg) -> Self {
        match i {
            IntegratorArg::Zhai => xwind_solver::Integrator::Zhai,
            IntegratorArg::NewmarkTrack => xwind_solver::Integrator::NewmarkTrack,
            IntegratorArg::ZhaiPhysical => xwind_solver::Integrator::ZhaiPhysical,
        }
    }
}

/// Channel naming on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ChannelNamesArg {
    /// The paper's: P vertical, Q lateral wheel force (default).
    Paper,
    /// EN 14363's: Q vertical, Y lateral wheel force.
    En14363,
}

impl From<ChannelNamesArg> for xwind_solver::channels::Naming {
    fn from(n: ChannelNamesArg) -> Self {
        match n {
            ChannelNamesArg::Paper => xwind_solver::channels::Naming::Paper,
            ChannelNamesArg::En14363 => xwind_solver::channels::Naming::En14363,
        }
    }
}

/// `xwind simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Vehicle speed V_T, km/h.
    #[arg(long, allow_hyphen_values = true, default_value_t = Scenario::DEFAULT_VEHICLE_SPEED_KMH)]
    pub speed_kmh: f64,
    /// Mean wind speed U, m/s.
    #[arg(long, allow_hyphen_values = true, default_value_t = Scenario::DEFAULT_WIND_SPEED_MS)]
    pub wind_ms: f64,
    /// Wind attack angle α_w, degrees (90 = from the left; 270 = from the right).
    #[arg(long, allow_hyphen_values = true, default_value_t = Scenario::DEFAULT_ATTACK_ANGLE_DEG)]
    pub angle_deg: f64,
    /// Track model (default: the model file's, ballasted for the built-in model).
    #[arg(long, value_enum)]
    pub track: Option<TrackArg>,
    /// Model file (JSON, as printed by `xwind model show`).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Evaluation of the criteria (the model's `criteria.filter.kind`; default: the model's,
    /// raw for the built-in model). Filtered runs report the raw criteria beside the filtered.
    #[arg(long, value_enum)]
    pub criteria_filter: Option<CriteriaFilterArg>,
    /// Wind scenario with its default constants (SPEC §3.7; default: the model's, steady for the
    /// built-in model). For a gust --wind-ms is the peak û. Constants: the model file's `wind`.
    #[arg(long, value_enum, conflicts_with = "wind_series")]
    pub wind_kind: Option<WindKindArg>,
    /// A measured or computed wind: CSV of t_s (or x_m with --series-axis position), speed_ms
    /// and optionally direction_deg (offset from --angle-deg); scaled so its largest speed is
    /// --wind-ms.
    #[arg(long, value_name = "CSV")]
    pub wind_series: Option<PathBuf>,
    /// Seed of a turbulent wind (with --wind-kind turbulent, or a turbulent model file).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Axis of --wind-series: time after the wind entry, or track position from the wind's edge.
    #[arg(long, value_enum, default_value = "time", requires = "wind_series")]
    pub series_axis: SeriesAxisArg,
    /// Simulated time after the wind entry, s.
    #[arg(long, allow_hyphen_values = true, default_value_t = Scenario::DEFAULT_DURATION_S)]
    pub duration_s: f64,
    /// Time at which the car body enters the wind, s.
    #[arg(long, allow_hyphen_values = true, default_value_t = Scenario::DEFAULT_WIND_ENTRY_S)]
    pub wind_entry_s: f64,
    /// Time step, s, or `auto` [default: 1e-4 where the model's explicit stability limit allows
    /// it, else the largest 1e-4/n below the limit (low speeds on the ballasted track)]. `auto`:
    /// the largest step the evaluation's accuracy allows (5e-4 s on the rigid track with
    /// `--criteria-filter en14363`, else the default; measured in the solver's `step` module).
    /// A given step beyond the limit is refused.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_step)]
    pub dt_s: Option<StepArg>,
    /// Time integration: the paper's explicit method (the reference) or the track implicit.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Zhai)]
    pub integrator: IntegratorArg,
    /// Write history.csv and summary.json into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Keep running after a derailment (for plotting the whole event).
    #[arg(long)]
    pub keep_running: bool,
    /// Names of the wheel-force columns in history.csv: the paper's (P vertical, Q lateral) or
    /// EN 14363's (Q vertical, Y lateral).
    #[arg(long, value_enum, default_value_t = ChannelNamesArg::Paper)]
    pub channel_names: ChannelNamesArg,
    /// History sampling interval with --out, s.
    #[arg(long, allow_hyphen_values = true, default_value_t = Options::DEFAULT_HISTORY_INTERVAL_S)]
    pub history_interval_s: f64,
    /// Window N of the summary's steady block, s: averages over the last N and the N before
    /// (settled when they agree within --steady-tolerance).
    #[arg(long, allow_hyphen_values = true, default_value_t = Options::DEFAULT_STEADY_WINDOW_S)]
    pub steady_window_s: f64,
    /// Relative tolerance of the steady block's settled rule.
    #[arg(long, allow_hyphen_values = true, default_value_t = Options::DEFAULT_STEADY_TOLERANCE)]
    pub steady_tolerance: f64,
}

/// `xwind model …`.
#[derive(Debug, Subcommand)]
pub enum ModelCmd {
    /// Print the resolved model (defaults included) as JSON, to copy and edit.
    Show(ModelShowArgs),
}

/// `xwind model show`.
#[derive(Debug, Args)]
pub struct ModelShowArgs {
    /// Model file to resolve (default: the built-in model).
    #[arg(long)]
    pub model: Option<PathBuf>,
}

/// `xwind bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Simulated time after the wind entry per run, s (default: the full 3 s scenario).
    #[arg(long, allow_hyphen_values = true, default_value_t = Scenario::DEFAULT_DURATION_S)]
    pub duration_s: f64,
    /// Leave out the sweep part (sweeps/quick.json).
    #[arg(long)]
    pub no_sweep: bool,
    /// Runs per track: the real-time factor reported is that of the fastest (the least disturbed
    /// by other work on the machine), the median beside it (1 … 50).
    #[arg(long, allow_hyphen_values = true, default_value_t = 3)]
    pub repeat: u32,
    /// Time integration of the runs.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Zhai)]
    pub integrator: IntegratorArg,
    /// Time step of the runs, s (default: 1e-4).
    #[arg(long, allow_hyphen_values = true, default_value_t = Options::DEFAULT_DT_S)]
    pub dt_s: f64,
}

/// `--dt-s`: a step in seconds or `auto`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepArg {
    /// This step, s.
    Seconds(f64),
    /// The step the evaluation allows (`xwind_solver::step_for_evaluation`).
    Auto,
}

fn parse_step(text: &str) -> Result<StepArg, String> {
    if text == "auto" {
        return Ok(StepArg::Auto);
    }
    text.parse::<f64>()
        .map(StepArg::Seconds)
        .map_err(|_| format!("'{text}' is neither a time step in seconds (e.g. 1e-4) nor 'auto'"))
}
