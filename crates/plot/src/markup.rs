//! Sub- and superscripts in labels. Labels are written with `_{…}` (subscript) and `^{…}`
//! (superscript), e.g. `Z_{up}`, `(L/V)_{s}`; the backend writes them verbatim and [`apply`] turns
//! them into `<tspan>` elements of the finished SVG. Also a width estimate of a label (for layout:
//! the SVG backend cannot measure text), tuned to DejaVu Sans / Arial, on the wide side.

/// The label without markup, as plain text.
#[cfg(test)]
pub fn plain(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        if (c == '_' || c == '^') && chars.peek() == Some(&'{') {
            chars.next();
            for d in chars.by_ref() {
                if d == '}' {
                    break;
                }
                out.push(d);
            }
        } else {
            out.push(c);
        }
    }
    out
}

fn char_em(c: char) -> f64 {
    match c {
        ' ' | '.' | ',' | ':' | ';' | '\'' | '!' | '|' | 'i' | 'j' | 'l' | 'I' => 0.32,
        '(' | ')' | '[' | ']' | '{' | '}' | '/' | 'f' | 't' | 'r' | '-' => 0.40,
        'm' | 'w' | 'M' | 'W' | '—' | '%' => 0.92,
        '=' | '+' | '<' | '>' | '≥' | '≤' | '×' | '−' | '±' | '~' => 0.84,
        '0'..='9' => 0.64,
        'A'..='Z' | 'Δ' | 'α' | 'ψ' | 'φ' | 'β' => 0.72,
        'a'..='z' => 0.60,
        _ => 0.70,
    }
}

/// Estimated width in px of label `s` (markup allowed) at font size `px`.
pub fn text_width(s: &str, px: f64) -> f64 {
    let mut w = 0.0;
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        if (c == '_' || c == '^') && chars.peek() == Some(&'{') {
            chars.next();
            for d in chars.by_ref() {
                if d == '}' {
                    break;
                }
                w += 0.75 * char_em(d);
            }
        } else {
            w += char_em(c);
        }
    }
    w * px
}

/// Replace the markup inside every `<text>` element of an SVG document by `<tspan>`s.
pub fn apply(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len() + svg.len() / 16);
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        let Some(gt) = rest[start..].find('>') else {
            break;
        };
        let open_end = start + gt + 1;
        let Some(close) = rest[open_end..].find("</text>") else {
            break;
        };
        out.push_str(&rest[..open_end]);
        out.push_str(&convert(&rest[open_end..open_end + close]));
        rest = &rest[open_end + close..];
    }
    out.push_str(rest);
    out
}

fn convert(content: &str) -> String {
    if !content.contains("_{") && !content.contains("^{") {
        return content.to_string();
    }
    let mut out = String::new();
    let mut chars = content.chars().peekable();
    while let Some(c) = chars.next() {
        if (c == '_' || c == '^') && chars.peek() == Some(&'{') {
            chars.next();
            let shift = if c == '_' { "sub" } else { "super" };
            out.push_str(&format!(
                "<tspan baseline-shift=\"{shift}\" font-size=\"75%\">"
            ));
            for d in chars.by_ref() {
                if d == '}' {
                    break;
                }
                out.push(d);
            }
            out.push_str("</tspan>");
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_becomes_tspans_only_inside_text() {
        let svg = r#"<svg><text x="1">Z_{up} (mm)</text><g id="a_{b}"/><text>T_{[L/V&gt;0.8]}</text></svg>"#;
        let out = apply(svg);
        assert!(out.contains(
            r#"<text x="1">Z<tspan baseline-shift="sub" font-size="75%">up</tspan> (mm)</text>"#
        ));
        assert!(out.contains(r#"<g id="a_{b}"/>"#));
        assert!(
            out.contains("T<tspan baseline-shift=\"sub\" font-size=\"75%\">[L/V&gt;0.8]</tspan>")
        );
        assert_eq!(plain("V_{D}/V_{0}"), "VD/V0");
    }

    #[test]
    fn widths_grow_with_text_and_subscripts_are_smaller() {
        assert!(text_width("ΔV/V", 15.0) > text_width("L/V", 15.0));
        assert!(text_width("Z_{up}", 15.0) < text_width("Zup", 15.0));
    }
}
