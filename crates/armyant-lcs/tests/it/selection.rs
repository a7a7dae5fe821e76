//! Conflict resolution draws with the documented probabilities.

use crate::common::{assert_binomial, rng};
use armyant_lcs::{Selection, select_winners};

const DRAWS: usize = 100_000;

fn first_draw_counts(bids: &[f64], count: usize, selection: &Selection, seed: u64) -> Vec<usize> {
    let mut rng = rng(seed);
    let mut out = Vec::new();
    let mut counts = vec![0; bids.len()];
    for _ in 0..DRAWS {
        select_winners(bids, count, selection, &mut rng, &mut out);
        counts[out[0]] += 1;
    }
    counts
}

#[test]
fn roulette_frequencies_follow_the_bid_shares() {
    let bids = [1.0, 2.0, 3.0, 4.0];
    let counts = first_draw_counts(&bids, 1, &Selection::Roulette, 11);
    for (i, &c) in counts.iter().enumerate() {
        assert_binomial(c, DRAWS, bids[i] / 10.0, &format!("roulette index {i}"));
    }
}

#[test]
fn boltzmann_frequencies_follow_the_softmax_of_the_bids() {
    let bids = [0.0, 1.0, 2.0];
    let t: f64 = 0.5;
    let z: f64 = bids.iter().map(|b| (b / t).exp()).sum();
    let counts = first_draw_counts(&bids, 1, &Selection::Boltzmann { temperature: t }, 12);
    for (i, &c) in counts.iter().enumerate() {
        assert_binomial(
            c,
            DRAWS,
            (bids[i] / t).exp() / z,
            &format!("boltzmann index {i}"),
        );
    }
}

#[test]
fn zero_and_negative_roulette_bids_are_drawn_uniformly_when_all_are_floored() {
    let bids = [0.0, -3.0, 0.0];
    let counts = first_draw_counts(&bids, 1, &Selection::Roulette, 13);
    for (i, &c) in counts.iter().enumerate() {
        assert_binomial(c, DRAWS, 1.0 / 3.0, &format!("floored index {i}"));
    }
}

#[test]
fn a_zero_bid_is_practically_never_drawn_beside_a_positive_one() {
    let counts = first_draw_counts(&[0.0, 1.0], 1, &Selection::Roulette, 14);
    assert_eq!(counts[0], 0);
}

#[test]
fn winners_are_distinct_and_the_second_draw_follows_the_remaining_shares() {
    // Without replacement: P(second = j | first = i) = b_j / (10 - b_i).
    let bids = [1.0, 2.0, 3.0, 4.0];
    let mut rng = rng(15);
    let mut out = Vec::new();
    let mut second_given_last = [0; 4];
    let mut last_first = 0;
    for _ in 0..DRAWS {
        select_winners(&bids, 2, &Selection::Roulette, &mut rng, &mut out);
        assert_eq!(out.len(), 2);
        assert_ne!(out[0], out[1]);
        if out[0] == 3 {
            last_first += 1;
            second_given_last[out[1]] += 1;
        }
    }
    for j in 0..3 {
        assert_binomial(
            second_given_last[j],
            last_first,
            bids[j] / 6.0,
            &format!("second draw {j}"),
        );
    }
    assert_eq!(second_given_last[3], 0);
}

#[test]
fn no_bids_give_no_winners() {
    let mut out = vec![7];
    select_winners(&[], 3, &Selection::Roulette, &mut rng(1), &mut out);
    assert!(out.is_empty());
}

#[test]
fn the_same_seed_gives_the_same_draws() {
    let a = first_draw_counts(&[1.0, 5.0, 2.0], 1, &Selection::Roulette, 99);
    let b = first_draw_counts(&[1.0, 5.0, 2.0], 1, &Selection::Roulette, 99);
    assert_eq!(a, b);
}
