//! The journal `results/<name>/journal.jsonl` (SPEC §5): a header line with the configuration
//! hash, then one JSON line per finished simulation, each appended, flushed and `sync_data`-ed on
//! its own. Running the same sweep again replays the journal: the search asks for the same winds
//! (a study for its listed winds), and a wind found in the journal for that grid point (exact
//! `f64` equality) is taken from it instead of simulated. Interrupting loses at most the runs in
//! flight.
//!
//! ```text
//! {"journal":"xwind-sweep","format":1,"config_hash":"fnv1a64:…","name":"fig12a","program_version":"0.1.0","points":9,"criteria":["nadal",…]}
//! {"point":0,"vehicle_speed_kmh":200.0,"attack_angle_deg":90.0,"wind_ms":60.0,"outcome":{"status":"derailed","mode":"overturning","at_s":1.2,"wheel":"w1 L"},"criteria":{"nadal":{"exceeded":true,"margin":0.4,"value":1.12},…}}
//! ```

use std::collections::HashMap;
use std::fs::{self, File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};
use xwind_solver::RunStatus;

use crate::error::SweepError;
use crate::grid::GridPoint;
use crate::layout::{move_aside, JOURNAL_FILE, RESULT_FILES};
use crate::search::record::{CriterionObs, RunRecord};

/// Format version of the journal lines.
pub const JOURNAL_FORMAT: u32 = 1;

/// The first line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JournalHeader {
    /// Always `xwind-sweep`.
    pub journal: String,
    /// [`JOURNAL_FORMAT`].
    pub format: u32,
    /// Configuration hash ([`crate::SweepSpec::config_hash`]); a journal is resumed only by the
    /// same configuration.
    pub config_hash: String,
    /// Sweep name (information only).
    pub name: String,
    /// Program version that started the journal (information; it is also part of the hash).
    pub program_version: String,
    /// Number of grid points.
    pub points: usize,
    /// Criteria searched (a study: reported; information only).
    pub criteria: Vec<String>,
    /// The winds of a parameter study, m/s (absent for a search; information only, the winds are
    /// also part of the hash).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub study_wind_speed_ms: Option<Vec<f64>>,
}

/// One finished simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JournalRecord {
    /// Grid point index (row-major `[speed][angle]`).
    pub point: usize,
    /// Vehicle speed of the point, km/h (a consistency check).
    pub vehicle_speed_kmh: f64,
    /// Attack angle of the point, degrees (a consistency check).
    pub attack_angle_deg: f64,
    /// Wind speed of the run, m/s.
    pub wind_ms: f64,
    /// How the run ended.
    pub outcome: RunStatus,
    /// Criteria (empty for a diverged run).
    pub criteria: std::collections::BTreeMap<String, CriterionObs>,
}

impl JournalRecord {
    /// The record of a run.
    pub fn new(point: &GridPoint, wind_ms: f64, record: &RunRecord) -> JournalRecord {
        JournalRecord {
            point: point.index,
            vehicle_speed_kmh: point.vehicle_speed_kmh,
            attack_angle_deg: point.attack_angle_deg,
            wind_ms,
            outcome: record.outcome.clone(),
            criteria: record.criteria.clone(),
        }
    }

    /// The run record.
    pub fn run_record(&self) -> RunRecord {
        RunRecord {
            outcome: self.outcome.clone(),
            criteria: self.criteria.clone(),
        }
    }
}

/// Runs loaded from a journal, by grid point and wind.
#[derive(Debug, Clone, Default)]
pub struct Replay {
    runs: HashMap<(usize, u64), RunRecord>,
}

impl Replay {
    /// The journaled run of `point` at `wind_ms` (exact equality of the wind).
    pub fn get(&self, point: usize, wind_ms: f64) -> Option<&RunRecord> {
        self.runs.get(&(point, wind_ms.to_bits()))
    }

    /// Number of runs available.
    pub fn len(&self) -> usize {
        self.runs.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }
}

/// An open journal, appended to by worker threads one record at a time.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

/// What opening a journal found.
#[derive(Debug)]
pub struct OpenedJournal {
    /// The journal, ready to append.
    pub journal: Journal,
    /// Runs to replay.
    pub replay: Replay,
    /// Warnings for the user (a torn last line, an old journal moved aside).
    pub warnings: Vec<String>,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |e| SweepError::io(path, e)
}

impl Journal {
    /// Open `dir/journal.jsonl` for `header`.
    ///
    /// - No journal: a new one is written with the header.
    /// - `fresh`: an existing journal is moved aside (`journal.jsonl.<n>.old`, with
    ///   `boundaries.json`, `study.json` and `manifest.json` beside it as `….<n>.old`) and a new
    ///   one begun.
    /// - Same configuration hash: its records are loaded for replay; a torn last line (an
    ///   interrupted write) is dropped from the file with a warning.
    /// - Different hash: [`SweepError::JournalMismatch`].
    pub fn open(
        dir: &Path,
        header: &JournalHeader,
        points: &[GridPoint],
        fresh: bool,
    ) -> Result<OpenedJournal, SweepError> {
        fs::create_dir_all(dir).map_err(io_err(dir))?;
        let path = dir.join(JOURNAL_FILE);
        let mut warnings = Vec::new();
        if path.exists() && fresh {
            let moved = move_aside(dir, &RESULT_FILES)?;
            let names: Vec<String> = moved.iter().map(|p| p.display().to_string()).collect();
            warnings.push(format!(
                "started over (--fresh): the previous results were moved to {}",
                names.join(", ")
            ));
        }
        if !path.exists() {
            return Ok(OpenedJournal {
                journal: Journal::create(&path, header)?,
                replay: Replay::default(),
                warnings,
            });
        }
        let mut text = Vec::new();
        File::open(&path)
            .and_then(|mut f| f.read_to_end(&mut text))
            .map_err(io_err(&path))?;
        let loaded = parse_journal(&path, &text, header, points)?;
        warnings.extend(loaded.warnings);
        let Some(valid_len) = loaded.valid_len else {
            // Only a torn header: nothing was recorded; begin again.
            return Ok(OpenedJournal {
                journal: Journal::create(&path, header)?,
                replay: Replay::default(),
                warnings,
            });
        };
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .open(&path)
            .map_err(io_err(&path))?;
        if (valid_len as usize) < text.len() {
            file.set_len(valid_len).map_err(io_err(&path))?;
        }
        let journal = Journal {
            path: path.clone(),
            file: Mutex::new(file),
        };
        {
            let mut f = journal.file.lock().expect("journal lock");
            use std::io::Seek;
            f.seek(std::io::SeekFrom::End(0)).map_err(io_err(&path))?;
            if !text[..valid_len as usize].ends_with(b"\n") {
                f.write_all(b"\n").map_err(io_err(&path))?;
                f.sync_data().map_err(io_err(&path))?;
            }
        }
        Ok(OpenedJournal {
            journal,
            replay: loaded.replay,
            warnings,
        })
    }

    fn create(path: &Path, header: &JournalHeader) -> Result<Journal, SweepError> {
        let mut file = File::create(path).map_err(io_err(path))?;
        let mut line = serde_json::to_string(header).expect("header serialises");
        line.push('\n');
        file.write_all(line.as_bytes()).map_err(io_err(path))?;
        file.sync_data().map_err(io_err(path))?;
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(file),
        })
    }

    /// Append one record: written, flushed and synced before returning.
    pub fn append(&self, record: &JournalRecord) -> Result<(), SweepError> {
        let mut line = serde_json::to_string(record).expect("journal record serialises");
        line.push('\n');
        let mut f = self.file.lock().unwrap_or_else(|p| p.into_inner());
        f.write_all(line.as_bytes()).map_err(io_err(&self.path))?;
        f.flush().map_err(io_err(&self.path))?;
        f.sync_data().map_err(io_err(&self.path))
    }

    /// The journal's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

struct Loaded {
    replay: Replay,
    /// Byte length of the valid prefix (`None`: not even a complete header).
    valid_len: Option<u64>,
    warnings: Vec<String>,
}

/// Parse a journal's text: header check, records, torn last line.
fn parse_journal(
    path: &Path,
    text: &[u8],
    header: &JournalHeader,
    points: &[GridPoint],
) -> Result<Loaded, SweepError> {
    let mut replay = Replay::default();
    let mut warnings = Vec::new();
    let mut offset = 0usize;
    let mut valid_len: Option<u64> = None;
    let lines: Vec<&[u8]> = text.split_inclusive(|&b| b == b'\n').collect();
    let n = lines.len();
    for (i, raw) in lines.iter().enumerate() {
        let line_no = i + 1;
        // NOTE: a record is written with its newline in one write, so only a last line without
        // its newline can be torn (a kill during the write); a complete line that does not parse
        // is damage, never silently dropped.
        let unfinished = i + 1 == n && !raw.ends_with(b"\n");
        let line = raw.strip_suffix(b"\n").unwrap_or(raw);
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let torn = |what: &str| {
            format!(
                "{}:{line_no}: ignored an incomplete last line ({what}); the run it recorded will be simulated again",
                path.display()
            )
        };
        if i == 0 {
            match serde_json::from_slice::<JournalHeader>(line) {
                Ok(found) => {
                    if found.config_hash != header.config_hash {
                        return Err(SweepError::JournalMismatch {
                            path: path.to_path_buf(),
                            found: found.config_hash,
                            expected: header.config_hash.clone(),
                        });
                    }
                }
                Err(e) if unfinished => {
                    warnings.push(torn(&format!("journal header: {e}")));
                    return Ok(Loaded {
                        replay,
                        valid_len: None,
                        warnings,
                    });
                }
                Err(e) => {
                    return Err(SweepError::JournalCorrupt {
                        path: path.to_path_buf(),
                        line: line_no,
                        message: format!("not an xwind sweep journal header: {e}"),
                    })
                }
            }
        } else if !line.iter().all(u8::is_ascii_whitespace) {
            match serde_json::from_slice::<JournalRecord>(line) {
                Ok(rec) => {
                    let ok = points.get(rec.point).is_some_and(|p| {
                        p.vehicle_speed_kmh == rec.vehicle_speed_kmh
                            && p.attack_angle_deg == rec.attack_angle_deg
                    });
                    if !ok {
                        return Err(SweepError::JournalCorrupt {
                            path: path.to_path_buf(),
                            line: line_no,
                            message: format!(
                                "grid point {} (V_T = {} km/h, α_w = {}°) is not in this sweep's grid",
                                rec.point, rec.vehicle_speed_kmh, rec.attack_angle_deg
                            ),
                        });
                    }
                    replay
                        .runs
                        .entry((rec.point, rec.wind_ms.to_bits()))
                        .or_insert_with(|| rec.run_record());
                }
                Err(e) if unfinished => {
                    warnings.push(torn(&e.to_string()));
                    break;
                }
                Err(e) => {
                    return Err(SweepError::JournalCorrupt {
                        path: path.to_path_buf(),
                        line: line_no,
                        message: e.to_string(),
                    })
                }
            }
        }
        offset += raw.len();
        valid_len = Some(offset as u64);
    }
    Ok(Loaded {
        replay,
        valid_len,
        warnings,
    })
}
