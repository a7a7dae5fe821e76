//! The Slurm job-array script: task `K` of `#SBATCH --array=0-(N-1)` runs
//! cell `K` with `armyant sweep run-one MANIFEST --index K`.

use crate::manifest::Manifest;
use std::path::Path;

/// The `sbatch` script for `manifest` (at `manifest_path`, absolute), run
/// with the armyant binary at `armyant`; `extra` are more `#SBATCH` options
/// (e.g. `--time=02:00:00`, `--partition=short`), one a line.
pub fn script(
    manifest: &Manifest,
    manifest_path: &Path,
    armyant: &Path,
    extra: &[String],
) -> String {
    let n = manifest.cells.len();
    let dir = crate::execute::sweep_dir(manifest_path);
    let mut s = String::new();
    s.push_str("#!/bin/bash\n");
    s.push_str(&format!(
        "# armyant sweep `{}`: {} cells × {} seeds of scenario `{}`, one cell per array task.\n",
        manifest.name,
        n,
        manifest.seeds.len(),
        manifest.scenario_name
    ));
    s.push_str("# Submit: sbatch THIS_FILE   then, when every task is done: armyant sweep collect SWEEP_DIR\n");
    s.push_str(&format!("#SBATCH --job-name=armyant-{}\n", manifest.name));
    s.push_str(&format!("#SBATCH --array=0-{}\n", n.saturating_sub(1)));
    s.push_str(&format!(
        "#SBATCH --output={}\n",
        shell_free(&dir.join("slurm").join("%A_%a.out"))
    ));
    for e in extra {
        s.push_str(&format!("#SBATCH {e}\n"));
    }
    s.push_str("set -euo pipefail\n");
    s.push_str(&format!(
        "ARMYANT=\"${{ARMYANT:-{}}}\"\n",
        armyant.display()
    ));
    s.push_str("# Results do not depend on the thread count; use the cores Slurm gave the task.\n");
    s.push_str(&format!(
        "exec \"$ARMYANT\" sweep run-one {} --index \"$SLURM_ARRAY_TASK_ID\" ${{SLURM_CPUS_PER_TASK:+--threads \"$SLURM_CPUS_PER_TASK\"}}\n",
        quote(&manifest_path.display().to_string())
    ));
    s
}

/// A path for an `#SBATCH` line (not shell-parsed: written as is).
fn shell_free(p: &Path) -> String {
    p.display().to_string()
}

/// Single-quotes a word for bash.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}
