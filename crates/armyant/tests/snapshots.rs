//! Snapshots of the user-facing text: `armyant list`, `armyant --help` and
//! every subcommand's `--help`, and what `armyant validate` says for each
//! kind of violation (one case per kind, from a `--set` on a shipped
//! scenario or a small bad file). Accept a deliberate change with
//! `INSTA_UPDATE=always cargo test -p armyant --test snapshots` (or
//! `cargo insta review`) and commit the `.snap` files.

use std::path::Path;
use std::process::Command;

/// `armyant ARGS` in `cwd`: exit code, stdout, stderr.
fn armyant(args: &[&str], cwd: &Path) -> (Option<i32>, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_armyant"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (o.status.code(), text(&o.stdout), text(&o.stderr))
}

#[test]
fn list() {
    let tmp = tempfile::tempdir().unwrap();
    let (code, out, err) = armyant(&["list"], tmp.path());
    assert_eq!(code, Some(0), "{err}");
    insta::assert_snapshot!("list", out);
}

#[test]
fn help_of_the_program_and_of_every_subcommand() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, args) in [
        ("help", &["--help"][..]),
        ("help_run", &["run", "--help"]),
        ("help_merge", &["merge", "--help"]),
        ("help_validate", &["validate", "--help"]),
        ("help_sweep", &["sweep", "--help"]),
        ("help_sweep_run_one", &["sweep", "run-one", "--help"]),
        ("help_sweep_collect", &["sweep", "collect", "--help"]),
        ("help_list", &["list", "--help"]),
        ("help_rules", &["rules", "--help"]),
        ("help_rules_show", &["rules", "show", "--help"]),
        ("help_dcs", &["dcs", "--help"]),
        ("help_dcs_rules", &["dcs", "rules", "--help"]),
        ("help_world", &["world", "--help"]),
        ("help_agent", &["agent", "--help"]),
        ("help_replay", &["replay", "--help"]),
        ("help_report", &["report", "--help"]),
        ("help_robot", &["robot", "--help"]),
        ("help_sim_robot", &["sim-robot", "--help"]),
        ("help_ros", &["ros", "--help"]),
        ("help_ros_encode", &["ros", "encode", "--help"]),
        ("help_ros_decode", &["ros", "decode", "--help"]),
        ("help_ros_keys", &["ros", "keys", "--help"]),
    ] {
        let (code, out, err) = armyant(args, tmp.path());
        assert_eq!(code, Some(0), "{args:?}: {err}");
        insta::assert_snapshot!(name, out);
    }
}

/// A small valid trials scenario, for the cases that need a file.
const GOOD: &str = r#"[scenario]
name = "tiny"
description = "a small scenario"
seeds = 2
trials = 3

[environment]
type = "animat"
map = "spie"
max_steps = 50

[controllers.baseline]
type = "rules"
rules = "builtin:animat-boolean"

[controllers.lcs]
type = "lcs"
population = 32
"#;

/// A rule file of the animat's shape (l = 6, k = 1) with one bad line.
const BAD_RULES: &str = "# armyant rules v1\n# l=6 k=1 n=1\n01001x : 11##11  S=3\n";

/// A valid rule file of the wrong shape (l = 4).
const NARROW_RULES: &str =
    "# armyant rules v1\n# l=4 k=1 n=1\n0100 : 11#1  S=3 age=0 exp=0 fired=0\n";

/// How a case's input is made.
enum Input {
    /// `armyant validate NAME ARGS…` on a shipped scenario (or not).
    Args(&'static [&'static str]),
    /// `armyant validate bad.toml` for GOOD with `from` replaced by `to`.
    Edit(&'static str, &'static str),
    /// `armyant validate bad.toml` for this text.
    File(&'static str),
}

/// What `armyant validate` prints for one bad input, with its exit code.
fn validate_error(input: Input) -> String {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("bad.rules"), BAD_RULES).unwrap();
    std::fs::write(tmp.path().join("narrow.rules"), NARROW_RULES).unwrap();
    let mut args = vec!["validate"];
    let text = match input {
        Input::Args(a) => {
            args.extend(a);
            None
        }
        Input::Edit(from, to) => {
            assert!(GOOD.contains(from), "{from}");
            Some(GOOD.replacen(from, to, 1))
        }
        Input::File(t) => Some(t.to_string()),
    };
    if let Some(t) = text {
        std::fs::write(tmp.path().join("bad.toml"), t).unwrap();
        args.push("bad.toml");
    }
    let (code, out, err) = armyant(&args, tmp.path());
    assert_eq!(code, Some(2), "{args:?} was accepted: {out}");
    assert!(out.is_empty(), "{args:?}: {out}");
    // The temporary folder's name changes from run to run.
    let mut err = err;
    for dir in [tmp.path().canonicalize().unwrap(), tmp.path().to_path_buf()] {
        err = err.replace(&*dir.to_string_lossy(), "<tmp>");
    }
    format!("armyant {}\nexit 2\n{err}", args.join(" "))
}

macro_rules! validate_errors {
    ($($test:ident: $input:expr;)*) => {
        $(
            #[test]
            fn $test() {
                insta::assert_snapshot!(stringify!($test), validate_error($input));
            }
        )*
    };
}

validate_errors! {
    // Numbers out of range.
    must_be_at_least_one: Input::Args(&["animat", "--set", "scenario.seeds=0"]);
    must_be_at_least: Input::Args(&["dcs-ring", "--set", "dcs.units_max=1"]);
    must_be_at_most: Input::Args(&["navigation-compare", "--set", "navigation.rocks=500"]);
    must_not_be_negative: Input::Args(&["animat", "--set", "environment.start_jitter=-1.0"]);
    must_be_positive: Input::Args(&["animat", "--set", "environment.step_size=0.0"]);
    must_be_finite: Input::Args(&["dlcs-animat", "--set", "dlcs.s_tx={ absolute = nan }"]);
    must_be_a_probability: Input::Args(&["dlcs-animat", "--set", "dlcs.faults.loss=1.5"]);
    bid_coefficient_must_be_in_unit_interval:
        Input::Args(&["animat", "--set", "controllers.lcs.bid_coefficient=0.0"]);
    initial_strength_must_exceed_floor:
        Input::Args(&["animat", "--set", "controllers.lcs.initial_strength=0.05"]);
    angle_must_be_within_half_circle:
        Input::Args(&["animat", "--set", "environment.sensors.goal_span_deg=270.0"]);
    goal_range_must_exceed_obstacle_range:
        Input::Args(&["animat", "--set", "environment.sensors.goal_range=10.0"]);
    // Names, types and keys.
    must_be_a_name: Input::Args(&["animat", "--set", "scenario.name=\"bad name\""]);
    unknown_type: Input::Args(&["animat", "--set", "controllers.lcs.type=\"genius\""]);
    unknown_map: Input::Args(&["animat", "--set", "environment.map=\"moon\""]);
    key_does_not_apply: Input::Args(&["ssx-fuzzy", "--set", "navigation.bales=3"]);
    key_required: Input::Args(&["animat", "--set", "controllers.extra={ type = \"rules\" }"]);
    exactly_one_family: Input::Args(&["heartbeat", "--set", "tracking.experiment=\"catch\""]);
    needs_a_controller: Input::File("[scenario]\nname = \"none\"\n\n[environment]\ntype = \"animat\"\nmap = \"spie\"\n");
    // Rule files.
    rules_unreadable: Input::Args(&["animat", "--set", "controllers.baseline.rules=\"missing.rules\""]);
    rules_must_parse: Input::Args(&["animat", "--set", "controllers.baseline.rules=\"bad.rules\""]);
    rules_must_fit_the_environment:
        Input::Args(&["animat", "--set", "controllers.baseline.rules=\"narrow.rules\""]);
    // One family's rules each.
    dlcs_must_fit: Input::Args(&["dlcs-animat", "--set", "dlcs.swarm_key=\"\""]);
    dlcs_threshold_must_fit:
        Input::Args(&["dlcs-animat", "--set", "dlcs.s_tx={ relative = 0.5, absolute = 1.0 }"]);
    heartbeat_must_fit: Input::Args(&["heartbeat", "--set", "heartbeat.x0=[1.0, 0.0]"]);
    xcs_must_fit: Input::Args(&["mux6", "--set", "xcs.bits=7"]);
    qprs_must_fit: Input::Args(&["cartpole-qprs", "--set", "qprs.nodes=[5, 5]"]);
    intercept_needs_vc_below_d: Input::Args(&["catch", "--set", "tracking.speeds_mm_s=[1300.0]"]);
    sigma_clamp_reversed:
        Input::Args(&["labmate-smoke", "--set", "dcs.sigma_min=0.6", "--set", "dcs.sigma_max=0.2"]);
    docking_start_out_of_reach: Input::Args(&[
        "docking", "--set", "docking.scene=arena", "--set", "docking.start_distance=1000.0",
    ]);
    cruise_must_not_exceed_speed_limit:
        Input::Args(&["course-bob", "--set", "navigation.cruise_speed_kmh=9.0"]);
    fuzzy_rule_base_invalid: Input::Args(&[
        "ssx-fuzzy", "--set", "navigation.fuzzy.goal_rules=[\"IF bearing IS up THEN turn = 1\"]",
    ]);
    // The file itself, and the command line.
    unknown_key_in_a_file: Input::Edit("max_steps = 50", "max_steps = 50\nmax_stepz = 3");
    wrong_type_in_a_file: Input::Edit("seeds = 2", "seeds = \"two\"");
    broken_toml: Input::Edit("trials = 3", "trials = = 3");
    invalid_value_in_a_file: Input::Edit("population = 32", "population = 0");
    unknown_key_in_an_override: Input::Args(&["animat", "--set", "scenario.colour=1"]);
    wrong_type_in_an_override: Input::Args(&["animat", "--set", "scenario.seeds=\"two\""]);
    override_without_a_value: Input::Args(&["animat", "--set", "scenario.seeds"]);
    unreadable_scenario: Input::Args(&["."]);
    not_a_file_nor_a_shipped_scenario: Input::Args(&["nowhere"]);
}
