//! The real binary on tiny inputs (SPEC §7, §10): the JSON contract of `simulate`, bad input
//! giving one line and exit code 2, and `sweep` resuming after a kill with results byte-identical
//! to an uninterrupted run whatever the thread count.

use crate::common;

use common::{ok, stderr, tempdir, workspace, xwind};

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

/// Run the binary, expect success, parse its stdout as one JSON object (returned with the text).
fn json_of(args: &[&str]) -> (serde_json::Value, String) {
    let out = xwind().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let v = serde_json::from_str(&text).expect("one JSON object on stdout");
    (v, text)
}

#[test]
fn simulate_json_prints_the_spec_object() {
    let (v, text) = json_of(&[
        "simulate",
        "--speed-kmh",
        "300",
        "--wind-ms",
        "20",
        "--angle-deg",
        "90",
        "--track",
        "rigid",
        "--duration-s",
        "0.3",
        "--json",
    ]);
    for key in [
        "scenario",
        "static",
        "criteria",
        "derailment",
        "peaks",
        "run",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["static"]["wheel_load_n"].as_array().unwrap().len(), 8);
    let crit = v["criteria"].as_object().unwrap();
    for key in xwind_solver::CRITERIA {
        let c = &crit[key];
        assert!(
            c.get("limit").is_some()
                && c.get("exceeded").is_some()
                && c.get("at_s").is_some()
                && c.get("where").is_some(),
            "{key}: {c}"
        );
    }
    assert!(
        crit["contact_position"].get("min").is_some()
            && crit["contact_position"].get("max").is_some()
    );
    assert!(v["derailment"].get("derailed").is_some() && v["derailment"].get("mode").is_some());
    for key in [
        "carbody_roll_deg",
        "carbody_lateral_mm",
        "max_normal_force_n",
    ] {
        assert!(v["peaks"][key].as_f64().is_some(), "{key}");
    }
    assert!(v["run"]["real_time_factor"].as_f64().unwrap() > 0.0);
    assert!(!text.contains("NaN"));
}

#[test]
fn simulate_out_writes_history_and_summary_without_nan() {
    let dir = tempdir("out");
    let out = xwind()
        .args([
            "simulate",
            "--wind-ms",
            "25",
            "--track",
            "rigid",
            "--duration-s",
            "0.4",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    ok(&out);
    let csv = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("time_s,carbody_y_mm,")
            && header.contains("w1L_P_kN")
            && header.contains("aero_Fy_kN")
    );
    assert!(csv.lines().count() > 500);
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    serde_json::from_str::<serde_json::Value>(&summary).unwrap();
}

fn bad(args: &[&str]) -> String {
    let out = xwind().args(args).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "exit code for {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    err
}

#[test]
fn bad_input_gives_one_line_and_exit_code_two() {
    let e = bad(&["simulate", "--wind-ms", "abc"]);
    assert!(e.contains("abc") && e.contains("--wind-ms"), "{e}");
    let dir = tempdir("bad");
    let model = |name: &str, edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value =
            serde_json::to_value(xwind_solver::Model::default_model().to_file()).unwrap();
        edit(&mut v);
        let p = dir.join(name);
        std::fs::write(&p, v.to_string()).unwrap();
        p
    };
    let neg = model("neg.json", &|v| {
        v["vehicle"]["carbody"]["mass_kg"] = serde_json::json!(-1.0)
    });
    let e = bad(&["simulate", "--model", neg.to_str().unwrap()]);
    assert!(
        e.contains("neg.json") && e.contains("vehicle.carbody.mass_kg") && e.contains("[1e1, 1e6]"),
        "{e}"
    );
    // A value many decades off (it once reached a failed factorisation: a panic) is refused.
    let soft = model("soft.json", &|v| {
        v["track"]["rail"]["young_modulus_pa"] = serde_json::json!(1e-10)
    });
    let e = bad(&["simulate", "--model", soft.to_str().unwrap()]);
    assert!(
        e.contains("soft.json")
            && e.contains("track.rail.young_modulus_pa")
            && e.contains("plausible"),
        "{e}"
    );
    // Errors inside the aerodynamic table and the profiles name the key (no "did not match any
    // variant of untagged enum").
    let aero = model("aero.json", &|v| {
        // The default model file carries the full table.
        v["aero"]["coefficients"][3]["cy"] = serde_json::json!("abc");
    });
    let e = bad(&["simulate", "--model", aero.to_str().unwrap()]);
    assert!(
        e.contains("aero.json") && e.contains("coefficients[3].cy") && !e.contains("untagged"),
        "{e}"
    );
    let prof = model("prof.json", &|v| {
        v["contact"]["wheel_profile"] =
            serde_json::json!({"name": "w", "points_mm": [], "colour": 1})
    });
    let e = bad(&["simulate", "--model", prof.to_str().unwrap()]);
    assert!(
        e.contains("contact.wheel_profile") && e.contains("colour") && !e.contains("untagged"),
        "{e}"
    );
    let both = model("both.json", &|v| {
        v["contact"]["wheel_profile"] = serde_json::json!({"file": "w.csv", "name": "w"})
    });
    let e = bad(&["simulate", "--model", both.to_str().unwrap()]);
    assert!(e.contains("both.json") && e.contains("alone"), "{e}");
    // A profile file with too few points: the model file and the profile file are both named.
    std::fs::write(dir.join("short.csv"), "y_mm,z_mm\n0,0\n1,0\n").unwrap();
    let short = model("short.json", &|v| {
        v["contact"]["wheel_profile"] = serde_json::json!({"file": "short.csv"})
    });
    let e = bad(&["simulate", "--model", short.to_str().unwrap()]);
    assert!(
        e.contains("short.json") && e.contains("short.csv") && e.contains("at least"),
        "{e}"
    );
    let e = bad(&["simulate", "--history-interval-s=-1"]);
    assert!(e.contains("--history-interval-s"), "{e}");
    let unknown = model("unknown.json", &|v| {
        v["vehicle"]["carbody"]["colour"] = serde_json::json!("red")
    });
    let e = bad(&["simulate", "--model", unknown.to_str().unwrap()]);
    assert!(e.contains("unknown.json") && e.contains("colour"), "{e}");
    let nan = dir.join("nan.json");
    let text = serde_json::to_string(&xwind_solver::Model::default_model().to_file()).unwrap();
    std::fs::write(&nan, text.replacen("40840.0", "NaN", 1)).unwrap();
    let e = bad(&["simulate", "--model", nan.to_str().unwrap()]);
    assert!(e.contains("nan.json"), "{e}");
    let e = bad(&["simulate", "--track", "rigid", "--dt-s", "0.005"]);
    assert!(e.contains("dt_s") && e.contains("stability"), "{e}");
    let e = bad(&["simulate", "--speed-kmh=-3"]);
    assert!(e.contains("vehicle_speed_kmh"), "{e}");
    let sweep = dir.join("s.json");
    std::fs::write(&sweep, r#"{"name":"s","model":{"track":"rigid"},"grid":{"vehicle_speed_kmh":[],"attack_angle_deg":[90]},"wind_speed_ms":{"min":0,"max":40}}"#).unwrap();
    let e = bad(&["sweep", sweep.to_str().unwrap()]);
    assert!(
        e.contains("s.json") && e.contains("grid.vehicle_speed_kmh"),
        "{e}"
    );
}

#[test]
fn bench_reports_the_fastest_of_repeated_runs() {
    let (v, _) = json_of(&[
        "bench",
        "--no-sweep",
        "--duration-s",
        "0.05",
        "--repeat",
        "2",
    ]);
    for (track, wind) in [
        ("ballasted", 20.0),
        ("rigid", 20.0),
        ("ballasted_near_b_d", 35.0),
    ] {
        let b = &v[track];
        assert_eq!(b["wind_speed_ms"].as_f64(), Some(wind), "{track}");
        let walls: Vec<f64> = b["wall_s_runs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_f64().unwrap())
            .collect();
        assert_eq!(walls.len(), 2);
        let fastest = walls.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(b["wall_s"].as_f64(), Some(fastest));
        // 0.25 s simulated (0.2 s before the wind entry + 0.05 s), 2500 steps of 1e-4 s.
        let simulated = b["simulated_s"].as_f64().unwrap();
        assert!((simulated - 0.25).abs() < 1e-9);
        assert_eq!(b["steps"].as_u64(), Some(2500));
        let rtf = b["real_time_factor"].as_f64().unwrap();
        assert!((rtf - simulated / fastest).abs() < 1e-9 * rtf);
        assert!(b["real_time_factor_median"].as_f64().unwrap() <= rtf);
    }
    assert!(v["sweep"].is_null());
    let e = bad(&["bench", "--no-sweep", "--repeat", "0"]);
    assert!(e.contains("--repeat") && e.contains("1 … 50"), "{e}");
}

fn journal_records(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("journal.jsonl"))
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

#[test]
fn sweep_resumes_after_a_kill_and_matches_an_uninterrupted_run_across_thread_counts() {
    let quick = workspace().join("sweeps/quick.json");
    let a = tempdir("sweep-a");
    // Not --quiet, stderr not a terminal (a batch log): plain progress lines instead of bars.
    let out = xwind()
        .args([
            "sweep",
            quick.to_str().unwrap(),
            "--jobs",
            "2",
            "--no-plot",
            "--out",
        ])
        .arg(&a)
        .stdout(Stdio::null())
        .output()
        .unwrap();
    assert!(out.status.success());
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(
        log.contains("xwind: progress: 1/4 grid points")
            && log.contains("xwind: progress: 4/4 grid points")
            && log.contains("elapsed"),
        "{log}"
    );
    let full = std::fs::read(a.join("boundaries.json")).unwrap();
    // The manifest names the build's revision (git describe, as build.rs ran it; "unknown"
    // outside git), the thread count and when the session ran (RFC 3339, UTC).
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("manifest.json")).unwrap()).unwrap();
    let rev = m["program"]["revision"].as_str().unwrap();
    let described = std::process::Command::new("git")
        .args(["describe", "--always", "--tags"])
        .current_dir(workspace())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    match described {
        // The build may predate the last commit of this checkout: same form, not the same hash.
        Some(d) if !d.is_empty() => assert!(!rev.is_empty() && rev != "unknown", "{rev} ({d})"),
        _ => assert_eq!(rev, "unknown"),
    }
    assert_eq!(m["run"]["threads"], 2);
    for key in ["started_utc", "finished_utc"] {
        let t = m["run"][key].as_str().unwrap();
        assert!(
            t.len() == 20 && t.ends_with('Z') && &t[10..11] == "T",
            "{key}: {t}"
        );
    }

    // One thread, killed part way through, then resumed by running the same command again.
    let b = tempdir("sweep-b");
    let mut child = xwind()
        .args([
            "sweep",
            quick.to_str().unwrap(),
            "--jobs",
            "1",
            "--quiet",
            "--no-plot",
            "--out",
        ])
        .arg(&b)
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while journal_records(&b) < 15 && start.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = journal_records(&b);
    assert!(
        before >= 15 && !b.join("boundaries.json").exists(),
        "killed too late: {before} runs"
    );
    let out = xwind()
        .args([
            "sweep",
            quick.to_str().unwrap(),
            "--jobs",
            "1",
            "--quiet",
            "--no-plot",
            "--out",
        ])
        .arg(&b)
        .output()
        .unwrap();
    ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("reused from the journal"), "{stdout}");
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(
        !log.contains("progress:"),
        "--quiet prints no progress: {log}"
    );
    assert_eq!(
        std::fs::read(b.join("boundaries.json")).unwrap(),
        full,
        "resumed 1-thread sweep differs from the 2-thread run"
    );
}

#[test]
fn model_show_round_trips_through_model_file() {
    let out = xwind().args(["model", "show"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert!(
        v["aero"]["estimate"].as_bool().unwrap(),
        "the estimate flag is in the resolved model"
    );
    assert_eq!(v["vehicle"]["carbody"]["mass_kg"].as_f64(), Some(40840.0));
    // An edited copy is used: a heavier car body changes the static wheel loads.
    let dir = tempdir("model");
    let mut edited = v.clone();
    edited["vehicle"]["carbody"]["mass_kg"] = serde_json::json!(44840.0);
    let p = dir.join("heavy.json");
    std::fs::write(&p, serde_json::to_string_pretty(&edited).unwrap()).unwrap();
    let run = |model: Option<&Path>| {
        let mut c = xwind();
        c.args([
            "simulate",
            "--track",
            "rigid",
            "--wind-ms",
            "0",
            "--duration-s",
            "0.01",
            "--json",
        ]);
        if let Some(m) = model {
            c.arg("--model").arg(m);
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        s["static"]["wheel_load_n"][0].as_f64().unwrap()
    };
    let (p0, p1) = (run(None), run(Some(&p)));
    assert!(
        (p1 - p0 - 4000.0 * 9.81 / 8.0).abs() < 0.01 * p0,
        "P0 {p0} → {p1}"
    );
}

/// `xwind … | head`: a reader that closes the pipe early ends the program quietly (exit 0, no
/// panic), as for any Unix filter.
#[test]
fn a_closed_stdout_is_no_panic() {
    for args in [&["model", "show"][..], &["--help"][..]] {
        let mut child = xwind()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
    }
}

/// Regression (low speeds passed the stability check and gave wrong criteria): at 60 km/h on the
/// ballasted track the default time step adapts below the creep-damping limit, with a note; an
/// explicit 1e-4 s is refused with the key, the allowed range and a step to use.
#[test]
fn low_speed_default_step_adapts_and_an_explicit_step_beyond_the_limit_is_refused() {
    let out = xwind()
        .args([
            "simulate",
            "--speed-kmh",
            "60",
            "--wind-ms",
            "15",
            "--duration-s",
            "0.2",
            "--json",
        ])
        .output()
        .unwrap();
    ok(&out);
    let err = stderr(&out);
    assert!(err.contains("note: time step 3.3333e-5 s"), "{err}");
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // 0.4 s (0.2 s to the wind entry + 0.2 s) at 1e-4/3 s.
    assert_eq!(summary["run"]["steps"], 12_000);
    let e = bad(&["simulate", "--speed-kmh", "60", "--dt-s", "1e-4"]);
    assert!(
        e.contains("dt_s")
            && e.contains("creep damping")
            && e.contains("allowed 1e-7 … 3.731e-5 s")
            && e.contains("e.g. 3.3333e-5 s"),
        "{e}"
    );
}

/// `--dt-s auto` takes the step the evaluation allows (5e-4 s: rigid track, filtered criteria;
/// else the default), says so, and a step that is neither a number nor `auto` is refused.
#[test]
fn dt_auto_takes_the_step_of_the_evaluation() {
    let steps = |track: &str, extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--track",
            track,
            "--duration-s",
            "0.1",
            "--json",
        ];
        args.extend_from_slice(extra);
        let out = xwind().args(&args).output().unwrap();
        ok(&out);
        let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (summary["run"]["steps"].as_u64().unwrap(), stderr(&out))
    };
    // 0.3 s (0.2 s to the wind entry + 0.1 s).
    let (n, err) = steps("rigid", &["--dt-s", "auto", "--criteria-filter", "en14363"]);
    assert_eq!(n, 600, "{err}");
    assert!(err.contains("--dt-s auto: time step 5e-4 s"), "{err}");
    assert_eq!(steps("rigid", &["--dt-s", "auto"]).0, 3000);
    // Where the evaluation's step is beyond the stability limit (60 km/h, ballasted), the
    // default step's rule below the limit: 1e-4/3 s, with a note.
    let (n, err) = steps("ballasted", &["--speed-kmh", "60", "--dt-s", "auto"]);
    assert_eq!(n, 9000, "{err}");
    assert!(
        err.contains("time step 3.3333e-5 s: the evaluation's step 1e-4 s"),
        "{err}"
    );
    let e = bad(&["simulate", "--dt-s", "fast"]);
    assert!(
        e.contains("'fast' is neither a time step in seconds"),
        "{e}"
    );
}

#[test]
fn a_sweep_with_dt_auto_takes_a_smaller_step_at_speeds_below_the_stability_limit() {
    // Ballasted track, 60 and 300 km/h: with a numeric 1e-4 s the sweep is refused before any
    // run at 60 km/h (its explicit limit is lower); with "auto" it is valid and says which step
    // 60 km/h takes (1e-4/3 s, the step `simulate --dt-s auto` takes there).
    let dir = tempdir("auto-sweep");
    let file = |dt: &str| {
        let p = dir.join(format!("s{}.json", dt.len()));
        std::fs::write(
            &p,
            format!(
                r#"{{ "name": "low", "simulation": {{ "dt_s": {dt} }},
                     "grid": {{ "vehicle_speed_kmh": [60, 300], "attack_angle_deg": [90] }},
                     "wind_speed_ms": {{ "max": 40 }} }}"#
            ),
        )
        .unwrap();
        p
    };
    let check = |p: &Path| run_xwind(&["sweep", "--check", p.to_str().unwrap()]);
    let (code, _, err) = check(&file("1e-4"));
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("at vehicle_speed_kmh 60: simulation.dt_s")
            && err.contains("beyond the explicit stability limit"),
        "{err}"
    );
    let (code, out, err) = check(&file(r#""auto""#));
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.contains(
            "Δt = 0.0001 s (auto: the step of the evaluation; below the stability limit \
             3.3333e-5 s at 60 km/h)"
        ),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Run `xwind` with `args`; (exit code, stdout, stderr).
fn run_xwind(args: &[&str]) -> (Option<i32>, String, String) {
    let out = xwind().args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).to_string(),
        stderr(&out),
    )
}

#[test]
fn a_mistyped_flag_or_subcommand_keeps_clap_s_hint_and_usage() {
    let (code, _, err) = run_xwind(&["simulate", "--wind-m", "5"]);
    assert_eq!(code, Some(2), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(
        lines[0], "xwind: unexpected argument '--wind-m' found",
        "{err}"
    );
    assert!(
        err.contains("tip: a similar argument exists: '--wind-ms'"),
        "{err}"
    );
    assert!(err.contains("Usage: xwind simulate"), "{err}");
    let (code, _, err) = run_xwind(&["simulat"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.starts_with("xwind: unrecognized subcommand 'simulat'")
            && err.contains("a similar subcommand exists: 'simulate'")
            && err.contains("Usage: xwind <COMMAND>"),
        "{err}"
    );
}

#[test]
fn xwind_alone_prints_the_help() {
    let (code, out, err) = run_xwind(&[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.contains("Usage: xwind <COMMAND>") && out.contains("simulate") && out.contains("sweep"),
        "{out}"
    );
}

#[test]
fn a_negative_number_reaches_the_range_check() {
    let e = bad(&["simulate", "--wind-ms", "-5"]);
    assert!(
        e.contains("wind_speed_ms") && e.contains("[0, 100]") && e.contains("-5"),
        "{e}"
    );
    let e = bad(&["simulate", "--speed-kmh", "-300"]);
    assert!(e.contains("vehicle_speed_kmh") && e.contains("-300"), "{e}");
    let e = bad(&["simulate", "--dt-s", "-1e-4"]);
    assert!(e.contains("dt_s"), "{e}");
}

#[test]
fn completions_are_printed_for_each_shell() {
    for (shell, marker) in [
        ("bash", "_xwind()"),
        ("zsh", "#compdef xwind"),
        ("fish", "complete -c xwind"),
        ("powershell", "xwind"),
        ("elvish", "xwind"),
    ] {
        let (code, out, err) = run_xwind(&["completions", shell]);
        assert_eq!(code, Some(0), "{shell}: {err}");
        assert!(out.contains(marker) && out.contains("simulate"), "{shell}");
    }
    let e = bad(&["completions", "tcsh"]);
    assert!(e.contains("tcsh"), "{e}");
}

#[test]
fn en14363_channel_names_swap_the_wheel_force_columns_only() {
    let dir = tempdir("en14363");
    let header = |names: &str| {
        let out = dir.join(names);
        let o = xwind()
            .args(["simulate", "--track", "rigid", "--duration-s", "0.02"])
            .args(["--channel-names", names, "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        ok(&o);
        let text = std::fs::read_to_string(out.join("history.csv")).unwrap();
        let lines: Vec<String> = text.lines().map(str::to_string).collect();
        (out, lines)
    };
    let (_, paper) = header("paper");
    let (en_dir, en) = header("en14363");
    let cols = |l: &str| l.split(',').map(str::to_string).collect::<Vec<_>>();
    let (p, e) = (cols(&paper[0]), cols(&en[0]));
    let at = |c: &[String], n: &str| c.iter().position(|x| x == n);
    // EN 14363: Q vertical (the paper's P), Y lateral (the paper's Q).
    assert_eq!(at(&e, "w1L_Q_kN"), at(&p, "w1L_P_kN"));
    assert_eq!(at(&e, "w3R_Y_kN"), at(&p, "w3R_Q_kN"));
    assert_eq!(at(&e, "w1L_P_kN"), None);
    assert_eq!(p.iter().zip(&e).filter(|(a, b)| a != b).count(), 16);
    assert_eq!(paper[1..], en[1..], "the data rows are the same");
    // The plotter reads the EN header back to the paper's names.
    ok(&xwind()
        .args(["plot", en_dir.to_str().unwrap()])
        .output()
        .unwrap());
}
