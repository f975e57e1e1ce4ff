//! Sweep files: the SPEC example parses; every validation error names its key and the allowed
//! range; model overrides are applied and re-validated; the configuration hash is stable.

use crate::common;

use common::sweep_json;
use serde_json::{json, Value};
use xwind_solver::{Model, TrackKind, CRITERIA};
use xwind_sweep::{SolverSimulator, SpecError, SweepFile, SweepSpec, TimeStep};

const SPEC_EXAMPLE: &str = r#"{
  "name": "fig12a",
  "description": "Safety boundaries vs vehicle speed, wind perpendicular (paper Fig. 12a)",
  "model": { "vehicle": "crh380a", "track": "ballasted", "aero": "ice2-estimate" },
  "simulation": { "duration_s": 3.0, "dt_s": 1e-4, "wind_entry_s": 0.2 },
  "grid": { "vehicle_speed_kmh": [200, 225, 250, 275, 300, 325, 350, 375, 400], "attack_angle_deg": [90] },
  "wind_speed_ms": { "min": 0.0, "max": 60.0, "tolerance": 0.1 },
  "criteria": "all"
}"#;

/// The error of the SPEC example with `edit` applied to its JSON.
fn error_with(edit: impl FnOnce(&mut Value)) -> SpecError {
    let mut v: Value = serde_json::from_str(SPEC_EXAMPLE).unwrap();
    edit(&mut v);
    SweepSpec::from_json(&v.to_string()).expect_err("must be refused")
}

#[track_caller]
fn assert_key(e: &SpecError, key: &str, words: &[&str]) {
    assert_eq!(e.key, key, "{e}");
    for w in words {
        assert!(e.to_string().contains(w), "'{w}' missing in: {e}");
    }
}

#[test]
fn the_spec_example_is_valid() {
    let spec = SweepSpec::from_json(SPEC_EXAMPLE).unwrap();
    // "all": every criterion but the EN one (searched when named).
    assert_eq!(
        spec.criteria,
        CRITERIA
            .iter()
            .filter(|k| **k != "running_gear_unloading")
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
    );
    assert_eq!(spec.points().len(), 9);
    assert_eq!(spec.model.track.kind, TrackKind::Ballasted);
    let p = spec.points()[4];
    assert_eq!(
        (p.index, p.speed_index, p.angle_index, p.vehicle_speed_kmh),
        (4, 4, 0, 300.0)
    );
}

#[test]
fn defaults_fill_optional_sections() {
    let text = r#"{ "name": "q", "grid": { "vehicle_speed_kmh": [300], "attack_angle_deg": [90] },
                   "wind_speed_ms": { "max": 40 } }"#;
    let spec = SweepSpec::from_json(text).unwrap();
    assert_eq!(spec.simulation.dt_s, TimeStep::Seconds(1e-4));
    assert_eq!(spec.simulation.duration_s, 3.0);
    assert_eq!(spec.simulation.wind_entry_s, 0.2);
    assert_eq!(
        (
            spec.search_range().unwrap().min,
            spec.search_range().unwrap().tolerance
        ),
        (0.0, 0.1)
    );
    assert_eq!(spec.criteria.len(), 11);
}

#[test]
fn errors_name_the_key_and_the_allowed_range() {
    assert_key(
        &error_with(|v| v["grid"]["vehicle_speed_kmh"] = json!([])),
        "grid.vehicle_speed_kmh",
        &["empty"],
    );
    assert_key(
        &error_with(|v| v["grid"]["attack_angle_deg"] = json!([])),
        "grid.attack_angle_deg",
        &["empty"],
    );
    assert_key(
        &error_with(|v| v["wind_speed_ms"]["min"] = json!(70.0)),
        "wind_speed_ms.min",
        &["below wind_speed_ms.max"],
    );
    assert_key(
        &error_with(|v| v["wind_speed_ms"]["min"] = json!(60.0)),
        "wind_speed_ms.min",
        &["below"],
    );
    assert_key(
        &error_with(|v| v["wind_speed_ms"]["tolerance"] = json!(0.0)),
        "wind_speed_ms.tolerance",
        &["[0.001, max − min = 60]"],
    );
    assert_key(
        &error_with(|v| v["wind_speed_ms"]["tolerance"] = json!(-1.0)),
        "wind_speed_ms.tolerance",
        &["got -1"],
    );
    assert_key(
        &error_with(|v| v["wind_speed_ms"]["max"] = json!(120.0)),
        "wind_speed_ms.max",
        &["[0, 100]"],
    );
    assert_key(
        &error_with(|v| v["criteria"] = json!(["nadal", "nadall"])),
        "criteria[1]",
        &["unknown criterion 'nadall'", "unloading"],
    );
    assert_key(
        &error_with(|v| v["criteria"] = json!(["nadal", "nadal"])),
        "criteria[1]",
        &["twice"],
    );
    assert_key(
        &error_with(|v| v["criteria"] = json!([])),
        "criteria",
        &["empty"],
    );
    assert_key(
        &error_with(|v| v["criteria"] = json!("some")),
        "criteria",
        &["\"all\" or a list"],
    );
    assert_key(
        &error_with(|v| v["grid"]["attack_angle_deg"] = json!([45, 90, 90])),
        "grid.attack_angle_deg[2]",
        &["duplicate value 90"],
    );
    assert_key(
        &error_with(|v| v["grid"]["attack_angle_deg"] = json!([90, 45])),
        "grid.attack_angle_deg[1]",
        &["increasing"],
    );
    assert_key(
        &error_with(|v| v["grid"]["vehicle_speed_kmh"] = json!([5, 300])),
        "grid.vehicle_speed_kmh[0]",
        &["[10, 600] km/h", "got 5"],
    );
    assert_key(
        &error_with(|v| v["grid"]["attack_angle_deg"] = json!([400])),
        "grid.attack_angle_deg[0]",
        &["[0, 360] degrees"],
    );
    assert_key(
        &error_with(|v| v["simulation"]["dt_s"] = json!(0.5)),
        "simulation.dt_s",
        &["[0.0000001, 0.01] s"],
    );
    assert_key(
        &error_with(|v| v["simulation"]["duration_s"] = json!(0.0)),
        "simulation.duration_s",
        &["[0.001, 600] s"],
    );
    assert_key(
        &error_with(|v| v["name"] = json!("../up")),
        "name",
        &["not a valid name"],
    );
    assert_key(
        &error_with(|v| v["model"]["vehicle"] = json!("ice3")),
        "model.vehicle",
        &["crh380a"],
    );
    assert_key(
        &error_with(|v| v["model"]["aero"] = json!("measured")),
        "model.aero",
        &["ice2-estimate"],
    );
}

#[test]
fn parse_errors_name_the_key_path() {
    let e = error_with(|v| v["grid"]["spacing"] = json!(3));
    assert_eq!(e.key, "grid.spacing", "{e}");
    assert!(e.message.contains("unknown field"), "{e}");
    let e = error_with(|v| v["model"]["track"] = json!("slab"));
    assert_eq!(e.key, "model.track", "{e}");
    assert!(
        e.message.contains("ballasted") && e.message.contains("rigid"),
        "{e}"
    );
    let e = error_with(|v| v["grid"]["vehicle_speed_kmh"] = json!([300, "fast"]));
    assert_eq!(e.key, "grid.vehicle_speed_kmh[1]", "{e}");
    let e = error_with(|v| {
        v.as_object_mut().unwrap().remove("wind_speed_ms");
    });
    assert_key(&e, "wind_speed_ms", &["missing", "search range", "study"]);
    // JSON has no NaN; huge numbers are refused by the parser, NaN from code by validation.
    let e =
        SweepSpec::from_json(&SPEC_EXAMPLE.replace("\"max\": 60.0", "\"max\": 1e999")).unwrap_err();
    assert_eq!(e.key, "wind_speed_ms.max", "{e}");
    let mut file = SweepFile::from_json(SPEC_EXAMPLE).unwrap();
    file.simulation.dt_s = TimeStep::Seconds(f64::NAN);
    let e = SweepSpec::from_file(file, None).unwrap_err();
    assert_key(&e, "simulation.dt_s", &["finite", "got NaN"]);
}

#[test]
fn overrides_are_applied_and_revalidated() {
    let mut v: Value = serde_json::from_str(SPEC_EXAMPLE).unwrap();
    v["model"]["track"] = json!("rigid");
    v["model"]["overrides"] = json!({ "criteria.unloading": 0.9, "name": "variant" });
    let spec = SweepSpec::from_json(&v.to_string()).unwrap();
    assert_eq!(spec.model.criteria.unloading, 0.9);
    assert_eq!(spec.model.name, "variant");
    assert_eq!(spec.model.track.kind, TrackKind::Rigid);

    v["model"]["overrides"] = json!({ "criteria.unloadin": 0.9 });
    let e = SweepSpec::from_json(&v.to_string()).unwrap_err();
    assert_key(
        &e,
        "model.overrides.criteria.unloadin",
        &["no key 'unloadin'", "unloading"],
    );

    v["model"]["overrides"] = json!({ "criteria.unloading": 7.0 });
    let e = SweepSpec::from_json(&v.to_string()).unwrap_err();
    assert_key(&e, "model.overrides", &["criteria.unloading"]);
}

#[test]
fn a_model_file_is_resolved_by_the_caller() {
    let mut v: Value = serde_json::from_str(SPEC_EXAMPLE).unwrap();
    v["model"] = json!({ "file": "my_model.json", "track": "rigid" });
    let file = SweepFile::from_json(&v.to_string()).unwrap();
    assert_eq!(file.model_file(), Some("my_model.json"));
    let e = SweepSpec::from_file(file.clone(), None).unwrap_err();
    assert_key(&e, "model.file", &["my_model.json", "not read"]);
    let spec = SweepSpec::from_file(file, Some(Model::default_model())).unwrap();
    assert_eq!(spec.model.track.kind, TrackKind::Rigid);

    v["model"] = json!({ "file": "my_model.json", "vehicle": "crh380a" });
    let e = SweepSpec::from_file(
        SweepFile::from_json(&v.to_string()).unwrap(),
        Some(Model::default_model()),
    )
    .unwrap_err();
    assert_key(
        &e,
        "model.vehicle",
        &["not allowed together with model.file"],
    );
}

#[test]
fn criteria_lists_are_put_in_canonical_order() {
    let spec = SweepSpec::from_json(
        &SPEC_EXAMPLE.replace("\"all\"", "[\"derailment\", \"unloading\", \"nadal\"]"),
    )
    .unwrap();
    assert_eq!(spec.criteria, vec!["nadal", "unloading", "derailment"]);
}

#[test]
fn configuration_hash_covers_what_changes_results_only() {
    let a = SweepSpec::from_json(&sweep_json(0.1)).unwrap();
    let b = SweepSpec::from_json(&sweep_json(0.1)).unwrap();
    assert_eq!(a.config_hash(), b.config_hash());
    assert!(a.config_hash().starts_with("fnv1a64:") && a.config_hash().len() == 24);
    let mut renamed = a.clone();
    renamed.name = "other".into();
    renamed.description = "changed".into();
    assert_eq!(renamed.config_hash(), a.config_hash());
    let c = SweepSpec::from_json(&sweep_json(0.2)).unwrap();
    assert_ne!(c.config_hash(), a.config_hash());
    let mut d = a.clone();
    d.model.criteria.unloading = 0.85;
    assert_ne!(d.config_hash(), a.config_hash());
}

#[test]
fn the_criteria_filter_is_an_override_and_its_default_keeps_the_hash() {
    // `criteria.filter` is not written while it is `none`: overriding it with its default gives
    // the hash of the sweep without the override, the filtered sweep another one.
    let with = |overrides: Value| {
        let mut v: Value = serde_json::from_str(SPEC_EXAMPLE).unwrap();
        v["model"]["overrides"] = overrides;
        SweepSpec::from_json(&v.to_string())
    };
    let plain = SweepSpec::from_json(SPEC_EXAMPLE).unwrap();
    let none = with(json!({ "criteria.filter.kind": "none" })).unwrap();
    assert_eq!(none.config_hash(), plain.config_hash());
    let filtered = with(json!({ "criteria.filter.kind": "en14363" })).unwrap();
    assert_ne!(filtered.config_hash(), plain.config_hash());
    assert!(filtered.model.criteria.filter.is_active());
    let bad = with(json!({ "criteria.filter.kind": "en14363", "criteria.filter.cutoff_hz": 500 }))
        .expect_err("cut-off beyond its range");
    assert!(
        bad.to_string().contains("criteria.filter.cutoff_hz")
            && bad.to_string().contains("[1, 200]"),
        "{bad}"
    );
}

#[test]
fn every_sweep_file_of_the_repository_is_valid() {
    let crate_dir = std::fs::canonicalize(env!("CARGO_MANIFEST_DIR")).unwrap();
    let dir = crate_dir.join("../../sweeps");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let text = std::fs::read_to_string(&path).unwrap();
            let spec =
                SweepSpec::from_json(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let stem = path.file_stem().unwrap().to_string_lossy();
            assert_eq!(
                spec.name,
                stem,
                "{}: the name is the results folder",
                path.display()
            );
            n += 1;
        }
    }
    assert!(n >= 4, "sweep files found: {n}");
}

#[test]
fn a_wind_scenario_and_a_boundary_criterion_are_sweep_keys() {
    use xwind_sweep::synthetic::SyntheticSimulator;
    use xwind_sweep::{run_sweep, NoObserver, RunOptions};
    let mut v: Value = serde_json::from_str(SPEC_EXAMPLE).unwrap();
    let steady = SweepSpec::from_json(&v.to_string()).unwrap();
    assert_eq!(
        steady.criteria.len(),
        11,
        "\"all\": the paper's ten and derailment"
    );
    assert!(!steady
        .criteria
        .iter()
        .any(|k| k == "running_gear_unloading"));
    v["wind"] = json!({ "kind": "chinese_hat", "intensity": 0.1 });
    v["criteria"] = json!(["derailment"]);
    v["boundary_criterion"] = json!("running_gear_unloading");
    let gust = SweepSpec::from_json(&v.to_string()).unwrap();
    assert_eq!(gust.model.wind.kind(), "chinese_hat");
    assert_ne!(gust.config_hash(), steady.config_hash());
    assert_eq!(gust.criteria, ["running_gear_unloading", "derailment"]);
    assert_eq!(gust.boundary_criterion, "running_gear_unloading");
    // B_W is the U_cr of the boundary criterion; the boundaries say which, and ū/û.
    let dir = std::env::temp_dir().join(format!("xwind-spec-gust-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = RunOptions {
        out_dir: dir.clone(),
        jobs: 2,
        ..RunOptions::default()
    };
    let r = run_sweep(&gust, &SyntheticSimulator::default(), &opts, &NoObserver).unwrap();
    let b = r.boundaries().unwrap();
    assert_eq!(b.warning_criterion, "running_gear_unloading");
    for p in &b.points {
        assert_eq!(p.b_w_ms, p.criteria["running_gear_unloading"].u_cr_ms);
    }
    let w = b.wind.as_ref().expect("a gust sweep says so");
    assert!((w.mean_per_reference - 1.0 / (1.0 + 3.0 * 0.1)).abs() < 1e-12);
    assert!(w.note.as_deref().unwrap().contains("RECALLED"));
    assert!(r.manifest.wind_note.is_some());
    let _ = std::fs::remove_dir_all(&dir);
    // Refusals name the key.
    let e = error_with(|v| v["boundary_criterion"] = json!("derailment"));
    assert_key(&e, "boundary_criterion", &["allowed"]);
    let e = error_with(|v| v["boundary_criterion"] = json!("lv"));
    assert_key(&e, "boundary_criterion", &["nadal"]);
    let e = error_with(|v| v["wind"] = json!({ "kind": "chinese_hat", "intensity": 2.0 }));
    assert_key(&e, "wind.intensity", &["1"]);
    let e = error_with(|v| v["wind"] = json!({ "kind": "tornado" }));
    assert!(e.to_string().contains("tornado"), "{e}");
}

#[test]
fn a_curve_is_fixed_per_sweep_file_and_checked_at_every_grid_speed() {
    // `alignment` replaces the model's track.alignment; a_q with a cant gives R = V²/(a_q + g·h/1.5 m)
    // at each speed, so an a_q that needs a radius below the ballasted track's 1000 m at one grid
    // speed is refused naming the key and the speed. A tangent sweep's hash is unchanged by the key.
    let curve = json!({ "kind": "curve", "direction": "left", "cant_mm": 110, "a_q_ms2": 1.0 });
    let mut v: Value = serde_json::from_str(SPEC_EXAMPLE).unwrap();
    v["alignment"] = curve.clone();
    let spec = SweepSpec::from_json(&v.to_string()).unwrap();
    assert!(!spec.model.track.alignment.is_tangent());
    let plain = SweepSpec::from_json(SPEC_EXAMPLE).unwrap();
    assert_ne!(spec.config_hash(), plain.config_hash());
    v["alignment"] = json!({ "kind": "tangent" });
    let tangent = SweepSpec::from_json(&v.to_string()).unwrap();
    assert_eq!(tangent.config_hash(), plain.config_hash());
    // 100 km/h: R = 771.6 / 1.719 = 449 m on the ballasted track.
    let e = error_with(|v| {
        v["alignment"] = curve.clone();
        v["grid"]["vehicle_speed_kmh"] = json!([100, 300]);
        v["simulation"]["dt_s"] = json!(5e-5);
    });
    assert_key(&e, "alignment.a_q_ms2", &["100 km/h", "1000 m"]);
    let e = error_with(|v| {
        v["alignment"] = json!({ "kind": "curve", "direction": "left", "cant_mm": 110 })
    });
    assert_key(&e, "alignment", &["exactly two"]);
}

#[test]
fn a_list_of_alignments_gives_one_sweep_per_alignment_with_the_single_files_hash() {
    // `alignments` runs the grid once per entry; each entry's sweep is exactly the sweep of a
    // file giving that one `alignment` (same configuration hash, so journals and results are
    // interchangeable), and the file's own hash is the tangent one (its model is unchanged).
    let a =
        |aq: f64| json!({ "kind": "curve", "direction": "left", "cant_mm": 110, "a_q_ms2": aq });
    let mut v: Value = serde_json::from_str(SPEC_EXAMPLE).unwrap();
    v["alignments"] = json!([a(0.0), a(0.5), a(1.0)]);
    v["grid"]["vehicle_speed_kmh"] = json!([250, 300]);
    let spec = SweepSpec::from_json(&v.to_string()).unwrap();
    let labels: Vec<String> = spec
        .alignments
        .iter()
        .map(xwind_sweep::alignment_label)
        .collect();
    assert_eq!(
        labels,
        ["left-h110-aq0", "left-h110-aq0.5", "left-h110-aq1"]
    );
    for (al, aq) in spec.alignments.iter().zip([0.0, 0.5, 1.0]) {
        let mut single = v.clone();
        single.as_object_mut().unwrap().remove("alignments");
        single["alignment"] = a(aq);
        let single = SweepSpec::from_json(&single.to_string()).unwrap();
        assert_eq!(
            xwind_sweep::with_alignment(&spec, al).config_hash(),
            single.config_hash()
        );
    }
    let mut tangent = v.clone();
    tangent.as_object_mut().unwrap().remove("alignments");
    let tangent = SweepSpec::from_json(&tangent.to_string()).unwrap();
    assert!(tangent.alignments.is_empty());
    assert_eq!(spec.config_hash(), tangent.config_hash());
    // Errors name the entry and the key; at 100 km/h a_q = 1 needs R = 449 m (< 1000 m).
    let e = error_with(|v| {
        v["alignments"] = json!([a(0.0), a(1.0)]);
        v["grid"]["vehicle_speed_kmh"] = json!([100, 300]);
        v["simulation"]["dt_s"] = json!(5e-5);
    });
    assert_key(&e, "alignments[1].a_q_ms2", &["100 km/h", "1000 m"]);
    let e = error_with(|v| v["alignments"] = json!([a(0.5), a(0.5)]));
    assert_key(&e, "alignments[1]", &["alignments[0]", "left-h110-aq0.5"]);
    let e = error_with(|v| v["alignments"] = json!([]));
    assert_key(&e, "alignments", &["empty"]);
    let e = error_with(|v| {
        v["alignments"] = json!([a(0.5)]);
        v["alignment"] = a(1.0);
    });
    assert_key(&e, "alignments", &["not together with alignment"]);
    let e = error_with(|v| {
        v["alignments"] = json!([a(0.5)]);
        v.as_object_mut().unwrap().remove("wind_speed_ms");
        v["study"] = json!({ "wind_speed_ms": [10, 20] });
    });
    assert_key(&e, "alignments", &["search only"]);
}

#[test]
fn the_settled_stop_is_on_by_default_and_leaves_the_configuration_hash_alone() {
    // `simulation.settled_stop` (default true) is not serialised when true: the committed
    // results of fig12a keep their hash (results/paper/fig12a/boundaries.json), and turning it
    // off is a different configuration.
    let text = include_str!("../../../../sweeps/fig12a.json");
    let on = SweepSpec::from_json(text).unwrap();
    assert!(on.simulation.settled_stop);
    let committed: Value = serde_json::from_str(include_str!(
        "../../../../results/paper/fig12a/boundaries.json"
    ))
    .unwrap();
    assert_eq!(on.config_hash(), committed["config_hash"].as_str().unwrap());
    let mut v: Value = serde_json::from_str(text).unwrap();
    v["simulation"]["settled_stop"] = json!(false);
    let off = SweepSpec::from_json(&v.to_string()).unwrap();
    assert!(!off.simulation.settled_stop);
    assert_ne!(off.config_hash(), on.config_hash());
    let sim = |s: &SweepSpec| {
        xwind_sweep::SolverSimulator::solver(s.model.clone(), s.simulation.clone())
            .options
            .settle
    };
    assert_eq!(sim(&on), Some(xwind_solver::SettleRule::SWEEP));
    assert_eq!(sim(&off), None);
}

#[test]
fn dt_auto_is_the_step_of_the_evaluation_and_enters_the_hash() {
    // `"dt_s": "auto"` (issue 21 part 3): 5e-4 s for the rigid track with filtered criteria, the
    // default 1e-4 s otherwise; the runs take it; an existing numeric step hashes as before, and
    // the step "auto" stands for is hashed with it.
    let sweep = |track: &str, filtered: bool, dt: &str| {
        let overrides = if filtered {
            r#", "overrides": { "criteria.filter": { "kind": "en14363", "cutoff_hz": 20.0, "order": 4, "window_m": 2.0 } }"#
        } else {
            ""
        };
        format!(
            r#"{{ "name": "a", "model": {{ "track": "{track}"{overrides} }},
                 "simulation": {{ "dt_s": {dt} }},
                 "grid": {{ "vehicle_speed_kmh": [300], "attack_angle_deg": [90] }},
                 "wind_speed_ms": {{ "max": 40 }} }}"#
        )
    };
    let spec = |t: &str| SweepSpec::from_json(t).unwrap();
    let auto = spec(&sweep("rigid", true, r#""auto""#));
    assert_eq!(
        auto.simulation.dt_s,
        TimeStep::Auto(xwind_sweep::AutoStep::Auto)
    );
    let runs = SolverSimulator::solver(auto.model.clone(), auto.simulation.clone());
    assert_eq!(runs.options.dt_s, 5e-4);
    let plain = spec(&sweep("rigid", false, r#""auto""#));
    assert_eq!(
        SolverSimulator::solver(plain.model, plain.simulation)
            .options
            .dt_s,
        1e-4
    );
    let ballasted = spec(&sweep("ballasted", true, r#""auto""#));
    assert_eq!(
        SolverSimulator::solver(ballasted.model, ballasted.simulation)
            .options
            .dt_s,
        1e-4
    );
    // The same step written as a number: another configuration, and "auto" hashes its step.
    let fixed = spec(&sweep("rigid", true, "5e-4"));
    assert_ne!(fixed.config_hash(), auto.config_hash());
    assert_eq!(auto.hash_input()["simulation"]["dt_s_auto"], 5e-4);
    assert!(fixed.hash_input()["simulation"].get("dt_s_auto").is_none());
    let e = SweepSpec::from_json(&sweep("rigid", true, r#""fast""#)).unwrap_err();
    assert!(
        e.to_string().contains("simulation.dt_s")
            && e.to_string()
                .contains(r#"expected a time step in seconds (e.g. 1e-4) or "auto""#),
        "{e}"
    );
}

#[test]
fn dt_auto_below_the_stability_limit_enters_the_hash_per_speed() {
    // A ballasted grid from 60 km/h with `"dt_s": "auto"`: 60 km/h takes a step below 1e-4 s
    // (its explicit limit is lower), 300 km/h the evaluation's 1e-4 s; the hash names the speed's
    // step, and a grid without a low speed hashes none.
    let sweep = |speeds: &str| {
        format!(
            r#"{{ "name": "a", "simulation": {{ "dt_s": "auto" }},
                 "grid": {{ "vehicle_speed_kmh": {speeds}, "attack_angle_deg": [90] }},
                 "wind_speed_ms": {{ "max": 40 }} }}"#
        )
    };
    let low = SweepSpec::from_json(&sweep("[60, 300]")).unwrap();
    let high = SweepSpec::from_json(&sweep("[300]")).unwrap();
    let below = low.steps_below_limit();
    assert_eq!(below.len(), 1, "{below:?}");
    let (v, dt) = below[0];
    assert_eq!(v, 60.0);
    assert!(
        dt < 1e-4 && (1e-4 / dt - (1e-4 / dt).round()).abs() < 1e-9,
        "{dt:e}"
    );
    assert_eq!(low.time_step_at(60.0).unwrap(), dt);
    assert_eq!(low.time_step_at(300.0).unwrap(), 1e-4);
    assert_eq!(
        low.hash_input()["simulation"]["dt_s_auto_below_limit"],
        json!([[60.0, dt]])
    );
    assert!(high.steps_below_limit().is_empty());
    assert!(high.hash_input()["simulation"]
        .get("dt_s_auto_below_limit")
        .is_none());
    // A numeric step has no per-speed steps (the preflight refuses a speed it is too large for).
    let fixed = SweepSpec::from_json(&sweep("[60, 300]").replace(r#""auto""#, "1e-4")).unwrap();
    assert!(fixed.steps_below_limit().is_empty());
    assert_eq!(fixed.time_step_at(60.0).unwrap(), 1e-4);
}
