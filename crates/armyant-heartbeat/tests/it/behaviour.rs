//! Mean field, integrators, channel and network changes.

use armyant_core::SeedStreams;
use armyant_heartbeat::reference::dopri5;
use armyant_heartbeat::run::measure;
use armyant_heartbeat::{Channel, CouplingForm, Network, NetworkParams, Topology};
use proptest::prelude::*;

fn net(n: usize, topology: Topology, form: CouplingForm) -> Network {
    let w2: Vec<f64> = (0..n)
        .map(|i| 1.2 + 0.2 * ((i as f64 * 0.618_033_988_749_894_9) % 1.0))
        .collect();
    let x0: Vec<f64> = (0..n).map(|i| 2.0 * (i as f64 + 1.0).sin()).collect();
    Network::new(NetworkParams::new(w2, topology, form), &x0).unwrap()
}

proptest! {
    #[test]
    fn the_mean_field_equals_the_dense_sum(n in 2usize..40, lambda in -1.0f64..1.0, form in 0usize..4, leave in 0usize..40, gain in 0.7f64..1.3) {
        let form = [CouplingForm::Literal, CouplingForm::Normalised, CouplingForm::Diffusive, CouplingForm::Subtractive][form];
        for topology in [Topology::Full { lambda }, Topology::Ring { lambda }] {
            let mut nw = net(n, topology, form);
            nw.set_gain(0, gain);
            if leave < n { nw.set_active(leave, false); }
            let fast = nw.coupling();
            let dense = nw.dense_coupling();
            for i in 0..n {
                if nw.is_active(i) {
                    prop_assert!((fast[i] - dense[i]).abs() <= 1e-12 * (1.0 + dense[i].abs()), "{i}: {} vs {}", fast[i], dense[i]);
                }
            }
        }
    }
}

#[test]
fn the_fused_mean_field_step_equals_the_general_step() {
    // A full network stepped by the fast path and the same couplings as a matrix.
    let n = 7;
    let lambda = 0.13;
    let mut full = net(n, Topology::Full { lambda }, CouplingForm::Literal);
    let mut m = vec![lambda; n * n];
    for i in 0..n {
        m[i * n + i] = 0.0;
    }
    let mut dense = net(n, Topology::Matrix { lambda: m }, CouplingForm::Literal);
    for _ in 0..2000 {
        full.step(0.01);
        dense.step(0.01);
    }
    for i in 0..n {
        assert!((full.x()[i] - dense.x()[i]).abs() < 1e-10, "{i}");
    }
}

#[test]
fn rk4_at_dt_0_01_agrees_with_the_adaptive_reference() {
    let mut rk = net(3, Topology::Full { lambda: 0.3 }, CouplingForm::Literal);
    let probe = rk.clone();
    let mut y: Vec<f64> = rk.x().iter().chain(rk.v()).copied().collect();
    for _ in 0..5000 {
        rk.step(0.01);
    }
    let mut f = |_t: f64, y: &[f64], d: &mut [f64]| {
        let (x, v) = y.split_at(3);
        let (dx, dv) = d.split_at_mut(3);
        probe.derivatives(x, v, dx, dv);
    };
    dopri5(
        &mut f,
        0.0,
        50.0,
        &mut y,
        1e-11,
        1e-12,
        0.05,
        &mut |_, _| {},
    );
    for i in 0..3 {
        assert!(
            (rk.x()[i] - y[i]).abs() < 1e-6,
            "{i}: {} vs {}",
            rk.x()[i],
            y[i]
        );
    }
}

#[test]
fn entrainment_survives_a_noisy_delayed_lossy_channel() {
    let mut nw = net(3, Topology::Full { lambda: 0.3 }, CouplingForm::Subtractive);
    let channel = Channel {
        delay: 0.2,
        gain: 0.8,
        noise: 0.05,
        dropout: 0.05,
    };
    nw.set_channel(
        Some(channel),
        0.01,
        Some(SeedStreams::new(1).stream("channel")),
    );
    let m = measure(&mut nw, 0.01, 600.0, (300.0, 600.0), &mut |_| {});
    assert!(m.locked(1e-2), "{:?}", m.omegas);
}

#[test]
fn an_agent_that_leaves_is_excluded_and_the_rest_stay_entrained() {
    let mut nw = net(4, Topology::Full { lambda: 0.5 }, CouplingForm::Subtractive);
    let _ = measure(&mut nw, 0.01, 300.0, (0.0, 0.0), &mut |_| {});
    nw.set_active(2, false);
    let m = measure(&mut nw, 0.01, 1000.0, (800.0, 1000.0), &mut |_| {});
    let live: Vec<f64> = [0, 1, 3].iter().map(|&i| m.omegas[i]).collect();
    assert!(armyant_heartbeat::entrain::locked(&live, 1e-4), "{live:?}");
    assert!(m.omegas[2].is_nan(), "the failed heartbeat is silent");
}

/// Locked before (t in [200, 400]) and after `change` (t in [700, 900]),
/// at a lower common frequency after.
fn assert_change_slows_the_locked_group(nw: &mut Network, change: impl FnOnce(&mut Network)) {
    let before = measure(nw, 0.01, 400.0, (200.0, 400.0), &mut |_| {});
    change(nw);
    let after = measure(nw, 0.01, 900.0, (700.0, 900.0), &mut |_| {});
    assert!(
        before.locked(1e-4) && after.locked(1e-4),
        "{:?} {:?}",
        before.omegas,
        after.omegas
    );
    assert!(
        after.mean_omega() < before.mean_omega(),
        "{} -> {}",
        before.mean_omega(),
        after.mean_omega()
    );
}

#[test]
fn one_agent_lowering_its_coupling_slows_the_whole_group() {
    let mut nw = net(3, Topology::Full { lambda: 0.5 }, CouplingForm::Subtractive);
    assert_change_slows_the_locked_group(&mut nw, |nw| nw.set_listening(0, 0.7));
}

#[test]
fn a_failing_agent_that_lowers_its_frequency_lowers_the_common_one() {
    let params = NetworkParams::new(
        vec![1.2, 1.3, 1.4],
        Topology::Full { lambda: 0.3 },
        CouplingForm::Diffusive,
    );
    let mut nw = Network::new(params, &[1.0, 0.0, 0.0]).unwrap();
    assert_change_slows_the_locked_group(&mut nw, |nw| nw.set_omega2(2, 1.0));
}
