//! `xwind sweep`: read and validate the sweep file, check every grid speed against the model before
//! any run, then run (or resume) the sweep with progress bars and draw the figures.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use xwind_solver::{Options, Scenario};
use xwind_sweep::{
    journal_header, merge_shards, repair_journal, run_sweep, shard_dir, GridPoint, Observer,
    PointBoundaries, Progress, RunOptions, RunRecord, Shard, SolverSimulator, SweepError,
    SweepFile, SweepMethod, SweepOutput, SweepReport, SweepSpec,
};

use crate::args::{MergeArgs, SweepArgs};
use crate::error::BadInput;
use crate::model_io::load_model;

/// Read a sweep file and resolve its model (a model file is read relative to the sweep file).
pub fn load_spec(path: &Path) -> anyhow::Result<SweepSpec> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| BadInput(format!("cannot read sweep file {}: {e}", path.display())))?;
    let file =
        SweepFile::from_json(&text).map_err(|e| BadInput(format!("{}: {e}", path.display())))?;
    let base = match file.model_file() {
        Some(m) => {
            let p = path.parent().unwrap_or(Path::new(".")).join(m);
            Some(load_model(Some(&p))?)
        }
        None => None,
    };
    SweepSpec::from_file(file, base)
        .map_err(|e| BadInput(format!("{}: {e}", path.display())).into())
}

/// Check the model against every grid speed before any run (time-step stability, profiles, …).
fn preflight(spec: &SweepSpec, path: &Path) -> anyhow::Result<()> {
    for &v in &spec.grid.vehicle_speed_kmh {
        let refused = |e: xwind_solver::InputError| {
            BadInput(format!(
                "{}: at vehicle_speed_kmh {v}: simulation.{e}",
                path.display()
            ))
        };
        let options = Options {
            dt_s: spec.time_step_at(v).map_err(refused)?,
            history_interval_s: None,
            stop_at_derailment: true,
            integrator: spec.simulation.integrator,
            ..Options::default()
        };
        let sc = Scenario {
            vehicle_speed_kmh: v,
            wind_speed_ms: 0.0,
            attack_angle_deg: 90.0,
            wind_entry_s: spec.simulation.wind_entry_s,
            duration_s: spec.simulation.duration_s,
        };
        xwind_solver::preflight(&spec.model, &sc, &options).map_err(refused)?;
    }
    Ok(())
}

/// Progress bars: grid points (with ETA) and a simulation counter; in a batch log (stderr not a
/// terminal, where the bars hide themselves) plain progress lines instead ([`LogLines`]).
struct Bars {
    points: ProgressBar,
    sims: ProgressBar,
    log: Option<LogLines>,
}

/// Plain progress lines for batch logs (a Slurm task's output file): one line every
/// [`LogLines::EVERY`] or every twentieth of the grid points, whichever comes first, and at the end.
struct LogLines {
    start: Instant,
    last: Mutex<Instant>,
    points_step: usize,
}

impl LogLines {
    /// Longest time between two lines.
    const EVERY: Duration = Duration::from_secs(60);

    fn new(points_total: usize) -> LogLines {
        let now = Instant::now();
        LogLines {
            start: now,
            last: Mutex::new(now),
            points_step: (points_total / 20).max(1),
        }
    }

    /// A line, if one is due after a finished point.
    fn point_finished(&self, p: Progress) {
        let now = Instant::now();
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        let due = p.points_done == p.points_total
            || p.points_done.is_multiple_of(self.points_step)
            || now.duration_since(*last) >= Self::EVERY;
        if !due {
            return;
        }
        *last = now;
        let elapsed = now.duration_since(self.start).as_secs_f64();
        let left = if p.points_done > 0 && p.points_done < p.points_total {
            let per_point = elapsed / p.points_done as f64;
            format!(
                ", about {} left",
                clock(per_point * (p.points_total - p.points_done) as f64)
            )
        } else {
            String::new()
        };
        eprintln!(
            "xwind: progress: {}/{} grid points, {} runs ({} from the journal), elapsed {}{left}",
            p.points_done,
            p.points_total,
            p.simulations_run + p.simulations_reused,
            p.simulations_reused,
            clock(elapsed),
        );
    }
}

/// A duration in s as `1h02m03s`, `2m03s` or `3s`.
fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    let (h, m, s) = (s / 3600, s / 60 % 60, s % 60);
    if h > 0 {
        format!("{h}h{m:02}m{s:02}s")
    } else if m > 0 {
        format!("{m}m{s:02}s")
    } else {
        format!("{s}s")
    }
}

impl Bars {
    fn new(total: usize, simulations: Option<usize>, quiet: bool) -> Bars {
        let plain = !quiet && !std::io::stderr().is_terminal();
        let multi = MultiProgress::with_draw_target(if quiet || plain {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        });
        let points = multi.add(ProgressBar::new(total as u64));
        points.set_style(
            ProgressStyle::with_template(
                "grid points  {bar:30} {pos}/{len}  elapsed {elapsed}  eta {eta}",
            )
            .expect("valid template"),
        );
        let sims = match simulations {
            // A study knows its runs up front: a real bar with ETA.
            Some(n) => {
                let b = multi.add(ProgressBar::new(n as u64));
                b.set_style(
                    ProgressStyle::with_template(
                        "simulations  {bar:30} {pos}/{len}  eta {eta}  {msg}",
                    )
                    .expect("valid template"),
                );
                b
            }
            None => {
                let b = multi.add(ProgressBar::new_spinner());
                b.set_style(
                    ProgressStyle::with_template("simulations  {pos} {msg}")
                        .expect("valid template"),
                );
                b
            }
        };
        sims.enable_steady_tick(Duration::from_millis(500));
        Bars {
            points,
            sims,
            log: plain.then(|| LogLines::new(total)),
        }
    }
}

impl Observer for Bars {
    fn started(&self, _p: Progress, journal_records: usize) {
        if journal_records > 0 {
            self.sims
                .set_message(format!("(resuming: {journal_records} runs in the journal)"));
        }
    }

    fn simulation_finished(
        &self,
        point: &GridPoint,
        wind: f64,
        _r: &RunRecord,
        reused: bool,
        p: Progress,
    ) {
        self.sims
            .set_position((p.simulations_run + p.simulations_reused) as u64);
        if !reused {
            let msg = format!(
                "last: V_T {} km/h, α_w {}°, U {wind:.2} m/s",
                point.vehicle_speed_kmh, point.attack_angle_deg
            );
            self.sims.set_message(msg);
        }
    }

    fn point_finished(&self, _point: &GridPoint, _r: &PointBoundaries, p: Progress) {
        self.points.set_position(p.points_done as u64);
        if let Some(log) = &self.log {
            log.point_finished(p);
        }
    }
}

pub(crate) fn fmt_ms(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), |x| format!("{x:.1}"))
}

/// The B_W / B_D table of `points`.
fn print_points(points: &[PointBoundaries]) {
    outln!(
        "  {:>8} {:>8} {:>8} {:>8} {:>6}",
        "V_T km/h",
        "α_w °",
        "B_W m/s",
        "B_D m/s",
        "runs"
    );
    for p in points {
        outln!(
            "  {:>8} {:>8} {:>8} {:>8} {:>6}",
            p.vehicle_speed_kmh,
            p.attack_angle_deg,
            fmt_ms(p.b_w_ms),
            fmt_ms(p.b_d_ms),
            p.runs
        );
    }
}

fn print_report(spec: &SweepSpec, r: &SweepReport, out: &Path) {
    let b = match &r.output {
        SweepOutput::Boundaries(b) => b,
        SweepOutput::Shard(s) => {
            outln!(
                "sweep '{}', shard {}: grid points {} … {} of {}, {} simulations run, {} reused from the journal",
                spec.name,
                s.shard,
                s.points[0],
                s.points[1] - 1,
                spec.points().len(),
                r.simulations_run,
                r.simulations_reused
            );
            if let Some(points) = &s.boundaries {
                print_points(points);
            }
            if r.manifest.aero_estimate {
                outln!("  NOTE: aerodynamic coefficients are an ESTIMATE, not measured data.");
            }
            outln!(
                "  wrote {}; when every shard has finished: xwind merge {}",
                out.display(),
                out.parent()
                    .and_then(Path::parent)
                    .unwrap_or(Path::new("."))
                    .display()
            );
            return;
        }
        SweepOutput::Study(s) => {
            outln!(
                "study '{}': {} runs ({} completed, {} derailed, {} diverged), {} run now, {} reused from the journal",
                spec.name,
                s.totals.runs,
                s.totals.completed,
                s.totals.derailed,
                s.totals.diverged,
                r.simulations_run,
                r.simulations_reused
            );
            if r.manifest.aero_estimate {
                outln!("  NOTE: aerodynamic coefficients are an ESTIMATE, not measured data.");
            }
            outln!("  wrote {}", out.display());
            return;
        }
    };
    outln!(
        "sweep '{}': {} grid points, {} simulations run, {} reused from the journal",
        spec.name,
        b.points.len(),
        r.simulations_run,
        r.simulations_reused
    );
    if let Some(t) = r.manifest.run.simulated.filter(|t| t.settled_runs > 0) {
        outln!(
            "  {} of them stopped as settled: {:.1} s of {:.1} s simulated saved",
            t.settled_runs,
            t.settled_saved_s,
            t.simulated_s + t.settled_saved_s
        );
    }
    print_points(&b.points);
    outln!(
        "  simulations per grid point: mean {:.1}, max {}; {} stopped early (every criterion they \
         could still inform exceeded)",
        b.totals.simulations_per_point_mean,
        b.totals.simulations_per_point_max,
        b.totals.stopped_runs
    );
    if r.manifest.aero_estimate {
        outln!("  NOTE: aerodynamic coefficients are an ESTIMATE, not measured data.");
    }
    outln!("  wrote {}", out.display());
}

/// A sweep error for the user: bad input (exit 2) when it is about the user's files or folder.
pub(crate) fn sweep_error(e: SweepError) -> anyhow::Error {
    match e {
        SweepError::Spec(_)
        | SweepError::JournalMismatch { .. }
        | SweepError::JournalCorrupt { .. }
        | SweepError::Locked { .. }
        | SweepError::Merge { .. } => BadInput(e.to_string()).into(),
        e => e.into(),
    }
}

/// Run a validated sweep into `out` with progress bars; prints the report, draws the figures.
/// The results folder is locked for the whole of it ([`crate::results_dir::lock`]); `repair`
/// repairs a damaged journal first. With `shard`, `out` is the shard's own folder and only its
/// points run (no figures: `xwind merge` draws them).
#[allow(clippy::too_many_arguments)]
pub fn run_spec(
    spec: &SweepSpec,
    source: &Path,
    out: &Path,
    jobs: usize,
    fresh: bool,
    repair: bool,
    quiet: bool,
    plot: bool,
    shard: Option<Shard>,
) -> anyhow::Result<SweepReport> {
    crate::results_dir::check_jobs(jobs)?;
    preflight(spec, source)?;
    let _lock = crate::results_dir::lock(out)?;
    if repair {
        let r = repair_journal(out, &journal_header(spec), &spec.points()).map_err(sweep_error)?;
        eprintln!("xwind: {}", r.summary());
    }
    let sim = SolverSimulator::solver(spec.model.clone(), spec.simulation.clone());
    let points = shard.map_or(spec.points().len(), |s| s.points(spec.points().len()).len());
    let winds = spec.study().map(|s| s.wind_speed_ms.len());
    let bars = Bars::new(points, winds.map(|w| w * points), quiet);
    let options = RunOptions {
        out_dir: out.to_path_buf(),
        jobs,
        fresh,
        cancel: None,
        shard,
        revision: Some(crate::REVISION.to_string()),
    };
    let report = run_sweep(spec, &sim, &options, &bars).map_err(|e| {
        bars.points.finish_and_clear();
        bars.sims.finish_and_clear();
        sweep_error(e)
    })?;
    bars.points.finish_and_clear();
    bars.sims.finish_and_clear();
    for w in &report.warnings {
        eprintln!("xwind: warning: {w}");
    }
    print_report(spec, &report, out);
    if plot && shard.is_none() {
        crate::plot_cmd::draw(out)?;
    }
    Ok(report)
}

/// The shard of `--shard K/N` or `--shard-from-env`, checked against the grid.
fn shard_of(a: &SweepArgs, points: usize) -> Result<Option<Shard>, BadInput> {
    let shard = match (&a.shard, a.shard_from_env) {
        (Some(text), _) => Shard::parse(text).map_err(|e| BadInput(format!("--shard {e}")))?,
        (None, true) => Shard::from_env(|k| std::env::var(k).ok()).map_err(BadInput)?,
        (None, false) => return Ok(None),
    };
    shard
        .check(points)
        .map_err(|e| BadInput(format!("{}: --shard {e}", a.file.display())))?;
    Ok(Some(shard))
}

/// Run `xwind sweep`.
pub fn run(a: SweepArgs) -> anyhow::Result<()> {
    let spec = load_spec(&a.file)?;
    if a.check {
        crate::results_dir::check_jobs(a.jobs)?;
        preflight(&spec, &a.file)?;
        crate::sweep_check::report(&spec, &a.file, a.jobs);
        return Ok(());
    }
    if spec.method == SweepMethod::QuasiStatic {
        return crate::seeds_cmd::quasi_static_sweep(&a, &spec);
    }
    let shard = shard_of(&a, spec.points().len())?;
    let out: PathBuf = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("results").join(&spec.name));
    if !spec.alignments.is_empty() {
        return match shard {
            Some(s) => crate::alignments_cmd::run_alignments_shard(&spec, &a, &out, s),
            None => crate::alignments_cmd::run_alignments(&spec, &a, &out),
        };
    }
    if !spec.seeds.is_empty() {
        return match shard {
            Some(s) => crate::seeds_cmd::run_seeds_shard(&spec, &a, &out, s),
            None => crate::seeds_cmd::run_seeds(&spec, &a, &out),
        };
    }
    let dir = match &shard {
        Some(s) => {
            crate::results_dir::check_out_dir(&out)?;
            shard_dir(&out, s)
        }
        None => out,
    };
    run_spec(
        &spec, &a.file, &dir, a.jobs, a.fresh, a.repair, a.quiet, !a.no_plot, shard,
    )
    .map(|_| ())
}

/// Run `xwind merge`: the shards of `DIR/shards/` into `DIR`'s results and figures; for a
/// sharded sweep over seeds (`DIR/seeds/order.json`), every seed's shards, then `seeds.json`;
/// over alignments (`DIR/alignments/order.json`), every alignment's shards, then `alignments.json`.
pub fn merge(a: MergeArgs) -> anyhow::Result<()> {
    let _lock = crate::results_dir::lock(&a.dir)?;
    let order = a.dir.join("seeds").join(crate::seeds_cmd::SEED_ORDER_FILE);
    if order.exists() {
        return crate::seeds_cmd::merge_seeds(&a.dir, &order);
    }
    let order = a
        .dir
        .join(xwind_sweep::ALIGNMENTS_DIR)
        .join(crate::alignments_cmd::ALIGNMENT_ORDER_FILE);
    if order.exists() {
        return crate::alignments_cmd::merge_alignments(&a.dir, &order, !a.no_plot);
    }
    let r = merge_shards(&a.dir).map_err(sweep_error)?;
    for w in &r.warnings {
        eprintln!("xwind: warning: {w}");
    }
    let shards = r.manifest.shards.as_deref().unwrap_or_default();
    let hosts: std::collections::BTreeSet<&str> =
        shards.iter().map(|s| s.info.host.as_str()).collect();
    outln!(
        "merged {} shards of sweep '{}' ({} grid points; hosts: {})",
        shards.len(),
        r.spec.name,
        r.spec.points().len(),
        hosts.into_iter().collect::<Vec<_>>().join(", ")
    );
    match &r.output {
        SweepOutput::Boundaries(b) => {
            print_points(&b.points);
            outln!(
                "  simulations per grid point: mean {:.1}, max {}",
                b.totals.simulations_per_point_mean,
                b.totals.simulations_per_point_max
            );
        }
        SweepOutput::Study(s) => outln!("  study: {} runs", s.totals.runs),
        SweepOutput::Shard(_) => {}
    }
    if r.manifest.aero_estimate {
        outln!("  NOTE: aerodynamic coefficients are an ESTIMATE, not measured data.");
    }
    outln!("  wrote {}", r.output_path.display());
    if !a.no_plot {
        crate::plot_cmd::draw(&a.dir)?;
    }
    Ok(())
}

/// Write the order file of a sweep made of sub-sweeps (`seeds/`, `alignments/`): the JSON of
/// `list` into `dir/file`, created when missing and left untouched when it already holds it (a
/// shard rewrites nothing another shard wrote).
pub fn write_sub_sweep_order<T: serde::Serialize>(
    dir: &Path,
    file: &str,
    list: &[T],
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let order = dir.join(file);
    let text = serde_json::to_string(list)? + "\n";
    if std::fs::read_to_string(&order).ok().as_deref() != Some(text.as_str()) {
        xwind_sweep::layout::write_atomic(&order, &text).map_err(sweep_error)?;
    }
    Ok(())
}

/// Run shard `shard` of the sub-sweep `spec` into `dir` with the command's options (no figures:
/// they are drawn at the merge).
pub fn run_sub_sweep_shard(
    spec: &SweepSpec,
    a: &SweepArgs,
    dir: &Path,
    shard: Shard,
) -> anyhow::Result<()> {
    run_spec(
        spec,
        &a.file,
        dir,
        a.jobs,
        a.fresh,
        a.repair,
        a.quiet,
        false,
        Some(shard),
    )?;
    Ok(())
}
