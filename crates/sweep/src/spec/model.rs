//! Resolution of the model section: the built-in model or the model file, then the track kind,
//! then the overrides (the model is validated again).

use xwind_solver::Model;

use super::{ModelSection, BUILTIN_AERO, BUILTIN_VEHICLE};
use crate::error::SpecError;
use crate::overrides::apply_override;

pub(super) fn resolve_model(
    section: &ModelSection,
    base: Option<Model>,
) -> Result<Model, SpecError> {
    let model = match (&section.file, base) {
        (Some(_), Some(m)) => {
            for (key, v) in [
                ("model.vehicle", &section.vehicle),
                ("model.aero", &section.aero),
            ] {
                if v.is_some() {
                    return Err(SpecError::new(
                        key,
                        "not allowed together with model.file (the model file defines it; change it there or with model.overrides)",
                    ));
                }
            }
            m
        }
        (Some(f), None) => {
            return Err(SpecError::new(
                "model.file",
                format!(
                    "the model file '{f}' was not read (the caller reads it and passes the model)"
                ),
            ))
        }
        (None, Some(_)) => {
            return Err(SpecError::new(
                "model.file",
                "a base model was supplied but the sweep names no model file",
            ))
        }
        (None, None) => {
            if let Some(v) = &section.vehicle {
                if v != BUILTIN_VEHICLE {
                    return Err(SpecError::new(
                        "model.vehicle",
                        format!("unknown vehicle '{v}' (built in: {BUILTIN_VEHICLE}; other vehicles via model.file)"),
                    ));
                }
            }
            if let Some(a) = &section.aero {
                if a != BUILTIN_AERO {
                    return Err(SpecError::new(
                        "model.aero",
                        format!("unknown aerodynamic set '{a}' (built in: {BUILTIN_AERO}; other tables via model.file)"),
                    ));
                }
            }
            Model::default_model()
        }
    };
    let model = match section.track {
        Some(kind) => model.with_track(kind),
        None => model,
    };
    if section.overrides.is_empty() {
        return Ok(model);
    }
    let mut value = serde_json::to_value(model.to_file())
        .map_err(|e| SpecError::new("model", format!("cannot represent the model as JSON: {e}")))?;
    // NOTE: `criteria.filter` is not written while it is the default (so that hashes stay);
    // written here, its keys can be overridden like any other (`criteria.filter.kind`).
    if let Some(criteria) = value.get_mut("criteria").and_then(|c| c.as_object_mut()) {
        if !criteria.contains_key("filter") {
            let default =
                serde_json::to_value(xwind_solver::CriteriaFilter::default()).map_err(|e| {
                    SpecError::new("model", format!("cannot represent the filter: {e}"))
                })?;
            criteria.insert(String::from("filter"), default);
        }
    }
    for (path, v) in &section.overrides {
        apply_override(&mut value, path, v.clone())
            .map_err(|m| SpecError::new(format!("model.overrides.{path}"), m))?;
    }
    Model::from_json(&value.to_string()).map_err(|e| {
        SpecError::new(
            "model.overrides",
            format!("the overridden model is invalid: {e}"),
        )
    })
}
