//! Provenance shown under every figure: program, model, track and aerodynamic coefficient set,
//! and the words "aerodynamic coefficients: ESTIMATE" when they are an estimate (SPEC §3.4).

use std::path::Path;

use serde_json::Value;

use crate::draw::{Area, Txt, H, V};
use crate::error::PlotError;
use crate::markup::text_width;
use crate::style::{font, GREY_TEXT};

/// What the figures were computed with.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Provenance {
    /// Vehicle parameter set, e.g. `CRH380A_v6`.
    pub vehicle: Option<String>,
    /// Track kind, e.g. `ballasted`.
    pub track: Option<String>,
    /// Aerodynamic coefficient set.
    pub aero: Option<String>,
    /// `true` when the aerodynamic coefficients are an estimate.
    pub aero_estimate: bool,
}

fn str_at(v: &Value, ptrs: &[&str]) -> Option<String> {
    ptrs.iter()
        .find_map(|p| v.pointer(p).and_then(|x| x.as_str()).map(str::to_string))
}

impl Provenance {
    /// From a `manifest.json` (sweep) value: `sources.vehicle.name`, `sources.track.kind`,
    /// `sources.aero.name`, `aero_estimate`.
    pub fn from_manifest(m: &Value) -> Provenance {
        Provenance {
            vehicle: str_at(m, &["/sources/vehicle/name", "/model/vehicle/name"]),
            track: str_at(m, &["/sources/track/kind", "/model/track/kind"]),
            aero: str_at(m, &["/sources/aero/name", "/model/aero/name"]),
            aero_estimate: m
                .pointer("/aero_estimate")
                .or_else(|| m.pointer("/sources/aero/estimate"))
                .and_then(Value::as_bool)
                .unwrap_or(false),
        }
    }

    /// From a `summary.json` value (`track`, `aero.name`, `aero.estimate`; the vehicle from a
    /// `model.vehicle` or `vehicle` key when the CLI writes one).
    pub fn from_summary(s: &Value) -> Provenance {
        Provenance {
            vehicle: str_at(
                s,
                &[
                    "/model/vehicle",
                    "/model/vehicle/name",
                    "/vehicle",
                    "/vehicle/name",
                ],
            ),
            track: str_at(s, &["/track", "/model/track"]),
            aero: str_at(s, &["/aero/name"]),
            aero_estimate: s
                .pointer("/aero/estimate")
                .and_then(Value::as_bool)
                .unwrap_or(false),
        }
    }

    /// Read `manifest.json` in `dir` if it exists (missing or unreadable: `None`).
    pub fn read_manifest(dir: &Path) -> Option<Provenance> {
        let text = std::fs::read_to_string(dir.join("manifest.json")).ok()?;
        let v: Value = serde_json::from_str(&text).ok()?;
        Some(Provenance::from_manifest(&v))
    }

    /// The caption line.
    pub fn line(&self) -> String {
        self.parts().join(SEP)
    }

    fn parts(&self) -> Vec<String> {
        let mut parts = vec![format!("xwind {}", env!("CARGO_PKG_VERSION"))];
        if let Some(v) = &self.vehicle {
            parts.push(format!("model: {v}"));
        }
        if let Some(t) = &self.track {
            parts.push(format!("{t} track"));
        }
        if let Some(a) = &self.aero {
            parts.push(format!("aero: {a}"));
        }
        if self.aero_estimate {
            parts.push("aerodynamic coefficients: ESTIMATE".to_string());
        }
        parts
    }
}

/// Width of every figure, px.
pub(crate) const FIG_W: f64 = 1000.0;

/// Split `s` into lines that fit `width` px at the caption font (at spaces).
fn wrap(s: &str, width: f64) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for word in s.split(' ') {
        let trial = if cur.is_empty() {
            word.to_string()
        } else {
            format!("{cur} {word}")
        };
        if !cur.is_empty() && text_width(&trial, font::CAPTION) > width {
            lines.push(std::mem::take(&mut cur));
            cur = word.to_string();
        } else {
            cur = trial;
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

fn caption_lines(notes: &[String]) -> Vec<String> {
    notes.iter().flat_map(|n| wrap(n, FIG_W - 30.0)).collect()
}

/// The provenance, wrapped between its parts (a part such as "aerodynamic coefficients:
/// ESTIMATE" is never split).
fn provenance_lines(prov: &Provenance) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for part in prov.parts() {
        let trial = if cur.is_empty() {
            part.clone()
        } else {
            format!("{cur}{SEP}{part}")
        };
        if !cur.is_empty() && text_width(&trial, font::CAPTION) > FIG_W - 30.0 {
            lines.push(std::mem::take(&mut cur));
            cur = part;
        } else {
            cur = trial;
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

const SEP: &str = "  ·  ";

/// Height in px taken by a caption of `notes` plus the provenance, wrapped to the figure width.
pub(crate) fn caption_height(notes: &[String], prov: &Provenance) -> i32 {
    12 + 19 * (caption_lines(notes).len() + provenance_lines(prov).len()) as i32 + 4
}

/// Draw the notes and the provenance line at the bottom of a figure of height `h`.
pub(crate) fn draw_caption(
    area: &Area,
    h: i32,
    notes: &[String],
    prov: &Provenance,
) -> Result<(), PlotError> {
    let prov_lines = provenance_lines(prov);
    let mut y = h - caption_height(notes, prov) + 12;
    for n in &caption_lines(notes) {
        Txt::new(n, font::CAPTION)
            .color(GREY_TEXT)
            .anchor(H::Left, V::Top)
            .draw(area, (14, y))?;
        y += 19;
    }
    for line in &prov_lines {
        let mut t = Txt::new(line, font::CAPTION)
            .color(GREY_TEXT)
            .anchor(H::Left, V::Top);
        if prov.aero_estimate {
            t = t.italic();
        }
        t.draw(area, (14, y))?;
        y += 19;
    }
    Ok(())
}

/// Draw a figure title at the top.
pub(crate) fn draw_title(area: &Area, s: &str) -> Result<(), PlotError> {
    Txt::new(s, font::TITLE)
        .bold()
        .anchor(H::Left, V::Top)
        .draw(area, (14, 10))
}
