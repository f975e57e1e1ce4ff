//! JSON Schemas (draft 2020-12) of every file xwind reads or writes, generated from the Rust
//! types that read and write them (`schemars`, derived next to the serde derives), so that a
//! schema cannot drift from the code. Committed under `schemas/` at the workspace root; the
//! test `crates/sweep/tests/schemas.rs` regenerates them and fails on a difference
//! (`XWIND_BLESS=1` rewrites them), and validates the committed `results/paper/` files.
//!
//! What a schema cannot say: ranges and cross-field rules (U_min < U_max, a grid strictly
//! increasing, a time step below the stability limit) are checked when the file is read, with an
//! error naming the key; the schema describes the structure, the types and the documentation of
//! every key (the doc comments of the fields).

use schemars::{generate::SchemaSettings, JsonSchema};
use serde_json::Value;

/// One schema: the file it describes and the schema itself.
#[derive(Debug, Clone)]
pub struct FileSchema {
    /// File name under `schemas/` (`boundaries.schema.json`).
    pub file: &'static str,
    /// What it describes.
    pub describes: &'static str,
    /// The schema.
    pub schema: Value,
}

fn schema_of<T: JsonSchema>(id: &str, title: &str) -> Value {
    let mut s = SchemaSettings::draft2020_12()
        .into_generator()
        .into_root_schema_for::<T>();
    s.insert("$id".into(), Value::String(format!("xwind:schemas/{id}")));
    s.insert("title".into(), Value::String(title.to_string()));
    s.to_value()
}

macro_rules! file_schema {
    ($file:literal, $t:ty, $describes:literal) => {
        FileSchema {
            file: $file,
            describes: $describes,
            schema: schema_of::<$t>($file, $describes),
        }
    };
}

/// Every schema, in a fixed order.
pub fn all() -> Vec<FileSchema> {
    vec![
        file_schema!(
            "sweep.schema.json",
            crate::SweepFile,
            "xwind sweep file (sweeps/*.json)"
        ),
        file_schema!(
            "model.schema.json",
            xwind_solver::ModelFile,
            "xwind model file (as printed by `xwind model show`)"
        ),
        file_schema!(
            "summary.schema.json",
            xwind_solver::Summary,
            "summary.json of `xwind simulate --out` (and `--json`)"
        ),
        file_schema!(
            "boundaries.schema.json",
            crate::Boundaries,
            "boundaries.json of a search sweep"
        ),
        file_schema!(
            "alignments.schema.json",
            crate::AlignmentIndex,
            "alignments.json of a sweep over several track alignments"
        ),
        file_schema!(
            "study.schema.json",
            crate::Study,
            "study.json of a parameter study"
        ),
        file_schema!(
            "manifest.schema.json",
            crate::Manifest,
            "manifest.json of a sweep or study"
        ),
        file_schema!(
            "journal-header.schema.json",
            crate::JournalHeader,
            "first line of journal.jsonl"
        ),
        file_schema!(
            "journal-record.schema.json",
            crate::JournalRecord,
            "every further line of journal.jsonl (one finished simulation)"
        ),
        file_schema!(
            "compare.schema.json",
            crate::Comparison,
            "compare.json of `xwind compare`"
        ),
        file_schema!(
            "restrict.schema.json",
            crate::Restriction,
            "restrict.json of `xwind restrict`"
        ),
        file_schema!(
            "findings.schema.json",
            Vec<crate::findings::Finding>,
            "findings.json of `xwind reproduce`"
        ),
    ]
}

/// The text of a schema file (pretty, trailing newline).
pub fn to_text(s: &FileSchema) -> String {
    let mut t = serde_json::to_string_pretty(&s.schema).expect("a schema serialises");
    t.push('\n');
    t
}
