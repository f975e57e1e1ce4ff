//! Runs a sweep. A search runs one [`PointSearch`] per grid point, grid points in parallel; a
//! parameter study runs every (grid point, wind) once, runs in parallel. Both use the thread
//! count of a local rayon pool of `jobs` threads (0: rayon's default), in two ways:
//! - a search: that many scoped threads (`std::thread::scope`) take the grid points from a
//!   board under a mutex, each point as soon as the points its warm start is predicted from
//!   have finished; the rayon pool itself runs nothing;
//! - a study: the rayon pool, one (grid point, wind) run per unit of work.
//!
//! Both share everything else: every simulation journaled, journaled runs replayed
//! instead of simulated, cancellation, progress through the [`Observer`], then the results file
//! (`boundaries.json` or `study.json`) and `manifest.json`. Results do not depend on the thread
//! count or on interruptions: each point's search depends only on its own observations and, with
//! the warm start ([`crate::search::schedule`]), on the finished points it is predicted from (it
//! starts only once they have finished); each study run depends only on its scenario; results are
//! assembled in grid order.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

use rayon::prelude::*;
use xwind_solver::StopWhen;

use crate::boundaries::{Boundaries, PointBoundaries};
use crate::error::SweepError;
use crate::grid::GridPoint;
use crate::journal::{Journal, JournalHeader, JournalRecord, Replay, JOURNAL_FORMAT};
use crate::layout::{write_atomic, BOUNDARIES_FILE, MANIFEST_FILE, STUDY_FILE};
use crate::lock::host_name;
use crate::manifest::{Manifest, RunInfo, ShardInfo};
use crate::progress::{Observer, Progress};
use crate::search::record::RunRecord;
use crate::search::schedule::Schedule;
use crate::search::{Hint, PointSearch, SearchConfig, Step};
use crate::shard::{Shard, ShardResult, ShardRun, SHARD_FILE, SHARD_SCHEMA};
use crate::simulator::Simulator;
use crate::spec::{SweepMode, SweepSpec, WindRange};
use crate::study::Study;
use crate::PROGRAM_VERSION;

/// How to run a sweep.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Results folder (`results/<name>/`); created if missing.
    pub out_dir: PathBuf,
    /// Worker threads; 0 = one per CPU (rayon's default, honouring `RAYON_NUM_THREADS`).
    pub jobs: usize,
    /// Start over: move an existing journal aside instead of resuming it.
    pub fresh: bool,
    /// Set to stop the sweep: runs in flight finish and are journaled, no new run starts, and
    /// [`run_sweep`] returns [`SweepError::Interrupted`].
    pub cancel: Option<Arc<AtomicBool>>,
    /// Run only this shard of the grid ([`crate::shard`]): `out_dir` is then the shard's own
    /// folder ([`crate::shard::shard_dir`]), and the results go to its
    /// [`SHARD_FILE`] instead of `boundaries.json` / `study.json`.
    pub shard: Option<Shard>,
    /// Source revision of the program (`git describe` at build time), recorded in the manifest
    /// (`None`: `unknown`).
    pub revision: Option<String>,
}

/// The results of a finished sweep: boundaries of a search, or a study's values.
// NOTE: one value per finished sweep, moved a few times: the variants' sizes do not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum SweepOutput {
    /// A critical-speed search (written to `boundaries.json`).
    Boundaries(Boundaries),
    /// A parameter study (written to `study.json`).
    Study(Study),
    /// One shard of a search or a study (written to the shard's `shard.json`).
    Shard(ShardResult),
}

/// What a finished sweep produced.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// The boundaries or the study (also written to [`Self::output_path`]).
    pub output: SweepOutput,
    /// The manifest (also written to `manifest.json`).
    pub manifest: Manifest,
    /// Warnings for the user (torn journal line, old journal moved aside).
    pub warnings: Vec<String>,
    /// Simulations run in this session.
    pub simulations_run: usize,
    /// Runs replayed from the journal.
    pub simulations_reused: usize,
    /// Path of the journal.
    pub journal_path: PathBuf,
    /// Path of the results file: `boundaries.json` (search) or `study.json` (study).
    pub output_path: PathBuf,
    /// Path of `manifest.json`.
    pub manifest_path: PathBuf,
}

impl SweepReport {
    /// The boundaries, for a search sweep.
    pub fn boundaries(&self) -> Option<&Boundaries> {
        match &self.output {
            SweepOutput::Boundaries(b) => Some(b),
            _ => None,
        }
    }

    /// The study, for a parameter study.
    pub fn study(&self) -> Option<&Study> {
        match &self.output {
            SweepOutput::Study(s) => Some(s),
            _ => None,
        }
    }

    /// The shard's results, for one shard of a sweep.
    pub fn shard(&self) -> Option<&ShardResult> {
        match &self.output {
            SweepOutput::Shard(s) => Some(s),
            _ => None,
        }
    }
}

/// The journal header of a sweep.
pub fn journal_header(spec: &SweepSpec) -> JournalHeader {
    JournalHeader {
        journal: String::from("xwind-sweep"),
        format: JOURNAL_FORMAT,
        config_hash: spec.config_hash(),
        name: spec.name.clone(),
        program_version: PROGRAM_VERSION.to_string(),
        points: spec.points().len(),
        criteria: spec.criteria.clone(),
        study_wind_speed_ms: spec.study().map(|s| s.wind_speed_ms.clone()),
    }
}

struct Shared<'a> {
    sim: &'a dyn Simulator,
    /// The criterion of B_W.
    warning: &'a str,
    observer: &'a dyn Observer,
    journal: &'a Journal,
    replay: &'a Replay,
    cancel: Option<&'a AtomicBool>,
    /// Set on the first error, so that other points stop starting runs.
    stop: AtomicBool,
    points_total: usize,
    points_done: AtomicUsize,
    simulations_total: Option<usize>,
    /// Study: runs still to finish at each grid point (empty for a search).
    remaining: Vec<AtomicUsize>,
    run: AtomicUsize,
    reused: AtomicUsize,
}

impl Shared<'_> {
    fn progress(&self) -> Progress {
        Progress {
            points_total: self.points_total,
            points_done: self.points_done.load(Ordering::SeqCst),
            simulations_total: self.simulations_total,
            simulations_run: self.run.load(Ordering::SeqCst),
            simulations_reused: self.reused.load(Ordering::SeqCst),
        }
    }

    fn stopping(&self) -> bool {
        self.stop.load(Ordering::SeqCst) || self.cancel.is_some_and(|c| c.load(Ordering::SeqCst))
    }

    fn interrupted(&self) -> SweepError {
        SweepError::Interrupted {
            simulations: self.run.load(Ordering::SeqCst),
        }
    }

    /// The record of `point` at `wind`: replayed from the journal if it is there, else simulated
    /// and journaled (unless the sweep is stopping). Returns whether it was replayed.
    fn simulate(
        &self,
        point: &GridPoint,
        wind: f64,
        stop: StopWhen,
    ) -> Result<(RunRecord, bool), SweepError> {
        if let Some(r) = self.replay.get(point.index, wind) {
            self.reused.fetch_add(1, Ordering::SeqCst);
            return Ok((r.clone(), true));
        }
        if self.stopping() {
            return Err(self.interrupted());
        }
        let record = self.sim.run(point, wind, stop).map_err(|source| {
            self.stop.store(true, Ordering::SeqCst);
            SweepError::Simulation {
                vehicle_speed_kmh: point.vehicle_speed_kmh,
                attack_angle_deg: point.attack_angle_deg,
                wind_ms: wind,
                source,
            }
        })?;
        if let Err(e) = self
            .journal
            .append(&JournalRecord::new(point, wind, &record))
        {
            self.stop.store(true, Ordering::SeqCst);
            return Err(e);
        }
        self.run.fetch_add(1, Ordering::SeqCst);
        Ok((record, false))
    }

    /// Search one grid point to the end.
    fn search_point(
        &self,
        point: &GridPoint,
        config: &SearchConfig,
        range: &WindRange,
        hints: Vec<Option<Hint>>,
    ) -> Result<PointBoundaries, SweepError> {
        let mut search = PointSearch::with_hints(config.clone(), hints);
        while let Step::Run(wind) = search.next() {
            let (record, reused) = self.simulate(point, wind, search.stop_when(wind))?;
            self.observer
                .simulation_finished(point, wind, &record, reused, self.progress());
            search.observe(wind, record);
        }
        let result = PointBoundaries::from_search(point, &search, range, self.warning);
        self.points_done.fetch_add(1, Ordering::SeqCst);
        self.observer
            .point_finished(point, &result, self.progress());
        Ok(result)
    }

    /// One run of a study; the point counts as done with its last wind.
    fn study_run(&self, point: &GridPoint, wind: f64) -> Result<RunRecord, SweepError> {
        let (record, reused) = self.simulate(point, wind, StopWhen::NEVER)?;
        if self.remaining[point.index].fetch_sub(1, Ordering::SeqCst) == 1 {
            self.points_done.fetch_add(1, Ordering::SeqCst);
        }
        self.observer
            .simulation_finished(point, wind, &record, reused, self.progress());
        Ok(record)
    }

    /// Search every point of `schedule` on `threads` threads. A point starts as soon as the
    /// points its warm start is predicted from ([`Schedule::dependencies`]) have finished, the
    /// lowest (step, index) first; its hints depend only on those points, so results do not
    /// depend on timing. On an error no new point starts; the first error other than an
    /// interruption is returned, else the interruption. Results in grid order.
    ///
    /// `points` are the points of `schedule` (in its order); only those with `members[p]` are
    /// searched (a shard: the others belong to other shards, and predict nothing).
    fn search_scheduled(
        &self,
        schedule: &Schedule,
        points: &[GridPoint],
        members: &[bool],
        config: &SearchConfig,
        range: &WindRange,
        threads: usize,
    ) -> Result<Vec<PointBoundaries>, SweepError> {
        struct Board {
            ready: std::collections::BTreeSet<(usize, usize)>,
            waiting_on: Vec<usize>,
            solved: Vec<Option<PointBoundaries>>,
            running: usize,
            error: Option<SweepError>,
        }
        let n = points.len();
        let mut dependents = vec![Vec::new(); n];
        let mut waiting_on = vec![0; n];
        for p in (0..n).filter(|&p| members[p]) {
            for d in schedule.dependencies(p).into_iter().filter(|&d| members[d]) {
                dependents[d].push(p);
                waiting_on[p] += 1;
            }
        }
        let ready = (0..n)
            .filter(|&p| members[p] && waiting_on[p] == 0)
            .map(|p| (schedule.level(p), p))
            .collect();
        let board = std::sync::Mutex::new(Board {
            ready,
            waiting_on,
            solved: vec![None; n],
            running: 0,
            error: None,
        });
        let wake = std::sync::Condvar::new();
        let lock = || board.lock().unwrap_or_else(|e| e.into_inner());
        let worker = || loop {
            let (p, hints) = {
                let mut b = lock();
                loop {
                    if b.error.is_some() || (b.ready.is_empty() && b.running == 0) {
                        return;
                    }
                    if let Some(first) = b.ready.pop_first() {
                        b.running += 1;
                        let p = first.1;
                        let solved: Vec<_> = b
                            .solved
                            .iter()
                            .map(|s| s.as_ref().map(|s| &s.criteria))
                            .collect();
                        // The schedule knows the point by its position in it (a shard's
                        // schedule covers its rows only).
                        let at = GridPoint {
                            index: p,
                            ..points[p]
                        };
                        break (
                            p,
                            schedule.hints(&at, config, &solved, self.sim.load_index()),
                        );
                    }
                    b = wake.wait(b).unwrap_or_else(|e| e.into_inner());
                }
            };
            // NOTE: a panic in one point's search must not leave the other workers waiting for it
            // (`running` would never drop to zero): it becomes this point's error.
            let result = guarded(&points[p], || {
                self.search_point(&points[p], config, range, hints)
            });
            let mut b = lock();
            b.running -= 1;
            match result {
                Ok(r) => {
                    b.solved[p] = Some(r);
                    for &d in &dependents[p] {
                        b.waiting_on[d] -= 1;
                        if b.waiting_on[d] == 0 {
                            b.ready.insert((schedule.level(d), d));
                        }
                    }
                }
                Err(e) => {
                    let keep = matches!(b.error, None | Some(SweepError::Interrupted { .. }));
                    if keep {
                        b.error = Some(e);
                    }
                }
            }
            wake.notify_all();
        };
        std::thread::scope(|s| {
            for i in 0..threads.max(1) {
                std::thread::Builder::new()
                    .name(format!("xwind-sweep-{i}"))
                    .spawn_scoped(s, worker)
                    .expect("spawn a sweep thread");
            }
        });
        let b = board.into_inner().unwrap_or_else(|e| e.into_inner());
        match b.error {
            Some(SweepError::Interrupted { .. }) => Err(self.interrupted()),
            Some(e) => Err(e),
            None => Ok(b.solved.into_iter().flatten().collect()),
        }
    }

    /// The results in order, or the first error (an interruption once every unit has stopped).
    fn collect<T>(&self, results: Vec<Result<T, SweepError>>) -> Result<Vec<T>, SweepError> {
        let mut done = Vec::with_capacity(results.len());
        let mut interrupted = false;
        for r in results {
            match r {
                Ok(x) => done.push(x),
                Err(SweepError::Interrupted { .. }) => interrupted = true,
                Err(e) => return Err(e),
            }
        }
        if interrupted {
            return Err(self.interrupted());
        }
        Ok(done)
    }
}

/// The results file of a shard.
fn shard_result(
    spec: &SweepSpec,
    shard: &Shard,
    points: &std::ops::Range<usize>,
    boundaries: Option<Vec<PointBoundaries>>,
    study_runs: Option<Vec<ShardRun>>,
) -> ShardResult {
    ShardResult {
        schema: SHARD_SCHEMA.to_string(),
        name: spec.name.clone(),
        config_hash: spec.config_hash(),
        shard: *shard,
        points: [points.start, points.end],
        boundaries,
        study_runs,
    }
}

/// `work` for `point`, with a panic (a bug) turned into [`SweepError::Internal`] naming the point,
/// so that the other workers and the journal carry on to a clean stop.
fn guarded<T>(
    point: &GridPoint,
    work: impl FnOnce() -> Result<T, SweepError>,
) -> Result<T, SweepError> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)).unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| String::from("a panic without a message"));
        Err(SweepError::Internal {
            vehicle_speed_kmh: point.vehicle_speed_kmh,
            attack_angle_deg: point.attack_angle_deg,
            message,
        })
    })
}

/// Run (or resume) a sweep into `options.out_dir`: journal, then `boundaries.json` (a search) or
/// `study.json` (a parameter study), and `manifest.json`. The caller holds the folder's
/// [`crate::ResultsLock`] (the command line does, for the whole command).
pub fn run_sweep(
    spec: &SweepSpec,
    sim: &dyn Simulator,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<SweepReport, SweepError> {
    let clock = Instant::now();
    let started = std::time::SystemTime::now();
    let points = spec.points();
    let header = journal_header(spec);
    // The points this session runs: all, or a shard's ([`crate::shard`]).
    let mine = match &options.shard {
        Some(s) => {
            s.check(points.len())
                .map_err(|m| SweepError::Spec(crate::error::SpecError::new("--shard", m)))?;
            s.points(points.len())
        }
        None => 0..points.len(),
    };
    let opened = Journal::open(&options.out_dir, &header, &points, options.fresh)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .thread_name(|i| format!("xwind-sweep-{i}"))
        .build()
        .map_err(|e| SweepError::ThreadPool {
            jobs: options.jobs,
            message: e.to_string(),
        })?;
    let threads = pool.current_num_threads();
    let winds_per_point = spec.study().map_or(0, |s| s.wind_speed_ms.len());
    let shared = Shared {
        sim,
        warning: &spec.boundary_criterion,
        observer,
        journal: &opened.journal,
        replay: &opened.replay,
        cancel: options.cancel.as_deref(),
        stop: AtomicBool::new(false),
        points_total: mine.len(),
        points_done: AtomicUsize::new(0),
        simulations_total: spec.simulations_total(),
        remaining: (0..if spec.is_study() { points.len() } else { 0 })
            .map(|_| AtomicUsize::new(winds_per_point))
            .collect(),
        run: AtomicUsize::new(0),
        reused: AtomicUsize::new(0),
    };
    observer.started(shared.progress(), opened.replay.len());
    let (output, text, file) = match &spec.mode {
        SweepMode::Search(range) => {
            let config = spec
                .search_config()
                .expect("a search sweep has a search configuration");
            // The rows that hold this session's points (all rows without a shard), scheduled
            // as a grid of their own; points of other shards in the first and last row are
            // left out.
            let na = spec.grid.attack_angle_deg.len();
            let rows = mine.start / na..(mine.end - 1) / na + 1;
            let block = &points[rows.start * na..rows.end * na];
            let members: Vec<bool> = block.iter().map(|p| mine.contains(&p.index)).collect();
            let schedule = if config.warm_start {
                Schedule::new(
                    &spec.grid.vehicle_speed_kmh[rows.clone()],
                    &spec.grid.attack_angle_deg,
                )
            } else {
                Schedule::cold(block.len())
            };
            let solved =
                shared.search_scheduled(&schedule, block, &members, &config, range, threads)?;
            match &options.shard {
                Some(shard) => {
                    let r = shard_result(spec, shard, &mine, Some(solved), None);
                    let text = r.to_json();
                    (SweepOutput::Shard(r), text, SHARD_FILE)
                }
                None => {
                    let b = Boundaries::build(spec, range, solved);
                    let text = b.to_json();
                    (SweepOutput::Boundaries(b), text, BOUNDARIES_FILE)
                }
            }
        }
        SweepMode::Study(study) => {
            // Every (point, wind) in row-major order [speed][angle][wind]; each run is a unit of
            // parallel work, so small grids with many winds use every thread too.
            let runs: Vec<(GridPoint, f64)> = points[mine.clone()]
                .iter()
                .flat_map(|p| study.wind_speed_ms.iter().map(move |&u| (*p, u)))
                .collect();
            let results = pool.install(|| {
                runs.par_iter()
                    .with_max_len(1)
                    .map(|(p, u)| guarded(p, || shared.study_run(p, *u)))
                    .collect()
            });
            let records = shared.collect(results)?;
            match &options.shard {
                Some(shard) => {
                    let study_runs = runs
                        .iter()
                        .zip(records)
                        .map(|(&(p, wind_ms), record)| ShardRun {
                            point: p.index,
                            wind_ms,
                            record,
                        })
                        .collect();
                    let r = shard_result(spec, shard, &mine, None, Some(study_runs));
                    let text = r.to_json();
                    (SweepOutput::Shard(r), text, SHARD_FILE)
                }
                None => {
                    let s = Study::build(spec, &study.wind_speed_ms, &records);
                    let text = s.to_json();
                    (SweepOutput::Study(s), text, STUDY_FILE)
                }
            }
        }
    };
    let simulations_run = shared.run.load(Ordering::SeqCst);
    let simulations_reused = shared.reused.load(Ordering::SeqCst);
    let output_path = options.out_dir.join(file);
    write_atomic(&output_path, &text)?;
    let mut manifest = Manifest::new(
        spec,
        RunInfo {
            started_utc: crate::manifest::rfc3339_utc(started),
            finished_utc: crate::manifest::rfc3339_utc(std::time::SystemTime::now()),
            wall_s: clock.elapsed().as_secs_f64(),
            threads,
            simulations_run,
            simulations_reused,
            fresh: options.fresh,
            warnings: opened.warnings.clone(),
            simulated: shared.sim.simulated(),
        },
    );
    if let Some(shard) = &options.shard {
        manifest.set_shard(ShardInfo {
            shard: *shard,
            points: [mine.start, mine.end],
            host: host_name(),
        });
    }
    if let Some(r) = &options.revision {
        manifest.program.revision = r.clone();
    }
    let manifest_path = options.out_dir.join(MANIFEST_FILE);
    write_atomic(&manifest_path, &manifest.to_json())?;
    Ok(SweepReport {
        output,
        manifest,
        warnings: opened.warnings,
        simulations_run,
        simulations_reused,
        journal_path: opened.journal.path().to_path_buf(),
        output_path,
        manifest_path,
    })
}
