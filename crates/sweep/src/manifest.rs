//! `manifest.json`: what a sweep was run with (resolved sweep and model, their sources, whether
//! the aerodynamic coefficients are an estimate), by which program, how long it took and on how
//! many threads. Unlike `boundaries.json` and `study.json` it holds wall times, so it differs
//! between runs.

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::layout::{BOUNDARIES_FILE, JOURNAL_FILE, MANIFEST_FILE, STUDY_FILE};
use crate::search::{SecantVariable, WIND_RESOLUTION_MS};
use crate::shard::{Shard, SHARDS_DIR, SHARD_FILE};
use crate::spec::SweepSpec;
use crate::{PROGRAM_VERSION, SEARCH_VERSION};

/// Schema identifier of `manifest.json`.
pub const MANIFEST_SCHEMA: &str = "xwind.manifest/1";

/// The program that wrote the results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProgramInfo {
    /// `xwind`.
    pub name: String,
    /// Program version.
    pub version: String,
    /// Source revision: `git describe --always --dirty --tags` when the program was built
    /// (`unknown` outside a git checkout, and in manifests written before it was recorded).
    #[serde(default = "unknown")]
    pub revision: String,
}

fn unknown() -> String {
    String::from("unknown")
}

/// Where the inputs came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sources {
    /// `built-in` or the model file named by the sweep.
    pub model: String,
    /// Vehicle parameter set: `{ "name", "source" }` from the model.
    pub vehicle: Value,
    /// Track parameter set: `{ "kind", "name", "source" }` from the model.
    pub track: Value,
    /// Aerodynamic coefficients: `{ "name", "source", "estimate" }` from the model.
    pub aero: Value,
    /// Overrides applied to the model, by key path.
    pub overrides: Value,
}

/// The search settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SearchInfo {
    /// Search algorithm version (part of the configuration hash).
    pub algorithm: String,
    /// Variable of the secant step.
    pub secant_variable: SecantVariable,
    /// Resolution of the winds asked for, m/s.
    pub wind_resolution_ms: f64,
    /// Zero wind (when U_min = 0) is taken as not exceeded without a run.
    pub zero_wind_assumed_safe: bool,
    /// Grid points searched in levels, warm-started from their neighbours
    /// (`xwind_sweep::search::schedule`).
    #[serde(default)]
    pub warm_start: bool,
}

/// This session's execution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RunInfo {
    /// When this session started, UTC, RFC 3339 (`2026-12-17T18:21:57Z`; empty in manifests
    /// written before it was recorded).
    #[serde(default)]
    pub started_utc: String,
    /// When it finished (the manifest was written), UTC, RFC 3339.
    #[serde(default)]
    pub finished_utc: String,
    /// Wall time of this session, s.
    pub wall_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Simulations run in this session.
    pub simulations_run: usize,
    /// Runs replayed from the journal.
    pub simulations_reused: usize,
    /// Whether the session started over (`--fresh`).
    pub fresh: bool,
    /// Warnings of this session (e.g. a torn journal line).
    pub warnings: Vec<String>,
    /// Simulated time of this session's runs and what the settled-run stop saved (absent for
    /// simulators that do not count it, and in manifests written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulated: Option<SimulatedTime>,
}

/// Simulated time of a session's runs (`xwind_solver::settle`: runs stopped as settled).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulatedTime {
    /// Runs simulated.
    pub runs: u64,
    /// Simulated time of all of them, from t = 0 to where each ended, s (a run continued from a
    /// shared prelude counts the prelude's time too).
    pub simulated_s: f64,
    /// Runs stopped as settled.
    pub settled_runs: u64,
    /// Simulated time the settled runs did not need: their end time minus their settled time,
    /// summed, s.
    pub settled_saved_s: f64,
}

impl SimulatedTime {
    /// The sum of two sessions' (or shards') counts.
    pub fn plus(self, o: SimulatedTime) -> SimulatedTime {
        SimulatedTime {
            runs: self.runs + o.runs,
            simulated_s: self.simulated_s + o.simulated_s,
            settled_runs: self.settled_runs + o.settled_runs,
            settled_saved_s: self.settled_saved_s + o.settled_saved_s,
        }
    }
}

/// The shard a manifest belongs to (a shard's own `manifest.json`, [`crate::shard`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShardInfo {
    /// Which shard.
    pub shard: Shard,
    /// Its grid points: row-major indices `[from, to)`.
    pub points: [usize; 2],
    /// The machine it ran on ([`crate::lock::host_name`]).
    pub host: String,
}

/// One shard of a merged sweep, as its own manifest reported it (the last session of the shard:
/// a resumed shard's earlier sessions are in its journal, not here).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShardSummary {
    /// Which shard, and where it ran.
    #[serde(flatten)]
    pub info: ShardInfo,
    /// Its last session.
    pub run: RunInfo,
}

/// The content of `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`MANIFEST_SCHEMA`].
    pub schema: String,
    /// The program.
    pub program: ProgramInfo,
    /// Configuration hash (as in the journal header and `boundaries.json`).
    pub config_hash: String,
    /// `true` when the aerodynamic coefficients are an estimate (`model.aero.estimate`).
    pub aero_estimate: bool,
    /// A sentence for readers when they are.
    pub aero_note: Option<String>,
    /// A sentence for readers when the wind scenario's constants are recalled defaults (a gust).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind_note: Option<String>,
    /// A sentence for readers when the criteria are filtered (`criteria.filter`): what is
    /// filtered, and whether its constants are recalled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub criteria_filter_note: Option<String>,
    /// Where the inputs came from.
    pub sources: Sources,
    /// The resolved sweep.
    pub sweep: Value,
    /// The resolved model (every parameter, defaults included).
    pub model: Value,
    /// Search settings (absent for a parameter study, which searches nothing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchInfo>,
    /// This session.
    pub run: RunInfo,
    /// Files in the results folder written by the sweep.
    pub outputs: Vec<String>,
    /// A shard's manifest: which shard (absent for a whole sweep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardInfo>,
    /// A merged sweep (`xwind merge`): its shards, with their hosts and wall times; `run` is then
    /// the merge's own session, with the shards' simulations summed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shards: Option<Vec<ShardSummary>>,
}

fn pick(model: &Value, section: &str, keys: &[&str]) -> Value {
    let mut out = serde_json::Map::new();
    for k in keys {
        let v = model
            .pointer(&format!("/{section}/{k}"))
            .cloned()
            .unwrap_or(Value::Null);
        out.insert((*k).to_string(), v);
    }
    Value::Object(out)
}

impl Manifest {
    /// The manifest of a sweep session.
    pub fn new(spec: &SweepSpec, run: RunInfo) -> Manifest {
        let model = serde_json::to_value(&spec.model).unwrap_or(Value::Null);
        let aero_estimate = model
            .pointer("/aero/estimate")
            .and_then(Value::as_bool)
            .unwrap_or(false);
        let aero_name = model
            .pointer("/aero/name")
            .and_then(Value::as_str)
            .unwrap_or("?")
            .to_string();
        let sources = Sources {
            model: spec
                .model_section
                .file
                .clone()
                .unwrap_or_else(|| String::from("built-in")),
            vehicle: pick(&model, "vehicle", &["name", "source"]),
            track: pick(&model, "track", &["kind", "name", "source"]),
            aero: pick(&model, "aero", &["name", "source", "estimate"]),
            overrides: json!(spec.model_section.overrides),
        };
        Manifest {
            schema: MANIFEST_SCHEMA.to_string(),
            program: ProgramInfo {
                name: String::from("xwind"),
                version: PROGRAM_VERSION.to_string(),
                revision: unknown(),
            },
            config_hash: spec.config_hash(),
            aero_estimate,
            wind_note: spec.model.wind.estimate_note(),
            criteria_filter_note: spec.model.criteria.filter.note(),
            aero_note: aero_estimate.then(|| {
                format!(
                    "The aerodynamic coefficients ('{aero_name}') are an ESTIMATE, not measured data: \
                     critical wind speeds scale with them. Supply your own table for quantitative use."
                )
            }),
            sources,
            sweep: serde_json::to_value(spec.resolved()).unwrap_or(Value::Null),
            model,
            search: spec.search_config().map(|c| SearchInfo {
                algorithm: SEARCH_VERSION.to_string(),
                secant_variable: c.secant_variable,
                wind_resolution_ms: WIND_RESOLUTION_MS,
                zero_wind_assumed_safe: c.u_min_ms == 0.0,
                warm_start: c.warm_start,
            }),
            run,
            outputs: vec![
                JOURNAL_FILE.to_string(),
                if spec.is_study() {
                    STUDY_FILE.to_string()
                } else {
                    BOUNDARIES_FILE.to_string()
                },
                MANIFEST_FILE.to_string(),
            ],
            shard: None,
            shards: None,
        }
    }

    /// Make this the manifest of a shard: its results file is the shard's.
    pub fn set_shard(&mut self, info: ShardInfo) {
        self.outputs = vec![
            JOURNAL_FILE.to_string(),
            SHARD_FILE.to_string(),
            MANIFEST_FILE.to_string(),
        ];
        self.shard = Some(info);
    }

    /// Make this the manifest of a merged sweep: its journals are the shards'.
    pub fn set_shards(&mut self, shards: Vec<ShardSummary>) {
        let n = shards.first().map_or(0, |s| s.info.shard.n);
        self.outputs.retain(|f| f != JOURNAL_FILE);
        self.outputs
            .extend((1..=n).map(|k| format!("{SHARDS_DIR}/{k}-of-{n}/{JOURNAL_FILE}")));
        self.shards = Some(shards);
    }

    /// Read a `manifest.json`.
    pub fn read(path: &std::path::Path) -> Result<Manifest, crate::SweepError> {
        let text = std::fs::read_to_string(path).map_err(|e| crate::SweepError::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| crate::SweepError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// The JSON text written to `manifest.json`.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("manifest serialises");
        s.push('\n');
        s
    }
}

/// A time as UTC in RFC 3339 with whole seconds (`2026-12-17T18:21:57Z`); times before 1970 as
/// the epoch.
pub fn rfc3339_utc(t: std::time::SystemTime) -> String {
    let secs = t
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rem) = (secs / 86_400, secs % 86_400);
    let (y, m, d) = civil_from_days(days as i64);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The proleptic Gregorian date of a day count from 1970-01-01: years of 400 (146 097 days)
/// split into centuries, 4-year cycles and years, with the year starting on 1 March so that the
/// leap day falls at its end.
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468; // days from 0000-03-01
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097); // day of the 400-year era, 0 … 146 096
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365; // 0 … 399
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100); // day of the March-based year
    let mp = (5 * doy + 2) / 153; // month from March, 0 … 11
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, UNIX_EPOCH};

    #[test]
    fn rfc3339_of_known_instants() {
        let at = |s: u64| rfc3339_utc(UNIX_EPOCH + Duration::from_secs(s));
        assert_eq!(at(0), "1970-01-01T00:00:00Z");
        // `date -u -d @951782400` = 2000-02-29 00:00:00 (a leap day of a century leap year).
        assert_eq!(at(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(at(951_868_799), "2000-02-29T23:59:59Z");
        // 2026-12-17T18:21:57Z = 1797531717 s (`date -u -d 2026-12-17T18:21:57Z +%s`).
        assert_eq!(at(1_797_531_717), "2026-12-17T18:21:57Z");
        // 2100 is not a leap year: 2100-02-28 (4107456000 s) + 1 day = 2100-03-01.
        assert_eq!(at(4_107_456_000), "2100-02-28T00:00:00Z");
        assert_eq!(at(4_107_542_400), "2100-03-01T00:00:00Z");
    }
}
