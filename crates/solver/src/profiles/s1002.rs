//! The S1002 wheel profile (EN 13715) as its piecewise analytic definition F(S).
//!
//! Coefficients: `data/profiles/s1002_en13715_coefficients.json` (the DLR/Netter s1002 routine's
//! published values). S = lateral coordinate from the nominal rolling circle, mm, negative toward
//! the flange, −70 ≤ S ≤ 60; F = radius increase, mm (flange tip F = 28 at S = −55). Sections:
//! A, E straight lines; B, C polynomials; D, F, G, H circular arcs. Derivatives are exact.

use serde_json::Value;

/// Embedded coefficient file.
const S1002_JSON: &str = include_str!("../../data/profiles/s1002_en13715_coefficients.json");

#[derive(Debug, Clone)]
enum Form {
    /// F = Σ c_k S^k.
    Poly(Vec<f64>),
    /// F = a + sign·sqrt(r² − (S + c)²).
    Arc { a: f64, r: f64, c: f64, sign: f64 },
}

#[derive(Debug, Clone)]
struct Section {
    lo: f64,
    hi: f64,
    form: Form,
}

/// The S1002 definition, sections ordered by S.
#[derive(Debug, Clone)]
pub(crate) struct S1002 {
    sections: Vec<Section>,
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or(f64::NAN)
}

impl S1002 {
    /// Parse the embedded coefficients (checked by the tests; a malformed file gives NaN).
    pub fn embedded() -> Self {
        let root: Value = serde_json::from_str(S1002_JSON).unwrap_or(Value::Null);
        let mut sections = Vec::new();
        for sec in root["sections"]
            .as_array()
            .map(Vec::as_slice)
            .unwrap_or(&[])
        {
            let name = sec["name"].as_str().unwrap_or("");
            let (a, b) = (num(sec, "S_from"), num(sec, "S_to"));
            let k = |s: &str| num(sec, &format!("{s}{name}"));
            // NOTE: the alternating and all-negative sign patterns are those of the EN 13715
            // formulas as written in the coefficient file ("form" field).
            let form = match name {
                "A" => Form::Poly(vec![k("A"), -k("B")]),
                "B" => Form::Poly(
                    ["A", "B", "C", "D", "E", "F", "G", "H", "I"]
                        .iter()
                        .enumerate()
                        .map(|(i, c)| if i % 2 == 0 { k(c) } else { -k(c) })
                        .collect(),
                ),
                "C" => Form::Poly(
                    ["A", "B", "C", "D", "E", "F", "G", "H"]
                        .iter()
                        .map(|c| -k(c))
                        .collect(),
                ),
                "D" => Form::Arc {
                    a: k("A"),
                    r: k("B"),
                    c: k("C"),
                    sign: -1.0,
                },
                "E" => Form::Poly(vec![-k("A"), -k("B")]),
                _ => Form::Arc {
                    a: k("A"),
                    r: k("B"),
                    c: k("C"),
                    sign: 1.0,
                },
            };
            sections.push(Section {
                lo: a.min(b),
                hi: a.max(b),
                form,
            });
        }
        sections.sort_by(|x, y| x.lo.total_cmp(&y.lo));
        Self { sections }
    }

    /// Valid range of S, mm.
    pub fn range_mm(&self) -> (f64, f64) {
        match (self.sections.first(), self.sections.last()) {
            (Some(f), Some(l)) => (f.lo, l.hi),
            _ => (0.0, 0.0),
        }
    }

    /// F(S), dF/dS and d²F/dS² (mm, –, 1/mm) at S (mm); S is clamped to the valid range.
    pub fn eval_mm(&self, s: f64) -> (f64, f64, f64) {
        let (lo, hi) = self.range_mm();
        let s = s.clamp(lo, hi);
        let sec = self
            .sections
            .iter()
            .find(|x| s <= x.hi)
            .or(self.sections.last());
        let Some(sec) = sec else {
            return (f64::NAN, f64::NAN, f64::NAN);
        };
        match &sec.form {
            Form::Poly(c) => {
                let (mut f, mut d1, mut d2) = (0.0, 0.0, 0.0);
                for (k, &ck) in c.iter().enumerate().rev() {
                    f = f * s + ck;
                    if k >= 1 {
                        d1 = d1 * s + k as f64 * ck;
                    }
                    if k >= 2 {
                        d2 = d2 * s + (k * (k - 1)) as f64 * ck;
                    }
                }
                (f, d1, d2)
            }
            Form::Arc { a, r, c, sign } => {
                let u = s + c;
                let q = (r * r - u * u).max(0.0);
                let root = q.sqrt();
                // NOTE: F = a ± sqrt(r² − u²): F' = ∓u/sqrt(·), F'' = ∓r²/(·)^{3/2}.
                (
                    a + sign * root,
                    -sign * u / root,
                    -sign * r * r / (q * root),
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_checks() {
        let p = S1002::embedded();
        assert_eq!(p.range_mm(), (-70.0, 60.0));
        assert!(p.eval_mm(0.0).0.abs() < 1e-12);
        assert!(
            (p.eval_mm(60.0).0 - (-2.6357)).abs() < 1e-4,
            "{:?}",
            p.eval_mm(60.0)
        );
        assert!(
            (p.eval_mm(-70.0).0 - 9.5193).abs() < 1e-4,
            "{:?}",
            p.eval_mm(-70.0)
        );
        assert!((p.eval_mm(-55.0).0 - 28.0).abs() < 1e-9);
        // Flank section E: 70° (dF/dS = −2.7475).
        let (_, d, _) = p.eval_mm(-39.0);
        assert!((d.abs().atan().to_degrees() - 70.0).abs() < 0.01, "{d}");
    }

    #[test]
    fn continuous_with_exact_derivatives() {
        let p = S1002::embedded();
        for w in p.sections.windows(2) {
            let s = w[0].hi;
            let (f0, d0, _) = p.eval_mm(s - 1e-9);
            let (f1, d1, _) = p.eval_mm(s + 1e-9);
            assert!((f0 - f1).abs() < 2e-4, "jump in F at {s}: {f0} vs {f1}");
            assert!((d0 - d1).abs() < 2e-3, "jump in F' at {s}: {d0} vs {d1}");
        }
        // Derivatives against central differences inside sections.
        for s in [
            -65.0, -60.0, -52.0, -45.0, -39.0, -36.0, -30.0, -10.0, 0.5, 20.0, 45.0,
        ] {
            let h = 1e-4;
            let (_, d, dd) = p.eval_mm(s);
            let (fp, dp, _) = p.eval_mm(s + h);
            let (fm, dm, _) = p.eval_mm(s - h);
            assert!((d - (fp - fm) / (2.0 * h)).abs() < 1e-6, "F' at {s}");
            assert!((dd - (dp - dm) / (2.0 * h)).abs() < 1e-5, "F'' at {s}");
        }
    }
}
