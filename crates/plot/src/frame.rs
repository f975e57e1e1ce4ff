//! A 2-D plot frame: axes, ticks, grid and axis titles drawn by plotters' mesh; data drawn in
//! pixels through [`Frame`], which maps data to pixels the way plotters does, clips lines to the
//! plot rectangle and splits them at non-finite values (gaps, never "NaN" in the SVG).

use plotters::prelude::*;

use crate::draw::{self, Area, Stroke, Txt, H, V};
use crate::error::PlotError;
use crate::style::{font, Marker};

/// The mapping from data to pixels of one plot rectangle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    /// Plot rectangle in pixels: left, right (inclusive), top, bottom (inclusive).
    pub left: f64,
    pub right: f64,
    pub top: f64,
    pub bottom: f64,
    /// Data ranges.
    pub x: (f64, f64),
    pub y: (f64, f64),
}

/// Options of [`axes`].
#[derive(Clone)]
pub(crate) struct AxesOpts<'a> {
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x_ticks: usize,
    pub y_ticks: usize,
    /// Decimals of the tick labels (`None`: chosen from the range).
    pub x_digits: Option<usize>,
    pub y_digits: Option<usize>,
    /// Pixels reserved left of the plot for the y tick labels and title.
    pub y_label_area: u32,
    /// Pixels reserved below the plot for the x tick labels and title.
    pub x_label_area: u32,
    /// Draw the y tick labels (off for a categorical axis drawn by the caller).
    pub y_tick_labels: bool,
}

impl<'a> AxesOpts<'a> {
    pub fn new(x_label: &'a str, y_label: &'a str) -> Self {
        AxesOpts {
            x_label,
            y_label,
            x_ticks: 9,
            y_ticks: 7,
            x_digits: None,
            y_digits: None,
            y_label_area: 84,
            x_label_area: 58,
            y_tick_labels: true,
        }
    }
}

/// Decimals that show ticks of a range split in about `n` steps.
fn digits_for(range: (f64, f64), n: usize) -> usize {
    let step = (range.1 - range.0).abs() / n.max(1) as f64;
    if !(step.is_finite() && step > 0.0) {
        return 2;
    }
    let d = -step.log10().floor();
    d.clamp(0.0, 4.0) as usize
}

/// Draw axes in the panel rectangle `(x0, y0, x1, y1)` (pixels; the plot rectangle is inset by
/// the label areas and a small margin) and return the frame.
pub(crate) fn axes(
    area: &Area,
    panel: (i32, i32, i32, i32),
    x: (f64, f64),
    y: (f64, f64),
    o: &AxesOpts,
) -> Result<Frame, PlotError> {
    let (x0, y0, x1, y1) = panel;
    let sub = area.clone().shrink(
        (x0 + 4, y0),
        ((x1 - x0 - 4).max(10) as u32, (y1 - y0).max(10) as u32),
    );
    let xd = o.x_digits.unwrap_or_else(|| digits_for(x, o.x_ticks));
    let yd = o.y_digits.unwrap_or_else(|| digits_for(y, o.y_ticks));
    let xf = move |v: &f64| draw::num(*v, xd);
    let yf = move |v: &f64| draw::num(*v, yd);
    let blank = |_: &f64| String::new();
    let mut chart = ChartBuilder::on(&sub)
        .margin_top(8)
        .margin_right(14)
        .x_label_area_size(o.x_label_area)
        .y_label_area_size(o.y_label_area)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    {
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(o.x_label)
            .y_desc(o.y_label)
            .x_labels(o.x_ticks)
            .y_labels(o.y_ticks)
            .x_label_formatter(&xf)
            .label_style(draw::text_style(font::TICK, BLACK, false, false))
            .axis_desc_style(draw::text_style(font::AXIS, BLACK, false, false))
            .bold_line_style(RGBColor(0xDD, 0xDD, 0xDD))
            .light_line_style(RGBColor(0xF2, 0xF2, 0xF2))
            .axis_style(BLACK.mix(0.85))
            .set_all_tick_mark_size(5);
        if o.y_tick_labels {
            mesh.y_label_formatter(&yf);
        } else {
            mesh.y_label_formatter(&blank).disable_y_mesh();
        }
        mesh.draw()?;
    }
    let (px, py) = chart.plotting_area().get_pixel_range();
    let f = Frame {
        left: px.start as f64,
        right: (px.end - 1) as f64,
        top: py.start as f64,
        bottom: (py.end - 1) as f64,
        x,
        y,
    };
    // Close the box (plotters draws the left and bottom axes only).
    draw::polyline(
        area,
        &[(f.left, f.top), (f.right, f.top), (f.right, f.bottom)],
        Stroke::solid(RGBColor(0x26, 0x26, 0x26), 1),
    )?;
    Ok(f)
}

impl Frame {
    /// Pixel position of a data point (not clipped).
    pub fn px(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.left + (x - self.x.0) / (self.x.1 - self.x.0) * (self.right - self.left),
            self.bottom - (y - self.y.0) / (self.y.1 - self.y.0) * (self.bottom - self.top),
        )
    }

    /// Whether a pixel lies inside the plot rectangle (with `tol` px of slack).
    pub fn contains_px(&self, (x, y): (f64, f64), tol: f64) -> bool {
        x >= self.left - tol
            && x <= self.right + tol
            && y >= self.top - tol
            && y <= self.bottom + tol
    }

    /// Clip the segment a–b (pixels) to the plot rectangle (Liang–Barsky).
    fn clip(&self, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let mut t0: f64 = 0.0;
        let mut t1: f64 = 1.0;
        for (p, q) in [
            (-dx, a.0 - self.left),
            (dx, self.right - a.0),
            (-dy, a.1 - self.top),
            (dy, self.bottom - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        (t0 <= t1).then_some((
            (a.0 + t0 * dx, a.1 + t0 * dy),
            (a.0 + t1 * dx, a.1 + t1 * dy),
        ))
    }

    /// The visible pieces (pixels) of a data polyline: split where a value is not finite, clipped
    /// to the rectangle.
    pub fn pieces(&self, pts: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut cur: Vec<(f64, f64)> = Vec::new();
        let mut prev: Option<(f64, f64)> = None;
        for &(x, y) in pts {
            if !(x.is_finite() && y.is_finite()) {
                if cur.len() >= 2 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
                prev = None;
                continue;
            }
            let p = self.px(x, y);
            if let Some(q) = prev {
                match self.clip(q, p) {
                    Some((a, b)) => {
                        if cur.is_empty() || cur.last() != Some(&a) {
                            if cur.len() >= 2 {
                                out.push(std::mem::take(&mut cur));
                            }
                            cur = vec![a];
                        }
                        cur.push(b);
                        if b != p {
                            out.push(std::mem::take(&mut cur));
                        }
                    }
                    None => {
                        if cur.len() >= 2 {
                            out.push(std::mem::take(&mut cur));
                        }
                        cur.clear();
                    }
                }
            } else if self.contains_px(p, 0.0) {
                cur = vec![p];
            }
            prev = Some(p);
        }
        if cur.len() >= 2 {
            out.push(cur);
        }
        out
    }

    /// Draw a data polyline (gaps at non-finite values, clipped).
    pub fn line(&self, area: &Area, pts: &[(f64, f64)], stroke: Stroke) -> Result<(), PlotError> {
        for piece in self.pieces(pts) {
            draw::polyline(area, &piece, stroke)?;
        }
        Ok(())
    }

    /// A horizontal line across the plot at `y` (nothing if outside).
    pub fn hline(&self, area: &Area, y: f64, stroke: Stroke) -> Result<(), PlotError> {
        self.line(area, &[(self.x.0, y), (self.x.1, y)], stroke)
    }

    /// A vertical line across the plot at `x`.
    pub fn vline(&self, area: &Area, x: f64, stroke: Stroke) -> Result<(), PlotError> {
        self.line(area, &[(x, self.y.0), (x, self.y.1)], stroke)
    }

    /// A marker at a data point, if inside the plot (with `dx` px horizontal offset).
    pub fn marker(
        &self,
        area: &Area,
        (x, y): (f64, f64),
        dx: f64,
        m: Marker,
        color: RGBColor,
        filled: bool,
    ) -> Result<(), PlotError> {
        if !(x.is_finite() && y.is_finite()) {
            return Ok(());
        }
        let p = self.px(x, y);
        if self.contains_px(p, 1.0) {
            draw::marker(area, (p.0 + dx, p.1), m, color, filled, 5.5)?;
        }
        Ok(())
    }

    /// Fill the band between `lo` and `hi` over `xs` (data), clamped to the y range; a point where
    /// either bound is not finite breaks the band.
    pub fn band(
        &self,
        area: &Area,
        xs: &[f64],
        lo: &[f64],
        hi: &[f64],
        color: RGBAColor,
    ) -> Result<(), PlotError> {
        let clamp = |v: f64| v.clamp(self.y.0, self.y.1);
        let mut i = 0;
        while i < xs.len() {
            let ok = |k: usize| lo[k].is_finite() && hi[k].is_finite() && xs[k].is_finite();
            if !ok(i) {
                i += 1;
                continue;
            }
            let mut j = i;
            while j + 1 < xs.len() && ok(j + 1) {
                j += 1;
            }
            if j > i {
                let mut poly: Vec<(f64, f64)> =
                    (i..=j).map(|k| self.px(xs[k], clamp(hi[k]))).collect();
                poly.extend((i..=j).rev().map(|k| self.px(xs[k], clamp(lo[k]))));
                draw::fill_polygon(area, &poly, color)?;
            }
            i = j + 1;
        }
        Ok(())
    }

    /// A text annotation at a data point.
    pub fn text(&self, area: &Area, at: (f64, f64), t: &Txt) -> Result<(), PlotError> {
        let p = self.px(at.0, at.1);
        t.draw(area, (p.0.round() as i32, p.1.round() as i32))
    }

    /// Label a horizontal reference line at its right end, above the line.
    pub fn hline_label(
        &self,
        area: &Area,
        y: f64,
        s: &str,
        color: RGBColor,
    ) -> Result<(), PlotError> {
        let p = self.px(self.x.1, y);
        if p.1 < self.top || p.1 > self.bottom {
            return Ok(());
        }
        let (v, y) = if p.1 - self.top < 20.0 {
            (V::Top, p.1 + 4.0)
        } else {
            (V::Bottom, p.1 - 3.0)
        };
        Txt::new(s, font::NOTE)
            .color(color)
            .anchor(H::Right, v)
            .draw(area, ((self.right - 6.0) as i32, y as i32))
    }

    /// A panel title above the plot rectangle, at its left.
    pub fn title(&self, area: &Area, s: &str) -> Result<(), PlotError> {
        Txt::new(s, font::PANEL)
            .anchor(H::Left, V::Bottom)
            .draw(area, (self.left as i32, (self.top - 6.0) as i32))
    }
}

/// A padded range covering the finite values of `vals` and the `include` values, rounded out to
/// "nice" numbers; `(0, 1)` when there is nothing.
pub(crate) fn nice_range(
    vals: impl IntoIterator<Item = f64>,
    include: &[f64],
    pad: f64,
) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in vals.into_iter().chain(include.iter().copied()) {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        let d = if lo.abs() > 1e-9 { lo.abs() * 0.1 } else { 1.0 };
        return (lo - d, hi + d);
    }
    let span = hi - lo;
    let non_negative = lo >= 0.0;
    let (lo, hi) = (lo - pad * span, hi + pad * span);
    let step = nice_step(hi - lo, 8);
    let lo = (lo / step).floor() * step;
    // A quantity that is never negative (forces, rises, ratios from 0) keeps 0 as its floor.
    let lo = if non_negative { lo.max(0.0) } else { lo };
    (lo, (hi / step).ceil() * step)
}

/// A 1-2-5 step that splits `span` into about `n` parts.
pub(crate) fn nice_step(span: f64, n: usize) -> f64 {
    let raw = span / n as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame {
            left: 0.0,
            right: 100.0,
            top: 0.0,
            bottom: 100.0,
            x: (0.0, 10.0),
            y: (0.0, 10.0),
        }
    }

    #[test]
    fn gaps_split_lines_and_clipping_cuts_them() {
        let f = frame();
        let p = f.pieces(&[
            (0.0, 1.0),
            (1.0, 2.0),
            (2.0, f64::NAN),
            (3.0, 2.0),
            (4.0, 3.0),
        ]);
        assert_eq!(p.len(), 2);
        let p = f.pieces(&[(0.0, 5.0), (5.0, 15.0), (10.0, 5.0)]);
        assert_eq!(p.len(), 2);
        for piece in &p {
            for q in piece {
                assert!(f.contains_px(*q, 1e-9));
            }
        }
    }

    #[test]
    fn nice_ranges_cover_the_data() {
        let (a, b) = nice_range([0.13, 0.92], &[0.8], 0.05);
        assert!(a <= 0.13 && b >= 0.92);
        assert_eq!(nice_range([f64::NAN], &[], 0.0), (0.0, 1.0));
    }
}
