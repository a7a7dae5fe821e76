//! The broadcast channel between heartbeats.
//!
//! The seed coupled its oscillators over cheap FM links and saw "some phase
//! distortion", noise and lower entrained frequencies (its §III-D,
//! Figs. 7–8, 10). A [`Channel`] models that link: every receiver hears the
//! same broadcast (it is radio), `gain · y_j(t − delay) + noise`, and a
//! sender's heartbeat may drop out for a step.

use armyant_core::{Real, Rng};
use rand::Rng as _;
use rand_distr::{Distribution, StandardNormal};

/// A broadcast link model. `Channel::default()` is an ideal wire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    /// Transport delay in time units; at the heartbeat frequency ω it is a
    /// phase shift of `ω · delay` radians (FM phase distortion).
    pub delay: Real,
    /// Amplitude gain of the link.
    pub gain: Real,
    /// Standard deviation of additive Gaussian noise on each received signal.
    pub noise: Real,
    /// Probability that a sender's heartbeat is lost for one step.
    pub dropout: Real,
}

impl Default for Channel {
    fn default() -> Self {
        Self {
            delay: 0.0,
            gain: 1.0,
            noise: 0.0,
            dropout: 0.0,
        }
    }
}

/// A channel in use: the delay line and the noise stream.
#[derive(Debug, Clone)]
pub(crate) struct ChannelState {
    channel: Channel,
    /// Ring buffer of past broadcasts, `lag + 1` rows of `n`.
    history: Vec<Real>,
    lag: usize,
    head: usize,
    filled: usize,
    n: usize,
    rng: Option<Rng>,
}

impl ChannelState {
    pub(crate) fn new(channel: Channel, n: usize, dt: Real, rng: Option<Rng>) -> Self {
        let lag = (channel.delay / dt).round().max(0.0) as usize;
        Self {
            channel,
            history: vec![0.0; (lag + 1) * n],
            lag,
            head: 0,
            filled: 0,
            n,
            rng,
        }
    }

    /// Pushes the current broadcasts and returns what receivers hear now.
    pub(crate) fn receive(&mut self, y: &[Real]) -> Vec<Real> {
        let n = self.n;
        let rows = self.lag + 1;
        self.history[self.head * n..(self.head + 1) * n].copy_from_slice(y);
        self.filled = (self.filled + 1).min(rows);
        // The oldest row once the line is full; silence before that.
        let out_row = (self.head + 1) % rows;
        let mut out: Vec<Real> = if self.filled == rows {
            self.history[out_row * n..(out_row + 1) * n].to_vec()
        } else {
            vec![0.0; n]
        };
        self.head = (self.head + 1) % rows;
        let c = self.channel;
        for o in out.iter_mut() {
            *o *= c.gain;
            if let Some(rng) = self.rng.as_mut() {
                if c.noise > 0.0 {
                    let z: Real = StandardNormal.sample(rng);
                    *o += c.noise * z;
                }
                if c.dropout > 0.0 && rng.random::<Real>() < c.dropout {
                    *o = 0.0;
                }
            }
        }
        out
    }
}
