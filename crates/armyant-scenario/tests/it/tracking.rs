//! The `[tracking]` family: defaults, round trip and its rules.

use super::violation;
use armyant_scenario::Violation;
use armyant_scenario::family::tracking::Experiment;

const CATCH: &str = r#"[scenario]
name = "c"
seeds = 2

[tracking]
experiment = "catch"
speeds_mm_s = [50.0, 100.0]
"#;

#[test]
fn a_tracking_scenario_takes_the_seed_workcell_by_default() {
    let t = family_of!(CATCH, Tracking);
    assert_eq!(t.experiment, Experiment::Catch);
    assert_eq!(
        (t.timing.s, t.timing.transfer, t.timing.u),
        (33.0, 19.0, 30.0)
    );
    assert_eq!(t.q_ms, vec![40.0, 80.0]);
    assert_eq!(t.controller.c, 4.0);
}

#[test]
fn an_object_faster_than_d_per_sub_motion_is_rejected_as_uncatchable() {
    let (v, key, line) = violation(&CATCH.replace("100.0]", "1300.0]"));
    assert!(
        matches!(v, Violation::InterceptNeedsVcBelowD { speed, .. } if speed == 1300.0),
        "{v:?}"
    );
    assert_eq!(key, "tracking.speeds_mm_s");
    assert_eq!(line, 7);
    assert!(v.to_string().contains("v·c < d"), "{v}");
}

#[test]
fn tracking_times_must_be_positive() {
    let (v, key, _) = violation(&CATCH.replace("[tracking]", "[tracking]\nq_ms = [40.0, -1.0]"));
    assert_eq!(v, Violation::MustBePositive { got: -1.0 });
    assert_eq!(key, "tracking.q_ms[1]");
}

#[test]
fn tracking_jitter_and_noise_must_not_be_negative() {
    let (v, key, _) = violation(&CATCH.replace("[tracking]", "[tracking]\nu_jitter_ms = -2.0"));
    assert_eq!(v, Violation::MustNotBeNegative { got: -2.0 });
    assert_eq!(key, "tracking.u_jitter_ms");
}

#[test]
fn an_unknown_buffering_is_rejected_with_the_known_ones() {
    let (v, key, _) = violation(&CATCH.replace("[tracking]", "[tracking]\nbuffering = \"triple\""));
    match v {
        Violation::UnknownType { expected, .. } => assert_eq!(expected, "double, single"),
        other => panic!("{other:?}"),
    }
    assert_eq!(key, "tracking.buffering");
}

const MARGIN: &str = r#"[scenario]
name = "m"
seeds = 2

[tracking]
experiment = "catch-margin"
lag_sd_ms = 5.0

[tracking.margin]
lag_bias_ms = [-20.0, 0.0, 20.0]
"#;

#[test]
fn a_margin_grid_takes_the_scenario_s_variation_and_speeds_by_default() {
    let t = family_of!(MARGIN, Tracking);
    assert_eq!(t.experiment, Experiment::CatchMargin);
    assert_eq!(t.margin.lag_bias_ms, vec![-20.0, 0.0, 20.0]);
    assert_eq!(t.margin.lag_sd_ms, vec![5.0]);
    assert_eq!(t.margin.speed_mm_s, vec![50.0, 100.0, 200.0]);
    assert_eq!(t.lag_bias_ms, 0.0);
}

#[test]
fn margin_biases_must_ascend_and_the_grid_belongs_to_catch_margin() {
    let (v, key, _) = violation(&MARGIN.replace("[-20.0, 0.0, 20.0]", "[0.0, -20.0]"));
    assert!(matches!(v, Violation::MustFit { .. }), "{v:?}");
    assert_eq!(key, "tracking.margin.lag_bias_ms[1]");
    let (v, key, _) = violation(&MARGIN.replace("\"catch-margin\"", "\"catch\""));
    assert!(matches!(v, Violation::MustFit { .. }), "{v:?}");
    assert_eq!(key, "tracking.margin");
    let (v, key, _) = violation(&MARGIN.replace("lag_sd_ms = 5.0", "lag_sd_ms = -1.0"));
    assert_eq!(v, Violation::MustNotBeNegative { got: -1.0 });
    assert_eq!(key, "tracking.lag_sd_ms");
}
