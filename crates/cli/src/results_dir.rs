//! Checks before a command writes into a results folder: `--out` must be a directory, `--jobs`
//! within its documented bound, and the folder locked for this process ([`xwind_sweep::lock`]).

use std::path::Path;

use xwind_sweep::{ResultsLock, SweepError};

use crate::error::BadInput;

/// Threads per available CPU allowed for `--jobs`: more only adds threads that wait.
pub const JOBS_PER_CPU: usize = 4;

/// The largest `--jobs`: [`JOBS_PER_CPU`] × the CPUs available to this process.
pub fn max_jobs() -> (usize, usize) {
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    (JOBS_PER_CPU * cpus, cpus)
}

/// `--jobs N`: 0 (one thread per CPU) or 1 … [`max_jobs`].
pub fn check_jobs(jobs: usize) -> Result<(), BadInput> {
    let (max, cpus) = max_jobs();
    if jobs > max {
        return Err(BadInput(format!(
            "--jobs {jobs}: allowed 0 (one thread per CPU) or 1 … {max} ({JOBS_PER_CPU} × the \
             {cpus} CPUs available)"
        )));
    }
    Ok(())
}

/// `--out DIR` must be a directory (or not exist yet).
pub fn check_out_dir(dir: &Path) -> Result<(), BadInput> {
    if dir.exists() && !dir.is_dir() {
        return Err(BadInput(format!(
            "--out {}: is a file, not a directory: a results folder (directory) is needed; name a \
             new or existing folder",
            dir.display()
        )));
    }
    Ok(())
}

/// The command line, for the lock file.
fn command_line() -> String {
    let mut args = std::env::args();
    let _program = args.next();
    std::iter::once(String::from("xwind"))
        .chain(args)
        .collect::<Vec<_>>()
        .join(" ")
}

/// Lock `dir` for this process: refused (exit 2) if another process holds it; a lock left by a
/// process that ended without releasing it is taken over with a warning.
pub fn lock(dir: &Path) -> anyhow::Result<ResultsLock> {
    check_out_dir(dir)?;
    match ResultsLock::acquire(dir, &command_line()) {
        Ok(lock) => {
            if let Some(w) = lock.taken_over() {
                eprintln!("xwind: warning: {w}");
            }
            Ok(lock)
        }
        Err(e @ SweepError::Locked { .. }) => Err(BadInput(e.to_string()).into()),
        Err(e) => Err(e.into()),
    }
}
