//! One sweep file over several track alignments (SPEC §3.8: "a sweep may give a_q"): EN 14067-6
//! asks for characteristic wind curves at several uncompensated lateral accelerations a_q, so a
//! sweep file may list `"alignments": [ … ]` instead of one `alignment`. The sweep then runs once
//! per alignment, each into `<out>/alignments/<label>/` with its own journal, `boundaries.json`,
//! manifest and figures (the alignment is part of the model, so of the configuration hash: each
//! resumes, shards and merges on its own, exactly as a file with that one `alignment` would),
//! and writes the index `<out>/alignments.json` ([`AlignmentIndex`]): per alignment its folder,
//! the curve resolved at every grid speed and B_W, B_D of every grid point.
//!
//! The label names the alignment by what the file gives, so that a folder says what it holds:
//! `tangent`, or the direction followed by the given values, `left-h110-aq0.5` (`R` radius in m,
//! `h` cant in mm, `aq` a_q in m/s²). Two entries with one label are
//! refused when the file is read.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use xwind_solver::model::{Alignment, CurveDirection};

use crate::boundaries::Boundaries;
use crate::spec::SweepSpec;

/// Schema identifier of `alignments.json`.
pub const ALIGNMENTS_SCHEMA: &str = "xwind.alignments/1";
/// File name of the index of a sweep over alignments.
pub const ALIGNMENTS_FILE: &str = "alignments.json";
/// The folder under the results folder that holds one sub-folder per alignment.
pub const ALIGNMENTS_DIR: &str = "alignments";

/// The label of an alignment: its folder name under [`ALIGNMENTS_DIR`].
pub fn alignment_label(a: &Alignment) -> String {
    match a {
        Alignment::Tangent => String::from("tangent"),
        Alignment::Curve(c) => {
            let mut s = String::from(match c.direction {
                CurveDirection::Left => "left",
                CurveDirection::Right => "right",
            });
            let parts = [
                ("R", c.radius_m),
                ("h", c.cant_mm),
                ("aq", c.a_q_ms2),
                ("T", c.transition_m),
                ("S", c.start_before_transition_m),
            ];
            for (tag, v) in parts {
                if let Some(v) = v {
                    s.push_str(&format!("-{tag}{v}"));
                }
            }
            s
        }
    }
}

/// The folder of one alignment's sweep in the results folder `out`.
pub fn alignment_dir(out: &Path, a: &Alignment) -> PathBuf {
    out.join(ALIGNMENTS_DIR).join(alignment_label(a))
}

/// The sweep of one alignment: the spec with the model's alignment replaced and the list
/// emptied (its configuration hash is that of a file giving this `alignment`).
pub fn with_alignment(spec: &SweepSpec, a: &Alignment) -> SweepSpec {
    let mut s = spec.clone();
    s.model.track.alignment = a.clone();
    s.alignments = Vec::new();
    s
}

/// One grid point of one alignment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AlignmentPoint {
    /// Vehicle speed V_T, km/h.
    pub vehicle_speed_kmh: f64,
    /// Attack angle α_w, degrees.
    pub attack_angle_deg: f64,
    /// Radius R at this speed, m (`null` on tangent track).
    pub radius_m: Option<f64>,
    /// Cant h, mm (`null` on tangent track).
    pub cant_mm: Option<f64>,
    /// Uncompensated lateral acceleration a_q = V²/R − g·h/1.5 m at this speed, m/s² (`null` on
    /// tangent track).
    pub a_q_ms2: Option<f64>,
    /// Warning boundary B_W, m/s (as in the alignment's `boundaries.json`).
    pub b_w_ms: Option<f64>,
    /// Derailment boundary B_D, m/s.
    pub b_d_ms: Option<f64>,
}

/// One alignment of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AlignmentEntry {
    /// The label, also the folder name.
    pub label: String,
    /// The folder of its sweep, relative to the results folder (`alignments/<label>`).
    pub folder: String,
    /// The alignment as the sweep file gives it.
    pub alignment: Alignment,
    /// The configuration hash of its sweep (its journal's and `boundaries.json`'s).
    pub config_hash: String,
    /// Per grid point, row-major.
    pub points: Vec<AlignmentPoint>,
}

/// The content of `alignments.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AlignmentIndex {
    /// [`ALIGNMENTS_SCHEMA`].
    pub schema: String,
    /// Sweep name.
    pub name: String,
    /// The criterion of B_W.
    pub warning_criterion: String,
    /// The alignments, in the sweep file's order.
    pub alignments: Vec<AlignmentEntry>,
}

impl AlignmentIndex {
    /// The index of the boundaries of every alignment (`per_alignment` in `spec.alignments`
    /// order, each of the spec's grid).
    pub fn build(spec: &SweepSpec, per_alignment: &[Boundaries]) -> AlignmentIndex {
        let alignments = spec
            .alignments
            .iter()
            .zip(per_alignment)
            .map(|(a, b)| {
                let model = with_alignment(spec, a).model;
                let points = b
                    .points
                    .iter()
                    .map(|p| {
                        // Checked at every grid speed when the file was read.
                        let c = model.curve_at(p.vehicle_speed_kmh).ok().flatten();
                        let v = p.vehicle_speed_kmh / 3.6;
                        AlignmentPoint {
                            vehicle_speed_kmh: p.vehicle_speed_kmh,
                            attack_angle_deg: p.attack_angle_deg,
                            radius_m: c.map(|c| c.radius_m),
                            cant_mm: c.map(|c| c.cant_m * 1e3),
                            a_q_ms2: c.map(|c| c.a_q(v)),
                            b_w_ms: p.b_w_ms,
                            b_d_ms: p.b_d_ms,
                        }
                    })
                    .collect();
                let label = alignment_label(a);
                AlignmentEntry {
                    folder: format!("{ALIGNMENTS_DIR}/{label}"),
                    label,
                    alignment: a.clone(),
                    config_hash: b.config_hash.clone(),
                    points,
                }
            })
            .collect();
        AlignmentIndex {
            schema: ALIGNMENTS_SCHEMA.to_string(),
            name: spec.name.clone(),
            warning_criterion: spec.boundary_criterion.clone(),
            alignments,
        }
    }

    /// The JSON text written to [`ALIGNMENTS_FILE`].
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("alignment index serialises");
        s.push('\n');
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_transition_names_its_length_and_start_in_the_label() {
        // Two alignments that differ only in their transition get different folders; without
        // one, the label is that of before transitions existed.
        let a = |t: Option<f64>, s: Option<f64>| {
            Alignment::Curve(xwind_solver::model::CurveSpec {
                direction: CurveDirection::Left,
                radius_m: None,
                cant_mm: Some(110.0),
                a_q_ms2: Some(1.0),
                transition_m: t,
                start_before_transition_m: s,
            })
        };
        assert_eq!(alignment_label(&a(None, None)), "left-h110-aq1");
        assert_eq!(alignment_label(&a(Some(200.0), None)), "left-h110-aq1-T200");
        assert_eq!(
            alignment_label(&a(Some(200.0), Some(20.0))),
            "left-h110-aq1-T200-S20"
        );
    }
}
