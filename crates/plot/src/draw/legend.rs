//! The legend box: rows of swatch (line, marker or fill), label, note and second line.

use plotters::prelude::*;

use super::{marker, polyline, rect, Area, Stroke, Txt};
use crate::error::PlotError;
use crate::markup;
use crate::style::{font, Marker};

/// What one legend row shows on its left.
#[derive(Debug, Clone)]
pub(crate) enum Swatch {
    /// A line sample, with an optional marker on it.
    Line(Stroke, Option<(Marker, RGBColor, bool)>),
    /// A marker alone.
    Marker(Marker, RGBColor, bool),
    /// A filled box.
    Fill(RGBColor),
    /// Nothing (a heading or a note).
    None,
}

/// One legend row: swatch, label (markup allowed), optional grey note after the label (e.g. the
/// criterion key), optional second line.
#[derive(Debug, Clone)]
pub(crate) struct LegendRow {
    pub swatch: Swatch,
    pub label: String,
    pub note: Option<String>,
    pub second: Option<String>,
    pub bold: bool,
}

impl LegendRow {
    pub fn new(swatch: Swatch, label: impl Into<String>) -> Self {
        LegendRow {
            swatch,
            label: label.into(),
            note: None,
            second: None,
            bold: false,
        }
    }
    pub fn note(mut self, n: impl Into<String>) -> Self {
        self.note = Some(n.into());
        self
    }
    pub fn second(mut self, s: impl Into<String>) -> Self {
        self.second = Some(s.into());
        self
    }
    pub fn bold(mut self) -> Self {
        self.bold = true;
        self
    }
}

const SWATCH_W: f64 = 34.0;
const ROW_H: f64 = 22.0;

/// Width and height in px a legend needs.
pub(crate) fn legend_size(rows: &[LegendRow]) -> (f64, f64) {
    let mut w: f64 = 0.0;
    let mut h = 8.0;
    for r in rows {
        let bold = if r.bold { 1.12 } else { 1.0 };
        let mut rw = SWATCH_W + 8.0 + bold * markup::text_width(&r.label, font::LEGEND);
        if let Some(n) = &r.note {
            rw += 6.0 + markup::text_width(n, font::LEGEND);
        }
        if let Some(s) = &r.second {
            rw = rw.max(SWATCH_W + 8.0 + markup::text_width(s, font::LEGEND));
            h += ROW_H - 3.0;
        }
        w = w.max(rw);
        h += ROW_H;
    }
    (w + 16.0, h + 2.0)
}

/// Draw a legend with its top-left corner at `at` (a light frame around it).
pub(crate) fn legend(area: &Area, at: (i32, i32), rows: &[LegendRow]) -> Result<(), PlotError> {
    let (w, h) = legend_size(rows);
    let (x0, y0) = (at.0 as f64, at.1 as f64);
    rect(
        area,
        at,
        ((x0 + w) as i32, (y0 + h) as i32),
        WHITE.mix(0.92),
        true,
        1,
    )?;
    rect(
        area,
        at,
        ((x0 + w) as i32, (y0 + h) as i32),
        RGBColor(0xB0, 0xB0, 0xB0).to_rgba(),
        false,
        1,
    )?;
    let mut y = y0 + 6.0 + ROW_H / 2.0;
    for r in rows {
        let sx = x0 + 8.0;
        match &r.swatch {
            Swatch::Line(s, m) => {
                polyline(area, &[(sx, y), (sx + SWATCH_W, y)], *s)?;
                if let Some((mk, c, filled)) = m {
                    marker(area, (sx + SWATCH_W / 2.0, y), *mk, *c, *filled, 5.5)?;
                }
            }
            Swatch::Marker(mk, c, filled) => {
                marker(area, (sx + SWATCH_W / 2.0, y), *mk, *c, *filled, 5.5)?;
            }
            Swatch::Fill(c) => {
                rect(
                    area,
                    (sx as i32, (y - 8.0) as i32),
                    ((sx + SWATCH_W) as i32, (y + 8.0) as i32),
                    c.to_rgba(),
                    true,
                    1,
                )?;
                rect(
                    area,
                    (sx as i32, (y - 8.0) as i32),
                    ((sx + SWATCH_W) as i32, (y + 8.0) as i32),
                    RGBColor(0x99, 0x99, 0x99).to_rgba(),
                    false,
                    1,
                )?;
            }
            Swatch::None => {}
        }
        let tx = if matches!(r.swatch, Swatch::None) {
            sx
        } else {
            sx + SWATCH_W + 8.0
        };
        let mut t = Txt::new(&r.label, font::LEGEND);
        if r.bold {
            t = t.bold();
        }
        t.draw(area, (tx as i32, y as i32))?;
        if let Some(n) = &r.note {
            let nx = tx + t.width() + 6.0;
            Txt::new(n, font::LEGEND)
                .color(crate::style::GREY_TEXT)
                .draw(area, (nx as i32, y as i32))?;
        }
        if let Some(s) = &r.second {
            y += ROW_H - 3.0;
            Txt::new(s, font::LEGEND)
                .color(crate::style::GREY_TEXT)
                .draw(area, (tx as i32, y as i32))?;
        }
        y += ROW_H;
    }
    Ok(())
}
