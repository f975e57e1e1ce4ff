//! Numbers in labels: never "NaN", never "-0", typographic minus.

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
