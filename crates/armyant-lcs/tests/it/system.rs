//! The execution cycle end to end.

use crate::common::{msg, plain_params, rng, strengths, system};
use armyant_lcs::{
    ClassifierSystem, CreditParams, DiscoveryParams, LcsError, LcsParams, Message, RuleBase,
    Supplier,
};
use rand::Rng as _;

/// The deterministic animat table (SPEC §1): tags `01` sensor / `11`
/// effector, then s3 s2 s1 s0 (left obstacle, right obstacle, left goal,
/// right goal); action bits RW LW. Obstacle avoidance takes priority.
const ANIMAT_RULES: [&str; 7] = [
    "0110## : 110001 S=1", // obstacle left: turn right (left wheel only)
    "0101## : 110010 S=1", // obstacle right: turn left
    "0111## : 110001 S=1", // both: spin right
    "010010 : 110010 S=1", // goal left: turn left
    "010001 : 110001 S=1", // goal right: turn right
    "010011 : 110011 S=1", // goal ahead: forward
    "010000 : 110011 S=1", // nothing seen: forward
];

fn animat_expected(s3: bool, s2: bool, s1: bool, s0: bool) -> &'static str {
    match (s3, s2, s1, s0) {
        (true, _, _, _) => "110001",
        (false, true, _, _) => "110010",
        (false, false, true, false) => "110010",
        (false, false, false, true) => "110001",
        _ => "110011",
    }
}

#[test]
fn the_deterministic_animat_returns_the_expected_action_for_every_input_and_never_learns() {
    let mut lcs = system(
        LcsParams::default(),
        &ANIMAT_RULES,
        CreditParams::None,
        DiscoveryParams::None,
    );
    let before = strengths(&lcs);
    let mut rng = rng(41);
    for round in 0..20 {
        for input in 0..16u8 {
            let bit = |j: u8| input & (1 << j) != 0;
            let sensor = Message::from_bits(&[false, true, bit(3), bit(2), bit(1), bit(0)]);
            let out = lcs.cycle(std::slice::from_ref(&sensor), &mut rng).to_vec();
            assert_eq!(
                out,
                vec![msg(animat_expected(bit(3), bit(2), bit(1), bit(0)))],
                "input {sensor}"
            );
            assert_eq!(lcs.eligible().len(), 1, "the table is disjoint");
            lcs.reinforce(if round % 2 == 0 { 3.0 } else { -3.0 }, &mut rng);
        }
    }
    assert_eq!(strengths(&lcs), before);
    assert!(
        lcs.board().is_empty(),
        "m = 1 is reserved for the sensor message"
    );
}

#[test]
fn with_two_conditions_each_must_be_matched_by_some_message() {
    let lines = [
        "00## 11## : #1#0 S=1",
        "00## 10## : 1111 S=1",
        "0011 ##11 : #### S=1",
        "1### 0### : #000 S=1",
    ];
    let mut lcs = system(
        plain_params(4, 2, 3),
        &lines,
        CreditParams::None,
        DiscoveryParams::None,
    );
    let mut rng = rng(42);
    let mut out = lcs.cycle(&[msg("0011"), msg("1100")], &mut rng).to_vec();
    assert_eq!(lcs.eligible(), &[0, 2, 3]);
    out.sort_by_key(|m| m.to_string());
    // Rule 0 resolves `#1#0` against 0011 (its first condition's match);
    // rule 3 resolves `#000` against 1100.
    assert_eq!(out, vec![msg("0011"), msg("0110"), msg("1000")]);
    lcs.reinforce(0.0, &mut rng);
    lcs.cycle(&[msg("0011")], &mut rng);
    assert_eq!(
        lcs.eligible(),
        &[2],
        "one message cannot satisfy 00## and 11##"
    );
}

#[test]
fn effector_postings_go_out_and_internal_postings_stay_on_the_board() {
    let params = LcsParams {
        board_capacity: 2,
        all_postings_to_output: false,
        ..LcsParams::default()
    };
    let lines = [
        "01#### : 11##00 S=1",
        "01#### : 10##11 S=1",
        "10#### : 11##11 S=1",
    ];
    let mut lcs = system(params, &lines, CreditParams::None, DiscoveryParams::None);
    let mut rng = rng(43);
    let out = lcs.cycle(&[msg("010101")], &mut rng).to_vec();
    assert_eq!(out, vec![msg("110100")]);
    assert_eq!(lcs.board().messages(), &[msg("100111")]);
    assert_eq!(lcs.board().suppliers(), &[Supplier::Classifier(1)]);
    lcs.reinforce(0.0, &mut rng);
    lcs.cycle(&[msg("010101")], &mut rng);
    assert_eq!(
        lcs.eligible(),
        &[0, 1, 2],
        "rule 2 reads the internal posting"
    );
}

#[test]
fn echoed_effector_postings_also_go_back_on_the_board() {
    let params = LcsParams {
        board_capacity: 3,
        all_postings_to_output: false,
        echo_effectors: true,
        ..LcsParams::default()
    };
    let lines = ["01#### : 11##00 S=1", "01#### : 10##11 S=1"];
    let mut lcs = system(params, &lines, CreditParams::None, DiscoveryParams::None);
    let out = lcs.cycle(&[msg("010101")], &mut rng(44)).to_vec();
    assert_eq!(out, vec![msg("110100")]);
    let mut board: Vec<String> = lcs
        .board()
        .messages()
        .iter()
        .map(|m| m.to_string())
        .collect();
    board.sort();
    assert_eq!(board, vec!["100111", "110100"]);
}

#[test]
fn internal_postings_are_truncated_to_the_slots_left_after_the_sensors() {
    let params = LcsParams {
        all_postings_to_output: false,
        ..plain_params(4, 1, 3)
    };
    let lines = ["#### : 1000 S=1", "#### : 0100 S=1", "#### : 0010 S=1"];
    let mut lcs = system(params, &lines, CreditParams::None, DiscoveryParams::None);
    let mut rng = rng(45);
    lcs.cycle(&[msg("0000"), msg("1111")], &mut rng);
    assert_eq!(lcs.winners().len(), 3);
    assert_eq!(lcs.board().len(), 1);
    let first = lcs.winners()[0];
    assert_eq!(lcs.board().suppliers(), &[Supplier::Classifier(first)]);
}

#[test]
fn bids_are_scaled_by_specificity_when_asked() {
    let params = LcsParams {
        specificity_bid: true,
        ..plain_params(4, 1, 1)
    };
    let lines = ["01## : 1111 S=10", "#### : 0000 S=10"];
    let mut lcs = system(params, &lines, CreditParams::None, DiscoveryParams::None);
    let mut rng = rng(46);
    for _ in 0..200 {
        lcs.cycle(&[msg("0101")], &mut rng);
        assert_eq!(lcs.bids(), &[0.1 * 10.0 * 0.5, 0.0]);
        assert_eq!(lcs.winners(), &[0], "a zero bid never beats a positive one");
    }
}

#[test]
fn counters_track_age_experience_and_firing() {
    let lines = ["0### : 1111 S=10", "0### : 0000 S=10", "1### : 0000 S=10"];
    let mut lcs = system(
        plain_params(4, 1, 1),
        &lines,
        CreditParams::None,
        DiscoveryParams::None,
    );
    let mut rng = rng(47);
    for _ in 0..10 {
        lcs.cycle(&[msg("0000")], &mut rng);
        lcs.reinforce(0.0, &mut rng);
    }
    let p = lcs.population();
    assert!(p.iter().all(|c| c.age == 10));
    assert_eq!(
        (p[0].experience, p[1].experience, p[2].experience),
        (10, 10, 0)
    );
    assert_eq!(p[0].fired + p[1].fired, 10);
    assert_eq!(p[2].fired, 0);
    assert_eq!(lcs.tick(), 10);
}

#[test]
fn a_sensor_message_of_the_wrong_length_is_skipped_or_reported() {
    let mut lcs = system(
        plain_params(4, 1, 1),
        &["#### : 1111 S=1"],
        CreditParams::None,
        DiscoveryParams::None,
    );
    let mut rng = rng(48);
    assert!(lcs.cycle(&[msg("00000")], &mut rng).is_empty());
    assert!(lcs.eligible().is_empty());
    let e = lcs
        .try_cycle(&[msg("0000"), msg("01")], &mut rng)
        .unwrap_err();
    assert_eq!(
        e,
        LcsError::SensorMessageLength {
            index: 1,
            expected: 4,
            found: 2
        }
    );
    assert_eq!(
        lcs.try_cycle(&[msg("0000")], &mut rng).unwrap(),
        &[msg("1111")]
    );
}

#[test]
fn a_random_population_has_the_sensor_tag_in_conditions_and_the_effector_tag_in_actions() {
    let params = LcsParams::default();
    let lcs = ClassifierSystem::random(
        params.clone(),
        CreditParams::None,
        DiscoveryParams::None,
        &mut rng(49),
    )
    .unwrap();
    assert_eq!(lcs.population().len(), 32);
    for c in lcs.population() {
        assert!(c.conditions[0].to_string().starts_with("01"), "{c}");
        assert!(c.action.to_string().starts_with("11"), "{c}");
        assert_eq!(c.strength, params.initial_strength);
    }
    let hashes: usize = lcs
        .population()
        .iter()
        .map(|c| c.conditions[0].to_string()[2..].matches('#').count())
        .sum();
    // 32 rules × 4 free positions, P(#) = 1/3: mean 42.7, sd 5.3.
    assert!((15..=70).contains(&hashes), "{hashes}");
}

#[test]
fn saving_restoring_and_continuing_equals_an_uninterrupted_run() {
    let credit = CreditParams::RewardDistribution { w_pen: 0.1 };
    let mut rng_a = rng(50);
    let mut a = ClassifierSystem::random(
        LcsParams::default(),
        credit.clone(),
        DiscoveryParams::None,
        &mut rng_a,
    )
    .unwrap();
    let step = |lcs: &mut ClassifierSystem, rng: &mut crate::common::Rng| {
        let mut s = Message::zeros(6);
        s.set(1, true);
        for i in 2..6 {
            s.set(i, rng.random());
        }
        let out = lcs.cycle(std::slice::from_ref(&s), rng).to_vec();
        let payoff = if out.first().is_some_and(|m| m.get(5)) {
            1.0
        } else {
            -0.5
        };
        lcs.reinforce(payoff, rng);
    };
    for _ in 0..200 {
        step(&mut a, &mut rng_a);
    }
    let saved = RuleBase::parse(&a.rules().to_text()).unwrap();
    let mut b =
        ClassifierSystem::from_rules(LcsParams::default(), saved, credit, DiscoveryParams::None)
            .unwrap();
    let mut rng_b = rng_a.clone();
    for _ in 0..200 {
        step(&mut a, &mut rng_a);
        step(&mut b, &mut rng_b);
    }
    assert_eq!(a.rules(), b.rules());
}

#[test]
fn an_empty_rule_base_runs_and_posts_nothing() {
    let mut lcs = system(
        plain_params(4, 1, 1),
        &[],
        CreditParams::None,
        DiscoveryParams::None,
    );
    let mut rng = rng(51);
    assert!(lcs.cycle(&[msg("0000")], &mut rng).is_empty());
    lcs.reinforce(1.0, &mut rng);
    assert_eq!(lcs.params().population, 0);
}

#[test]
fn a_classifier_system_can_move_to_another_thread() {
    fn assert_send<T: Send>() {}
    assert_send::<ClassifierSystem>();
}

#[test]
fn a_huge_board_capacity_is_accepted_without_over_reserving() {
    let params = LcsParams {
        board_capacity: usize::MAX,
        ..plain_params(4, 1, 1)
    };
    let mut lcs = system(
        params,
        &["#### : 1111 S=1", "0### : 0000 S=1"],
        CreditParams::None,
        DiscoveryParams::None,
    );
    assert_eq!(lcs.cycle(&[msg("0000")], &mut rng(52)).len(), 2);
}
