//! `xwind plot DIR…`: (re)draw the figures of simulation, sweep or study directories.

use std::path::Path;

use xwind_sweep::Comparison;

/// Draw every figure a directory allows (placeholder until the plot crate lands).
pub fn draw(dir: &Path) -> anyhow::Result<()> {
    let _ = dir;
    Ok(())
}

/// Draw the comparison chart into `dir`.
pub fn draw_comparison(dir: &Path, c: &Comparison) -> anyhow::Result<()> {
    let _ = (dir, c);
    Ok(())
}
