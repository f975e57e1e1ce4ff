//! Progress reporting: the executor calls an [`Observer`]; the library prints nothing. The command
//! line drives its progress bars (grid points, simulations, ETA) from these calls.

use crate::boundaries::PointBoundaries;
use crate::grid::GridPoint;
use crate::search::record::RunRecord;

/// Counters at the time of a callback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Grid points in the sweep.
    pub points_total: usize,
    /// Grid points finished (search: all criteria resolved; study: every wind simulated).
    pub points_done: usize,
    /// Simulations the whole sweep needs, when known up front: grid points × winds for a study
    /// (including runs replayed from the journal); `None` for a search, whose run count depends
    /// on what it finds.
    pub simulations_total: Option<usize>,
    /// Simulations run in this session.
    pub simulations_run: usize,
    /// Runs taken from the journal instead of simulating.
    pub simulations_reused: usize,
}

/// Receives progress from a running sweep. Called from worker threads (hence `Sync`); every
/// method has an empty default.
pub trait Observer: Sync {
    /// The sweep starts: `progress.points_total` points; `journal_records` runs are available for
    /// replay from the journal.
    fn started(&self, progress: Progress, journal_records: usize) {
        let _ = (progress, journal_records);
    }

    /// A run finished (`reused`: taken from the journal, not simulated).
    fn simulation_finished(
        &self,
        point: &GridPoint,
        wind_ms: f64,
        record: &RunRecord,
        reused: bool,
        progress: Progress,
    ) {
        let _ = (point, wind_ms, record, reused, progress);
    }

    /// A grid point of a search finished, with its critical speeds and boundaries (not called
    /// for a study: its progress is `points_done` and the simulation counters).
    fn point_finished(&self, point: &GridPoint, result: &PointBoundaries, progress: Progress) {
        let _ = (point, result, progress);
    }
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {}
