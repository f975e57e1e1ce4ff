//! Default data embedded in the binary, copied from `../shared/reference/` with their source
//! headers intact (`crates/solver/data/`).

use super::{AeroParams, AeroRow, ModelFile};

/// The default model file (CRH380A_v6 on CHN60 ballasted track).
pub const DEFAULT_MODEL_JSON: &str = include_str!("../../data/default_model.json");
/// ICE2 driving-trailer coefficient ESTIMATE (see its header: not source data).
pub const ICE2_ESTIMATE_CSV: &str = include_str!("../../data/aero_ice2_tsi_ESTIMATED.csv");
/// Kalker linear creep coefficients (C11, C22, C23 from CONTACT; C33 unverified).
pub const KALKER_CSV: &str = include_str!("../../data/kalker_coefficients.csv");
/// Reference vehicle data (for traceability tests).
pub const VEHICLE_REFERENCE_JSON: &str = include_str!("../../data/vehicle_crh.json");
/// Reference track data (for traceability tests).
pub const TRACK_REFERENCE_JSON: &str = include_str!("../../data/track_ballasted.json");

/// The default model as a raw file.
pub fn default_model_file() -> ModelFile {
    serde_json::from_str(DEFAULT_MODEL_JSON).expect("embedded default model parses")
}

/// Look up a built-in aerodynamic coefficient set by name.
pub fn builtin_aero(name: &str) -> Option<AeroParams> {
    match name {
        "ice2-estimate" => Some(ice2_estimate()),
        _ => None,
    }
}

/// The ICE2 estimate as [`AeroParams`] (TSI normalisation, moments about the track centre at the
/// top of rail). The table's `Cmx` column is used (not the derived lee-rail `CMx_lee`).
pub fn ice2_estimate() -> AeroParams {
    let mut rows = Vec::new();
    for line in ICE2_ESTIMATE_CSV.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("beta_deg") {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| {
            f[i].trim()
                .parse::<f64>()
                .expect("embedded aero csv is numeric")
        };
        rows.push(AeroRow {
            beta_deg: num(0),
            cy: num(1),
            cz: num(2),
            cmx: num(3),
            cmy: num(5),
            cmz: num(6),
        });
    }
    AeroParams {
        name: "ice2-estimate".into(),
        source: "ESTIMATE, not measured data: data/aero_ice2_tsi_ESTIMATED.csv, an engineering guess of the ICE2 driving-trailer shape (Orellano & Schober 2003 / EN 14067-6 tables were not available); magnitudes uncertain by a factor 1.5–2. Replace with measured coefficients before drawing conclusions.".into(),
        estimate: true,
        air_density_kg_m3: 1.225,
        reference_area_m2: 10.0,
        reference_height_m: 3.0,
        moment_reference_height_m: 0.0,
        moment_reference_x_m: 0.0,
        coefficients: rows,
    }
}
