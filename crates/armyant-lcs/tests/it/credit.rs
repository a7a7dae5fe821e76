//! Credit assignment: hand-worked updates and the suite every scheme passes.

use crate::common::{msg, plain_params, rng, strengths, system};
use armyant_lcs::{ClassifierSystem, CreditParams, DiscoveryParams, LcsParams, Message, Supplier};
use rand::Rng as _;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

fn assert_strengths(lcs: &ClassifierSystem, expected: &[f64]) {
    let got = strengths(lcs);
    assert!(
        got.len() == expected.len() && got.iter().zip(expected).all(|(a, b)| close(*a, *b)),
        "strengths {got:?}, expected {expected:?}"
    );
}

/// A system of `lines` (4-bit messages, one condition, room for one message) without
/// discovery, crediting by `credit`.
fn plain_system(lines: &[&str], credit: CreditParams) -> ClassifierSystem {
    system(plain_params(4, 1, 1), lines, credit, DiscoveryParams::None)
}

// ---------------------------------------------------------------- reward distribution

#[test]
fn reward_distribution_pays_the_action_set_and_decays_the_rest_of_the_eligible_set() {
    // Sensor 0000: E = {0, 1, 2, 4}. Rules 0 and 1 post 1111; rules 2 and 4
    // both resolve to 0000 (rule 2 through its `#`s). Rule 3 is not eligible.
    let lines = [
        "0### : 1111 S=10",
        "00## : 1111 S=10",
        "0#0# : ##00 S=10",
        "1### : 1111 S=10",
        "0### : 0000 S=10",
    ];
    let credit = CreditParams::RewardDistribution { w_pen: 0.5 };
    let mut seen = [false; 2];
    for seed in 0..40 {
        let mut lcs = plain_system(&lines, credit.clone());
        let mut rng = rng(seed);
        lcs.cycle(&[msg("0000")], &mut rng);
        assert_eq!(lcs.eligible(), &[0, 1, 2, 4]);
        lcs.reinforce(6.0, &mut rng);
        // v/|A| = 6/2 = 3 for the action set; (1 - 0.5)·10 = 5 for E \ A.
        match lcs.winners()[0] {
            0 | 1 => {
                seen[0] = true;
                assert_strengths(&lcs, &[13.0, 13.0, 5.0, 10.0, 5.0]);
            }
            _ => {
                seen[1] = true;
                assert_strengths(&lcs, &[5.0, 5.0, 13.0, 10.0, 13.0]);
            }
        }
    }
    assert_eq!(seen, [true, true], "both branches exercised");
}

#[test]
fn reward_distribution_with_no_penalty_leaves_other_eligible_rules_alone() {
    let lines = ["0### : 1111 S=10", "0### : 0000 S=4"];
    let mut lcs = plain_system(&lines, CreditParams::RewardDistribution { w_pen: 0.0 });
    let mut rng = rng(3);
    lcs.cycle(&[msg("0000")], &mut rng);
    lcs.reinforce(-2.0, &mut rng);
    let w = lcs.winners()[0];
    let mut expected = [10.0, 4.0];
    expected[w] -= 2.0;
    assert_strengths(&lcs, &expected);
}

// ---------------------------------------------------------------- bucket brigade

fn bba(head_tax: f64, bid_tax: f64) -> CreditParams {
    CreditParams::BucketBrigade { head_tax, bid_tax }
}

/// A system of `lines` without discovery, crediting by `credit`, with `k`
/// conditions, room for `m` messages and internal postings kept off the
/// output.
fn brigade(k: usize, m: usize, lines: &[&str], credit: CreditParams) -> ClassifierSystem {
    system(internal_params(k, m), lines, credit, DiscoveryParams::None)
}

fn internal_params(k: usize, m: usize) -> LcsParams {
    LcsParams {
        all_postings_to_output: false,
        ..plain_params(4, k, m)
    }
}

#[test]
fn the_bucket_brigade_pays_bids_back_along_a_chain_and_payoff_to_the_winners() {
    let lines = ["0001 : 1000 S=10", "1000 : 0100 S=20"];
    let mut lcs = brigade(1, 2, &lines, bba(0.0, 0.0));
    let mut rng = rng(4);
    // Cycle 1: only rule 0 is eligible; it pays b·S = 1 to the sensor (lost).
    let out = lcs.cycle(&[msg("0001")], &mut rng);
    assert!(out.is_empty());
    assert_eq!(lcs.winners(), &[0]);
    assert_strengths(&lcs, &[9.0, 20.0]);
    assert_eq!(lcs.board().messages(), &[msg("1000")]);
    assert_eq!(lcs.board().suppliers(), &[Supplier::Classifier(0)]);
    lcs.reinforce(0.0, &mut rng);
    assert_strengths(&lcs, &[9.0, 20.0]);
    // Cycle 2: both win; rule 1 pays 2.0 to rule 0 (its supplier), rule 0
    // pays 0.9 to the sensor. Then the payoff 6 is shared: +3 each.
    lcs.cycle(&[msg("0001")], &mut rng);
    assert_eq!(lcs.eligible(), &[0, 1]);
    assert_strengths(&lcs, &[9.0 - 0.9 + 2.0, 18.0]);
    lcs.reinforce(6.0, &mut rng);
    assert_strengths(&lcs, &[9.0 - 0.9 + 2.0 + 3.0, 21.0]);
    // Room for one internal posting (m = 2, one sensor message).
    assert_eq!(lcs.board().len(), 1);
}

#[test]
fn bucket_brigade_taxes_take_their_fractions_of_the_strength_at_the_start_of_the_cycle() {
    let lines = ["0001 : 1000 S=10", "1### : 0000 S=20"];
    let mut lcs = brigade(1, 1, &lines, bba(0.1, 0.05));
    lcs.cycle(&[msg("0001")], &mut rng(5));
    // Rule 0: 10 - 0.1·10 (head) - 0.05·10 (bid tax) - 0.1·10 (bid) = 7.5.
    // Rule 1 (not a bidder): 20 - 0.1·20 = 18.
    assert_strengths(&lcs, &[7.5, 18.0]);
}

#[test]
fn a_bid_is_split_over_the_conditions_and_the_sensor_share_is_lost() {
    let lines = ["0001 0001 : 1000 S=10", "1000 0001 : 0100 S=20"];
    let mut lcs = brigade(2, 2, &lines, bba(0.0, 0.0));
    let mut rng = rng(6);
    lcs.cycle(&[msg("0001")], &mut rng);
    assert_strengths(&lcs, &[9.0, 20.0]);
    lcs.reinforce(0.0, &mut rng);
    lcs.cycle(&[msg("0001")], &mut rng);
    // Rule 1 pays 2: 1 to rule 0 (condition 1 matched its posting), 1 to the sensor.
    assert_strengths(&lcs, &[9.0 - 0.9 + 1.0, 18.0]);
}

#[test]
fn no_bucket_brigade_payment_crosses_the_end_of_a_trial() {
    let lines = ["0001 : 1000 S=10", "1000 : 0100 S=20"];
    let mut lcs = brigade(1, 2, &lines, bba(0.0, 0.0));
    let mut rng = rng(7);
    lcs.cycle(&[msg("0001")], &mut rng);
    lcs.reinforce(0.0, &mut rng);
    lcs.end_trial();
    assert!(lcs.board().is_empty());
    lcs.cycle(&[msg("0001")], &mut rng);
    assert_eq!(lcs.eligible(), &[0]);
    assert_strengths(&lcs, &[9.0 - 0.9, 20.0]);
}

#[test]
fn a_supplier_replaced_by_the_ga_is_retired_and_receives_nothing() {
    let lines = ["0001 : 1000 S=10", "1000 : 0100 S=20", "1111 : 1111 S=1"];
    let ga = DiscoveryParams::Ga {
        period: 1,
        crossover: 0.0,
        mutation: 0.0,
    };
    let mut seen = [false; 2];
    for seed in 0..30 {
        let mut lcs = system(internal_params(1, 2), &lines, bba(0.0, 0.0), ga.clone());
        let mut rng = rng(seed);
        lcs.cycle(&[msg("0001")], &mut rng);
        lcs.reinforce(0.0, &mut rng);
        let retired = lcs.board().suppliers() == [Supplier::Retired];
        let rule0_replaced = lcs.population()[0].age == 0;
        assert_eq!(retired, rule0_replaced, "seed {seed}");
        seen[usize::from(retired)] = true;
    }
    assert_eq!(seen, [true, true], "both branches exercised");
}

// ---------------------------------------------------------------- no credit

#[test]
fn no_credit_never_changes_a_strength() {
    let lines = ["0### : 1111 S=10", "0### : 0000 S=4"];
    let mut lcs = plain_system(&lines, CreditParams::None);
    let mut rng = rng(8);
    for _ in 0..100 {
        lcs.cycle(&[msg("0101")], &mut rng);
        lcs.reinforce(rng.random_range(-5.0..5.0), &mut rng);
    }
    assert_strengths(&lcs, &[10.0, 4.0]);
}

// ---------------------------------------------------------------- the shared suite

/// The behaviour every learning credit scheme shows. Later schemes (QLCS,
/// XCS) add one `#[test]` calling this with their params.
pub fn credit_suite(make: impl Fn() -> CreditParams) {
    params_are_comparable_and_printable(&make);
    the_paid_arm_of_a_two_armed_bandit_ends_stronger(&make);
    strengths_stay_finite_and_above_the_floor(&make);
    the_same_seed_gives_the_same_rules(&make);
    after_end_trial_a_payoff_reaches_no_rule(&make);
}

#[test]
fn reward_distribution_passes_the_credit_suite() {
    credit_suite(|| CreditParams::RewardDistribution { w_pen: 0.0 });
    // A large W_pen relative to the payoff drives the paid arm to the floor:
    // at S = 10 a lost auction costs it W_pen·10 while a win earns only 1.
    credit_suite(|| CreditParams::RewardDistribution { w_pen: 0.05 });
}

#[test]
fn bucket_brigade_passes_the_credit_suite() {
    credit_suite(|| bba(0.0, 0.0));
    credit_suite(|| bba(0.01, 0.02));
}

#[test]
fn implicit_bucket_brigade_passes_the_credit_suite() {
    // With taxes only: the suite's bandit never ends a trial, so without
    // taxes every bid circulates from arm to arm and nothing leaves the
    // system; strengths inflate (to ~800 after 3,000 steps) and the payoff
    // of 1 drowns in bid noise of ±80 per step (measured: the unpaid arm
    // ended stronger). Taxes make strength leak, as Holland intended.
    credit_suite(|| CreditParams::ImplicitBucketBrigade {
        head_tax: 0.01,
        bid_tax: 0.02,
    });
}

#[test]
fn qlcs_passes_the_credit_suite() {
    // Reward convention, so the suite's roulette draws on positive Q-values.
    // The suite's bandit never ends a trial, so Q bootstraps forever:
    // Q_paid → 1/(1 − γ), Q_unpaid → γ/(1 − γ); γ = 0.5 keeps the roulette
    // odds at 2:1 for the paid arm.
    credit_suite(|| CreditParams::Qlcs {
        alpha: 0.1,
        gamma: 0.5,
        convention: armyant_lcs::QConvention::Reward,
    });
}

fn params_are_comparable_and_printable(make: &impl Fn() -> CreditParams) {
    let p = make();
    assert_eq!(p.clone(), make());
    assert!(!format!("{p:?}").is_empty());
    assert!(p.validate().is_ok());
    assert!(!p.build().name().is_empty());
}

fn bandit(make: &impl Fn() -> CreditParams) -> ClassifierSystem {
    system(
        plain_params(2, 1, 1),
        &["## : 10 S=10", "## : 01 S=10"],
        make(),
        DiscoveryParams::None,
    )
}

fn the_paid_arm_of_a_two_armed_bandit_ends_stronger(make: &impl Fn() -> CreditParams) {
    let mut lcs = bandit(make);
    let mut rng = rng(31);
    let paid = msg("10");
    let mut late_paid_wins = 0;
    for t in 0..3000 {
        let out = lcs.cycle(&[msg("00")], &mut rng);
        let payoff = if out[0] == paid { 1.0 } else { 0.0 };
        if t >= 2500 && payoff > 0.0 {
            late_paid_wins += 1;
        }
        lcs.reinforce(payoff, &mut rng);
    }
    let s = strengths(&lcs);
    assert!(s[0] > s[1], "{}: strengths {s:?}", lcs.credit_name());
    assert!(
        late_paid_wins > 250,
        "{}: paid arm won {late_paid_wins} of 500",
        lcs.credit_name()
    );
}

fn run_random(make: &impl Fn() -> CreditParams, seed: u64) -> ClassifierSystem {
    let params = LcsParams::default();
    let ga = DiscoveryParams::Ga {
        period: 20,
        crossover: 0.5,
        mutation: 0.1,
    };
    let mut rng = rng(seed);
    let mut lcs = ClassifierSystem::random(params.clone(), make(), ga, &mut rng).unwrap();
    let mut sensor = Message::zeros(6);
    for t in 0..3000 {
        for i in 2..6 {
            sensor.set(i, rng.random());
        }
        params.tags.stamp_message(&mut sensor, &params.tags.sensor);
        lcs.cycle(std::slice::from_ref(&sensor), &mut rng);
        lcs.reinforce(rng.random_range(-10.0..10.0), &mut rng);
        if t % 100 == 99 {
            lcs.end_trial();
        }
    }
    lcs
}

fn strengths_stay_finite_and_above_the_floor(make: &impl Fn() -> CreditParams) {
    let lcs = run_random(make, 32);
    // Q-values are not strengths: a scheme may opt out of the floor.
    let floor = if make().build().uses_strength_floor() {
        lcs.params().strength_floor
    } else {
        f64::NEG_INFINITY
    };
    for c in lcs.population() {
        assert!(
            c.strength.is_finite() && c.strength >= floor,
            "{}: {c}",
            lcs.credit_name()
        );
    }
}

fn the_same_seed_gives_the_same_rules(make: &impl Fn() -> CreditParams) {
    assert_eq!(run_random(make, 33).rules(), run_random(make, 33).rules());
}

fn after_end_trial_a_payoff_reaches_no_rule(make: &impl Fn() -> CreditParams) {
    let mut lcs = bandit(make);
    let mut rng = rng(34);
    for _ in 0..10 {
        lcs.cycle(&[msg("00")], &mut rng);
        lcs.reinforce(1.0, &mut rng);
    }
    lcs.end_trial();
    let before = strengths(&lcs);
    lcs.reinforce(5.0, &mut rng);
    assert_eq!(strengths(&lcs), before, "{}", lcs.credit_name());
}
