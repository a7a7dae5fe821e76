//! The `[navigation]` family: defaults, round trip and its rule.

use super::{load, violation};
use armyant_scenario::family::navigation::{Task, Vehicle};
use armyant_scenario::{Family, ScenarioError, Violation};

const COURSE: &str = r#"[scenario]
name = "n"
seeds = 2

[navigation]
vehicles = ["calvin", "bob"]
glare_probability = 0.3
"#;

#[test]
fn a_navigation_scenario_takes_the_course_defaults() {
    let n = family_of!(COURSE, Navigation);
    assert_eq!(n.task, Task::Course);
    assert_eq!(n.vehicles, vec![Vehicle::Calvin, Vehicle::Bob]);
    assert_eq!(
        (n.course_length_m, n.speed_limit_kmh, n.cruise_speed_kmh),
        (150.0, 8.0, 3.22)
    );
    assert!(n.has_glare());
}

#[test]
fn the_cruise_speed_must_not_exceed_the_speed_limit() {
    let text = COURSE.replace("glare_probability = 0.3", "cruise_speed_kmh = 9.0");
    let (v, key, _) = violation(&text);
    let limit = Violation::CruiseMustNotExceedSpeedLimit {
        cruise: 9.0,
        limit: 8.0,
    };
    assert_eq!((v, key.as_str()), (limit, "navigation.cruise_speed_kmh"));
}

#[test]
fn an_unknown_vehicle_is_rejected_with_the_known_ones() {
    let text = COURSE.replace("\"bob\"", "\"hal\"");
    let (v, key, line) = violation(&text);
    assert!(matches!(v, Violation::UnknownType { .. }), "{v:?}");
    assert_eq!((key.as_str(), line), ("navigation.vehicles", 6));
}

const SSX: &str = r#"[scenario]
name = "s"
seeds = 2

[navigation]
task = "ssx"
range_noise = 0.1
"#;

#[test]
fn a_course_key_in_a_cave_task_is_an_error_naming_key_and_line() {
    for task in ["ssx", "compare"] {
        let text = SSX.replace("\"ssx\"", &format!("\"{task}\"")) + "bales = 3\n";
        let (v, key, line) = violation(&text);
        let kind = task.into();
        let family = "navigation task";
        assert_eq!(v, Violation::KeyDoesNotApply { family, kind });
        assert_eq!((key.as_str(), line), ("navigation.bales", 8));
    }
}

#[test]
fn a_cave_may_hold_at_most_max_cave_rocks_rocks() {
    let max = armyant_envs::cave::MAX_CAVE_ROCKS;
    assert!(load(&(SSX.to_string() + &format!("rocks = {max}\n"))).is_ok());
    // More would make drawing a passable cave take minutes or never end.
    let (v, key, _) = violation(&(SSX.to_string() + "rocks = 1000\n"));
    let got = 1000.0;
    assert_eq!(
        v,
        Violation::MustBeAtMost {
            max: max as f64,
            got
        }
    );
    assert_eq!(key, "navigation.rocks");
}

#[test]
fn cave_keys_do_not_apply_to_the_course_and_untuned_only_to_ssx() {
    let text = COURSE.to_string() + "rocks = 3\n";
    let (v, key, _) = violation(&text);
    assert!(matches!(v, Violation::KeyDoesNotApply { .. }), "{v:?}");
    assert_eq!(key, "navigation.rocks");
    let text = SSX.replace("\"ssx\"", "\"compare\"") + "compare_untuned = false\n";
    assert!(load(&text).is_err());
    let text = SSX.to_string() + "lcs_training_caves = 3\n";
    assert!(load(&text).is_err());
    let text = SSX.replace("\"ssx\"", "\"compare\"") + "lcs_training_caves = 3\n";
    assert!(load(&text).is_ok());
}

#[test]
fn the_built_in_rule_base_is_the_default_and_is_spelt_out_when_resolved() {
    let first = load(SSX).unwrap();
    let Family::Navigation(n) = &first.scenario.family else {
        panic!()
    };
    assert_eq!(n.rule_base, armyant_control::fuzzy::SsxRuleBase::default());
    let text = &first.resolved_toml;
    assert!(
        text.contains("IF range IS near AND bearing IS ahead THEN turn IS hard_left"),
        "{text}"
    );
    assert!(text.contains("IF bearing IS left THEN turn = 1"), "{text}");
    assert!(
        !text.contains("bales"),
        "course keys leak into a cave task: {text}"
    );
    let again = load(text).unwrap();
    assert_eq!(first.scenario, again.scenario);
    assert_eq!(first.resolved_toml, again.resolved_toml);
}

const CUSTOM: &str = r#"
[navigation.fuzzy]
range_terms = [
  { name = "close", shape = "trapezoid", points = [-1.0, -1.0, 0.3, 0.8] },
  { name = "open", shape = "trapezoid", points = [0.3, 0.8, 1e9, 1e9] },
]
avoid_weight = [1.0, 0.0]
goal_rules = [
  "IF bearing IS right THEN turn = -1",
  "if bearing is ahead then turn = 0 + 0.5 * bearing",
  "IF bearing IS left THEN turn = 1",
]
avoid_rules = [
  "IF range IS close AND bearing IS right THEN turn IS soft_left",
  "IF range IS close THEN turn IS hard_left",
]
"#;

#[test]
fn a_rule_base_written_in_the_file_is_used() {
    let s = load(&(SSX.to_string() + CUSTOM)).unwrap();
    let Family::Navigation(n) = &s.scenario.family else {
        panic!()
    };
    let rb = &n.rule_base;
    assert_eq!(rb.range_terms[0].name, "close");
    assert_eq!(rb.avoid_rules.len(), 2);
    assert_eq!(rb.avoid_rules[1].antecedent, vec![Some(0), None]);
    assert_eq!(rb.avoid_rules[1].consequent, 4);
    assert_eq!(rb.goal_rules[1].consequent, vec![0.0, 0.5]);
    assert_eq!(
        rb.turn_terms.len(),
        5,
        "turn terms default to the built-in ones"
    );
    let again = load(&s.resolved_toml).unwrap();
    assert_eq!(s.scenario, again.scenario);
}

fn fuzzy_error(text: &str) -> (String, usize, String) {
    match load(text) {
        Err(ScenarioError::Invalid {
            violation,
            key,
            line,
            ..
        }) => match *violation {
            Violation::FuzzyRuleBaseInvalid { item, reason } => {
                (key, line, format!("{item}: {reason}"))
            }
            v => panic!("{v:?}"),
        },
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_rule_naming_an_unknown_term_is_reported_with_key_line_and_the_known_terms() {
    let text = SSX.to_string() + &CUSTOM.replace("IS close THEN", "IS clsoe THEN");
    let (key, line, msg) = fuzzy_error(&text);
    assert_eq!((key.as_str(), line), ("navigation.fuzzy.avoid_rules", 20));
    assert!(
        msg.contains("rule 2") && msg.contains("`clsoe`") && msg.contains("close, open"),
        "{msg}"
    );
}

#[test]
fn bad_terms_and_sentences_are_rejected() {
    // (what is replaced in CUSTOM, by what, the key named, the reason's words)
    let cases = [
        (
            "[-1.0, -1.0, 0.3, 0.8]",
            "[-1.0, 0.3, 0.8]",
            "range_terms",
            "takes 4",
        ),
        (
            "[-1.0, -1.0, 0.3, 0.8]",
            "[0.8, -1.0, 0.3, 0.9]",
            "range_terms",
            "ordered",
        ),
        (
            "\"trapezoid\", points = [0.3",
            "\"bell\", points = [0.3",
            "range_terms",
            "unknown shape",
        ),
        (
            "avoid_weight = [1.0, 0.0]",
            "avoid_weight = [1.0]",
            "avoid_weight",
            "per range term",
        ),
        (
            "THEN turn = 1\"",
            "THEN turn IS 1\"",
            "goal_rules",
            "turn = <number>",
        ),
        (
            "IF range IS close THEN",
            "WHEN range IS close THEN",
            "avoid_rules",
            "IF",
        ),
        (
            "IF range IS close THEN",
            "IF speed IS close THEN",
            "avoid_rules",
            "unknown variable",
        ),
    ];
    for (from, to, key, what) in cases {
        let (k, _, msg) = fuzzy_error(&(SSX.to_string() + &CUSTOM.replace(from, to)));
        assert_eq!(k, format!("navigation.fuzzy.{key}"), "{msg}");
        assert!(msg.contains(what), "{key}: {msg}");
    }
}

#[test]
fn the_course_choices_default_to_the_vehicles_as_raced() {
    use armyant_control::subsumption::vehicles::{AvoidTuning, EmergencyPathLayer};
    use armyant_envs::course::{BodyModel, GlareModel};
    let n = family_of!(COURSE, Navigation);
    assert_eq!(n.emergency_path, EmergencyPathLayer::Absent);
    assert_eq!(n.bodies, BodyModel::Own);
    assert_eq!(n.glare_model, GlareModel::Independent);
    assert_eq!(n.avoid_tuning, AvoidTuning::TrainingLayouts);
    assert_eq!((n.attempts, n.tuning_layouts), (3, 10));
    assert_eq!((n.bob_width_m, n.bob_wheelbase_m), (0.9, 1.0));
    let first = load(COURSE).unwrap();
    let text = &first.resolved_toml;
    for key in [
        "emergency_path = \"absent\"",
        "bodies = \"own\"",
        "glare_model = \"independent\"",
        "avoid_tuning = \"training-layouts\"",
        "attempts = 3",
    ] {
        assert!(text.contains(key), "{key} not spelt out: {text}");
    }
    assert!(!text.contains("range_bias_model"), "{text}");
    assert_eq!(load(text).unwrap().scenario, first.scenario);
}

#[test]
fn an_unknown_alternative_of_a_navigation_choice_names_the_alternatives() {
    let cases = [
        (COURSE, "emergency_path", "absent, present"),
        (COURSE, "bodies", "own, shared"),
        (COURSE, "glare_model", "independent, sun"),
        (COURSE, "avoid_tuning", "none, training-layouts"),
        (SSX, "range_bias_model", "fixed, per-cave"),
    ];
    for (base, key, expected_names) in cases {
        let text = format!("{base}{key} = \"sometimes\"\n");
        let (v, k, line) = violation(&text);
        let Violation::UnknownChoice { got, expected, .. } = v else {
            panic!("{key}: {v:?}")
        };
        assert_eq!(
            (got.as_str(), expected.as_str()),
            ("sometimes", expected_names)
        );
        assert_eq!(k, format!("navigation.{key}"));
        assert_eq!(line, base.lines().count() + 1);
    }
    // Each chosen alternative loads.
    for ok in [
        "emergency_path = \"present\"",
        "bodies = \"shared\"",
        "glare_model = \"sun\"",
        "avoid_tuning = \"none\"",
    ] {
        assert!(load(&format!("{COURSE}{ok}\n")).is_ok(), "{ok}");
    }
    assert!(load(&format!("{SSX}range_bias_model = \"per-cave\"\n")).is_ok());
}

#[test]
fn bob_must_be_narrower_than_the_rules_allow_and_course_choices_stay_on_the_course() {
    let (v, key, _) = violation(&format!("{COURSE}bob_width_m = 1.6\n"));
    assert_eq!(key, "navigation.bob_width_m");
    assert!(matches!(v, Violation::MustBeAtMost { .. }), "{v:?}");
    let (v, key, _) = violation(&format!("{SSX}glare_model = \"sun\"\n"));
    assert!(matches!(v, Violation::KeyDoesNotApply { .. }), "{v:?}");
    assert_eq!(key, "navigation.glare_model");
    let (v, key, _) = violation(&format!("{COURSE}range_bias_model = \"fixed\"\n"));
    assert!(matches!(v, Violation::KeyDoesNotApply { .. }), "{v:?}");
    assert_eq!(key, "navigation.range_bias_model");
    let (_, key, _) = violation(&format!("{COURSE}attempts = 0\n"));
    assert_eq!(key, "navigation.attempts");
}
