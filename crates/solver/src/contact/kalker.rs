//! Kalker's linear creep coefficients (Kalker 1967/1990, Table E.3) for an elliptical contact.
//!
//! Data: `data/kalker_coefficients.csv` (C11, C22, C23 from CONTACT, E. Vollebregt, routine
//! `linrol`; **C33 from memory of Kalker's table, UNVERIFIED**, confidence medium).
//! Interpolation, as CONTACT does it: with g = min(a/b, b/a), linear in g between the rows
//! (g = 0.1, 0.2, …, 1.0 on either side of a = b), then a quadratic Lagrange polynomial in ν on
//! 1/C through ν = 0, 0.25, 0.5.
//!
//! Beyond the table (g < 0.1):
//! - a/b < 0.1: the asymptotes of CONTACT (given in the CSV header) for C11, C22, C23;
//! - a/b > 10: the asymptotes of CONTACT's `linrol` for a > b (not in the CSV; same source);
//! - both blended with the table so that C is continuous at g = 0.1:
//!   C(g) = C_asym(g) + [C_table(0.1) − C_asym(0.1)]·(g/0.1). At g = 0.1 the raw asymptotes
//!   differ from the table by up to 5 % (C23, a < b); CONTACT switches abruptly, which would put
//!   a jump into the creep forces of a time simulation. The correction vanishes as g → 0, so the
//!   exact limits are kept.
//! - C33 has no asymptote in the sources: it is held at its g = 0.1 value (clamped).

use crate::error::InputError;

use super::hertz::Ellipse;

/// Number of table rows on each side of a = b (g = 0.1 … 1.0).
const ROWS: usize = 10;

/// Kalker's coefficients C11, C22, C23, C33 at ν = 0, 0.25, 0.5 for g = 0.1 … 1.0 on both sides
/// of a = b (a = semi-axis in the rolling direction, b lateral).
#[derive(Debug, Clone, PartialEq)]
pub struct KalkerTable {
    /// Rows for a ≤ b, index k ↔ g = a/b = (k+1)/10: `[coefficient][ν index]`.
    a_below_b: [[[f64; 3]; 4]; ROWS],
    /// Rows for a ≥ b, index k ↔ g = b/a = (k+1)/10.
    a_above_b: [[[f64; 3]; 4]; ROWS],
}

/// Dimensionless Kalker coefficients in the order C11, C22, C23, C33.
pub type KalkerCoefficients = [f64; 4];

impl KalkerTable {
    /// The table embedded in the solver (`crate::model::defaults::KALKER_CSV`).
    pub fn embedded() -> Self {
        // The embedded file is checked by the tests; parsing it cannot fail at run time.
        Self::parse(crate::model::defaults::KALKER_CSV).expect("embedded Kalker table is valid")
    }

    /// Parse a table in the format of `data/kalker_coefficients.csv` (comment lines `#`, a header,
    /// then rows `case,g,C11×3,C22×3,C23×3,C33×3` with case `a<b` or `a>b`; g = 0.1 … 1.0 for
    /// `a<b`, 0.1 … 0.9 for `a>b`, the a = b row being shared).
    pub fn parse(csv: &str) -> Result<Self, InputError> {
        let key = "kalker_coefficients";
        let mut below = [[[f64::NAN; 3]; 4]; ROWS];
        let mut above = [[[f64::NAN; 3]; 4]; ROWS];
        for (line_no, line) in csv.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') || line.starts_with("case") {
                continue;
            }
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            let bad = || {
                InputError::new(
                    key,
                    format!("line {}: expected case,g and 12 numbers", line_no + 1),
                )
            };
            if f.len() != 14 {
                return Err(bad());
            }
            let g: f64 = f[1].parse().map_err(|_| bad())?;
            let k = (g * 10.0).round() as usize;
            if !(1..=ROWS).contains(&k) || (g * 10.0 - k as f64).abs() > 1e-9 {
                return Err(InputError::new(
                    key,
                    format!("line {}: g must be 0.1, 0.2, …, 1.0", line_no + 1),
                ));
            }
            let mut row = [[0.0; 3]; 4];
            for c in 0..4 {
                for nu in 0..3 {
                    let v: f64 = f[2 + 3 * c + nu].parse().map_err(|_| bad())?;
                    if !(v.is_finite() && v > 0.0) {
                        return Err(bad());
                    }
                    row[c][nu] = v;
                }
            }
            match f[0] {
                "a<b" => below[k - 1] = row,
                "a>b" => above[k - 1] = row,
                _ => return Err(bad()),
            }
        }
        above[ROWS - 1] = below[ROWS - 1];
        if below
            .iter()
            .chain(above.iter())
            .flatten()
            .flatten()
            .any(|v| v.is_nan())
        {
            return Err(InputError::new(
                key,
                "missing rows: need g = 0.1 … 1.0 (a<b) and 0.1 … 0.9 (a>b)",
            ));
        }
        Ok(Self {
            a_below_b: below,
            a_above_b: above,
        })
    }

    /// Table value (ν-interpolated) at row position x = 10·g ∈ [1, 10] of one side.
    fn table(&self, above: bool, x: f64, poisson: f64) -> KalkerCoefficients {
        let rows = if above {
            &self.a_above_b
        } else {
            &self.a_below_b
        };
        let i = ((x as usize).clamp(1, ROWS - 1)) - 1;
        let w = (x - (i + 1) as f64).clamp(0.0, 1.0);
        let mut out = [0.0; 4];
        // NOTE: CONTACT linrol: 1/C interpolated by the Lagrange parabola through
        // ν = 0, 0.25, 0.5 (weights 8(ν−¼)(ν−½), −16ν(ν−½), 8ν(ν−¼)).
        let nu = poisson;
        let l0 = 8.0 * (nu - 0.25) * (nu - 0.5);
        let l1 = -16.0 * nu * (nu - 0.5);
        let l2 = 8.0 * nu * (nu - 0.25);
        for c in 0..4 {
            let v = |n: usize| (1.0 - w) * rows[i][c][n] + w * rows[i + 1][c][n];
            out[c] = 1.0 / (l0 / v(0) + l1 / v(1) + l2 / v(2));
        }
        out
    }

    /// C11, C22, C23, C33 for the semi-axis ratio a/b (a rolling, b lateral) and Poisson's ratio.
    ///
    /// Non-finite or non-positive a/b is treated as 1. No allocation; ~20 ns.
    pub fn coefficients(&self, a_over_b: f64, poisson: f64) -> KalkerCoefficients {
        let r = if a_over_b.is_finite() && a_over_b > 0.0 {
            a_over_b
        } else {
            1.0
        };
        let above = r > 1.0;
        let g = if above { 1.0 / r } else { r };
        if g >= 0.1 {
            return self.table(above, 10.0 * g, poisson);
        }
        let at_edge = self.table(above, 1.0, poisson);
        let asym = |g: f64| {
            if above {
                asymptote_a_above_b(g, poisson)
            } else {
                asymptote_a_below_b(g, poisson)
            }
        };
        let (a_g, a_edge) = (asym(g), asym(0.1));
        let blend = g / 0.1;
        [
            a_g[0] + (at_edge[0] - a_edge[0]) * blend,
            a_g[1] + (at_edge[1] - a_edge[1]) * blend,
            a_g[2] + (at_edge[2] - a_edge[2]) * blend,
            at_edge[3],
        ]
    }
}

/// CONTACT asymptotes for g = a/b → 0 (C11, C22, C23).
fn asymptote_a_below_b(g: f64, nu: f64) -> [f64; 3] {
    use std::f64::consts::PI;
    // NOTE: Kalker via CONTACT: C11 = π²/(4(1−ν)), C22 = π²/4,
    // C23 = π√g/(3(1−ν))·(1 + ν(ln(16/g) − 5)).
    [
        PI * PI / (4.0 * (1.0 - nu)),
        PI * PI / 4.0,
        PI * g.sqrt() / (3.0 * (1.0 - nu)) * (1.0 + nu * ((16.0 / g).ln() - 5.0)),
    ]
}

/// CONTACT asymptotes for g = b/a → 0 (C11, C22, C23).
fn asymptote_a_above_b(g: f64, nu: f64) -> [f64; 3] {
    use std::f64::consts::PI;
    // NOTE: Kalker via CONTACT linrol (a > b): with Λ = ln(16/g²),
    // C11 = 2π/((Λ − 2ν) g)·(1 + (3 − ln 4)/(Λ − 2ν)),
    // C22 = 2π/g·(1 + (1−ν)(3 − ln 4)/((1−ν)Λ + 2ν))/((1−ν)Λ + 2ν),
    // C23 = 2π/(3 g^1.5 ((1−ν)Λ − 2 + 4ν)).
    let al = (16.0 / (g * g)).ln();
    let c = 3.0 - 4.0f64.ln();
    let d = (1.0 - nu) * al + 2.0 * nu;
    [
        2.0 * PI / ((al - 2.0 * nu) * g) * (1.0 + c / (al - 2.0 * nu)),
        2.0 * PI / g * (1.0 + (1.0 - nu) * c / d) / d,
        2.0 * PI / (3.0 * g.powf(1.5) * ((1.0 - nu) * al - 2.0 + 4.0 * nu)),
    ]
}

/// Kalker's linear creep coefficients of one contact.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CreepCoefficients {
    /// Longitudinal f11 = G·a·b·C11, N.
    pub f11: f64,
    /// Lateral f22 = G·a·b·C22, N.
    pub f22: f64,
    /// Lateral/spin f23 = G·(ab)^1.5·C23, N·m.
    pub f23: f64,
    /// Spin f33 = G·(ab)²·C33, N·m² (**C33 unverified**, see the module docs).
    pub f33: f64,
}

/// Creep coefficients for a Hertz ellipse (m), the combined shear modulus (Pa) and Poisson's
/// ratio of wheel and rail. A degenerate ellipse (a or b ≤ 0, e.g. no contact) gives zeros.
pub fn creep_coefficients(
    table: &KalkerTable,
    ellipse: &Ellipse,
    shear_modulus_pa: f64,
    poisson: f64,
) -> CreepCoefficients {
    let (a, b) = (ellipse.a, ellipse.b);
    if !(a > 0.0 && b > 0.0) {
        return CreepCoefficients::default();
    }
    let [c11, c22, c23, c33] = table.coefficients(a / b, poisson);
    let ab = a * b;
    let g = shear_modulus_pa;
    // NOTE: Kalker (1967): f11 = G·ab·C11, f22 = G·ab·C22, f23 = G·(ab)^1.5·C23,
    // f33 = G·(ab)²·C33 (contact_models.md).
    CreepCoefficients {
        f11: g * ab * c11,
        f22: g * ab * c22,
        f23: g * ab * ab.sqrt() * c23,
        f33: g * ab * ab * c33,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_table_parses() {
        let t = KalkerTable::embedded();
        assert_eq!(t.a_below_b[0][0], [2.51, 3.31, 4.85]);
        assert_eq!(t.a_above_b[0][2], [12.2, 14.6, 18.0]);
        assert_eq!(t.a_above_b[9], t.a_below_b[9]);
    }

    #[test]
    fn parse_errors_name_the_problem() {
        assert!(KalkerTable::parse("case,g\na<b,0.15,1,1,1,1,1,1,1,1,1,1,1,1").is_err());
        assert!(KalkerTable::parse("a<b,0.1,1,1").is_err());
        assert!(KalkerTable::parse("")
            .unwrap_err()
            .message
            .contains("missing rows"));
    }
}
