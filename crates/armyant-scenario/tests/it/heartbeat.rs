//! The `[heartbeat]` family: defaults, round trip and its rule.

use super::load;
use armyant_scenario::family::heartbeat::Experiment;
use armyant_scenario::{Family, ScenarioError, Violation};

const SWEEP: &str = r#"[scenario]
name = "h"
seeds = 1

[heartbeat]
experiment = "coupling-sweep"
form = "diffusive"
compare_forms = ["literal"]
channel = { delay = 0.2, noise = 0.05 }
"#;

#[test]
fn a_heartbeat_scenario_takes_the_seed_oscillators_by_default() {
    let s = load(SWEEP).unwrap().scenario;
    let Family::Heartbeat(h) = &s.family else {
        panic!("{:?}", s.family)
    };
    assert_eq!(h.experiment, Experiment::CouplingSweep);
    assert_eq!(h.omega2, vec![1.2, 1.3, 1.4]);
    assert_eq!(h.x0, vec![1.0, 0.0, 0.0]);
    assert_eq!(h.window, (400.0, 800.0));
    assert_eq!(h.forms.len(), 2);
}

#[test]
fn heartbeat_settings_must_fit_the_number_of_oscillators() {
    let text = SWEEP.replace(
        "experiment = \"coupling-sweep\"",
        "experiment = \"entrainment\"\nx0 = [1.0, 0.0]",
    );
    let err = load(&text).unwrap_err();
    assert!(
        matches!(err.violation(), Some(Violation::HeartbeatMustFit { .. })),
        "{err}"
    );
    let msg = err.to_string();
    assert!(msg.contains("heartbeat.x0") && msg.contains(":7:"), "{msg}");
    let leader = SWEEP.replace("form = \"diffusive\"", "form = \"diffusive\"\nleader = 4");
    assert!(matches!(
        load(&leader).unwrap_err().violation(),
        Some(Violation::HeartbeatMustFit { .. })
    ));
}

#[test]
fn an_unknown_coupling_form_is_named_with_the_forms_there_are() {
    let err = load(&SWEEP.replace("\"diffusive\"", "\"bogus\"")).unwrap_err();
    assert!(matches!(err, ScenarioError::Invalid { .. }), "{err}");
    assert!(
        err.to_string()
            .contains("literal, normalised, diffusive, subtractive"),
        "{err}"
    );
}
