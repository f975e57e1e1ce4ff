//! The comparison chart of `xwind compare` (paper §5: which criterion is the most conservative):
//! (a) mean U_cr of each criterion over the grid with min–max whiskers, ranked from the most
//! conservative (lowest mean) at the top; (b) the safety surplus U_cr,derailment − U_cr (mean as a
//! bar, minimum as a tick).

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use xwind_sweep::{Comparison, ComparisonRow};

use crate::caption::{caption_height, draw_caption, draw_title, Provenance};
use crate::draw::{self, Area, Stroke, Txt, H, V};
use crate::error::PlotError;
use crate::frame::{axes, nice_range, AxesOpts, Frame};
use crate::markup::text_width;
use crate::style::{criterion_name, font, style_or_default, CriterionStyle, GREY_TEXT};

/// Draw the comparison chart into `out_dir/compare.svg`. The provenance comes from
/// `manifest.json` in `out_dir` when there is one.
pub fn comparison_chart(c: &Comparison, out_dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let mut prov = Provenance::read_manifest(out_dir).unwrap_or_default();
    prov.aero_estimate |= c.aero_estimate;
    let n = c.rows.len();
    if n == 0 {
        return Err(PlotError::data("comparison chart", "no criteria"));
    }
    let labels = row_labels(c);
    let label_w = labels
        .iter()
        .map(|(a, b)| text_width(a, font::TICK) + 8.0 + text_width(b, font::TICK))
        .fold(0.0, f64::max)
        .ceil() as i32
        + 24;
    let notes = vec![
        "Mean over the grid points; not reached below U_{max} counts as U_{max} (open marker, ≥: a lower bound); unresolved points left out.".to_string(),
        "Surplus U_{cr,derailment} − U_{cr}: bar = mean, black tick = smallest, over the points where both have a value.".to_string(),
    ];
    let fw = 1000u32;
    let fh = (130 + 40 * n as i32 + caption_height(&notes, &prov)).max(560) as u32;
    let u_vals: Vec<f64> = c
        .rows
        .iter()
        .flat_map(|r| [r.min_u_cr_ms, r.max_u_cr_ms, r.mean_u_cr_ms])
        .flatten()
        .collect();
    let ux = (0.0, nice_range(u_vals, &[0.0, c.u_max_ms], 0.02).1);
    let s_vals: Vec<f64> = c
        .rows
        .iter()
        .flat_map(|r| [r.surplus_mean_ms, r.surplus_min_ms])
        .flatten()
        .collect();
    // Room right of the largest bar for its value label.
    let s_hi = s_vals.iter().copied().fold(0.0, f64::max);
    let s_lo = s_vals.iter().copied().fold(0.0, f64::min);
    let sx = nice_range(s_vals, &[0.0, s_hi + 0.25 * (s_hi - s_lo).max(1.0)], 0.04);
    let path = out_dir.join("compare.svg");
    let p = draw::render(&path, (fw, fh), |area| {
        draw_title(
            area,
            &format!(
                "Criteria ranked by conservativeness — {} ({} grid points)",
                c.name, c.points
            ),
        )?;
        let bottom = fh as i32 - caption_height(&notes, &prov);
        let yr = (-0.5, n as f64 - 0.5);
        let split = label_w + (fw as i32 - label_w) * 55 / 100;
        let mut oa = AxesOpts::new("critical wind speed U_{cr} (m/s)", "");
        oa.y_tick_labels = false;
        oa.y_label_area = 4;
        let fa = axes(area, (label_w, 72, split, bottom), ux, yr, &oa)?;
        fa.title(area, "(a) mean U_{cr}, min–max over the grid")?;
        let mut ob = AxesOpts::new("safety surplus (m/s)", "");
        ob.y_tick_labels = false;
        ob.y_label_area = 4;
        ob.x_ticks = 6;
        let fb = axes(area, (split + 16, 72, fw as i32 - 10, bottom), sx, yr, &ob)?;
        fb.title(area, "(b) U_{cr,derailment} − U_{cr}")?;
        fb.vline(area, 0.0, Stroke::solid(RGBColor(0x44, 0x44, 0x44), 1))?;
        fa.vline(
            area,
            c.u_max_ms,
            Stroke::dashed(RGBColor(0x88, 0x88, 0x88), 1, (4, 4)),
        )?;
        for (k, r) in c.rows.iter().enumerate() {
            let y = (n - 1 - k) as f64;
            let st = style_or_default(&r.criterion);
            if k % 2 == 1 {
                for f in [&fa, &fb] {
                    f.band(
                        area,
                        &[f.x.0, f.x.1],
                        &[y - 0.5, y - 0.5],
                        &[y + 0.5, y + 0.5],
                        RGBColor(0xF3, 0xF3, 0xF3).to_rgba(),
                    )?;
                }
            }
            draw_row_label(area, &labels[k], fa.px(0.0, y).1 as i32)?;
            draw_u_cr(area, &fa, r, y, &st, ux)?;
            draw_surplus(area, &fb, r, y, &st, sx)?;
        }
        draw_caption(area, fh as i32, &notes, &prov)
    })?;
    Ok(vec![p])
}

/// The label of each row: rank and paper name, and the criterion key.
fn row_labels(c: &Comparison) -> Vec<(String, String)> {
    c.rows
        .iter()
        .map(|r| {
            (
                format!("{}. {}", r.rank, criterion_name(&r.criterion)),
                r.criterion.clone(),
            )
        })
        .collect()
}

/// A row's label at pixel height `py`: rank and name, then the key in grey when it differs.
fn draw_row_label(area: &Area, (name, key): &(String, String), py: i32) -> Result<(), PlotError> {
    let t = Txt::new(name, font::TICK).anchor(H::Left, V::Center);
    t.draw(area, (12, py))?;
    if criterion_name(key) != *key {
        Txt::new(key, font::TICK)
            .color(GREY_TEXT)
            .anchor(H::Left, V::Center)
            .draw(area, (12 + t.width() as i32 + 8, py))?;
    }
    Ok(())
}

/// Panel (a) of one row: the min–max whisker, the mean marker and its value.
fn draw_u_cr(
    area: &Area,
    fa: &Frame,
    r: &ComparisonRow,
    y: f64,
    st: &CriterionStyle,
    ux: (f64, f64),
) -> Result<(), PlotError> {
    if let (Some(lo), Some(hi)) = (r.min_u_cr_ms, r.max_u_cr_ms) {
        fa.line(area, &[(lo, y), (hi, y)], Stroke::solid(st.color, 2))?;
        for x in [lo, hi] {
            fa.line(
                area,
                &[(x, y - 0.22), (x, y + 0.22)],
                Stroke::solid(st.color, 2),
            )?;
        }
    }
    if let Some(m) = r.mean_u_cr_ms {
        fa.marker(
            area,
            (m, y),
            0.0,
            st.marker,
            st.color,
            !r.mean_is_lower_bound,
        )?;
        let s = if r.mean_is_lower_bound {
            format!("≥ {}", draw::fixed(m, 1))
        } else {
            draw::fixed(m, 1)
        };
        let xr = r.max_u_cr_ms.unwrap_or(m).max(m);
        let p = fa.px(xr, y);
        let w = text_width(&s, font::NOTE);
        let (x, h) = if p.0 + 10.0 + w < fa.right {
            (p.0 + 10.0, H::Left)
        } else {
            let pl = fa.px(r.min_u_cr_ms.unwrap_or(m).min(m), y);
            (pl.0 - 10.0, H::Right)
        };
        Txt::new(&s, font::NOTE)
            .anchor(h, V::Center)
            .draw(area, (x as i32, p.1 as i32))?;
    } else {
        fa.text(
            area,
            (ux.0, y),
            &Txt::new("  no value", font::NOTE).color(GREY_TEXT),
        )?;
    }
    Ok(())
}

/// Panel (b) of one row: the mean surplus as a bar, the smallest as a tick, and the value.
fn draw_surplus(
    area: &Area,
    fb: &Frame,
    r: &ComparisonRow,
    y: f64,
    st: &CriterionStyle,
    sx: (f64, f64),
) -> Result<(), PlotError> {
    if let Some(m) = r.surplus_mean_ms {
        fb.band(
            area,
            &[0.0_f64.min(m), 0.0_f64.max(m)],
            &[y - 0.28, y - 0.28],
            &[y + 0.28, y + 0.28],
            st.color.mix(0.75),
        )?;
        if let Some(lo) = r.surplus_min_ms {
            fb.line(
                area,
                &[(lo, y - 0.36), (lo, y + 0.36)],
                Stroke::solid(BLACK, 3),
            )?;
        }
        let xr = m.max(r.surplus_min_ms.unwrap_or(m)).max(0.0);
        let p = fb.px(xr, y);
        let s = draw::fixed(m, 1);
        let w = text_width(&s, font::NOTE);
        let x = if p.0 + 8.0 + w < fb.right {
            p.0 + 8.0
        } else {
            p.0 - 8.0 - w
        };
        Txt::new(&s, font::NOTE).draw(area, (x as i32, p.1 as i32))?;
    } else {
        fb.text(
            area,
            (sx.0, y),
            &Txt::new("  –", font::NOTE).color(GREY_TEXT),
        )?;
    }
    Ok(())
}
