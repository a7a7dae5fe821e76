//! The CLI end to end: each shipped scenario runs briefly, bad input exits 2
//! and writes nothing.

use std::path::Path;
use std::process::{Command, Output};

fn armyant(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armyant"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn each_shipped_scenario_runs_briefly_and_writes_a_whole_run_folder() {
    for name in ["animat", "animat-lab"] {
        let tmp = tempfile::tempdir().unwrap();
        let scenario = repo().join(format!("scenarios/{name}.toml"));
        let out = tmp.path().join("run");
        let o = armyant(
            &[
                "run",
                scenario.to_str().unwrap(),
                "--set",
                "scenario.seeds=2",
                "--set",
                "scenario.trials=2",
                "--out",
                out.to_str().unwrap(),
            ],
            tmp.path(),
        );
        assert!(o.status.success(), "{name}: {}", text(&o.stderr));
        for f in [
            "scenario.resolved.toml",
            "meta.json",
            "metrics.csv",
            "summary.json",
            "trajectories.csv",
            "rules/lcs/rep-000.rules",
            "rules/baseline/rep-001.rules",
            "plots/learning_curve.svg",
            "plots/learning_curve.png",
            "plots/trajectories.svg",
            "plots/trajectories.png",
        ] {
            assert!(out.join(f).is_file(), "{name}: missing {f}");
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        for m in [
            "baseline.success_rate",
            "baseline.mean_steps",
            "random.success_rate",
            "lcs.success_rate",
            "lcs.mean_steps",
            "lcs.final_rules",
        ] {
            assert!(summary["metrics"][m].is_number(), "{name}: {m} missing");
        }
        let meta: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("meta.json")).unwrap()).unwrap();
        assert_eq!(meta["seed"], 1);
        assert_eq!(meta["config_hash"].as_str().unwrap().len(), 64);
        // the resolved scenario is itself a valid scenario
        let again = armyant(
            &[
                "validate",
                out.join("scenario.resolved.toml").to_str().unwrap(),
            ],
            tmp.path(),
        );
        assert!(again.status.success(), "{}", text(&again.stderr));
    }
}

#[test]
fn the_same_seed_gives_byte_identical_metrics_and_rules_through_the_cli() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = repo().join("scenarios/animat.toml");
    let mut dirs = Vec::new();
    for (i, threads) in ["1", "3"].iter().enumerate() {
        let out = tmp.path().join(format!("run{i}"));
        let o = armyant(
            &[
                "run",
                scenario.to_str().unwrap(),
                "--seed",
                "9",
                "--threads",
                threads,
                "--set",
                "scenario.seeds=3",
                "--set",
                "scenario.trials=3",
                "--out",
                out.to_str().unwrap(),
            ],
            tmp.path(),
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        dirs.push(out);
    }
    for f in [
        "metrics.csv",
        "trajectories.csv",
        "rules/lcs/rep-002.rules",
        "summary.json",
    ] {
        let a = std::fs::read(dirs[0].join(f)).unwrap();
        let b = std::fs::read(dirs[1].join(f)).unwrap();
        assert_eq!(a, b, "{f} differs between 1 and 3 threads");
    }
}

#[test]
fn an_invalid_scenario_exits_2_names_file_line_and_key_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    let good = std::fs::read_to_string(repo().join("scenarios/animat.toml")).unwrap();
    std::fs::write(&bad, good.replace("mutation = 0.1 }", "mutation = 2.0 }")).unwrap();
    let o = armyant(&["run", bad.to_str().unwrap()], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("bad.toml:"), "{err}");
    assert!(err.contains("controllers.lcs.discovery.mutation"), "{err}");
    assert!(err.contains("probability"), "{err}");
    assert!(!tmp.path().join("runs").exists(), "nothing may be written");
}

#[test]
fn an_unknown_key_exits_2() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    let good = std::fs::read_to_string(repo().join("scenarios/animat.toml")).unwrap();
    std::fs::write(
        &bad,
        good.replace("[environment]\n", "[environment]\ncolour = \"red\"\n"),
    )
    .unwrap();
    let o = armyant(&["validate", bad.to_str().unwrap()], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("colour"), "{err}");
    assert!(err.contains("unknown field"), "{err}");
}

#[test]
fn a_bad_override_exits_2() {
    let tmp = tempfile::tempdir().unwrap();
    let o = armyant(
        &["validate", "animat", "--set", "scenario.seeds=-4"],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--set scenario.seeds=-4"));
}

#[test]
fn list_names_every_shipped_scenario_with_a_description() {
    let o = armyant(&["list"], repo());
    assert!(o.status.success());
    let out = text(&o.stdout);
    assert!(
        out.contains("animat ") && out.contains("animat-lab"),
        "{out}"
    );
    assert!(out.contains("SPIE animat"), "{out}");
}

#[test]
fn every_shipped_scenario_file_matches_its_embedded_copy() {
    for entry in std::fs::read_dir(repo().join("scenarios")).unwrap() {
        let path = entry.unwrap().path();
        let o = armyant(&["validate", path.to_str().unwrap()], repo());
        assert!(
            o.status.success(),
            "{}: {}",
            path.display(),
            text(&o.stderr)
        );
    }
    let o = armyant(&["list"], repo());
    let listed = text(&o.stdout).lines().count();
    let files = std::fs::read_dir(repo().join("scenarios")).unwrap().count();
    assert_eq!(
        listed, files,
        "every file in scenarios/ must be shipped in builtin.rs"
    );
}

#[test]
fn rules_show_prints_the_hand_coded_table_strongest_first() {
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("b.rules");
    std::fs::write(
        &f,
        "# armyant rules v1\n# l=6 k=1 n=2\n010011 : 11##11  S=3 age=0 exp=0 fired=0\n011### : 11##01  S=9 age=0 exp=0 fired=0\n",
    )
    .unwrap();
    let o = armyant(&["rules", "show", f.to_str().unwrap()], tmp.path());
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let first = out.find("011### : 11##01").unwrap();
    let second = out.find("010011 : 11##11").unwrap();
    assert!(first < second, "{out}");
    assert!(
        out.contains("forward") && out.contains("turn right"),
        "{out}"
    );
}

#[test]
fn rules_show_on_a_malformed_file_exits_2_with_the_line() {
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("b.rules");
    std::fs::write(
        &f,
        "# armyant rules v1\n# l=6 k=1 n=1\n01001x : 11##11  S=3\n",
    )
    .unwrap();
    let o = armyant(&["rules", "show", f.to_str().unwrap()], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains('3'), "{}", text(&o.stderr));
}
