//! A small orthographic 3-D view for surface plots (Figs. 11 and 13): a data box normalised to a
//! unit cube, seen from an azimuth and elevation; back walls with grid lines, ticks and axis
//! titles; faces sorted far-to-near (painter's algorithm) so that nearer faces cover farther ones.

use plotters::prelude::*;

use crate::draw::{self, Area, Stroke, Txt, H, V};
use crate::error::PlotError;
use crate::frame::nice_step;
use crate::style::font;

/// A point on an axis edge as a function of the tick value.
type EdgeFn = Box<dyn Fn(f64) -> [f64; 3]>;

/// A 3-D view fitted into a pixel rectangle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View {
    ranges: [(f64, f64); 3],
    az: f64,
    el: f64,
    /// Height of the box relative to its width.
    zr: f64,
    scale: f64,
    cx: f64,
    cy: f64,
}

/// Sign helpers for the anchor of a label offset in direction `(dx, dy)` (screen, y down).
fn anchor_for(dx: f64, dy: f64) -> (H, V) {
    let n = (dx * dx + dy * dy).sqrt().max(1e-9);
    let (dx, dy) = (dx / n, dy / n);
    let h = if dx < -0.35 {
        H::Right
    } else if dx > 0.35 {
        H::Left
    } else {
        H::Center
    };
    let v = if dy > 0.35 {
        V::Top
    } else if dy < -0.35 {
        V::Bottom
    } else {
        V::Center
    };
    (h, v)
}

impl View {
    /// A view of the data box `ranges` (x, y, z) from azimuth `az_deg` and elevation `el_deg`,
    /// scaled to fit `rect` = (x0, y0, x1, y1) in pixels with `pad` px for labels.
    pub fn fit(
        ranges: [(f64, f64); 3],
        az_deg: f64,
        el_deg: f64,
        rect: (f64, f64, f64, f64),
        pad: (f64, f64, f64, f64),
    ) -> View {
        let mut v = View {
            ranges,
            az: az_deg.to_radians(),
            el: el_deg.to_radians(),
            zr: 0.75,
            scale: 1.0,
            cx: 0.0,
            cy: 0.0,
        };
        let mut lo = (f64::INFINITY, f64::INFINITY);
        let mut hi = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for i in 0..8 {
            let p = [
                if i & 1 == 0 { ranges[0].0 } else { ranges[0].1 },
                if i & 2 == 0 { ranges[1].0 } else { ranges[1].1 },
                if i & 4 == 0 { ranges[2].0 } else { ranges[2].1 },
            ];
            let (sx, sy) = v.raw(p);
            lo = (lo.0.min(sx), lo.1.min(sy));
            hi = (hi.0.max(sx), hi.1.max(sy));
        }
        let (x0, y0, x1, y1) = (
            rect.0 + pad.0,
            rect.1 + pad.1,
            rect.2 - pad.2,
            rect.3 - pad.3,
        );
        let s = ((x1 - x0) / (hi.0 - lo.0)).min((y1 - y0) / (hi.1 - lo.1));
        v.scale = s;
        v.cx = (x0 + x1) / 2.0 - s * (lo.0 + hi.0) / 2.0;
        v.cy = (y0 + y1) / 2.0 + s * (lo.1 + hi.1) / 2.0;
        v
    }

    fn norm(&self, p: [f64; 3]) -> [f64; 3] {
        let n = |k: usize| {
            let (a, b) = self.ranges[k];
            (p[k] - a) / (b - a) - 0.5
        };
        [n(0), n(1), n(2) * self.zr]
    }

    /// Screen coordinates before scaling (y up).
    fn raw(&self, p: [f64; 3]) -> (f64, f64) {
        let [x, y, z] = self.norm(p);
        let xr = x * self.az.cos() + y * self.az.sin();
        let yr = -x * self.az.sin() + y * self.az.cos();
        (xr, z * self.el.cos() + yr * self.el.sin())
    }

    /// Pixel position of a data point.
    pub fn px(&self, p: [f64; 3]) -> (f64, f64) {
        let (sx, sy) = self.raw(p);
        (self.cx + self.scale * sx, self.cy - self.scale * sy)
    }

    /// Depth of a data point (larger = farther from the viewer).
    pub fn depth(&self, p: [f64; 3]) -> f64 {
        let [x, y, z] = self.norm(p);
        let yr = -x * self.az.sin() + y * self.az.cos();
        yr * self.el.cos() - z * self.el.sin()
    }

    /// The box's ranges.
    pub fn ranges(&self) -> [(f64, f64); 3] {
        self.ranges
    }

    fn line(&self, area: &Area, a: [f64; 3], b: [f64; 3], s: Stroke) -> Result<(), PlotError> {
        draw::polyline(area, &[self.px(a), self.px(b)], s)
    }

    /// Draw the back walls and floor with grid lines, the ticks and the axis titles.
    /// `fmt[k]` formats the tick values of axis k.
    pub fn draw_box(
        &self,
        area: &Area,
        titles: [&str; 3],
        ticks: [Vec<f64>; 3],
        digits: [usize; 3],
    ) -> Result<(), PlotError> {
        let [(x0, x1), (y0, y1), (z0, z1)] = self.ranges;
        let wall = RGBColor(0xF4, 0xF4, 0xF4).to_rgba();
        let edge = Stroke::solid(RGBColor(0x60, 0x60, 0x60), 1);
        let grid = Stroke::solid(RGBColor(0xD0, 0xD0, 0xD0), 1);
        // Floor z = z0, back wall y = y1, side wall x = x0.
        let poly = |pts: [[f64; 3]; 4]| pts.map(|p| self.px(p)).to_vec();
        draw::fill_polygon(
            area,
            &poly([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0]]),
            wall,
        )?;
        draw::fill_polygon(
            area,
            &poly([[x0, y1, z0], [x1, y1, z0], [x1, y1, z1], [x0, y1, z1]]),
            wall,
        )?;
        draw::fill_polygon(
            area,
            &poly([[x0, y0, z0], [x0, y1, z0], [x0, y1, z1], [x0, y0, z1]]),
            wall,
        )?;
        for &x in &ticks[0] {
            self.line(area, [x, y0, z0], [x, y1, z0], grid)?;
            self.line(area, [x, y1, z0], [x, y1, z1], grid)?;
        }
        for &y in &ticks[1] {
            self.line(area, [x0, y, z0], [x1, y, z0], grid)?;
            self.line(area, [x0, y, z0], [x0, y, z1], grid)?;
        }
        for &z in &ticks[2] {
            self.line(area, [x0, y1, z], [x1, y1, z], grid)?;
            self.line(area, [x0, y0, z], [x0, y1, z], grid)?;
        }
        for (a, b) in [
            ([x0, y0, z0], [x1, y0, z0]),
            ([x1, y0, z0], [x1, y1, z0]),
            ([x0, y1, z0], [x1, y1, z0]),
            ([x0, y0, z0], [x0, y1, z0]),
            ([x0, y0, z0], [x0, y0, z1]),
            ([x0, y1, z0], [x0, y1, z1]),
            ([x1, y1, z0], [x1, y1, z1]),
            ([x0, y1, z1], [x1, y1, z1]),
            ([x0, y0, z1], [x0, y1, z1]),
        ] {
            self.line(area, a, b, edge)?;
        }
        // Ticks and labels: x along the front edge (y = y0), y along the right edge (x = x1),
        // z along the left vertical edge (x = x0, y = y0).
        let dy = (y1 - y0) * 0.06;
        let dx = (x1 - x0) * 0.06;
        let axes: [(usize, EdgeFn, EdgeFn); 3] = [
            (
                0,
                Box::new(move |t| [t, y0, z0]),
                Box::new(move |t| [t, y0 - dy, z0]),
            ),
            (
                1,
                Box::new(move |t| [x1, t, z0]),
                Box::new(move |t| [x1 + dx, t, z0]),
            ),
            (
                2,
                Box::new(move |t| [x0, y0, t]),
                Box::new(move |t| [x0 - dx * 0.7, y0 - dy * 0.7, t]),
            ),
        ];
        for (k, on, out) in axes.iter() {
            let k = *k;
            for &t in &ticks[k] {
                let a = self.px(on(t));
                let b = self.px(out(t));
                let (ddx, ddy) = (b.0 - a.0, b.1 - a.1);
                let n = (ddx * ddx + ddy * ddy).sqrt().max(1e-9);
                let tick_end = (a.0 + 6.0 * ddx / n, a.1 + 6.0 * ddy / n);
                draw::polyline(area, &[a, tick_end], edge)?;
                let (h, v) = anchor_for(ddx, ddy);
                let s = draw::num(t, digits[k]);
                Txt::new(&s, font::TICK).anchor(h, v).draw(
                    area,
                    ((a.0 + 10.0 * ddx / n) as i32, (a.1 + 10.0 * ddy / n) as i32),
                )?;
            }
            let (lo, hi) = self.ranges[k];
            let mid = (lo + hi) / 2.0;
            let a = self.px(on(mid));
            let b = self.px(out(mid));
            let (ddx, ddy) = (b.0 - a.0, b.1 - a.1);
            let n = (ddx * ddx + ddy * ddy).sqrt().max(1e-9);
            let (h, v) = anchor_for(ddx, ddy);
            let dist = if k == 2 { 62.0 } else { 44.0 };
            let mut t = Txt::new(titles[k], font::AXIS).anchor(h, v);
            if k == 2 {
                t = t.vertical().anchor(H::Center, V::Bottom);
            }
            t.draw(
                area,
                ((a.0 + dist * ddx / n) as i32, (a.1 + dist * ddy / n) as i32),
            )?;
        }
        Ok(())
    }
}

/// Tick values over a range: multiples of a 1-2-5 step, about `n` of them.
pub(crate) fn ticks(range: (f64, f64), n: usize) -> Vec<f64> {
    let step = nice_step(range.1 - range.0, n);
    let mut t = (range.0 / step).ceil() * step;
    let mut out = Vec::new();
    while t <= range.1 + 1e-9 * step {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

/// Decimals needed to print ticks of step `ticks[1] - ticks[0]`.
pub(crate) fn tick_digits(ticks: &[f64]) -> usize {
    if ticks.len() < 2 {
        return 1;
    }
    let step = ticks[1] - ticks[0];
    (-step.log10().floor()).clamp(0.0, 4.0) as usize
}

/// A filled face of a surface.
#[derive(Debug, Clone)]
pub(crate) struct Face {
    pub corners: Vec<[f64; 3]>,
    pub fill: RGBAColor,
    pub edge: RGBAColor,
    /// Dashed edges (a face that is only a bound).
    pub dashed: bool,
}

/// Shade `base` by the face's tilt (a light from above and the viewer's side).
pub(crate) fn shade(view: &View, corners: &[[f64; 3]], base: RGBColor) -> RGBColor {
    let p: Vec<[f64; 3]> = corners.iter().map(|c| view.norm(*c)).collect();
    let u = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
    let w = [
        p[3 % p.len()][0] - p[1][0],
        p[3 % p.len()][1] - p[1][1],
        p[3 % p.len()][2] - p[1][2],
    ];
    let n = [
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-12);
    let light = [-0.35, -0.45, 0.82];
    let c = ((n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / len).abs();
    let k = 0.62 + 0.38 * c;
    let f = |v: u8| {
        ((v as f64) * k + 255.0 * (1.0 - k) * 0.25)
            .round()
            .clamp(0.0, 255.0) as u8
    };
    RGBColor(f(base.0), f(base.1), f(base.2))
}

/// Draw faces far to near.
pub(crate) fn draw_faces(area: &Area, view: &View, faces: &mut [Face]) -> Result<(), PlotError> {
    let depth =
        |f: &Face| f.corners.iter().map(|c| view.depth(*c)).sum::<f64>() / f.corners.len() as f64;
    let mut order: Vec<(f64, usize)> = faces
        .iter()
        .enumerate()
        .map(|(i, f)| (depth(f), i))
        .collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    for (_, i) in order {
        let f = &faces[i];
        let pts: Vec<(f64, f64)> = f.corners.iter().map(|c| view.px(*c)).collect();
        draw::fill_polygon(area, &pts, f.fill)?;
        let mut closed = pts.clone();
        closed.push(pts[0]);
        draw::polyline(
            area,
            &closed,
            Stroke {
                color: f.edge,
                width: 1,
                dash: f.dashed.then_some((4, 3)),
            },
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        let t = ticks((200.0, 400.0), 5);
        assert_eq!(t.first(), Some(&200.0));
        assert_eq!(t.last(), Some(&400.0));
        assert_eq!(tick_digits(&t), 0);
    }

    #[test]
    fn the_front_corner_is_nearest() {
        let v = View::fit(
            [(0.0, 1.0), (0.0, 1.0), (0.0, 1.0)],
            35.0,
            25.0,
            (0.0, 0.0, 500.0, 500.0),
            (10.0, 10.0, 10.0, 10.0),
        );
        let front = v.depth([1.0, 0.0, 0.0]);
        for p in [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]] {
            assert!(front < v.depth(p));
        }
        let (a, b) = (v.px([0.0, 0.0, 0.0]), v.px([1.0, 0.0, 0.0]));
        assert!(b.0 > a.0 && b.1 > a.1, "x runs right and toward the viewer");
    }
}
