//! Model overrides of a sweep file: `{ "vehicle.carbody.mass_kg": 40000 }` replaces one value of
//! the resolved model's JSON; the model is then validated again.

use serde_json::Value;

/// Replace the value at the dotted `path` (object keys; array indices as numbers) in `root`.
///
/// Every segment must exist, so that a typo is an error rather than a silently ignored key.
pub fn apply_override(root: &mut Value, path: &str, value: Value) -> Result<(), String> {
    if path.is_empty() {
        return Err(String::from("empty key path"));
    }
    let mut node = root;
    let mut walked = String::new();
    for segment in path.split('.') {
        let here = if walked.is_empty() {
            String::from("the model")
        } else {
            format!("'{walked}'")
        };
        node = match node {
            Value::Object(map) => {
                if !map.contains_key(segment) {
                    let known: Vec<&str> = map.keys().map(String::as_str).collect();
                    return Err(format!(
                        "no key '{segment}' in {here} (known keys: {})",
                        known.join(", ")
                    ));
                }
                map.get_mut(segment).expect("key checked above")
            }
            Value::Array(items) => {
                let len = items.len();
                let idx: usize = segment.parse().map_err(|_| {
                    format!(
                        "{here} is a list: use an index 0…{} instead of '{segment}'",
                        len.saturating_sub(1)
                    )
                })?;
                items.get_mut(idx).ok_or_else(|| {
                    format!("index {idx} is out of range for {here} (length {len})")
                })?
            }
            _ => {
                return Err(format!(
                    "{here} is a single value, it has no key '{segment}'"
                ))
            }
        };
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(segment);
    }
    *node = value;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn replaces_nested_values_and_array_items() {
        let mut v = json!({"a": {"b": 1, "c": [1, 2, 3]}});
        apply_override(&mut v, "a.b", json!(5)).unwrap();
        apply_override(&mut v, "a.c.1", json!(9)).unwrap();
        assert_eq!(v, json!({"a": {"b": 5, "c": [1, 9, 3]}}));
    }

    #[test]
    fn unknown_keys_are_errors_naming_the_known_ones() {
        let mut v = json!({"a": {"b": 1}});
        let e = apply_override(&mut v, "a.x", json!(5)).unwrap_err();
        assert!(
            e.contains("no key 'x' in 'a'") && e.contains("known keys: b"),
            "{e}"
        );
        let e = apply_override(&mut v, "a.b.c", json!(5)).unwrap_err();
        assert!(e.contains("single value"), "{e}");
    }
}
