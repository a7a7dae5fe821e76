//! The `[navigation]` family: defaults, round trip and its rule.

use super::load;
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
    let s = load(COURSE).unwrap().scenario;
    let Family::Navigation(n) = &s.family else {
        panic!("{:?}", s.family)
    };
    assert_eq!(n.task, Task::Course);
    assert_eq!(n.vehicles, vec![Vehicle::Calvin, Vehicle::Bob]);
    assert_eq!(
        (n.course_length_m, n.speed_limit_kmh, n.cruise_speed_kmh),
        (150.0, 8.0, 3.22)
    );
    assert!(n.has_glare());
}

#[test]
fn loading_the_resolved_navigation_text_gives_the_same_config() {
    let first = load(COURSE).unwrap();
    let again = load(&first.resolved_toml).unwrap();
    assert_eq!(first.scenario, again.scenario);
    assert_eq!(first.resolved_toml, again.resolved_toml);
}

#[test]
fn the_cruise_speed_must_not_exceed_the_speed_limit() {
    let text = COURSE.replace("glare_probability = 0.3", "cruise_speed_kmh = 9.0");
    match load(&text) {
        Err(ScenarioError::Invalid { violation, key, .. }) => {
            assert_eq!(
                *violation,
                Violation::CruiseMustNotExceedSpeedLimit {
                    cruise: 9.0,
                    limit: 8.0
                }
            );
            assert_eq!(key, "navigation.cruise_speed_kmh");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unknown_vehicle_is_rejected_with_the_known_ones() {
    let text = COURSE.replace("\"bob\"", "\"hal\"");
    match load(&text) {
        Err(ScenarioError::Invalid {
            violation,
            key,
            line,
            ..
        }) => {
            assert!(matches!(*violation, Violation::UnknownType { .. }));
            assert_eq!((key.as_str(), line), ("navigation.vehicles", 6));
        }
        other => panic!("{other:?}"),
    }
}
