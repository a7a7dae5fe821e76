//! The `[dcs]` family: defaults, round trip and its rules.

use super::{load, violation};
use armyant_scenario::Family;
use armyant_scenario::Violation;
use armyant_scenario::family::dcs::Sonar;

const LABMATE: &str = r#"[scenario]
name = "l"
seeds = 2
trials = 10

[dcs]
sonar = "ideal"
"#;

#[test]
fn a_dcs_scenario_takes_the_documented_defaults() {
    let s = load(LABMATE).unwrap().scenario;
    let Family::Dcs(d) = &s.family else {
        panic!("{:?}", s.family)
    };
    assert_eq!(d.sonar, Sonar::Ideal);
    assert_eq!((d.window, d.units_max, d.lambda), (100, 150, 0.0));
}

#[test]
fn the_resolved_dcs_scenario_loads_back_to_the_same_scenario() {
    let first = load(LABMATE).unwrap();
    let again = load(&first.resolved_toml).unwrap();
    assert_eq!(first.scenario, again.scenario);
    assert_eq!(first.resolved_toml, again.resolved_toml);
}

#[test]
fn the_sigma_clamp_must_not_be_reversed() {
    let (v, key, line) = violation(&LABMATE.replace(
        "sonar = \"ideal\"",
        "sonar = \"ideal\"\nsigma_min = 0.6\nsigma_max = 0.2",
    ));
    assert_eq!(v, Violation::SigmaClampReversed { min: 0.6, max: 0.2 });
    assert_eq!(key, "dcs.sigma_min");
    assert_eq!(line, 8);
}

#[test]
fn an_unknown_sonar_model_is_rejected() {
    let (v, key, _) = violation(&LABMATE.replace("\"ideal\"", "\"laser\""));
    assert!(matches!(v, Violation::UnknownType { .. }), "{v:?}");
    assert_eq!(key, "dcs.sonar");
}

#[test]
fn the_trace_decay_must_be_a_probability() {
    let (v, key, _) = violation(&LABMATE.replace("sonar = \"ideal\"", "lambda = 1.5"));
    assert_eq!(v, Violation::MustBeAProbability { got: 1.5 });
    assert_eq!(key, "dcs.lambda");
}
