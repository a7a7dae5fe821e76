//! The CLI end to end: bad input exits 2 and writes nothing; `list` and
//! `rules show`. (Every shipped scenario's run: `family_suite.rs`.)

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
