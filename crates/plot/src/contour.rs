//! Level lines on a rectangular grid (marching squares with linear interpolation), for the bold
//! limit contour of Fig. 11. Cells with a missing corner are skipped (no line through a gap).

/// Segments `((x, y), (x, y))` of the level `level` of `z[i][j]` over the grid `xs[i]`, `ys[j]`.
pub(crate) fn level_segments(
    xs: &[f64],
    ys: &[f64],
    z: &[Vec<f64>],
    level: f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    if xs.len() < 2 || ys.len() < 2 {
        return out;
    }
    for i in 0..xs.len() - 1 {
        for j in 0..ys.len() - 1 {
            let c = [
                (xs[i], ys[j], z[i][j]),
                (xs[i + 1], ys[j], z[i + 1][j]),
                (xs[i + 1], ys[j + 1], z[i + 1][j + 1]),
                (xs[i], ys[j + 1], z[i][j + 1]),
            ];
            if c.iter().any(|p| !p.2.is_finite()) {
                continue;
            }
            let mut cuts = Vec::new();
            for k in 0..4 {
                let (a, b) = (c[k], c[(k + 1) % 4]);
                let (da, db) = (a.2 - level, b.2 - level);
                if (da < 0.0) != (db < 0.0) {
                    let t = da / (da - db);
                    cuts.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                }
            }
            match cuts.len() {
                2 => out.push((cuts[0], cuts[1])),
                4 => {
                    // Saddle: decide by the centre value.
                    let centre = c.iter().map(|p| p.2).sum::<f64>() / 4.0;
                    if (centre < level) == (c[0].2 < level) {
                        out.push((cuts[0], cuts[3]));
                        out.push((cuts[1], cuts[2]));
                    } else {
                        out.push((cuts[0], cuts[1]));
                        out.push((cuts[2], cuts[3]));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_has_a_straight_level_line() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 1.0];
        let z: Vec<Vec<f64>> = xs.iter().map(|x| ys.iter().map(|_| *x).collect()).collect();
        let s = level_segments(&xs, &ys, &z, 1.5);
        assert_eq!(s.len(), 1);
        assert!((s[0].0 .0 - 1.5).abs() < 1e-12 && (s[0].1 .0 - 1.5).abs() < 1e-12);
        let mut z2 = z.clone();
        z2[2][1] = f64::NAN;
        assert!(level_segments(&xs, &ys, &z2, 1.5).is_empty());
    }
}
