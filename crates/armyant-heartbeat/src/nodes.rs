//! Amplitudes of an oscillator's circuit nodes (issue 15).
//!
//! For a μ = 1 van der Pol limit cycle the peak |x| is ≈ 2 whatever the
//! frequency, so an amplitude measured on `x` cannot change with coupling.
//! The seed's simulated oscillators do change amplitude with coupling (its
//! Fig. 6) and on decoupling (Fig. 3), so it plotted some other node of its
//! block diagram (Fig. 2: a summing junction, two integrators, the gain ω²).
//! Which one the seed does not say; these are the candidates recorded beside
//! peak |x|:
//!
//! * `x` — the heartbeat itself (the second integrator's output);
//! * `v` — `x'`, the first integrator's output (≈ ω·|x| on a near-sinusoid);
//! * `x_over_omega` — `|x| / ω`, with ω the agent's measured frequency over
//!   the same window: the node of a stage whose gain falls as 1/ω (an
//!   integrator of `x`; a frequency-to-voltage stage read inversely);
//! * `junction` — the summing junction's output, `x''` (the input of the
//!   first integrator, ≈ ω²·|x|);
//! * `coupling` — the junction's coupling input alone, `κ_i C_i` (what the
//!   agent hears, weighted and summed).
//!
//! Each is a peak |·| over a time window, averaged over the agents asked for.

use crate::network::Network;
use armyant_core::Real;

/// Node names in the order of [`NodeAmplitudes::values`], as they appear in
/// column and metric names.
pub const NODE_NAMES: [&str; 5] = ["x", "v", "x_over_omega", "junction", "coupling"];

/// Peak |·| per agent of every node within a window.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct NodePeaks {
    window: (Real, Real),
    /// Peak |x| per agent.
    pub x: Vec<Real>,
    /// Peak |x'| per agent.
    pub v: Vec<Real>,
    /// Peak |x''| (the summing junction's output) per agent.
    pub junction: Vec<Real>,
    /// Peak |κ C| (the junction's coupling input) per agent.
    pub coupling: Vec<Real>,
}

/// Amplitudes of the nodes, each the mean over agents of a peak |·|.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeAmplitudes {
    /// Peak |x|.
    pub x: Real,
    /// Peak |x'|.
    pub v: Real,
    /// Peak |x| / ω (ω measured over the window).
    pub x_over_omega: Real,
    /// Peak |x''|, the summing junction's output.
    pub junction: Real,
    /// Peak |κ C|, the junction's coupling input.
    pub coupling: Real,
}

impl NodeAmplitudes {
    /// The values in the order of [`NODE_NAMES`].
    pub fn values(&self) -> [Real; 5] {
        [
            self.x,
            self.v,
            self.x_over_omega,
            self.junction,
            self.coupling,
        ]
    }

    /// Every node NaN (a diverged or silent run).
    pub fn nan() -> Self {
        Self {
            x: Real::NAN,
            v: Real::NAN,
            x_over_omega: Real::NAN,
            junction: Real::NAN,
            coupling: Real::NAN,
        }
    }
}

impl NodePeaks {
    /// Peaks of `n` agents within `[t0, t1]`.
    pub fn new(n: usize, window: (Real, Real)) -> Self {
        Self {
            window,
            x: vec![0.0; n],
            v: vec![0.0; n],
            junction: vec![0.0; n],
            coupling: vec![0.0; n],
        }
    }

    /// Whether `t` is inside the window.
    pub fn covers(&self, t: Real) -> bool {
        t >= self.window.0 && t <= self.window.1
    }

    /// Records the network's current state if its time is in the window.
    pub fn observe(&mut self, net: &Network) {
        if !self.covers(net.time()) {
            return;
        }
        let (coupling, junction) = net.junction();
        for i in 0..self.x.len() {
            self.x[i] = self.x[i].max(net.x()[i].abs());
            self.v[i] = self.v[i].max(net.v()[i].abs());
            self.junction[i] = self.junction[i].max(junction[i].abs());
            self.coupling[i] = self.coupling[i].max(coupling[i].abs());
        }
    }

    /// Means over `agents` (all when empty); `omegas[i]` is agent `i`'s
    /// measured frequency over the window (for `x_over_omega`).
    pub fn amplitudes(&self, agents: &[usize], omegas: &[Real]) -> NodeAmplitudes {
        let all: Vec<usize> = if agents.is_empty() {
            (0..self.x.len()).collect()
        } else {
            agents.to_vec()
        };
        let k = all.len().max(1) as Real;
        let m = |f: &dyn Fn(usize) -> Real| all.iter().map(|&i| f(i)).sum::<Real>() / k;
        NodeAmplitudes {
            x: m(&|i| self.x[i]),
            v: m(&|i| self.v[i]),
            x_over_omega: m(&|i| self.x[i] / omegas[i]),
            junction: m(&|i| self.junction[i]),
            coupling: m(&|i| self.coupling[i]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::{CouplingForm, NetworkParams, Topology};

    #[test]
    fn a_lone_oscillator_s_nodes_scale_with_its_frequency() {
        // Two uncoupled oscillators at ω² = 1 and 4: |x| ≈ 2 for both (the
        // van der Pol amplitude), |x'| and |x''| grow with ω, |x|/ω falls.
        let p = NetworkParams::new(
            vec![1.0, 4.0],
            Topology::Full { lambda: 0.0 },
            CouplingForm::Literal,
        );
        let mut net = Network::new(p, &[1.0, 1.0]).unwrap();
        let mut peaks = NodePeaks::new(2, (100.0, 150.0));
        for _ in 0..15000 {
            net.step(0.01);
            peaks.observe(&net);
        }
        assert!((peaks.x[0] - peaks.x[1]).abs() < 0.05, "{peaks:?}");
        assert!(peaks.v[1] > 1.5 * peaks.v[0], "{peaks:?}");
        assert!(peaks.junction[1] > 2.5 * peaks.junction[0], "{peaks:?}");
        assert_eq!(peaks.coupling, vec![0.0, 0.0]);
        let a = peaks.amplitudes(&[1], &[0.9, 1.9]);
        assert!((a.x_over_omega - peaks.x[1] / 1.9).abs() < 1e-12);
    }

    #[test]
    fn the_junction_output_is_the_right_hand_side() {
        let p = NetworkParams::new(
            vec![1.2, 1.3, 1.4],
            Topology::Ring { lambda: 0.3 },
            CouplingForm::Diffusive,
        );
        let mut net = Network::new(p, &[1.0, 0.0, -0.5]).unwrap();
        for _ in 0..137 {
            net.step(0.01);
        }
        let (x, v) = (net.x().to_vec(), net.v().to_vec());
        let (mut dx, mut dv) = (vec![0.0; 3], vec![0.0; 3]);
        net.derivatives(&x, &v, &mut dx, &mut dv);
        let (coupling, junction) = net.junction();
        for i in 0..3 {
            assert!((junction[i] - dv[i]).abs() < 1e-12, "{junction:?} {dv:?}");
        }
        assert!(coupling.iter().all(|c| c.abs() > 1e-6), "{coupling:?}");
    }
}
