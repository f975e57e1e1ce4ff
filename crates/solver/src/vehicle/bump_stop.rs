//! Lateral bump stop: zero force within the free gap, then a stiffening piecewise-linear table,
//! odd-symmetric, extrapolated with its last slope.

/// A bump stop characteristic.
#[derive(Debug, Clone, PartialEq)]
pub struct BumpStop {
    /// Table `[displacement m, force N]`, starting at [0, 0].
    pub table: Vec<[f64; 2]>,
}

impl BumpStop {
    /// Force for displacement d (odd: F(−d) = −F(d)), N.
    pub fn force(&self, d: f64) -> f64 {
        let a = d.abs();
        let t = &self.table;
        let n = t.len();
        let f = if a >= t[n - 1][0] {
            let [x0, f0] = t[n - 2];
            let [x1, f1] = t[n - 1];
            f1 + (a - x1) * (f1 - f0) / (x1 - x0)
        } else {
            let mut k = 1;
            while t[k][0] < a {
                k += 1;
            }
            let [x0, f0] = t[k - 1];
            let [x1, f1] = t[k];
            f0 + (a - x0) * (f1 - f0) / (x1 - x0)
        };
        f.copysign(d)
    }

    /// The free gap (largest displacement with zero force), m.
    pub fn free_gap(&self) -> f64 {
        self.table
            .iter()
            .take_while(|p| p[1] == 0.0)
            .last()
            .map(|p| p[0])
            .unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crh() -> BumpStop {
        BumpStop {
            table: vec![
                [0.0, 0.0],
                [0.02, 0.0],
                [0.026, 2000.0],
                [0.032, 5000.0],
                [0.038, 11000.0],
                [0.044, 25500.0],
                [0.048, 49000.0],
            ],
        }
    }

    #[test]
    fn free_gap_then_table_odd_symmetric() {
        let b = crh();
        assert_eq!(b.force(0.015), 0.0);
        assert_eq!(b.free_gap(), 0.02);
        assert!((b.force(0.029) - 3500.0).abs() < 1e-9);
        assert!((b.force(-0.029) + 3500.0).abs() < 1e-9);
        // Extrapolation with the last slope 23.5 kN / 4 mm.
        assert!((b.force(0.050) - (49000.0 + 0.002 * 23500.0 / 0.004)).abs() < 1e-6);
    }
}
