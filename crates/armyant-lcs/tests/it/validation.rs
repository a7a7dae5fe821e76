//! Every validation rule has its own error variant, and a test.

use crate::common::{rng, rules};
use armyant_lcs::{
    Classifier, ClassifierSystem, CreditParams, DiscoveryParams, LcsError, LcsParams, Selection,
    TagLayout,
};

fn check(edit: impl FnOnce(&mut LcsParams)) -> Result<(), LcsError> {
    let mut p = LcsParams::default();
    edit(&mut p);
    p.validate()
}

#[test]
fn the_default_params_are_valid() {
    assert_eq!(LcsParams::default().validate(), Ok(()));
}

#[test]
fn message_len_must_be_at_least_one() {
    let r = check(|p| {
        p.message_len = 0;
        p.tags = TagLayout::none();
    });
    assert_eq!(r, Err(LcsError::MessageLenZero));
}

#[test]
fn conditions_per_rule_must_be_at_least_one() {
    assert_eq!(
        check(|p| p.conditions_per_rule = 0),
        Err(LcsError::ConditionsPerRuleZero)
    );
}

#[test]
fn board_capacity_must_be_at_least_one() {
    assert_eq!(
        check(|p| p.board_capacity = 0),
        Err(LcsError::BoardCapacityZero)
    );
}

#[test]
fn population_must_be_at_least_one() {
    assert_eq!(check(|p| p.population = 0), Err(LcsError::PopulationZero));
}

#[test]
fn bid_coefficient_must_lie_in_the_half_open_unit_interval() {
    for b in [0.0, -0.1, 1.5, f64::NAN] {
        assert!(
            matches!(
                check(|p| p.bid_coefficient = b),
                Err(LcsError::BidCoefficientOutOfRange(_))
            ),
            "{b}"
        );
    }
    assert_eq!(check(|p| p.bid_coefficient = 1.0), Ok(()));
}

#[test]
fn initial_strength_must_be_finite() {
    assert!(matches!(
        check(|p| p.initial_strength = f64::INFINITY),
        Err(LcsError::InitialStrengthNotFinite(_))
    ));
}

#[test]
fn strength_floor_must_be_finite() {
    assert!(matches!(
        check(|p| p.strength_floor = f64::NAN),
        Err(LcsError::StrengthFloorNotFinite(_))
    ));
}

#[test]
fn initial_strength_must_not_lie_below_the_floor() {
    let r = check(|p| {
        p.initial_strength = 1.0;
        p.strength_floor = 2.0;
    });
    assert_eq!(
        r,
        Err(LcsError::InitialStrengthBelowFloor {
            initial: 1.0,
            floor: 2.0
        })
    );
}

#[test]
fn dont_care_probability_must_be_a_probability() {
    assert_eq!(
        check(|p| p.dont_care_probability = 1.2),
        Err(LcsError::DontCareProbabilityOutOfRange(1.2))
    );
}

#[test]
fn boltzmann_temperature_must_be_positive() {
    for t in [0.0, -1.0, f64::INFINITY] {
        let r = check(|p| p.selection = Selection::Boltzmann { temperature: t });
        assert!(matches!(r, Err(LcsError::TemperatureNotPositive(_))), "{t}");
    }
}

#[test]
fn tag_positions_must_lie_inside_the_message() {
    let r = check(|p| p.tags.positions = vec![0, 6]);
    assert_eq!(
        r,
        Err(LcsError::TagPositionOutOfRange {
            position: 6,
            message_len: 6
        })
    );
}

#[test]
fn tag_positions_must_be_distinct() {
    assert_eq!(
        check(|p| p.tags.positions = vec![1, 1]),
        Err(LcsError::TagPositionDuplicated(1))
    );
}

#[test]
fn tag_values_must_have_one_bit_per_tag_position() {
    let r = check(|p| p.tags.internal = vec![true]);
    assert_eq!(
        r,
        Err(LcsError::TagValueLength {
            which: "internal",
            expected: 2,
            found: 1
        })
    );
}

#[test]
fn the_effector_tag_must_differ_from_the_sensor_and_internal_tags() {
    assert_eq!(
        check(|p| p.tags.effector = vec![false, true]),
        Err(LcsError::EffectorTagNotDistinct)
    );
}

#[test]
fn reward_distribution_penalty_must_be_a_probability() {
    let r = CreditParams::RewardDistribution { w_pen: -0.1 }.validate();
    assert_eq!(r, Err(LcsError::PenaltyFactorOutOfRange(-0.1)));
}

#[test]
fn head_tax_must_be_a_probability() {
    let r = CreditParams::BucketBrigade {
        head_tax: 2.0,
        bid_tax: 0.0,
    }
    .validate();
    assert_eq!(r, Err(LcsError::HeadTaxOutOfRange(2.0)));
}

#[test]
fn bid_tax_must_be_a_probability() {
    let r = CreditParams::BucketBrigade {
        head_tax: 0.0,
        bid_tax: f64::NAN,
    }
    .validate();
    assert!(matches!(r, Err(LcsError::BidTaxOutOfRange(_))));
}

#[test]
fn ga_period_must_be_at_least_one() {
    let r = DiscoveryParams::Ga {
        period: 0,
        crossover: 0.5,
        mutation: 0.1,
    }
    .validate();
    assert_eq!(r, Err(LcsError::GaPeriodZero));
}

#[test]
fn crossover_must_be_a_probability() {
    let r = DiscoveryParams::Ga {
        period: 1,
        crossover: 1.1,
        mutation: 0.1,
    }
    .validate();
    assert_eq!(r, Err(LcsError::CrossoverOutOfRange(1.1)));
}

#[test]
fn mutation_must_be_a_probability() {
    let r = DiscoveryParams::Ga {
        period: 1,
        crossover: 0.5,
        mutation: -0.5,
    }
    .validate();
    assert_eq!(r, Err(LcsError::MutationOutOfRange(-0.5)));
}

#[test]
fn the_constructors_validate_the_credit_and_discovery_params() {
    let bad_ga = DiscoveryParams::Ga {
        period: 0,
        crossover: 0.5,
        mutation: 0.1,
    };
    let r = ClassifierSystem::random(
        LcsParams::default(),
        CreditParams::None,
        bad_ga,
        &mut rng(1),
    );
    assert_eq!(r.unwrap_err(), LcsError::GaPeriodZero);
    let bad_credit = CreditParams::RewardDistribution { w_pen: 3.0 };
    let r = ClassifierSystem::from_rules(
        LcsParams::default(),
        rules(6, 1, &[]),
        bad_credit,
        DiscoveryParams::None,
    );
    assert_eq!(r.unwrap_err(), LcsError::PenaltyFactorOutOfRange(3.0));
}

#[test]
fn a_rule_base_of_another_message_length_is_rejected() {
    let r = ClassifierSystem::from_rules(
        LcsParams::default(),
        rules(4, 1, &[]),
        CreditParams::None,
        DiscoveryParams::None,
    );
    assert_eq!(
        r.unwrap_err(),
        LcsError::RuleBaseMessageLen {
            params: 6,
            rules: 4
        }
    );
}

#[test]
fn a_rule_base_with_another_number_of_conditions_is_rejected() {
    let r = ClassifierSystem::from_rules(
        LcsParams::default(),
        rules(6, 2, &[]),
        CreditParams::None,
        DiscoveryParams::None,
    );
    assert_eq!(
        r.unwrap_err(),
        LcsError::RuleBaseConditionsPerRule {
            params: 1,
            rules: 2
        }
    );
}

#[test]
fn a_rule_of_the_wrong_shape_is_rejected() {
    let mut rb = rules(6, 1, &["010000 : 110011 S=1"]);
    rb.rules.push(Classifier::new(
        vec!["0100".parse().unwrap()],
        "110011".parse().unwrap(),
        1.0,
    ));
    let r = ClassifierSystem::from_rules(
        LcsParams::default(),
        rb,
        CreditParams::None,
        DiscoveryParams::None,
    );
    assert!(
        matches!(r, Err(LcsError::RuleShape { rule: 1, .. })),
        "{r:?}"
    );
}

#[test]
fn a_rule_with_a_non_finite_strength_is_rejected() {
    let mut rb = rules(6, 1, &["010000 : 110011 S=1"]);
    rb.rules[0].strength = f64::NAN;
    let r = ClassifierSystem::from_rules(
        LcsParams::default(),
        rb,
        CreditParams::None,
        DiscoveryParams::None,
    );
    assert!(matches!(
        r,
        Err(LcsError::RuleStrengthNotFinite { rule: 0, .. })
    ));
}

#[test]
fn errors_explain_themselves() {
    let text = LcsError::TagPositionOutOfRange {
        position: 6,
        message_len: 6,
    }
    .to_string();
    assert!(text.contains("6") && text.contains("tag"), "{text}");
}
