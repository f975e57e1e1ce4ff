//! Runs a sweep: one [`PointSearch`] per grid point, grid points in parallel on a local rayon
//! pool of `jobs` threads, every simulation journaled, journaled runs replayed, then
//! `boundaries.json` and `manifest.json` written. Results do not depend on the thread count or on
//! interruptions: each point's search depends only on its own observations.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

use rayon::prelude::*;

use crate::boundaries::{write_atomic, Boundaries, PointBoundaries, BOUNDARIES_FILE};
use crate::error::SweepError;
use crate::grid::GridPoint;
use crate::journal::{Journal, JournalHeader, JournalRecord, Replay, JOURNAL_FORMAT};
use crate::manifest::{Manifest, RunInfo, MANIFEST_FILE};
use crate::progress::{Observer, Progress};
use crate::search::{PointSearch, Step};
use crate::simulator::Simulator;
use crate::spec::SweepSpec;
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
}

/// What a finished sweep produced.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// The boundaries (also written to `boundaries.json`).
    pub boundaries: Boundaries,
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
    /// Path of `boundaries.json`.
    pub boundaries_path: PathBuf,
    /// Path of `manifest.json`.
    pub manifest_path: PathBuf,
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
    }
}

struct Shared<'a> {
    spec: &'a SweepSpec,
    sim: &'a dyn Simulator,
    observer: &'a dyn Observer,
    journal: &'a Journal,
    replay: &'a Replay,
    cancel: Option<&'a AtomicBool>,
    /// Set on the first error, so that other points stop starting runs.
    stop: AtomicBool,
    points_total: usize,
    points_done: AtomicUsize,
    run: AtomicUsize,
    reused: AtomicUsize,
}

impl Shared<'_> {
    fn progress(&self) -> Progress {
        Progress {
            points_total: self.points_total,
            points_done: self.points_done.load(Ordering::SeqCst),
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

    /// Search one grid point to the end.
    fn run_point(&self, point: &GridPoint) -> Result<PointBoundaries, SweepError> {
        let mut search = PointSearch::new(self.spec.search_config());
        while let Step::Run(wind) = search.next() {
            let (record, reused) = match self.replay.get(point.index, wind) {
                Some(r) => {
                    self.reused.fetch_add(1, Ordering::SeqCst);
                    (r.clone(), true)
                }
                None => {
                    if self.stopping() {
                        return Err(self.interrupted());
                    }
                    let record = self.sim.run(point, wind).map_err(|source| {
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
                    (record, false)
                }
            };
            self.observer
                .simulation_finished(point, wind, &record, reused, self.progress());
            search.observe(wind, record);
        }
        let result = PointBoundaries::from_search(point, &search, &self.spec.wind_speed_ms);
        self.points_done.fetch_add(1, Ordering::SeqCst);
        self.observer
            .point_finished(point, &result, self.progress());
        Ok(result)
    }
}

/// Run (or resume) a sweep into `options.out_dir`: journal, `boundaries.json`, `manifest.json`.
pub fn run_sweep(
    spec: &SweepSpec,
    sim: &dyn Simulator,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<SweepReport, SweepError> {
    let clock = Instant::now();
    let points = spec.points();
    let header = journal_header(spec);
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
    let shared = Shared {
        spec,
        sim,
        observer,
        journal: &opened.journal,
        replay: &opened.replay,
        cancel: options.cancel.as_deref(),
        stop: AtomicBool::new(false),
        points_total: points.len(),
        points_done: AtomicUsize::new(0),
        run: AtomicUsize::new(0),
        reused: AtomicUsize::new(0),
    };
    observer.started(shared.progress(), opened.replay.len());
    let results: Vec<Result<PointBoundaries, SweepError>> = pool.install(|| {
        points
            .par_iter()
            .with_max_len(1)
            .map(|p| shared.run_point(p))
            .collect()
    });
    let mut done = Vec::with_capacity(results.len());
    let mut interrupted = None;
    for r in results {
        match r {
            Ok(p) => done.push(p),
            Err(e @ SweepError::Interrupted { .. }) => interrupted = Some(e),
            Err(e) => return Err(e),
        }
    }
    if interrupted.is_some() {
        return Err(shared.interrupted());
    }
    let boundaries = Boundaries::build(spec, done);
    let simulations_run = shared.run.load(Ordering::SeqCst);
    let simulations_reused = shared.reused.load(Ordering::SeqCst);
    let boundaries_path = options.out_dir.join(BOUNDARIES_FILE);
    write_atomic(&boundaries_path, &boundaries.to_json())?;
    let manifest = Manifest::new(
        spec,
        RunInfo {
            wall_s: clock.elapsed().as_secs_f64(),
            threads,
            simulations_run,
            simulations_reused,
            fresh: options.fresh,
            warnings: opened.warnings.clone(),
        },
    );
    let manifest_path = options.out_dir.join(MANIFEST_FILE);
    write_atomic(&manifest_path, &manifest.to_json())?;
    Ok(SweepReport {
        boundaries,
        manifest,
        warnings: opened.warnings,
        simulations_run,
        simulations_reused,
        journal_path: opened.journal.path().to_path_buf(),
        boundaries_path,
        manifest_path,
    })
}

/// The results folder of a sweep by default: `<results_root>/<name>/`.
pub fn default_out_dir(results_root: &Path, spec: &SweepSpec) -> PathBuf {
    results_root.join(&spec.name)
}
