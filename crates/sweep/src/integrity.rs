//! What keeps a results folder honest (SPEC §5 "Integrity"):
//!
//! - every journal record is **bound** to its configuration (the header's `config_hash`, written
//!   into the record) and carries a **checksum** of its own content (`crc32:` of the record's
//!   JSON line without the `check` field), so that a record spliced in from another sweep, or
//!   damaged by two writers or by the disk, is found and reported by its line ([`seal`],
//!   [`verify`]);
//! - damage is **repairable** without losing valid work: [`repair_journal`] moves damaged lines to
//!   `journal.damaged.jsonl` and keeps every valid record;
//! - a write that fails for want of space (a full disk, a quota, a file-size limit) says so and
//!   leaves the previous files intact ([`write_failed`]).
//!
//! The checksum guards against accidents (a torn or interleaved write, a record copied from
//! another results folder, bit rot), not against someone who edits a record and recomputes it.

use crate::layout::DAMAGED_FILE;
use std::fs::{self, File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use crate::error::SweepError;
use crate::grid::GridPoint;
use crate::journal::{io_err, parse_journal, Damaged, JournalHeader, JournalRecord};
use crate::layout::JOURNAL_FILE;

/// Prefix of a record's checksum.
const CHECK_PREFIX: &str = "crc32:";

/// The checksum of `record` as written in its `check` field: CRC-32 of its JSON text without
/// `check` (the `config_hash` included).
fn checksum(record: &JournalRecord) -> String {
    let bare = JournalRecord {
        check: None,
        ..record.clone()
    };
    let text = serde_json::to_string(&bare).expect("journal record serialises");
    format!("{CHECK_PREFIX}{:08x}", crc32fast::hash(text.as_bytes()))
}

/// The journal line (without its newline) of `record` bound to `config_hash`, with its checksum.
pub fn seal(record: &JournalRecord, config_hash: &str) -> String {
    let mut sealed = JournalRecord {
        config_hash: Some(config_hash.to_string()),
        check: None,
        ..record.clone()
    };
    sealed.check = Some(checksum(&sealed));
    serde_json::to_string(&sealed).expect("journal record serialises")
}

/// Check a parsed record against the journal it is in: its checksum matches its content and it
/// is bound to `config_hash`. From journal `format` 2 both are required; a format-1 record
/// carries neither (it is bound only by its journal's header).
pub fn verify(record: &JournalRecord, config_hash: &str, format: u32) -> Result<(), String> {
    match (&record.config_hash, &record.check) {
        (None, None) if format < 2 => return Ok(()),
        (None, None) => {
            return Err(format!(
                "the record carries no configuration hash and checksum (required from journal \
                 format 2; this journal is format {format})"
            ))
        }
        (None, Some(_)) => {
            return Err(String::from(
                "the record has a checksum but no configuration hash",
            ))
        }
        (Some(_), None) => {
            return Err(String::from(
                "the record has a configuration hash but no checksum",
            ))
        }
        (Some(_), Some(found)) => {
            let expected = checksum(record);
            if *found != expected {
                return Err(format!(
                    "checksum {found} does not match the record's content ({expected}): the line \
                     was altered or damaged"
                ));
            }
        }
    }
    match &record.config_hash {
        Some(h) if h != config_hash => Err(format!(
            "the record belongs to another configuration ({h}; this journal's is {config_hash}): \
             it was copied from another sweep's journal"
        )),
        _ => Ok(()),
    }
}

/// Line numbers of `damaged`, as `3, 7, 9` (the first 10, then `…`).
pub(crate) fn line_list(damaged: &[Damaged]) -> String {
    let mut s: Vec<String> = damaged
        .iter()
        .take(10)
        .map(|d| d.line.to_string())
        .collect();
    if damaged.len() > 10 {
        s.push(String::from("…"));
    }
    s.join(", ")
}

/// Whether `e` means there is no room to write: a full disk, a quota or a file-size limit
/// (`ulimit -f`; the process must ignore SIGXFSZ to see the error).
pub fn is_out_of_space(e: &std::io::Error) -> bool {
    use std::io::ErrorKind;
    matches!(
        e.kind(),
        ErrorKind::StorageFull | ErrorKind::FileTooLarge | ErrorKind::QuotaExceeded
    )
}

/// The error of a failed write to `path`: [`SweepError::NoSpace`] saying what was kept (`kept`,
/// if `cleaned_up`) when there was no room, else [`SweepError::Io`].
pub fn write_failed(
    path: &Path,
    source: std::io::Error,
    cleaned_up: bool,
    kept: &str,
) -> SweepError {
    if is_out_of_space(&source) && cleaned_up {
        SweepError::NoSpace {
            path: path.to_path_buf(),
            source,
            kept: kept.to_string(),
        }
    } else {
        SweepError::io(path, source)
    }
}

/// What [`repair_journal`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RepairReport {
    /// The journal.
    pub journal: PathBuf,
    /// Valid records kept.
    pub kept: usize,
    /// Damaged lines moved (a torn last line included), by line number in the journal as it was.
    pub moved_lines: Vec<usize>,
    /// Where they were moved to (`journal.damaged.jsonl`).
    pub damaged_file: PathBuf,
}

impl RepairReport {
    /// One sentence for the user.
    pub fn summary(&self) -> String {
        if self.moved_lines.is_empty() {
            return format!(
                "{}: nothing to repair ({} valid records)",
                self.journal.display(),
                self.kept
            );
        }
        let lines: Vec<String> = self.moved_lines.iter().map(|l| l.to_string()).collect();
        format!(
            "{}: repaired: kept {} valid records, moved {} damaged line{} (line{} {}) to {}",
            self.journal.display(),
            self.kept,
            self.moved_lines.len(),
            if self.moved_lines.len() == 1 { "" } else { "s" },
            if self.moved_lines.len() == 1 { "" } else { "s" },
            lines.join(", "),
            self.damaged_file.display()
        )
    }
}

/// Repair the journal of `dir` for `header`: every damaged line (one that does not parse, names a
/// grid point not in `points`, or fails [`verify`]) and a torn last line are appended to
/// `journal.damaged.jsonl`, then the journal is rewritten (atomically: a temporary file renamed
/// over it) with its header and every valid record, byte for byte. A journal of another
/// configuration is not repaired ([`SweepError::JournalMismatch`]); no journal: nothing to do.
pub fn repair_journal(
    dir: &Path,
    header: &JournalHeader,
    points: &[GridPoint],
) -> Result<RepairReport, SweepError> {
    let path = dir.join(JOURNAL_FILE);
    let damaged_file = dir.join(DAMAGED_FILE);
    let mut report = RepairReport {
        journal: path.clone(),
        kept: 0,
        moved_lines: Vec::new(),
        damaged_file: damaged_file.clone(),
    };
    if !path.exists() {
        return Ok(report);
    }
    let mut text = Vec::new();
    File::open(&path)
        .and_then(|mut f| f.read_to_end(&mut text))
        .map_err(io_err(&path))?;
    let loaded = parse_journal(&path, &text, header, points)?;
    report.kept = loaded.records.len();
    let moved: Vec<&Damaged> = loaded.damaged.iter().chain(loaded.torn.iter()).collect();
    if moved.is_empty() {
        return Ok(report);
    }
    // First the damaged lines are kept elsewhere, then the journal is replaced: a failure at any
    // point loses nothing.
    let mut aside = Vec::new();
    for d in &moved {
        aside.extend_from_slice(&text[d.bytes.clone()]);
        if !aside.ends_with(b"\n") {
            aside.push(b'\n');
        }
    }
    let mut f = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&damaged_file)
        .map_err(io_err(&damaged_file))?;
    f.write_all(&aside)
        .and_then(|()| f.sync_data())
        .map_err(io_err(&damaged_file))?;
    let mut clean = text[loaded.header.clone()].to_vec();
    for r in &loaded.records {
        clean.extend_from_slice(&text[r.clone()]);
        if !clean.ends_with(b"\n") {
            clean.push(b'\n');
        }
    }
    let tmp = dir.join(format!("{JOURNAL_FILE}.repair.tmp"));
    let written = File::create(&tmp).and_then(|mut f| {
        f.write_all(&clean)?;
        f.sync_data()
    });
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(write_failed(
            &tmp,
            e,
            true,
            "the journal was not changed (its damaged lines are also in journal.damaged.jsonl)",
        ));
    }
    fs::rename(&tmp, &path).map_err(io_err(&path))?;
    report.moved_lines = moved.iter().map(|d| d.line).collect();
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::record::CriterionObs;
    use xwind_solver::RunStatus;

    fn record() -> JournalRecord {
        let mut criteria = std::collections::BTreeMap::new();
        criteria.insert(
            String::from("unloading"),
            CriterionObs {
                exceeded: true,
                margin: Some(0.125),
                value: Some(0.9),
                ..CriterionObs::default()
            },
        );
        JournalRecord {
            point: 3,
            vehicle_speed_kmh: 300.0,
            attack_angle_deg: 90.0,
            wind_ms: 21.5,
            outcome: RunStatus::Completed,
            criteria,
            config_hash: None,
            check: None,
        }
    }

    #[test]
    fn a_sealed_record_verifies_and_any_change_of_content_is_found() {
        let line = seal(&record(), "fnv1a64:1");
        let rec: JournalRecord = serde_json::from_str(&line).unwrap();
        assert_eq!(verify(&rec, "fnv1a64:1", 2), Ok(()));
        let e = verify(&rec, "fnv1a64:2", 2).unwrap_err();
        assert!(e.contains("another configuration"), "{e}");
        let edited: JournalRecord = serde_json::from_str(&line.replace("21.5", "21.25")).unwrap();
        let e = verify(&edited, "fnv1a64:1", 2).unwrap_err();
        assert!(e.contains("checksum"), "{e}");
        // Rebinding a record to another configuration without its checksum is found too.
        let rebound: JournalRecord =
            serde_json::from_str(&line.replace("fnv1a64:1", "fnv1a64:2")).unwrap();
        assert!(verify(&rebound, "fnv1a64:2", 2).is_err());
    }

    #[test]
    fn an_unbound_record_is_accepted_only_in_a_format_1_journal() {
        assert_eq!(verify(&record(), "fnv1a64:1", 1), Ok(()));
        assert!(verify(&record(), "fnv1a64:1", 2).is_err());
    }
}
