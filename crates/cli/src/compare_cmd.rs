//! `xwind compare DIR`: criteria ranked by conservativeness (SPEC §6): terminal table, and
//! `compare.md` / `compare.json` (and the chart) in the sweep directory.

use anyhow::Context;
use xwind_sweep::{Boundaries, Comparison};

use crate::args::CompareArgs;
use crate::error::BadInput;

/// Run `xwind compare`.
pub fn run(a: CompareArgs) -> anyhow::Result<()> {
    let path = a.dir.join("boundaries.json");
    // The error names the file itself.
    let b = Boundaries::read(&path).map_err(|e| BadInput(e.to_string()))?;
    let _lock = crate::results_dir::lock(&a.dir)?;
    let c = Comparison::from_boundaries(&b);
    let md = c.to_markdown();
    outln!("{md}");
    std::fs::write(a.dir.join("compare.md"), &md).context("writing compare.md")?;
    std::fs::write(a.dir.join("compare.json"), c.to_json() + "\n")
        .context("writing compare.json")?;
    crate::plot_cmd::draw_comparison(&a.dir, &c)?;
    outln!("wrote {}/compare.md and compare.json", a.dir.display());
    Ok(())
}
