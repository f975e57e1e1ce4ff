//! `xwind compare DIR`: criteria ranked by conservativeness (SPEC §6): terminal table, and
//! `compare.md` / `compare.json` (and the chart) in the sweep directory; with `--against OTHER`
//! a second sweep beside it (`compare_against.md`), e.g. raw against filtered criteria.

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
    if let Some(other) = &a.against {
        let ob = Boundaries::read(&other.join("boundaries.json"))
            .map_err(|e| BadInput(format!("--against: {e}")))?;
        let both = c.side_by_side(&Comparison::from_boundaries(&ob));
        outln!("\n{both}");
        std::fs::write(a.dir.join("compare_against.md"), &both)
            .context("writing compare_against.md")?;
        outln!("wrote {}/compare_against.md", a.dir.display());
    }
    Ok(())
}
