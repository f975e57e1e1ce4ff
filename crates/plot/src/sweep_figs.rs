//! Figures of a critical-speed sweep (`boundaries.json`, paper §5): Fig. 12a/12b — U_cr of every
//! criterion along V_T or α_w with the warning boundary B_W (ΔV/V), the derailment boundary B_D and
//! the safe, warning and derailment areas A_S, A_W, A_D; Fig. 13 — B_W and B_D as surfaces over
//! (V_T, α_w); and [`crate::boundary_maps`].
//!
//! Honest display of points without a number: a criterion not reached below U_max is an **open**
//! marker at U_max (U_cr ≥ U_max); one exceeded already at U_min an open marker at U_min
//! (U_cr ≤ U_min); an unresolved one (a run diverged in its bracket) has no marker. Lines join
//! only converged values.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use plotters::prelude::*;
use xwind_sweep::{Boundaries, SearchStatus};

use crate::caption::{caption_height, draw_caption, draw_title, Provenance};
use crate::draw::{self, legend, legend_size, Area, LegendRow, Stroke, Swatch, Txt, H, V};
use crate::error::PlotError;
use crate::frame::{axes, AxesOpts, Frame};
use crate::projection::{draw_faces, shade, tick_digits, ticks, Face, View};
use crate::style::{
    style_or_default, Marker, AREA_DERAILMENT, AREA_DERAILMENT_TEXT, AREA_SAFE, AREA_SAFE_TEXT,
    AREA_WARNING, AREA_WARNING_TEXT,
};

/// Grid indices `(speed, angle)` of the i-th value along a figure's axis.
type IndexFn = Box<dyn Fn(usize) -> (usize, usize)>;

/// The axis of a 1-D boundary figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepAxis {
    /// Along the vehicle speed V_T at one attack angle (Fig. 12a).
    VehicleSpeed,
    /// Along the attack angle α_w at one vehicle speed (Fig. 12b).
    AttackAngle,
}

/// (status, U_cr) of `key` at grid indices.
fn at(b: &Boundaries, si: usize, ai: usize, key: &str) -> Option<(SearchStatus, Option<f64>)> {
    b.point(si, ai)
        .and_then(|p| p.criteria.get(key))
        .map(|c| (c.status, c.u_cr_ms))
}

/// The level a boundary puts on the areas: its U_cr, U_max when not reached, NaN when unknown.
fn level(s: Option<(SearchStatus, Option<f64>)>, u_max: f64) -> f64 {
    match s {
        Some((SearchStatus::Converged | SearchStatus::ExceededAtMin, Some(u))) => u,
        Some((SearchStatus::NotReached, _)) => u_max,
        _ => f64::NAN,
    }
}

/// Fig. 12a (`axis` = V_T, at attack angle index `fixed`) or Fig. 12b (`axis` = α_w, at speed
/// index `fixed`). Writes `fig12a_vs_speed.svg` / `fig12b_vs_angle.svg` for a 1-D sweep, with
/// `_at_<angle>deg` / `_at_<speed>kmh` appended for a slice of a 2-D sweep.
pub fn fig12_boundaries(
    b: &Boundaries,
    axis: SweepAxis,
    fixed: usize,
    prov: &Provenance,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let speeds = &b.grid.vehicle_speed_kmh;
    let angles = &b.grid.attack_angle_deg;
    let (xs, n_other, idx): (&[f64], usize, IndexFn) = match axis {
        SweepAxis::VehicleSpeed => (speeds, angles.len(), Box::new(move |i| (i, fixed))),
        SweepAxis::AttackAngle => (angles, speeds.len(), Box::new(move |i| (fixed, i))),
    };
    if xs.len() < 2 || fixed >= n_other {
        return Err(PlotError::data(
            "Fig. 12",
            "needs at least two grid values along the axis",
        ));
    }
    let (u_min, u_max) = (b.wind_speed_ms.min, b.wind_speed_ms.max);
    let (stem, x_label, title, fixed_text) = match axis {
        SweepAxis::VehicleSpeed => (
            "fig12a_vs_speed",
            "vehicle speed V_{T} (km/h)",
            "Operational safety boundaries vs vehicle speed",
            format!("α_{{w}} = {}°", draw::num(angles[fixed], 1)),
        ),
        SweepAxis::AttackAngle => (
            "fig12b_vs_angle",
            "wind attack angle α_{w} (deg)",
            "Operational safety boundaries vs wind attack angle",
            format!("V_{{T}} = {} km/h", draw::num(speeds[fixed], 1)),
        ),
    };
    let file = if n_other > 1 {
        match axis {
            SweepAxis::VehicleSpeed => format!("{stem}_at_{}deg.svg", draw::num(angles[fixed], 1)),
            SweepAxis::AttackAngle => format!("{stem}_at_{}kmh.svg", draw::num(speeds[fixed], 1)),
        }
    } else {
        format!("{stem}.svg")
    };
    let path = out_dir.join(file.replace('−', "-"));

    // Areas from the B_W and B_D levels at each grid value.
    let w: Vec<f64> = (0..xs.len())
        .map(|i| {
            let (s, a) = idx(i);
            level(at(b, s, a, &b.warning_criterion), u_max)
        })
        .collect();
    let d: Vec<f64> = (0..xs.len())
        .map(|i| {
            let (s, a) = idx(i);
            level(at(b, s, a, &b.derailment_criterion), u_max)
        })
        .collect();
    let lower: Vec<f64> = w.iter().zip(&d).map(|(w, d)| w.min(*d)).collect();
    let umin_v = vec![u_min; xs.len()];
    let umax_v = vec![u_max; xs.len()];

    let (rows, any) = fig12_legend(b, xs, &*idx, &w, &d, (u_min, u_max));
    let (lw, _) = legend_size(&rows);
    let mut notes = vec![format!(
        "U_{{cr}}: lowest wind at which a criterion reaches its limit (search {}–{} m/s, tolerance {} m/s). B_{{W}} = U_{{cr}} of ΔV/V, B_{{D}} = U_{{cr}} of derailment (paper §5).",
        draw::num(u_min, 1),
        draw::num(u_max, 1),
        draw::num(b.wind_speed_ms.tolerance, 3)
    )];
    if any.2 {
        notes.push("A missing marker: unresolved (a run diverged inside the search bracket, see boundaries.json).".into());
    }
    if any.3 {
        notes.push("No marker where a criterion is not reached before the vehicle derails (runs stop at derailment): its U_{cr} lies above B_{D}.".into());
    }
    let (fw, fh) = (1000u32, 680u32);
    let y_top = u_max + (u_max - u_min) * 0.05;
    let p = draw::render(&path, (fw, fh), |area| {
        draw_title(area, &format!("{title} — {fixed_text}"))?;
        let bottom = fh as i32 - caption_height(&notes, prov);
        let right = fw as i32 - lw as i32 - 24;
        let mut o = AxesOpts::new(x_label, "critical wind speed U_{cr} (m/s)");
        o.x_ticks = xs.len().clamp(4, 10);
        let f = axes(
            area,
            (0, 46, right, bottom),
            (xs[0], xs[xs.len() - 1]),
            (u_min, y_top),
            &o,
        )?;
        f.band(area, xs, &umin_v, &lower, AREA_SAFE.to_rgba())?;
        f.band(area, xs, &lower, &d, AREA_WARNING.to_rgba())?;
        f.band(area, xs, &d, &umax_v, AREA_DERAILMENT.to_rgba())?;
        f.hline(
            area,
            u_max,
            Stroke::dashed(RGBColor(0x88, 0x88, 0x88), 1, (4, 4)),
        )?;
        draw_area_labels(area, &f, b, xs, &*idx, [&umin_v, &lower, &d, &umax_v])?;
        let bound_offset = bound_offsets(&f, b, xs, &*idx, u_max);
        draw_criteria(area, &f, b, xs, &*idx, &bound_offset, (u_min, u_max))?;
        legend(area, (right + 12, 54), &rows)?;
        draw_caption(area, fh as i32, &notes, prov)
    })?;
    Ok(vec![p])
}

/// Grid indices `(speed, angle)` of the i-th value along a figure's axis, borrowed.
type Index<'a> = &'a dyn Fn(usize) -> (usize, usize);

/// The legend rows of Fig. 12 and which points without a number it shows: (not reached,
/// exceeded at U_min, unresolved, above derailment).
fn fig12_legend(
    b: &Boundaries,
    xs: &[f64],
    idx: Index,
    w: &[f64],
    d: &[f64],
    (u_min, u_max): (f64, f64),
) -> (Vec<LegendRow>, (bool, bool, bool, bool)) {
    let mut rows = Vec::new();
    // Seen: not reached, exceeded at U_min, unresolved, above derailment.
    let mut any = (false, false, false, false);
    for key in &b.criteria {
        let st = style_or_default(key);
        let mut label = crate::style::criterion_name(key);
        if key == &b.warning_criterion {
            label = format!("{label} = B_{{W}}");
        } else if key == &b.derailment_criterion {
            label = "B_{D} (dynamic derailment)".to_string();
        }
        let mut row = LegendRow::new(
            Swatch::Line(
                Stroke::solid(st.color, st.line_width),
                Some((st.marker, st.color, true)),
            ),
            label,
        )
        .note(key.clone());
        if st.line_width > 2 {
            row = row.bold();
        }
        rows.push(row);
        for i in 0..xs.len() {
            let (s, a) = idx(i);
            match at(b, s, a, key).map(|x| x.0) {
                Some(SearchStatus::NotReached) => any.0 = true,
                Some(SearchStatus::ExceededAtMin) => any.1 = true,
                Some(SearchStatus::Converged) => {}
                Some(SearchStatus::AboveDerailment) => any.3 = true,
                _ => any.2 = true,
            }
        }
    }
    if w.iter().chain(d).any(|v| v.is_finite()) {
        rows.push(LegendRow::new(Swatch::None, ""));
        rows.push(LegendRow::new(Swatch::Fill(AREA_SAFE), "A_{S} safe area"));
        rows.push(LegendRow::new(
            Swatch::Fill(AREA_WARNING),
            "A_{W} warning area",
        ));
        rows.push(LegendRow::new(
            Swatch::Fill(AREA_DERAILMENT),
            "A_{D} derailment area",
        ));
    }
    rows.push(LegendRow::new(Swatch::None, ""));
    let grey = RGBColor(0x44, 0x44, 0x44);
    rows.push(LegendRow::new(
        Swatch::Marker(Marker::Circle, grey, true),
        "U_{cr} found",
    ));
    if any.0 {
        rows.push(
            LegendRow::new(Swatch::Marker(Marker::Circle, grey, false), "not reached:")
                .second(format!("U_{{cr}} ≥ U_{{max}} = {}", draw::num(u_max, 1))),
        );
    }
    if any.1 {
        rows.push(
            LegendRow::new(
                Swatch::Marker(Marker::Circle, grey, false),
                "exceeded at U_{min}:",
            )
            .second(format!("U_{{cr}} ≤ {}", draw::num(u_min, 1))),
        );
    }
    (rows, any)
}

/// Area labels in the largest free gap between the curves, midway between grid values; `levels`
/// are U_min, the lower of B_W and B_D, B_D and U_max at each grid value.
fn draw_area_labels(
    area: &Area,
    f: &Frame,
    b: &Boundaries,
    xs: &[f64],
    idx: Index,
    [umin_v, lower, d, umax_v]: [&[f64]; 4],
) -> Result<(), PlotError> {
    let curve = |key: &str, i: usize| -> f64 {
        let (s, a) = idx(i);
        match at(b, s, a, key) {
            Some((SearchStatus::Converged, Some(u))) => u,
            _ => f64::NAN,
        }
    };
    for (lo, hi, text, color) in [
        (umin_v, lower, "A_{S}", AREA_SAFE_TEXT),
        (lower, d, "A_{W}", AREA_WARNING_TEXT),
        (d, umax_v, "A_{D}", AREA_DERAILMENT_TEXT),
    ] {
        let mut best: Option<(f64, f64, f64)> = None; // (gap px, x, y)
        for i in 0..xs.len() - 1 {
            let xm = (xs[i] + xs[i + 1]) / 2.0;
            let (l, h) = ((lo[i] + lo[i + 1]) / 2.0, (hi[i] + hi[i + 1]) / 2.0);
            if !(l.is_finite() && h.is_finite()) || h <= l {
                continue;
            }
            let mut ys = vec![l, h];
            for key in &b.criteria {
                let v = (curve(key, i) + curve(key, i + 1)) / 2.0;
                if v.is_finite() && v > l && v < h {
                    ys.push(v);
                }
            }
            ys.sort_by(f64::total_cmp);
            for w in ys.windows(2) {
                let gap = f.px(xm, w[0]).1 - f.px(xm, w[1]).1;
                if best.is_none_or(|b| gap > b.0 + 0.5) {
                    best = Some((gap, xm, (w[0] + w[1]) / 2.0));
                }
            }
        }
        if let Some((gap, xm, ym)) = best {
            if gap >= 24.0 {
                f.text(
                    area,
                    (xm, ym),
                    &Txt::new(text, 22.0)
                        .bold()
                        .color(color)
                        .anchor(H::Center, V::Center),
                )?;
            }
        }
    }
    Ok(())
}

/// Open markers of bounds, side by side at each grid value (kept inside the frame): the
/// horizontal offset in px of each (grid value, criterion).
fn bound_offsets(
    f: &Frame,
    b: &Boundaries,
    xs: &[f64],
    idx: Index,
    u_max: f64,
) -> BTreeMap<(usize, String), f64> {
    let mut bound_offset = BTreeMap::new();
    for i in 0..xs.len() {
        for status in [SearchStatus::NotReached, SearchStatus::ExceededAtMin] {
            let keys: Vec<&String> = b
                .criteria
                .iter()
                .filter(|k| {
                    let (s, a) = idx(i);
                    at(b, s, a, k).map(|x| x.0) == Some(status)
                })
                .collect();
            let m = keys.len() as f64;
            let step = 11.0;
            let xp = f.px(xs[i], u_max).0;
            let (mut lo_o, mut hi_o) = (-(m - 1.0) * step / 2.0, (m - 1.0) * step / 2.0);
            let shift = if xp + hi_o > f.right - 7.0 {
                f.right - 7.0 - (xp + hi_o)
            } else if xp + lo_o < f.left + 7.0 {
                f.left + 7.0 - (xp + lo_o)
            } else {
                0.0
            };
            lo_o += shift;
            hi_o += shift;
            let _ = hi_o;
            for (k, key) in keys.iter().enumerate() {
                bound_offset.insert((i, (*key).clone()), lo_o + k as f64 * step);
            }
        }
    }
    bound_offset
}

/// Criteria: thin ones first, B_W and B_D on top; a line through the converged values, a filled
/// marker at each, open markers at U_max (not reached) and U_min (exceeded at U_min).
fn draw_criteria(
    area: &Area,
    f: &Frame,
    b: &Boundaries,
    xs: &[f64],
    idx: Index,
    bound_offset: &BTreeMap<(usize, String), f64>,
    (u_min, u_max): (f64, f64),
) -> Result<(), PlotError> {
    let mut keys: Vec<&String> = b.criteria.iter().collect();
    keys.sort_by_key(|k| style_or_default(k).line_width);
    for key in keys {
        let st = style_or_default(key);
        let jitter = |i: usize| bound_offset.get(&(i, key.clone())).copied().unwrap_or(0.0);
        let pts: Vec<(f64, f64)> = (0..xs.len())
            .map(|i| {
                let (s, a) = idx(i);
                match at(b, s, a, key) {
                    Some((SearchStatus::Converged, Some(u))) => (xs[i], u),
                    _ => (xs[i], f64::NAN),
                }
            })
            .collect();
        f.line(area, &pts, Stroke::solid(st.color, st.line_width))?;
        for i in 0..xs.len() {
            let (s, a) = idx(i);
            match at(b, s, a, key) {
                Some((SearchStatus::Converged, Some(u))) => {
                    f.marker(area, (xs[i], u), 0.0, st.marker, st.color, true)?
                }
                Some((SearchStatus::NotReached, _)) => {
                    f.marker(area, (xs[i], u_max), jitter(i), st.marker, st.color, false)?
                }
                Some((SearchStatus::ExceededAtMin, _)) => {
                    f.marker(area, (xs[i], u_min), jitter(i), st.marker, st.color, false)?
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// Fig. 13: the surfaces B_W (lower) and B_D (upper) over (V_T, α_w), with the areas A_S, A_W,
/// A_D labelled. A cell with a corner without a value (not reached, unresolved) is left open.
/// Writes `fig13_surfaces.svg`.
pub fn fig13_surfaces(
    b: &Boundaries,
    prov: &Provenance,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let xs = &b.grid.vehicle_speed_kmh;
    let ys = &b.grid.attack_angle_deg;
    if xs.len() < 2 || ys.len() < 2 {
        return Err(PlotError::data(
            "Fig. 13",
            "needs a 2-D grid (≥ 2 speeds and ≥ 2 angles)",
        ));
    }
    let (u_min, u_max) = (b.wind_speed_ms.min, b.wind_speed_ms.max);
    // Heights (NaN: unresolved) and whether a height is only a bound (not reached: U_max).
    let surf = |key: &str| -> (Vec<Vec<f64>>, Vec<Vec<bool>>) {
        let mut z = vec![vec![f64::NAN; ys.len()]; xs.len()];
        let mut bound = vec![vec![false; ys.len()]; xs.len()];
        for i in 0..xs.len() {
            for j in 0..ys.len() {
                match at(b, i, j, key) {
                    Some((SearchStatus::Converged, Some(u))) => z[i][j] = u,
                    Some((SearchStatus::ExceededAtMin, _)) => {
                        z[i][j] = u_min;
                        bound[i][j] = true;
                    }
                    Some((SearchStatus::NotReached, _)) => {
                        z[i][j] = u_max;
                        bound[i][j] = true;
                    }
                    _ => {}
                }
            }
        }
        (z, bound)
    };
    let (bw, bw_bound) = surf(&b.warning_criterion);
    let (bd, bd_bound) = surf(&b.derailment_criterion);
    let any_bound = bw_bound.iter().chain(&bd_bound).flatten().any(|x| *x);
    let zr = (u_min, u_max);
    let (fw, fh) = (1000u32, 740u32);
    let notes = vec![format!(
        "Lower surface B_{{W}} (U_{{cr}} of ΔV/V), upper surface B_{{D}} (dynamic derailment). Pale cells with dashed edges touch a point not reached below U_{{max}} = {} m/s (drawn at U_{{max}}: a lower bound); open cells: unresolved.",
        draw::num(u_max, 1)
    )];
    let path = out_dir.join("fig13_surfaces.svg");
    let bw_style = style_or_default(&b.warning_criterion);
    let bd_fill = RGBColor(0x8C, 0x8C, 0x8C);
    let p = draw::render(&path, (fw, fh), |area| {
        draw_title(
            area,
            &format!("Derailment and safe operation areas — {}", b.name),
        )?;
        let bottom = (fh as i32 - caption_height(&notes, prov)) as f64;
        let view = View::fit(
            [(xs[0], xs[xs.len() - 1]), (ys[0], ys[ys.len() - 1]), zr],
            35.0,
            24.0,
            (0.0, 50.0, 730.0, bottom),
            (110.0, 20.0, 60.0, 70.0),
        );
        let tk = [
            ticks(view.ranges()[0], 5),
            ticks(view.ranges()[1], 5),
            ticks(zr, 6),
        ];
        let dg = [
            tick_digits(&tk[0]),
            tick_digits(&tk[1]),
            tick_digits(&tk[2]),
        ];
        view.draw_box(
            area,
            ["V_{T} (km/h)", "α_{w} (deg)", "wind speed U (m/s)"],
            tk,
            dg,
        )?;
        let mut faces = Vec::new();
        for (z, bound, base, alpha, edge) in [
            (
                &bw,
                &bw_bound,
                bw_style.color,
                0.95,
                RGBColor(0x7A, 0x3A, 0x10),
            ),
            (&bd, &bd_bound, bd_fill, 0.55, RGBColor(0x20, 0x20, 0x20)),
        ] {
            for i in 0..xs.len() - 1 {
                for j in 0..ys.len() - 1 {
                    let c = [
                        [xs[i], ys[j], z[i][j]],
                        [xs[i + 1], ys[j], z[i + 1][j]],
                        [xs[i + 1], ys[j + 1], z[i + 1][j + 1]],
                        [xs[i], ys[j + 1], z[i][j + 1]],
                    ];
                    if c.iter().any(|p| !p[2].is_finite()) {
                        continue;
                    }
                    let is_bound =
                        bound[i][j] || bound[i + 1][j] || bound[i + 1][j + 1] || bound[i][j + 1];
                    faces.push(Face {
                        corners: c.to_vec(),
                        fill: shade(&view, &c, base).mix(if is_bound {
                            alpha * 0.35
                        } else {
                            alpha
                        }),
                        edge: edge.mix(if is_bound { 0.45 } else { 0.7 }),
                        dashed: is_bound,
                    });
                }
            }
        }
        draw_faces(area, &view, &mut faces)?;
        // Area labels beside the right-most grid column (on screen) where both boundaries have a
        // value.
        let mut col: Option<(f64, usize, usize)> = None;
        for i in 0..xs.len() {
            for j in 0..ys.len() {
                if bw_bound[i][j]
                    || bd_bound[i][j]
                    || !(bw[i][j].is_finite() && bd[i][j].is_finite())
                {
                    continue;
                }
                let sx = view.px([xs[i], ys[j], u_min]).0;
                if col.is_none_or(|c| sx > c.0 + 0.5) {
                    col = Some((sx, i, j));
                }
            }
        }
        let (i, j) = col.map_or((xs.len() - 1, ys.len() - 1), |c| (c.1, c.2));
        let (w_here, d_here) = (bw[i][j], bd[i][j]);
        let lab = |z: f64, s: &str, c: RGBColor| -> Result<(), PlotError> {
            if z.is_finite() {
                let p = view.px([xs[i], ys[j], z]);
                Txt::new(s, 20.0)
                    .bold()
                    .color(c)
                    .anchor(H::Left, V::Center)
                    .draw(area, (p.0 as i32 + 14, p.1 as i32))?;
            }
            Ok(())
        };
        lab((u_min + w_here) / 2.0, "A_{S}", AREA_SAFE_TEXT)?;
        lab((w_here + d_here) / 2.0, "A_{W}", AREA_WARNING_TEXT)?;
        lab((d_here + u_max) / 2.0, "A_{D}", AREA_DERAILMENT_TEXT)?;
        let mut rows = vec![
            LegendRow::new(Swatch::Fill(bw_style.color), "B_{W} warning boundary")
                .second("(unloading)"),
            LegendRow::new(Swatch::Fill(bd_fill), "B_{D} derailment boundary")
                .second("(derailment)"),
            LegendRow::new(Swatch::None, ""),
            LegendRow::new(Swatch::Fill(AREA_SAFE), "A_{S} below B_{W}"),
            LegendRow::new(Swatch::Fill(AREA_WARNING), "A_{W} between"),
            LegendRow::new(Swatch::Fill(AREA_DERAILMENT), "A_{D} above B_{D}"),
        ];
        if any_bound {
            rows.push(LegendRow::new(Swatch::None, ""));
            rows.push(
                LegendRow::new(
                    Swatch::Line(Stroke::dashed(RGBColor(0x44, 0x44, 0x44), 1, (4, 3)), None),
                    "pale, dashed:",
                )
                .second(format!("≥ U_{{max}} = {}", draw::num(u_max, 1))),
            );
        }
        let (lw, _) = legend_size(&rows);
        legend(area, (fw as i32 - lw as i32 - 14, 56), &rows)?;
        draw_caption(area, fh as i32, &notes, prov)
    })?;
    Ok(vec![p])
}

/// Index of the value nearest `target`.
fn nearest(v: &[f64], target: f64) -> usize {
    let mut best = 0;
    for (i, x) in v.iter().enumerate() {
        if (x - target).abs() < (v[best] - target).abs() {
            best = i;
        }
    }
    best
}

/// Every boundary figure a sweep allows: a 1-D grid along V_T → Fig. 12a; along α_w → Fig. 12b;
/// a 2-D grid → Fig. 13 surfaces and maps, plus the Fig. 12a slice at the angle nearest 90° and
/// the Fig. 12b slice at the speed nearest 300 km/h. The comparison chart is
/// [`crate::comparison_chart`].
pub fn plot_boundaries(
    b: &Boundaries,
    prov: &Provenance,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let ns = b.grid.vehicle_speed_kmh.len();
    let na = b.grid.attack_angle_deg.len();
    let mut out = Vec::new();
    if ns >= 2 && na >= 2 {
        out.extend(fig13_surfaces(b, prov, out_dir)?);
        out.extend(crate::maps::boundary_maps(b, prov, out_dir)?);
        let ai = nearest(&b.grid.attack_angle_deg, 90.0);
        out.extend(fig12_boundaries(
            b,
            SweepAxis::VehicleSpeed,
            ai,
            prov,
            out_dir,
        )?);
        let si = nearest(&b.grid.vehicle_speed_kmh, 300.0);
        out.extend(fig12_boundaries(
            b,
            SweepAxis::AttackAngle,
            si,
            prov,
            out_dir,
        )?);
    } else if ns >= 2 {
        out.extend(fig12_boundaries(
            b,
            SweepAxis::VehicleSpeed,
            0,
            prov,
            out_dir,
        )?);
    } else if na >= 2 {
        out.extend(fig12_boundaries(
            b,
            SweepAxis::AttackAngle,
            0,
            prov,
            out_dir,
        )?);
    }
    Ok(out)
}
