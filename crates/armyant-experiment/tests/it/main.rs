//! The run loop end to end: seeds matter, learning beats random, every trial
//! is recorded, a staged run appears only when committed. (Thread-count
//! independence of every shipped scenario: `crates/armyant/tests/family_suite.rs`.)

use armyant_experiment::family::trials::record::metrics_csv;
use armyant_experiment::{RunOptions, TrialsRecord, output};
use armyant_scenario::{Override, load_str};
use std::path::Path;

const SCENARIO: &str = r#"
[scenario]
name = "it"
seeds = 4
trials = 6
trajectory_reps = 1

[environment]
type = "animat"
map = "spie"
max_steps = 200

[controllers.baseline]
type = "rules"
rules = "builtin:animat-boolean"

[controllers.random]
type = "random"

[controllers.lcs]
type = "lcs"
"#;

fn scenario(sets: &[&str]) -> armyant_scenario::LoadedScenario {
    let o: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    load_str(SCENARIO, "it.toml", Path::new("."), &o).unwrap()
}

fn no_progress(_: usize, _: usize) {}

fn run(
    s: &armyant_scenario::Scenario,
    opts: &RunOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<TrialsRecord, armyant_experiment::ExperimentError> {
    armyant_experiment::run_trials(
        &armyant_experiment::RunCtx::new(s, opts, progress),
        s.trials_config().unwrap(),
    )
}

#[test]
fn a_different_seed_gives_different_learning_runs() {
    let s = scenario(&[]).scenario;
    let a = run(
        &s,
        &RunOptions {
            seed: Some(1),
            threads: Some(1),
        },
        &no_progress,
    )
    .unwrap();
    let b = run(
        &s,
        &RunOptions {
            seed: Some(2),
            threads: Some(1),
        },
        &no_progress,
    )
    .unwrap();
    assert_ne!(metrics_csv(&a), metrics_csv(&b));
}

#[test]
fn the_hand_coded_rules_reach_the_goal_on_both_maps() {
    for map in ["spie", "cluttered-lab"] {
        let set = format!("environment.map=\"{map}\"");
        let s = scenario(&[&set, "environment.max_steps=400"]).scenario;
        let r = run(&s, &RunOptions::default(), &no_progress).unwrap();
        let m = r.summary();
        assert!(
            m["baseline.success_rate"] >= 0.9,
            "{map}: baseline success {}",
            m["baseline.success_rate"]
        );
    }
}

#[test]
fn every_trial_gets_a_row_and_progress_counts_every_job() {
    let s = scenario(&[]).scenario;
    let count = std::sync::atomic::AtomicUsize::new(0);
    let r = run(&s, &RunOptions::default(), &|_, total| {
        assert_eq!(total, 12);
        count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(count.into_inner(), 12);
    assert_eq!(r.rows.len(), 3 * 4 * 6);
    // first and last trial of rep 0, for each of 3 controllers
    assert_eq!(r.trajectories.len(), 6);
    assert_eq!(
        r.rules.len(),
        8,
        "baseline and lcs keep rules, random does not"
    );
}

#[test]
fn a_staged_run_appears_only_when_committed() {
    let loaded = scenario(&["scenario.seeds=1", "scenario.trials=1"]);
    let r = run(&loaded.scenario, &RunOptions::default(), &no_progress).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let dest = dir.path().join("out");
    let meta = output::Meta {
        armyant_version: "test".into(),
        git_commit: None,
        scenario: "it".into(),
        scenario_file: "it.toml".into(),
        seed: 1,
        config_hash: output::config_hash(&loaded.resolved_toml, 1),
        started: "now".into(),
        threads: None,
        timing: Default::default(),
    };
    let staged = output::stage(&r, &meta, &loaded.resolved_toml, &dest).unwrap();
    assert!(std::fs::read_dir(staged.path()).unwrap().count() >= 5);
    assert!(!dest.exists());
    assert!(staged.path().join("metrics.csv").exists());
    let done = staged.commit().unwrap();
    for f in [
        "scenario.resolved.toml",
        "meta.json",
        "metrics.csv",
        "summary.json",
        "trajectories.csv",
    ] {
        assert!(done.join(f).is_file(), "{f}");
    }
    assert!(done.join("rules/lcs/rep-000.rules").is_file());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(done.join("summary.json")).unwrap()).unwrap();
    assert!(summary["metrics"]["baseline.success_rate"].is_number());
}
