//! armyant-sweep without the binary: the sweep file's checks, the cells of
//! each design, the manifest, the sensitivity table.

use armyant_sweep::collect::{Row, sensitivity_md};
use armyant_sweep::{SweepError, file, plan, write_manifest};
use std::collections::BTreeMap;
use std::path::Path;

const TINY: &str = r#"
[scenario]
name = "tiny"
seeds = 1
trials = 1
[environment]
type = "animat"
max_steps = 100
[controllers.baseline]
type = "rules"
rules = "builtin:animat-boolean"
"#;

fn setup(
    sweep: &str,
) -> (
    tempfile::TempDir,
    Result<armyant_sweep::Manifest, SweepError>,
) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.toml"), TINY).unwrap();
    let m = file::parse(sweep, "s.toml", "s", dir.path()).and_then(|s| plan(&s, &|_| None));
    (dir, m)
}

fn error(sweep: &str) -> String {
    let (_d, m) = setup(sweep);
    let e = m.expect_err("the sweep must be refused");
    assert!(e.is_bad_input(), "{e}");
    e.to_string()
}

#[test]
fn a_grid_is_the_full_factorial_in_file_order_last_key_fastest() {
    let (_d, m) = setup(
        "scenario = \"tiny.toml\"\nseeds = [5, 6]\ndesign = \"grid\"\n[set]\n\"scenario.trials\" = 2\n[vary]\n\"environment.max_steps\" = [10, 20, 30]\n\"environment.random_heading\" = [true, false]\n",
    );
    let m = m.unwrap();
    let labels: Vec<&str> = m.cells.iter().map(|c| c.label.as_str()).collect();
    assert_eq!(labels.len(), 6);
    assert_eq!(
        labels[0],
        "environment.max_steps=10, environment.random_heading=true"
    );
    assert_eq!(
        labels[1],
        "environment.max_steps=10, environment.random_heading=false"
    );
    assert_eq!(
        labels[5],
        "environment.max_steps=30, environment.random_heading=false"
    );
    assert_eq!(
        m.cells[3].overrides,
        [
            "scenario.trials=2",
            "environment.max_steps=20",
            "environment.random_heading=false"
        ]
    );
    assert_eq!(m.cells[3].runs[1].dir, Path::new("cells/cell-003/seed-6"));
    assert_eq!(m.run_count(), 12);
    assert!(m.cells.iter().all(|c| c.same_as.is_none()));
}

#[test]
fn one_at_a_time_is_a_base_and_one_cell_per_alternative_with_twins_sharing_runs() {
    let (_d, m) = setup(
        "scenario = \"tiny.toml\"\nseeds = [1]\ndesign = \"one-at-a-time\"\n[vary]\n\"environment.max_steps\" = [50, 100]\n\"environment.goal_radius\" = [10.0]\n",
    );
    let m = m.unwrap();
    let labels: Vec<&str> = m.cells.iter().map(|c| c.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "base",
            "environment.max_steps=50",
            "environment.max_steps=100",
            "environment.goal_radius=10.0"
        ]
    );
    // max_steps = 100 is the scenario's own value: the base cell.
    assert_eq!(m.cells[2].same_as, Some(0));
    assert_eq!(m.cells[2].runs, m.cells[0].runs);
    assert_eq!(m.run_count(), 3);
    // Every cell holds every swept key's value, the others at the base.
    assert_eq!(m.cells[1].values["environment.max_steps"], "50");
    assert_eq!(m.cells[1].values["environment.goal_radius"], "25.0");
    assert_eq!(m.cells[3].values["environment.max_steps"], "100");
}

#[test]
fn an_unknown_key_is_named_with_the_sweep_file_line_and_column() {
    let e = error(
        "scenario = \"tiny.toml\"\nseeds = [1]\ndesign = \"grid\"\n[vary]\n\"environment.colour\" = [\"red\"]\n",
    );
    assert!(
        e.starts_with("s.toml:5:25: key `vary.\"environment.colour\"` = \"red\": "),
        "{e}"
    );
    assert!(e.contains("unknown field `colour`"), "{e}");
    let e = error(
        "scenario = \"tiny.toml\"\nseeds = [1]\ndesign = \"grid\"\n[set]\n\"scenario.trialz\" = 3\n[vary]\n\"environment.max_steps\" = [5]\n",
    );
    assert!(
        e.starts_with("s.toml:5:1: key `set.\"scenario.trialz\"` = 3: "),
        "{e}"
    );
}

#[test]
fn empty_grids_and_misshapen_tables_are_refused() {
    let head = "scenario = \"tiny.toml\"\nseeds = [1]\ndesign = \"grid\"\n";
    let e = error(&format!("{head}[vary]\n\"environment.max_steps\" = []\n"));
    assert!(
        e.contains("s.toml:5:1:") && e.contains("the grid is empty"),
        "{e}"
    );
    let e = error(&format!("{head}[vary]\n"));
    assert!(e.contains("is empty"), "{e}");
    let e = error(&format!("{head}[vary]\n\"environment.max_steps\" = 5\n"));
    assert!(e.contains("must be a list of alternatives"), "{e}");
    let e = error(&format!("{head}[vary]\nenvironment.max_steps = [5]\n"));
    assert!(e.contains("write dotted keys in quotes"), "{e}");
    let e = error(&format!(
        "{head}[vary]\n\"environment.max_steps\" = [5, 5]\n"
    ));
    assert!(
        e.contains("s.toml:5:31:") && e.contains("listed twice"),
        "{e}"
    );
    let e = error(&format!(
        "{head}[set]\n\"environment.max_steps\" = 5\n[vary]\n\"environment.max_steps\" = [6]\n"
    ));
    assert!(e.contains("also in [set]"), "{e}");
    let e =
        error("scenario = \"tiny.toml\"\nseeds = [1]\n[vary]\n\"environment.max_steps\" = [5]\n");
    assert!(e.contains("needs design = \"grid\""), "{e}");
    let e = error(
        "scenario = \"tiny.toml\"\nseeds = [1, -2]\ndesign = \"grid\"\n[vary]\n\"environment.max_steps\" = [5]\n",
    );
    assert!(
        e.contains("s.toml:2:13:") && e.contains("must not be negative"),
        "{e}"
    );
    let e = error(
        "scenario = \"tiny.toml\"\nseeds = [1]\ndesign = \"grid\"\nmetrics = []\n[vary]\n\"environment.max_steps\" = [5]\n",
    );
    assert!(e.contains("key `metrics`"), "{e}");
}

#[test]
fn a_csv_design_is_a_cell_per_row_with_empty_fields_at_the_scenario_value() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.toml"), TINY).unwrap();
    std::fs::write(
        dir.path().join("d.csv"),
        "environment.max_steps,environment.map\n7,spie\n,spie\n",
    )
    .unwrap();
    let s = file::parse(
        "scenario = \"tiny.toml\"\nseeds = [1]\ndesign_csv = \"d.csv\"\n",
        "s.toml",
        "s",
        dir.path(),
    )
    .unwrap();
    let m = plan(&s, &|_| None).unwrap();
    assert_eq!(m.design, "csv");
    assert_eq!(m.keys, ["environment.max_steps", "environment.map"]);
    assert_eq!(
        m.cells[0].overrides,
        ["environment.max_steps=7", "environment.map=\"spie\""]
    );
    assert_eq!(m.cells[1].values["environment.max_steps"], "100");
    assert_eq!(m.cells[1].label, "row 3");
}

#[test]
fn a_folder_keeps_its_plan_and_refuses_another() {
    let (d, m) = setup(
        "scenario = \"tiny.toml\"\nseeds = [1]\ndesign = \"grid\"\n[vary]\n\"environment.max_steps\" = [5, 6]\n",
    );
    let m = m.unwrap();
    let out = d.path().join("out");
    let p = write_manifest(&m, &out).unwrap();
    let first = std::fs::read(&p).unwrap();
    assert_eq!(
        write_manifest(&m, &out).unwrap(),
        p,
        "the same plan resumes"
    );
    assert_eq!(std::fs::read(&p).unwrap(), first);
    assert_eq!(armyant_sweep::Manifest::read(&p).unwrap(), m);
    let mut other = m.clone();
    other.seeds.push(2);
    let e = write_manifest(&other, &out).unwrap_err();
    assert!(matches!(e, SweepError::DifferentPlan { .. }), "{e}");
    assert!(e.to_string().contains("seeds differ"), "{e}");
}

#[test]
fn the_sensitivity_table_has_a_row_per_alternative_with_mean_sd_and_n() {
    let (_d, m) = setup(
        "scenario = \"tiny.toml\"\nseeds = [1, 2]\ndesign = \"one-at-a-time\"\n[vary]\n\"environment.max_steps\" = [100, 50]\n",
    );
    let m = m.unwrap();
    let row = |cell, seed, x: f64| Row {
        cell,
        seed,
        metrics: BTreeMap::from([("m".to_string(), x)]),
    };
    let rows = vec![
        row(0, 1, 1.0),
        row(0, 2, 0.0),
        row(2, 1, 0.25),
        row(2, 2, 0.75),
    ];
    let md = sensitivity_md(&m, &rows, "m");
    let table: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
    assert_eq!(
        table,
        [
            "| key | alternative | m mean ± sd (n) |",
            "|---|---|---|",
            "| (base) | the scenario's own values | 0.500 ± 0.707 (2) |",
            "| `environment.max_steps` | `100` (the base value) | 0.500 ± 0.707 (2) |",
            "| `environment.max_steps` | `50` | 0.500 ± 0.354 (2) |",
        ]
    );
}

#[test]
fn the_slurm_script_runs_task_k_as_cell_k() {
    let (_d, m) = setup(
        "scenario = \"tiny.toml\"\nseeds = [1]\ndesign = \"grid\"\n[vary]\n\"environment.max_steps\" = [5, 6, 7]\n",
    );
    let m = m.unwrap();
    let s = armyant_sweep::slurm::script(
        &m,
        Path::new("/x/s/manifest.json"),
        Path::new("/bin/armyant"),
        &["--time=1:00:00".to_string()],
    );
    assert!(s.contains("\n#SBATCH --array=0-2\n"), "{s}");
    assert!(
        s.contains("\n#SBATCH --output=/x/s/slurm/%A_%a.out\n"),
        "{s}"
    );
    assert!(s.contains("\n#SBATCH --time=1:00:00\n"), "{s}");
    assert!(s.contains("ARMYANT=\"${ARMYANT:-/bin/armyant}\""), "{s}");
    assert!(
        s.contains(
            "exec \"$ARMYANT\" sweep run-one '/x/s/manifest.json' --index \"$SLURM_ARRAY_TASK_ID\""
        ),
        "{s}"
    );
}
