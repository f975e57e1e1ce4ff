//! The sweeps `xwind sweep` hands on: a turbulent sweep over its seeds (whole, sharded, and
//! their merge into `seeds.json`) and a sweep file with `"method": "quasi_static"`.

use std::path::{Path, PathBuf};

use xwind_sweep::{
    merge_shards, seed_dir, shard_dir, with_seed, SeedSummary, Shard, SweepOutput, SweepSpec,
    SEEDS_FILE,
};

use crate::args::SweepArgs;
use crate::error::BadInput;
use crate::sweep_cmd::{fmt_ms, run_spec, run_sub_sweep_shard, sweep_error, write_sub_sweep_order};

/// A turbulent sweep over its seeds: one sweep per seed into `out/seeds/seed-<n>/`, then
/// `out/seeds.json` with the quantiles over the seeds ([`xwind_sweep::seeds`]).
pub(crate) fn run_seeds(spec: &SweepSpec, a: &SweepArgs, out: &Path) -> anyhow::Result<()> {
    let _lock = crate::results_dir::lock(out)?;
    let mut per_seed = Vec::new();
    for (i, &seed) in spec.seeds.iter().enumerate() {
        eprintln!("xwind: seed {seed} ({} of {})", i + 1, spec.seeds.len());
        let s = with_seed(spec, seed);
        let r = run_spec(
            &s,
            &a.file,
            &seed_dir(out, seed),
            a.jobs,
            a.fresh,
            a.repair,
            a.quiet,
            false,
            None,
        )?;
        match r.output {
            SweepOutput::Boundaries(b) => per_seed.push(b),
            _ => unreachable!("a seeded sweep is a search"),
        }
    }
    write_seed_summary(spec, &spec.seeds, &per_seed, out)
}

/// The seeds of a sharded seeded sweep, in the sweep file's order (`seeds/order.json`): what
/// `xwind merge` reads to merge every seed and write `seeds.json` as the unsharded sweep does.
pub(crate) const SEED_ORDER_FILE: &str = "order.json";

/// One shard of a turbulent sweep over its seeds: shard K of every seed's sweep, into
/// `out/seeds/seed-<n>/shards/K-of-N/` (the same points for every seed); `xwind merge out`
/// then merges each seed and writes `seeds.json`.
pub(crate) fn run_seeds_shard(
    spec: &SweepSpec,
    a: &SweepArgs,
    out: &Path,
    shard: Shard,
) -> anyhow::Result<()> {
    crate::results_dir::check_out_dir(out)?;
    write_sub_sweep_order(&out.join("seeds"), SEED_ORDER_FILE, &spec.seeds)?;
    for (i, &seed) in spec.seeds.iter().enumerate() {
        eprintln!(
            "xwind: seed {seed} ({} of {}), shard {}",
            i + 1,
            spec.seeds.len(),
            shard
        );
        let s = with_seed(spec, seed);
        let dir = shard_dir(&seed_dir(out, seed), &shard);
        run_sub_sweep_shard(&s, a, &dir, shard)?;
    }
    Ok(())
}

/// `seeds.json` of a seeded sweep from each seed's boundaries, and its table on the terminal.
fn write_seed_summary(
    spec: &SweepSpec,
    seeds: &[u64],
    per_seed: &[xwind_sweep::Boundaries],
    out: &Path,
) -> anyhow::Result<()> {
    let summary = SeedSummary::build(spec, seeds, per_seed);
    let path = out.join(SEEDS_FILE);
    xwind_sweep::layout::write_atomic(&path, &summary.to_json()).map_err(sweep_error)?;
    outln!(
        "sweep '{}' over {} seeds: {} (median, 5 % and 95 % of U_cr over the seeds, m/s)",
        spec.name,
        seeds.len(),
        spec.boundary_criterion
    );
    outln!(
        "  {:>8} {:>8} {:>8} {:>8} {:>8}",
        "V_T km/h",
        "α_w °",
        "median",
        "5 %",
        "95 %"
    );
    for p in &summary.points {
        let q = &p.criteria[&spec.boundary_criterion];
        outln!(
            "  {:>8} {:>8} {:>8} {:>8} {:>8}{}",
            p.vehicle_speed_kmh,
            p.attack_angle_deg,
            fmt_ms(q.median_ms),
            fmt_ms(q.p05_ms),
            fmt_ms(q.p95_ms),
            if q.censored {
                "  (≥: seeds not reached below U_max)"
            } else {
                ""
            }
        );
    }
    if let Some(n) = &summary.wind_note {
        outln!("  NOTE: {n}");
    }
    outln!("  wrote {}", path.display());
    Ok(())
}

/// A sweep file with `"method": "quasi_static"`: the quasi-static curve of `xwind cwc` over the
/// file's grid, up to its `wind_speed_ms.max`, at the model's running-gear unloading limit, into
/// the sweep's results folder (milliseconds per point: no journal, nothing to shard or resume).
pub(crate) fn quasi_static_sweep(a: &SweepArgs, spec: &SweepSpec) -> anyhow::Result<()> {
    if a.shard.is_some() || a.shard_from_env {
        return Err(BadInput(format!(
            "{}: --shard: a quasi-static sweep takes milliseconds per point; run it whole",
            a.file.display()
        ))
        .into());
    }
    let out: PathBuf = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("results").join(&spec.name));
    let range = spec
        .search_range()
        .ok_or_else(|| BadInput(format!("{}: wind_speed_ms is required", a.file.display())))?;
    let model_file = spec
        .model_section
        .file
        .as_ref()
        .map(|f| a.file.parent().unwrap_or_else(|| Path::new(".")).join(f));
    let _lock = crate::results_dir::lock(&out)?;
    crate::cwc_cmd::run_request(&crate::cwc_cmd::Request {
        model: &spec.model,
        model_file: model_file.as_deref(),
        speeds_kmh: &spec.grid.vehicle_speed_kmh,
        angles_deg: &spec.grid.attack_angle_deg,
        aq_ms2: 0.0,
        limit: spec.model.criteria.running_gear_unloading,
        u_max_ms: range.max,
        out: Some(&out),
        command: format!("sweep {}", a.file.display()),
    })
}

/// Merge a sharded sweep over seeds: each `seeds/seed-<n>/` from its shards (all checks of
/// [`merge_shards`]), then `seeds.json` over the seeds in the sweep file's order.
pub(crate) fn merge_seeds(dir: &Path, order: &Path) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(order)
        .map_err(|e| BadInput(format!("{}: {e}", order.display())))?;
    let seeds: Vec<u64> = serde_json::from_str(&text)
        .map_err(|e| BadInput(format!("{}: not a list of seeds: {e}", order.display())))?;
    let mut per_seed = Vec::new();
    let mut spec = None;
    for &seed in &seeds {
        let d = seed_dir(dir, seed);
        let _seed_lock = crate::results_dir::lock(&d)?;
        let r = merge_shards(&d).map_err(|e| sweep_error(e).context(format!("seed {seed}")))?;
        for w in &r.warnings {
            eprintln!("xwind: warning: seed {seed}: {w}");
        }
        match r.output {
            SweepOutput::Boundaries(b) => per_seed.push(b),
            _ => return Err(BadInput(format!("{}: not a search", d.display())).into()),
        }
        spec.get_or_insert(r.spec);
    }
    let spec = spec.ok_or_else(|| BadInput(format!("{}: no seeds listed", order.display())))?;
    write_seed_summary(&spec, &seeds, &per_seed, dir)
}
