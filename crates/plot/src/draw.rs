//! Drawing primitives on top of the plotters SVG backend, all in pixel coordinates: the figure
//! file ([`render`]), text, polylines (solid or dashed, split at gaps), filled polygons, markers,
//! and the legend box. Figures draw their data through these so that line clipping, NaN gaps and
//! marker shapes are handled in one place.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use crate::error::PlotError;
use crate::markup;
use crate::style::{font, Marker};

/// The drawing area of a figure (pixel coordinates, origin top left).
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Draw a figure into `path` (SVG, `size` px) with `draw`, turn label markup into tspans and write
/// the file. Returns the path.
pub(crate) fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Result<(), PlotError>,
) -> Result<PathBuf, PlotError> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    let svg = markup::apply(&buf);
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| PlotError::io(dir, e))?;
        }
    }
    std::fs::write(path, svg).map_err(|e| PlotError::io(path, e))?;
    Ok(path.to_path_buf())
}

/// Horizontal anchor.
#[derive(Debug, Clone, Copy)]
pub(crate) enum H {
    Left,
    Center,
    Right,
}

/// Vertical anchor.
#[derive(Debug, Clone, Copy)]
pub(crate) enum V {
    Top,
    Center,
    Bottom,
}

/// A text to draw.
#[derive(Debug, Clone)]
pub(crate) struct Txt<'s> {
    pub s: &'s str,
    pub px: f64,
    pub color: RGBColor,
    pub h: H,
    pub v: V,
    pub bold: bool,
    pub italic: bool,
    /// Rotated by 270° (reads bottom to top).
    pub vertical: bool,
}

impl<'s> Txt<'s> {
    /// Black text of size `px`, anchored left/centre.
    pub fn new(s: &'s str, px: f64) -> Self {
        Txt {
            s,
            px,
            color: BLACK,
            h: H::Left,
            v: V::Center,
            bold: false,
            italic: false,
            vertical: false,
        }
    }
    pub fn color(mut self, c: RGBColor) -> Self {
        self.color = c;
        self
    }
    pub fn anchor(mut self, h: H, v: V) -> Self {
        self.h = h;
        self.v = v;
        self
    }
    pub fn bold(mut self) -> Self {
        self.bold = true;
        self
    }
    pub fn italic(mut self) -> Self {
        self.italic = true;
        self
    }
    pub fn vertical(mut self) -> Self {
        self.vertical = true;
        self
    }
    /// Estimated width, px.
    pub fn width(&self) -> f64 {
        markup::text_width(self.s, self.px) * if self.bold { 1.12 } else { 1.0 }
    }

    /// Draw at pixel position `at`.
    pub fn draw(&self, area: &Area, at: (i32, i32)) -> Result<(), PlotError> {
        let style = text_style(self.px, self.color, self.bold, self.italic)
            .pos(Pos::new(
                match self.h {
                    H::Left => HPos::Left,
                    H::Center => HPos::Center,
                    H::Right => HPos::Right,
                },
                match self.v {
                    V::Top => VPos::Top,
                    V::Center => VPos::Center,
                    V::Bottom => VPos::Bottom,
                },
            ))
            .transform(if self.vertical {
                FontTransform::Rotate270
            } else {
                FontTransform::None
            });
        area.draw(&Text::new(self.s.to_string(), at, style))?;
        Ok(())
    }
}

/// A plotters text style of `px` SVG pixels (plotters divides sizes by 1.24 when writing SVG).
pub(crate) fn text_style(px: f64, color: RGBColor, bold: bool, italic: bool) -> TextStyle<'static> {
    let style = if bold {
        FontStyle::Bold
    } else if italic {
        FontStyle::Italic
    } else {
        FontStyle::Normal
    };
    TextStyle {
        font: ("sans-serif", px * 1.24, style).into_font(),
        color: color.to_backend_color(),
        pos: Pos::new(HPos::Left, VPos::Top),
    }
}

/// A line style: colour (with opacity), width, optional dash pattern (on, off) in px.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Stroke {
    pub color: RGBAColor,
    pub width: u32,
    pub dash: Option<(u32, u32)>,
}

impl Stroke {
    pub fn solid(color: RGBColor, width: u32) -> Self {
        Stroke {
            color: color.to_rgba(),
            width,
            dash: None,
        }
    }
    pub fn dashed(color: RGBColor, width: u32, dash: (u32, u32)) -> Self {
        Stroke {
            color: color.to_rgba(),
            width,
            dash: Some(dash),
        }
    }
    pub fn with_dash(mut self, dash: Option<(u32, u32)>) -> Self {
        self.dash = dash;
        self
    }
    fn shape(&self) -> ShapeStyle {
        ShapeStyle {
            color: self.color,
            filled: false,
            stroke_width: self.width,
        }
    }
}

/// Round to pixels and thin out: of a run of points in one pixel column only the first, the
/// lowest, the highest and the last are kept (the drawn envelope is unchanged; a history recorded
/// every 0.1 ms does not make a 1 MB figure). Repeated points are dropped.
fn to_pixels(pts: &[(f64, f64)]) -> Vec<(i32, i32)> {
    let px: Vec<(i32, i32)> = pts
        .iter()
        .map(|&(x, y)| (x.round() as i32, y.round() as i32))
        .collect();
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(px.len().min(4096));
    let mut i = 0;
    while i < px.len() {
        let mut j = i;
        while j + 1 < px.len() && px[j + 1].0 == px[i].0 {
            j += 1;
        }
        let run = &px[i..=j];
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in run.iter().enumerate() {
            if p.1 < run[lo].1 {
                lo = k;
            }
            if p.1 > run[hi].1 {
                hi = k;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        for k in [0, a, b, run.len() - 1] {
            if out.last() != Some(&run[k]) {
                out.push(run[k]);
            }
        }
        i = j + 1;
    }
    out
}

/// Draw a polyline given in pixel coordinates (finite points only; callers split gaps).
pub(crate) fn polyline(area: &Area, pts: &[(f64, f64)], stroke: Stroke) -> Result<(), PlotError> {
    if pts.len() < 2 {
        return Ok(());
    }
    match stroke.dash {
        None => {
            let px = to_pixels(pts);
            if px.len() >= 2 {
                area.draw(&PathElement::new(px, stroke.shape()))?;
            }
        }
        Some((on, off)) => {
            for dash in dashes(pts, on as f64, off as f64) {
                let px = to_pixels(&dash);
                if px.len() >= 2 {
                    area.draw(&PathElement::new(px, stroke.shape()))?;
                }
            }
        }
    }
    Ok(())
}

/// Cut a polyline into dashes of length `on` separated by `off` (px, along the line).
fn dashes(pts: &[(f64, f64)], on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = vec![pts[0]];
    let mut drawing = true;
    let mut left = on;
    for w in pts.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut seg = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        while seg > left {
            let t = left / seg;
            let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if drawing {
                cur.push(p);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![p];
            }
            drawing = !drawing;
            seg -= left;
            a = p;
            left = if drawing { on } else { off };
        }
        left -= seg;
        if drawing {
            cur.push(b);
        }
    }
    if drawing && cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Fill a polygon given in pixel coordinates.
pub(crate) fn fill_polygon(
    area: &Area,
    pts: &[(f64, f64)],
    color: RGBAColor,
) -> Result<(), PlotError> {
    let px = to_pixels(pts);
    if px.len() >= 3 {
        area.draw(&Polygon::new(px, color.filled()))?;
    }
    Ok(())
}

/// A rectangle in pixels, filled or outlined.
pub(crate) fn rect(
    area: &Area,
    (x0, y0): (i32, i32),
    (x1, y1): (i32, i32),
    color: RGBAColor,
    filled: bool,
    width: u32,
) -> Result<(), PlotError> {
    let style = ShapeStyle {
        color,
        filled,
        stroke_width: width,
    };
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], style))?;
    Ok(())
}

/// The outline of a marker of radius `r` px centred on the origin.
fn marker_outline(m: Marker, r: f64) -> Vec<(f64, f64)> {
    let regular = |n: usize, r: f64, phase_deg: f64| -> Vec<(f64, f64)> {
        (0..n)
            .map(|k| {
                let a = (phase_deg + 360.0 * k as f64 / n as f64).to_radians();
                (r * a.cos(), -r * a.sin())
            })
            .collect()
    };
    match m {
        Marker::Circle => regular(20, r * 0.95, 90.0),
        Marker::Square => regular(4, r * 1.15, 45.0),
        Marker::TriangleUp => regular(3, r * 1.25, 90.0)
            .into_iter()
            .map(|(x, y)| (x, y + 0.2 * r))
            .collect(),
        Marker::TriangleDown => regular(3, r * 1.25, 270.0)
            .into_iter()
            .map(|(x, y)| (x, y - 0.2 * r))
            .collect(),
        Marker::TriangleRight => regular(3, r * 1.25, 0.0)
            .into_iter()
            .map(|(x, y)| (x - 0.2 * r, y))
            .collect(),
        Marker::Diamond => {
            vec![
                (0.0, -1.3 * r),
                (0.95 * r, 0.0),
                (0.0, 1.3 * r),
                (-0.95 * r, 0.0),
            ]
        }
        Marker::Pentagon => regular(5, r * 1.1, 90.0),
        Marker::Hexagon => regular(6, r * 1.05, 0.0),
        Marker::Star => {
            let outer = regular(5, r * 1.35, 90.0);
            let inner = regular(5, r * 0.6, 126.0);
            outer
                .into_iter()
                .zip(inner)
                .flat_map(|(o, i)| [o, i])
                .collect()
        }
        Marker::Plus | Marker::Cross => {
            let (a, b) = (r * 1.2, r * 0.38);
            let plus = vec![
                (-b, -a),
                (b, -a),
                (b, -b),
                (a, -b),
                (a, b),
                (b, b),
                (b, a),
                (-b, a),
                (-b, b),
                (-a, b),
                (-a, -b),
                (-b, -b),
            ];
            if m == Marker::Plus {
                plus
            } else {
                let c = std::f64::consts::FRAC_1_SQRT_2;
                plus.into_iter()
                    .map(|(x, y)| (c * (x - y), c * (x + y)))
                    .collect()
            }
        }
    }
}

/// Draw a marker at pixel `(x, y)`: `filled` = solid, else white inside with a coloured outline.
pub(crate) fn marker(
    area: &Area,
    (x, y): (f64, f64),
    m: Marker,
    color: RGBColor,
    filled: bool,
    r: f64,
) -> Result<(), PlotError> {
    let pts: Vec<(f64, f64)> = marker_outline(m, r)
        .into_iter()
        .map(|(dx, dy)| (x + dx, y + dy))
        .collect();
    let fill = if filled {
        color.to_rgba()
    } else {
        WHITE.to_rgba()
    };
    fill_polygon(area, &pts, fill)?;
    let mut closed = pts.clone();
    closed.push(pts[0]);
    let outline: Vec<(i32, i32)> = closed
        .iter()
        .map(|&(a, b)| (a.round() as i32, b.round() as i32))
        .collect();
    area.draw(&PathElement::new(
        outline,
        ShapeStyle {
            color: if filled {
                BLACK.mix(0.55)
            } else {
                color.to_rgba()
            },
            filled: false,
            stroke_width: if filled { 1 } else { 2 },
        },
    ))?;
    Ok(())
}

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

/// Format a number for a label: at most `digits` decimals, trailing zeros dropped, never "NaN"
/// ("–" for a value that does not exist), no "-0".
pub(crate) fn num(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "–".to_string();
    }
    let mut s = format!("{v:.digits$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".to_string();
    }
    s.replace('-', "−")
}

/// Format a number with exactly `digits` decimals (typographic minus; "–" when not finite).
pub(crate) fn fixed(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "–".to_string();
    }
    let s = format!("{v:.digits$}");
    let zero = s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    if zero {
        s.trim_start_matches('-').to_string()
    } else {
        s.replace('-', "−")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_cover_the_line_in_pieces() {
        let d = dashes(&[(0.0, 0.0), (100.0, 0.0)], 10.0, 5.0);
        assert_eq!(d.len(), 7);
        assert!((d[0][1].0 - 10.0).abs() < 1e-9);
        assert!((d[1][0].0 - 15.0).abs() < 1e-9);
    }

    #[test]
    fn thinning_keeps_the_envelope_of_each_pixel_column() {
        let pts: Vec<(f64, f64)> = (0..1000)
            .map(|k| (k as f64 / 100.0, if k % 2 == 0 { 0.0 } else { 10.0 }))
            .collect();
        let px = to_pixels(&pts);
        assert!(px.len() <= 4 * 11, "{}", px.len());
        assert!(px.iter().any(|p| p.1 == 10) && px.iter().any(|p| p.1 == 0));
        assert_eq!(px.first(), Some(&(0, 0)));
        assert_eq!(px.last(), Some(&(10, 10)));
    }

    #[test]
    fn numbers_never_print_nan() {
        assert_eq!(num(f64::NAN, 2), "–");
        assert_eq!(num(2.50, 2), "2.5");
        assert_eq!(num(-0.0001, 2), "0");
        assert_eq!(num(-3.0, 1), "−3");
        assert_eq!(fixed(4.0, 1), "4.0");
        assert_eq!(fixed(-0.01, 1), "0.0");
        assert_eq!(fixed(-3.26, 1), "−3.3");
    }
}
