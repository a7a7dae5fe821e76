//! Running a network for a while and measuring it.

use crate::entrain::{Crossings, locked};
use crate::network::Network;
use crate::nodes::{NodeAmplitudes, NodePeaks};
use armyant_core::Real;

/// |x| or |x'| beyond which a run counts as diverged: a van der Pol limit
/// cycle with μ = 1 stays within |x| ≈ 2.1 and |x'| ≈ 2.7, so 1e3 is far
/// outside every bounded solution.
pub const DIVERGED: Real = 1e3;

/// Peak |x| in the window beyond which a network that stopped crossing zero
/// counts as diverged: the μ = 1 limit cycle has amplitude ≈ 2.0 (2.3 at
/// most in the coupled runs of `reference/heartbeat.md`), while past the
/// overflow (literal form, λ ≳ 0.65) |x| grows like √t without oscillating.
pub const ESCAPE: Real = 5.0;

/// Lock tolerance of `reference/heartbeat.md`: "entrained = all ω equal to
/// 1e-6" (relative).
pub const REFERENCE_LOCK_TOLERANCE: Real = 1e-6;

/// What a run of a network over a measurement window showed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Measurement {
    /// ω per agent over the window (NaN: no oscillation there).
    pub omegas: Vec<Real>,
    /// Mean over agents of the peak |x| in the window.
    pub amplitude: Real,
    /// Whether the state left [`DIVERGED`] (then the run stopped early), or
    /// stopped oscillating beyond [`ESCAPE`].
    pub diverged: bool,
    /// Upward crossing times per agent within the window.
    pub crossings: Vec<Vec<Real>>,
    /// Peak |x| per agent within the window.
    pub peaks: Vec<Real>,
    /// Peaks of every circuit node per agent within the window
    /// ([`crate::nodes`]).
    pub nodes: NodePeaks,
}

impl Measurement {
    /// Mean ω over the agents.
    pub fn mean_omega(&self) -> Real {
        self.omegas.iter().sum::<Real>() / self.omegas.len().max(1) as Real
    }

    /// Node amplitudes, means over the agents `agents` (all when empty);
    /// NaN when the run diverged.
    pub fn node_amplitudes(&self, agents: &[usize]) -> NodeAmplitudes {
        if self.diverged {
            NodeAmplitudes::nan()
        } else {
            self.nodes.amplitudes(agents, &self.omegas)
        }
    }

    /// Whether every ω agrees to `rel_tol` (and nothing diverged).
    pub fn locked(&self, rel_tol: Real) -> bool {
        !self.diverged && locked(&self.omegas, rel_tol)
    }
}

/// Steps `net` with `dt` until `t_end`, measuring over `window`; `each`
/// is called after every step (for recording waveforms or events).
pub fn measure(
    net: &mut Network,
    dt: Real,
    t_end: Real,
    window: (Real, Real),
    each: &mut dyn FnMut(&mut Network),
) -> Measurement {
    let n = net.len();
    let mut cr = Crossings::new(n, window);
    let mut nodes = NodePeaks::new(n, window);
    let steps = ((t_end - net.time()) / dt).round().max(0.0) as usize;
    let mut before = net.x().to_vec();
    let mut diverged = false;
    for _ in 0..steps {
        let t = net.time();
        net.step(dt);
        cr.observe(t, dt, &before, net.x());
        before.copy_from_slice(net.x());
        nodes.observe(net);
        each(net);
        if !net.is_bounded(DIVERGED) {
            diverged = true;
            break;
        }
    }
    let escaped = cr.peak.iter().any(|&p| p > ESCAPE) && cr.times.iter().all(|c| c.len() < 2);
    let diverged = diverged || escaped;
    Measurement {
        omegas: if diverged {
            vec![Real::NAN; n]
        } else {
            cr.omegas()
        },
        amplitude: if diverged {
            Real::INFINITY
        } else {
            cr.amplitude()
        },
        diverged,
        peaks: cr.peak,
        crossings: cr.times,
        nodes,
    }
}
