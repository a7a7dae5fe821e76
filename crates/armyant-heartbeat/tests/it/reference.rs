//! `reference/heartbeat.md`: N = 3, ω² = (1.2, 1.3, 1.4), μ = 1, RK4 at
//! dt = 0.01, ω from upward crossings over t ∈ [400, 800], relative 1e-5.

use armyant_heartbeat::run::{REFERENCE_LOCK_TOLERANCE, measure};
use armyant_heartbeat::{CouplingForm, Network, NetworkParams, Topology};

const W2: [f64; 3] = [1.2, 1.3, 1.4];
const A: [f64; 3] = [1.0, 0.0, 0.0];
const B: [f64; 3] = [0.5, 1.0, 1.5];
const TOL: f64 = 1e-5;

fn run(lambda: f64, start: [f64; 3], leader: Option<usize>) -> armyant_heartbeat::run::Measurement {
    let params = NetworkParams::new(
        W2.to_vec(),
        Topology::Full { lambda },
        CouplingForm::Literal,
    );
    let mut net = Network::new(params, &start).unwrap();
    if let Some(k) = leader {
        net.set_listening(k, 0.0);
    }
    measure(&mut net, 0.01, 800.0, (400.0, 800.0), &mut |_| {})
}

fn assert_rel(got: f64, want: f64) {
    assert!(((got - want) / want).abs() < TOL, "got {got}, want {want}");
}

fn assert_locked_at(lambda: f64, start: [f64; 3], want: f64) {
    assert_run_locked_at(lambda, start, None, want);
}

/// The run of `run(lambda, start, leader)` locks, every oscillator at `want`.
fn assert_run_locked_at(lambda: f64, start: [f64; 3], leader: Option<usize>, want: f64) {
    let m = run(lambda, start, leader);
    assert!(
        m.locked(REFERENCE_LOCK_TOLERANCE),
        "λ = {lambda}, leader {leader:?}: {:?}",
        m.omegas
    );
    for w in m.omegas {
        assert_rel(w, want);
    }
}

#[test]
fn uncoupled_oscillators_run_at_their_natural_frequencies() {
    let m = run(0.0, A, None);
    // Oscillators 2 and 3 start at rest at the origin: kick them.
    let m2 = run(0.0, B, None);
    assert_rel(m.omegas[0], 1.0425618);
    assert_rel(m2.omegas[1], 1.0890647);
    assert_rel(m2.omegas[2], 1.1337138);
}

#[test]
fn full_coupling_from_start_a_entrains_on_the_splay_branch() {
    assert_locked_at(0.2, A, 1.1665905);
    assert_locked_at(0.3, A, 1.2143651);
    assert_locked_at(0.5, A, 1.2978720);
}

#[test]
fn full_coupling_from_start_b_entrains_on_the_in_phase_branch() {
    assert_locked_at(0.3, B, 0.7952977);
    assert_locked_at(0.5, B, 0.4611879);
}

#[test]
fn inhibitory_coupling_entrains_above_every_natural_frequency() {
    assert_locked_at(-0.3, A, 1.3263108);
    assert_locked_at(-0.5, A, 1.4749811);
    assert_locked_at(-0.7, A, 1.6057722);
}

#[test]
fn the_subtractive_form_is_the_literal_form_with_the_sign_flipped() {
    let params = NetworkParams::new(
        W2.to_vec(),
        Topology::Full { lambda: 0.5 },
        CouplingForm::Subtractive,
    );
    let mut net = Network::new(params, &A).unwrap();
    let m = measure(&mut net, 0.01, 800.0, (400.0, 800.0), &mut |_| {});
    assert!(m.locked(REFERENCE_LOCK_TOLERANCE));
    assert_rel(m.mean_omega(), 1.4749811);
}

#[test]
fn the_literal_form_diverges_at_coupling_0_7_from_every_start() {
    for start in [A, B] {
        let m = run(0.7, start, None);
        assert!(m.diverged, "start {start:?}: {:?}", m.omegas);
    }
}

#[test]
fn a_decoupled_leader_keeps_its_natural_frequency_and_the_others_follow() {
    let natural = [1.0425618, 1.0890647, 1.1337138];
    for (k, &want) in natural.iter().enumerate() {
        assert_run_locked_at(0.3, B, Some(k), want);
    }
}

#[test]
fn weak_coupling_does_not_entrain() {
    let m = run(0.1, A, None);
    assert!(!m.locked(REFERENCE_LOCK_TOLERANCE), "{:?}", m.omegas);
}
