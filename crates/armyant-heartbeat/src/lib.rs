//! Heartbeat coordination (SPEC §6; seed 000, "A Reactive Coordination
//! Scheme for a Many-Robot System", Sharman Evans, Unsal and Bay).
//!
//! Every agent owns a van der Pol oscillator — its *heartbeat* — broadcasts
//! it, and adds what it hears into the oscillator's summing junction:
//!
//! ```text
//! x_i'' − μ_i (1 − x_i²) x_i' + ω_i² x_i = κ_i · C_i(y),   y_j = A_j x_j
//! ```
//!
//! Coupled heartbeats entrain to a common frequency, which the swarm uses as
//! a clock, as a speed command and as a load-balance check.
//!
//! # Main types and data flow
//!
//! * [`NetworkParams`] (ω², μ, [`Topology`], [`CouplingForm`]) →
//!   [`Network`]: state as structure of arrays; [`Network::step`] is a
//!   fixed-step RK4. Full (broadcast) coupling costs O(N) per step through
//!   the mean field `Σ_{j≠i} y_j = S − y_i`; a ring uses the predecessor
//!   only; a [`Topology::Matrix`] is dense. Setters change the network while
//!   it runs: listening gain κ_i (0 = a leader, below 1 = an agent slowing
//!   the group), feedback gain `A_i`, ω_i² (a failing agent lowers it),
//!   joining and leaving ([`Network::set_active`]), and a broadcast
//!   [`Channel`] (delay / phase shift, gain, noise, dropouts).
//! * [`run::measure`] steps a network and returns a [`run::Measurement`]:
//!   ω per agent from interpolated upward zero crossings over a window
//!   ([`entrain`]), the amplitude, and whether it diverged.
//! * [`speed::SpeedConverter`] turns an entrained frequency into a speed
//!   command with a trip point just above the highest free frequency.
//! * [`load`] maps force sensors to feedback gains and computes the error
//!   signals of ring and full coupling.
//! * [`reference::dopri5`] is an adaptive Dormand–Prince integrator used by
//!   the tests to check RK4.
//!
//! # Which coupling form
//!
//! All four forms are kept; `scenarios/heartbeat-sweep*.toml` plot them
//! over the seed's range 0.1 … 1.0 from start A, start B and two random
//! starts (N = 3, ω² = 1.2, 1.3, 1.4). What they show:
//!
//! * [`CouplingForm::Literal`] (`+Σ λ_ij x_j`, the seed's summing junction
//!   as written) reproduces `reference/heartbeat.md` to 1e-5 (tested) but
//!   not the seed's range: a splay branch rising 1.167 → 1.298 for
//!   λ = 0.2 … 0.5 coexists with an in-phase branch falling 0.795 → 0.213,
//!   and every start overflows from λ ≈ 0.65.
//! * [`CouplingForm::Diffusive`] (`Σ λ_ij (x_j − x_i)`) is the form the
//!   project uses to reproduce the seed: from three of the four starts it
//!   entrains above every free frequency for λ ≥ 0.2 and rises smoothly,
//!   ω = 1.326, 1.439, 1.637, 1.811, 2.045 at λ = 0.2, 0.3, 0.5, 0.7, 1.0
//!   (ratio to the mean natural ω: slope 0.82 per unit coupling, r² = 0.996),
//!   never overflows, and matches the seed's own numbers: its Table II
//!   entrained/natural ratios for oscillator 1 at λ = 0.3, 0.5, 0.7 are
//!   1.385, 1.566, 1.716; this form gives 1.380, 1.570, 1.737. It is still
//!   multistable: from start B (a near in-phase start) it locks in phase at
//!   ≈ 1.09, the mean natural frequency, *below* the fastest free oscillator
//!   — the state a speed-control trip point reads as "not coupled".
//! * [`CouplingForm::Subtractive`] (`−Σ λ_ij x_j`, the literal form with
//!   inhibitory coupling — the sign of the seed's own Fig. 3 and load-error
//!   examples, −0.3) has a rising branch ω ≈ 1.122 + 0.697 λ over 0.3 … 1.0
//!   and no overflow (differential stiffness ω² − λ > 0), but from start A
//!   and random starts it falls onto a slower branch (0.83 → 0.54) at larger
//!   λ. With four oscillators (Fig. 3) it is the form that locks all four
//!   above every natural frequency.
//! * [`CouplingForm::Normalised`] (λ/(N − 1)) is the literal form at half the
//!   coupling for N = 3: no overflow up to 1.0, the splay branch rises
//!   1.135 → 1.298 but only clears the fastest free frequency from λ ≈ 0.4,
//!   and start B still falls.
//!
//! # Example
//!
//! ```
//! use armyant_heartbeat::{CouplingForm, Network, NetworkParams, Topology, run};
//!
//! // The seed's three oscillators, fully coupled at 0.3 (diffusive form).
//! let params = NetworkParams::new(
//!     vec![1.2, 1.3, 1.4],
//!     Topology::Full { lambda: 0.3 },
//!     CouplingForm::Diffusive,
//! );
//! let mut net = Network::new(params, &[1.0, 0.0, 0.0])?;
//! let m = run::measure(&mut net, 0.01, 300.0, (200.0, 300.0), &mut |_| {});
//! assert!(m.locked(1e-4));
//! assert!(m.mean_omega() > 1.4); // above every free frequency (≤ 1.134)
//! # Ok::<(), armyant_heartbeat::HeartbeatError>(())
//! ```
#![warn(missing_docs)]

pub mod channel;
pub mod entrain;
pub mod load;
mod network;
pub mod reference;
pub mod run;
pub mod speed;

pub use channel::Channel;
pub use network::{CouplingForm, Network, NetworkParams, Topology};

/// Why a network could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeartbeatError {
    /// A network needs at least one agent.
    #[error("a network needs at least one oscillator")]
    Empty,
    /// A per-agent vector of the wrong length.
    #[error("{what} has {got} values, expected {want}")]
    Length {
        /// Which input.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The length needed.
        want: usize,
    },
}
