//! The genetic algorithm: tag invariance, mutation statistics, strength sharing.

use crate::common::{assert_binomial, rng, rules};
use armyant_lcs::discovery::ga::{cross, mutate};
use armyant_lcs::population::random_word;
use armyant_lcs::{
    Classifier, ClassifierSystem, CreditParams, DiscoveryParams, GeneticAlgorithm, LcsParams,
    Message, Symbol, TagLayout, Ternary,
};
use rand::Rng as _;

#[test]
fn the_ga_never_changes_tag_columns() {
    let tags = TagLayout {
        positions: vec![0, 7, 3],
        sensor: vec![false, true, true],
        internal: vec![true, false, false],
        effector: vec![true, true, false],
    };
    let params = LcsParams {
        message_len: 9,
        conditions_per_rule: 2,
        board_capacity: 2,
        population: 40,
        tags: tags.clone(),
        ..LcsParams::default()
    };
    let ga = DiscoveryParams::Ga {
        period: 1,
        crossover: 1.0,
        mutation: 0.3,
    };
    let mut rng = rng(21);
    let credit = CreditParams::RewardDistribution { w_pen: 0.1 };
    let mut lcs = ClassifierSystem::random(params, credit, ga, &mut rng).unwrap();
    let mut sensor = Message::zeros(9);
    for _ in 0..2000 {
        for i in 0..9 {
            sensor.set(i, rng.random());
        }
        tags.stamp_message(&mut sensor, &tags.sensor);
        lcs.cycle(std::slice::from_ref(&sensor), &mut rng);
        lcs.reinforce(rng.random_range(-1.0..1.0), &mut rng);
        for c in lcs.population() {
            for (j, &p) in tags.positions.iter().enumerate() {
                for cond in &c.conditions {
                    assert_eq!(cond.get(p), Symbol::from_bit(tags.sensor[j]), "{c}");
                }
                assert_eq!(c.action.get(p), Symbol::from_bit(tags.effector[j]), "{c}");
            }
        }
    }
}

#[test]
fn three_way_mutation_changes_positions_at_rate_mu_and_picks_both_other_symbols_evenly() {
    let mu = 0.2;
    let l = 1000;
    let mut rng = rng(22);
    let protected = vec![false; l];
    // transitions[from][to]
    let mut transitions = [[0usize; 3]; 3];
    let mut positions = 0;
    let index = |s: Symbol| Symbol::ALL.iter().position(|&x| x == s).unwrap();
    for _ in 0..50 {
        let before = Classifier::new(
            vec![random_word(l, 1.0 / 3.0, &mut rng)],
            random_word(l, 1.0 / 3.0, &mut rng),
            1.0,
        );
        let mut after = before.clone();
        let reported = mutate(&mut after, &protected, mu, &mut rng);
        let mut changed = 0;
        for (b, a) in before
            .conditions
            .iter()
            .chain([&before.action])
            .zip(after.conditions.iter().chain([&after.action]))
        {
            for i in 0..l {
                transitions[index(b.get(i))][index(a.get(i))] += 1;
                changed += usize::from(b.get(i) != a.get(i));
            }
        }
        assert_eq!(reported, changed);
        positions += 2 * l;
    }
    let changed: usize = (0..3)
        .flat_map(|f| (0..3).filter(move |&t| t != f).map(move |t| (f, t)))
        .map(|(f, t)| transitions[f][t])
        .sum();
    assert_binomial(changed, positions, mu, "mutated positions");
    for (from, row) in transitions.iter().enumerate() {
        let out: usize = row
            .iter()
            .enumerate()
            .filter(|&(t, _)| t != from)
            .map(|(_, c)| c)
            .sum();
        let (t, _) = row.iter().enumerate().find(|&(t, _)| t != from).unwrap();
        assert_binomial(
            row[t],
            out,
            0.5,
            &format!("{:?} -> {:?}", Symbol::ALL[from], Symbol::ALL[t]),
        );
    }
}

#[test]
fn mutation_skips_protected_columns() {
    let mut rng = rng(23);
    let mut c = Classifier::new(vec!["0000".parse().unwrap()], "1111".parse().unwrap(), 1.0);
    let mut second_column_changes = 0;
    for _ in 0..100 {
        let before = c.conditions[0].get(1);
        assert_eq!(mutate(&mut c, &[true, false, true, true], 1.0, &mut rng), 2);
        second_column_changes += usize::from(c.conditions[0].get(1) != before);
        for (word, tag) in [(&c.conditions[0], Symbol::Zero), (&c.action, Symbol::One)] {
            for p in [0, 2, 3] {
                assert_eq!(word.get(p), tag, "{c}");
            }
        }
    }
    assert_eq!(second_column_changes, 100);
}

#[test]
fn crossover_takes_parent_two_from_the_point_on_except_tag_columns() {
    let p1 = Classifier::new(vec!["0000".parse().unwrap()], "0000".parse().unwrap(), 1.0);
    let p2 = Classifier::new(vec!["1111".parse().unwrap()], "####".parse().unwrap(), 1.0);
    let mut child = p1.clone();
    cross(&mut child, &p2, 3, &[false; 4]);
    assert_eq!(child.conditions[0].to_string(), "0001");
    assert_eq!(child.action.to_string(), "####");
    let mut child = p1.clone();
    cross(&mut child, &p2, 3, &[true, false, false, false]);
    assert_eq!(child.action.to_string(), "0###");
}

fn population(strengths: &[f64]) -> Vec<Classifier> {
    let lines: Vec<String> = strengths
        .iter()
        .enumerate()
        .map(|(i, s)| format!("{:04b} : {:04b} S={s}", i, i))
        .collect();
    let refs: Vec<&str> = lines.iter().map(String::as_str).collect();
    rules(4, 1, &refs).rules
}

#[test]
fn replication_halves_the_parents_strength_with_the_child() {
    let ga = GeneticAlgorithm {
        period: 1,
        crossover: 0.0,
        mutation: 0.0,
    };
    let mut rng = rng(24);
    for _ in 0..200 {
        let mut pop = population(&[10.0, 20.0, 30.0, 40.0]);
        let before = pop.clone();
        let e = ga.step(&mut pop, &[false; 4], &mut rng).unwrap();
        let v = e.child.unwrap();
        assert_eq!(e.second_parent, None);
        assert_ne!(v, e.parent);
        assert_ne!(v, 3, "the strongest is never replaced");
        let half = before[e.parent].strength / 2.0;
        assert_eq!(pop[e.parent].strength, half);
        assert_eq!(pop[v].strength, half);
        assert_eq!(pop[v].conditions, before[e.parent].conditions);
        assert_eq!((pop[v].age, pop[v].experience, pop[v].fired), (0, 0, 0));
        let total_before: f64 = before.iter().map(|c| c.strength).sum();
        let total_after: f64 = pop.iter().map(|c| c.strength).sum();
        assert!((total_after - (total_before - before[v].strength)).abs() < 1e-9);
    }
}

#[test]
fn crossover_shares_the_two_parents_strength_in_thirds() {
    let ga = GeneticAlgorithm {
        period: 1,
        crossover: 1.0,
        mutation: 0.0,
    };
    let mut rng = rng(25);
    let mut seen_two = false;
    for _ in 0..200 {
        let mut pop = population(&[10.0, 20.0, 30.0, 40.0, 50.0]);
        let before = pop.clone();
        let e = ga.step(&mut pop, &[false; 4], &mut rng).unwrap();
        let Some(q) = e.second_parent else { continue };
        seen_two = true;
        let v = e.child.unwrap();
        assert!(v != e.parent && v != q && v != 4);
        let third = (before[e.parent].strength + before[q].strength) / 3.0;
        for i in [e.parent, q, v] {
            assert!((pop[i].strength - third).abs() < 1e-12);
        }
    }
    assert!(seen_two);
}

#[test]
fn when_all_non_parents_are_equally_strong_the_victim_is_uniform_among_them() {
    let ga = GeneticAlgorithm {
        period: 1,
        crossover: 0.0,
        mutation: 0.0,
    };
    let mut rng = rng(26);
    let mut counts = [0usize; 4];
    let mut trials = 0;
    for _ in 0..20_000 {
        let mut pop = population(&[5.0, 5.0, 5.0, 5.0]);
        let e = ga.step(&mut pop, &[false; 4], &mut rng).unwrap();
        if e.parent == 0 {
            trials += 1;
            counts[e.child.unwrap()] += 1;
        }
    }
    assert_eq!(counts[0], 0);
    for (i, &c) in counts.iter().enumerate().skip(1) {
        assert_binomial(c, trials, 1.0 / 3.0, &format!("victim {i}"));
    }
}

#[test]
fn a_single_rule_population_is_mutated_but_not_replaced() {
    let ga = GeneticAlgorithm {
        period: 1,
        crossover: 0.0,
        mutation: 1.0,
    };
    let mut pop = population(&[5.0]);
    let e = ga.step(&mut pop, &[false; 4], &mut rng(27)).unwrap();
    assert_eq!(e.child, None);
    assert_eq!(e.mutated, 8);
    assert_eq!(pop[0].strength, 5.0);
}

#[test]
fn the_ga_runs_only_every_period_cycles() {
    let params = LcsParams {
        population: 16,
        ..LcsParams::default()
    };
    let ga = DiscoveryParams::Ga {
        period: 50,
        crossover: 0.5,
        mutation: 1.0,
    };
    let mut rng = rng(28);
    let mut lcs = ClassifierSystem::random(params, CreditParams::None, ga, &mut rng).unwrap();
    let sensor: Message = "010101".parse().unwrap();
    let start = lcs.rules();
    for t in 1..=50u64 {
        lcs.cycle(std::slice::from_ref(&sensor), &mut rng);
        lcs.reinforce(0.0, &mut rng);
        let conditions: Vec<&Ternary> = lcs.population().iter().map(|c| &c.conditions[0]).collect();
        let initial: Vec<&Ternary> = start.rules.iter().map(|c| &c.conditions[0]).collect();
        assert_eq!(conditions == initial, t < 50, "tick {t}");
    }
}
