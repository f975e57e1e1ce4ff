//! A sweep file over several track alignments (`"alignments": [ … ]`,
//! [`xwind_sweep::alignments`]): one sweep per alignment into `out/alignments/<label>/`, whole
//! or sharded, their merge, and the index `alignments.json`.

use std::path::Path;

use xwind_sweep::{
    alignment_dir, merge_shards, shard_dir, with_alignment, AlignmentIndex, Boundaries, Shard,
    SweepOutput, SweepSpec, ALIGNMENTS_DIR, ALIGNMENTS_FILE,
};

use crate::args::SweepArgs;
use crate::error::BadInput;
use crate::sweep_cmd::{fmt_ms, run_spec, run_sub_sweep_shard, sweep_error, write_sub_sweep_order};

/// The alignments of a sharded sweep over alignments, in the sweep file's order
/// (`alignments/order.json`): what `xwind merge` reads to merge every alignment and write
/// `alignments.json` as the unsharded sweep does.
pub(crate) const ALIGNMENT_ORDER_FILE: &str = "order.json";

/// A sweep over alignments: one sweep per alignment, then `out/alignments.json`.
pub(crate) fn run_alignments(spec: &SweepSpec, a: &SweepArgs, out: &Path) -> anyhow::Result<()> {
    let _lock = crate::results_dir::lock(out)?;
    let mut per = Vec::new();
    for (i, al) in spec.alignments.iter().enumerate() {
        let dir = alignment_dir(out, al);
        eprintln!(
            "xwind: alignment {} ({} of {})",
            dir.file_name().unwrap_or_default().to_string_lossy(),
            i + 1,
            spec.alignments.len()
        );
        let r = run_spec(
            &with_alignment(spec, al),
            &a.file,
            &dir,
            a.jobs,
            a.fresh,
            a.repair,
            a.quiet,
            !a.no_plot,
            None,
        )?;
        match r.output {
            SweepOutput::Boundaries(b) => per.push(b),
            _ => unreachable!("a sweep over alignments is a search"),
        }
    }
    write_index(spec, &per, out)
}

/// Shard K of every alignment's sweep, into `out/alignments/<label>/shards/K-of-N/`;
/// `xwind merge out` then merges each alignment and writes `alignments.json`.
pub(crate) fn run_alignments_shard(
    spec: &SweepSpec,
    a: &SweepArgs,
    out: &Path,
    shard: Shard,
) -> anyhow::Result<()> {
    crate::results_dir::check_out_dir(out)?;
    write_sub_sweep_order(
        &out.join(ALIGNMENTS_DIR),
        ALIGNMENT_ORDER_FILE,
        &spec.alignments,
    )?;
    for (i, al) in spec.alignments.iter().enumerate() {
        let dir = alignment_dir(out, al);
        eprintln!(
            "xwind: alignment {} ({} of {}), shard {shard}",
            dir.file_name().unwrap_or_default().to_string_lossy(),
            i + 1,
            spec.alignments.len(),
        );
        run_sub_sweep_shard(
            &with_alignment(spec, al),
            a,
            &shard_dir(&dir, &shard),
            shard,
        )?;
    }
    Ok(())
}

/// Merge a sharded sweep over alignments: each `alignments/<label>/` from its shards (all checks
/// of [`merge_shards`]), then `alignments.json` in the sweep file's order.
pub(crate) fn merge_alignments(dir: &Path, order: &Path, plot: bool) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(order)
        .map_err(|e| BadInput(format!("{}: {e}", order.display())))?;
    let list: Vec<xwind_solver::model::Alignment> = serde_json::from_str(&text).map_err(|e| {
        BadInput(format!(
            "{}: not a list of alignments: {e}",
            order.display()
        ))
    })?;
    let mut per = Vec::new();
    let mut spec: Option<SweepSpec> = None;
    for al in &list {
        let d = alignment_dir(dir, al);
        let label = xwind_sweep::alignment_label(al);
        let _lock = crate::results_dir::lock(&d)?;
        let r =
            merge_shards(&d).map_err(|e| sweep_error(e).context(format!("alignment {label}")))?;
        for w in &r.warnings {
            eprintln!("xwind: warning: alignment {label}: {w}");
        }
        match r.output {
            SweepOutput::Boundaries(b) => per.push(b),
            _ => return Err(BadInput(format!("{}: not a search", d.display())).into()),
        }
        if plot {
            crate::plot_cmd::draw(&d)?;
        }
        spec.get_or_insert(r.spec);
    }
    let mut spec = spec.ok_or_else(|| BadInput(format!("{}: no alignments", order.display())))?;
    spec.alignments = list;
    write_index(&spec, &per, dir)
}

/// `alignments.json` from each alignment's boundaries, and its table on the terminal.
fn write_index(spec: &SweepSpec, per: &[Boundaries], out: &Path) -> anyhow::Result<()> {
    let index = AlignmentIndex::build(spec, per);
    let path = out.join(ALIGNMENTS_FILE);
    xwind_sweep::layout::write_atomic(&path, &index.to_json()).map_err(sweep_error)?;
    outln!(
        "sweep '{}' over {} alignments: B_W ({}) and B_D, m/s",
        spec.name,
        index.alignments.len(),
        index.warning_criterion
    );
    outln!(
        "  {:<22} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "alignment",
        "V_T km/h",
        "α_w °",
        "R m",
        "a_q",
        "B_W",
        "B_D"
    );
    for e in &index.alignments {
        for p in &e.points {
            outln!(
                "  {:<22} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
                e.label,
                p.vehicle_speed_kmh,
                p.attack_angle_deg,
                p.radius_m.map_or("—".into(), |r| format!("{r:.0}")),
                p.a_q_ms2.map_or("—".into(), |q| format!("{q:.2}")),
                fmt_ms(p.b_w_ms),
                fmt_ms(p.b_d_ms)
            );
        }
    }
    outln!("  wrote {}", path.display());
    Ok(())
}
