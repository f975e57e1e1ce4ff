//! Lines and areas in pixel coordinates: strokes (solid or dashed), polylines thinned to the
//! pixel grid, filled polygons and rectangles.

use plotters::prelude::*;

use super::Area;
use crate::error::PlotError;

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
}
