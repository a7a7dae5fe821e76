//! Cart-pole (the dynamics of Barto, Sutton & Anderson's `pole.c`, which
//! Gymnasium's CartPole-v1 copies): the continuous DCS actor-critic against
//! the discrete ASE/ACE of Barto, Sutton & Anderson (1983) over many seeds
//! (`dcs-notes.md` §2.1, §2.3). Counts failures before a trial balances for
//! 100,000 steps, giving up after `MAX_FAILURES`.
//!
//! Usage: `cargo run --release -p armyant-dcs --example cartpole [SEEDS] [MAX_FAILURES]`

use armyant_core::{Real, Rng, SeedStreams};
use armyant_dcs::{ActorCritic, ActorCriticParams, DcsParams, FuzzyRule};
use rand::Rng as _;

/// `pole.c`: a trial longer than this counts as balanced.
const MAX_STEPS: u32 = 100_000;

#[derive(Clone, Copy, Default)]
struct Cart {
    x: Real,
    x_dot: Real,
    theta: Real,
    theta_dot: Real,
}

impl Cart {
    /// One Euler step of `pole.c` (τ = 0.02 s, m_c = 1, m_p = 0.1, l = 0.5).
    fn step(&mut self, force: Real) {
        let (g, mp, tm, len, tau) = (9.8, 0.1, 1.1, 0.5, 0.02);
        let pml = mp * len;
        let (s, c) = self.theta.sin_cos();
        let temp = (force + pml * self.theta_dot * self.theta_dot * s) / tm;
        let th_acc = (g * s - c * temp) / (len * (4.0 / 3.0 - mp * c * c / tm));
        let x_acc = temp - pml * th_acc * c / tm;
        self.x += tau * self.x_dot;
        self.x_dot += tau * x_acc;
        self.theta += tau * self.theta_dot;
        self.theta_dot += tau * th_acc;
    }

    fn failed(&self) -> bool {
        self.x.abs() > 2.4 || self.theta.abs() > 12f64.to_radians()
    }

    /// `pole.c`'s 162 boxes.
    fn boxed(&self) -> usize {
        let one = 1f64.to_radians();
        let six = 6f64.to_radians();
        let fifty = 50f64.to_radians();
        let mut b = if self.x < -0.8 {
            0
        } else if self.x < 0.8 {
            1
        } else {
            2
        };
        b += if self.x_dot < -0.5 {
            0
        } else if self.x_dot < 0.5 {
            3
        } else {
            6
        };
        b += if self.theta < -six {
            0
        } else if self.theta < -one {
            9
        } else if self.theta < 0.0 {
            18
        } else if self.theta < one {
            27
        } else if self.theta < six {
            36
        } else {
            45
        };
        b + if self.theta_dot < -fifty {
            0
        } else if self.theta_dot < fifty {
            54
        } else {
            108
        }
    }
}

/// ASE/ACE with `pole.c`'s parameters; failures before balancing.
fn ase(rng: &mut Rng, max_failures: u32) -> Option<u32> {
    let (alpha, beta, gamma, lw, lv) = (1000.0, 0.5, 0.95, 0.9, 0.8);
    let (mut w, mut v, mut e, mut xb) = ([0.0; 162], [0.0; 162], [0.0; 162], [0.0; 162]);
    let mut cart = Cart::default();
    let mut bx = cart.boxed();
    let (mut failures, mut steps) = (0, 0);
    while failures < max_failures {
        let p = 1.0 / (1.0 + (-(w[bx] as Real).clamp(-50.0, 50.0)).exp());
        let y = if rng.random::<Real>() < p { 1.0 } else { 0.0 };
        e[bx] += (1.0 - lw) * (y - 0.5);
        xb[bx] += 1.0 - lv;
        let old = v[bx];
        cart.step(if y > 0.5 { 10.0 } else { -10.0 });
        let failed = cart.failed();
        let (r, pred) = if failed {
            failures += 1;
            steps = 0;
            cart = Cart::default();
            (-1.0, 0.0)
        } else {
            steps += 1;
            (0.0, v[cart.boxed()])
        };
        bx = cart.boxed();
        let rhat = r + gamma * pred - old;
        for i in 0..162 {
            w[i] += alpha * rhat * e[i];
            v[i] += beta * rhat * xb[i];
            if failed {
                e[i] = 0.0;
                xb[i] = 0.0;
            } else {
                e[i] *= lw;
                xb[i] *= lv;
            }
        }
        if steps >= MAX_STEPS {
            return Some(failures);
        }
    }
    None
}

/// The DCS actor-critic (after the notes' §2.3 trace row: λ = 0.9,
/// α_μ = 2, α_σ = 0.1, σ₀ = 0.5, σ_min = 0.05, here on a growing DCS instead
/// of the notes' fixed 162-Gaussian grid); failures before balancing.
/// Measured: 0/10 seeds within 1,000 failures — not yet a working setting.
fn dcs(rng: &mut Rng, max_failures: u32) -> Option<u32> {
    let mut net = DcsParams::new(4, 0);
    net.insert_distance = 0.3;
    net.width = 0.15;
    net.max_units = 200;
    net.eps_bmu = 0.01;
    net.eps_neighbour = 0.001;
    let mut p = ActorCriticParams::new(1);
    p.lambda = 0.9;
    // The notes' traces accumulate (1 − λ)·gradient; ours accumulate the
    // gradient, so the steps are the notes' times (1 − λ).
    p.actor_rate_mu = 2.0 * (1.0 - 0.9);
    p.actor_rate_sigma = 0.1 * (1.0 - 0.9);
    p.critic_rate = 0.5 * (1.0 - 0.9);
    p.sigma_max = 0.5;
    let prior = FuzzyRule {
        centre: vec![0.0; 4],
        value: 0.0,
        action: vec![0.0],
        sigma: vec![0.5],
    };
    let mut ac = ActorCritic::new(net, p, &[prior]).expect("valid settings");
    let scale = |c: &Cart| [c.x / 2.4, c.x_dot / 2.0, c.theta / 0.21, c.theta_dot / 2.0];
    for failures in 0..max_failures {
        let mut cart = Cart::default();
        for _ in 0..MAX_STEPS {
            let (u, _) = ac.step(&scale(&cart), 0.0, true, rng).expect("4 inputs");
            cart.step(10.0 * u[0].clamp(-1.0, 1.0));
            if cart.failed() {
                break;
            }
        }
        if !cart.failed() {
            return Some(failures);
        }
        ac.end_trial(-1.0, None, true).expect("4 inputs");
    }
    None
}

fn median(mut v: Vec<u32>) -> Option<Real> {
    v.sort_unstable();
    let n = v.len();
    (n > 0).then(|| {
        if n % 2 == 1 {
            v[n / 2] as Real
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2]) as Real
        }
    })
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(30);
    let max_failures: u32 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1000);
    for (name, f) in [
        ("ase", ase as fn(&mut Rng, u32) -> Option<u32>),
        ("dcs", dcs),
    ] {
        let results: Vec<Option<u32>> = (0..seeds)
            .map(|s| {
                f(
                    &mut SeedStreams::new(s).stream(&format!("cartpole/{name}")),
                    max_failures,
                )
            })
            .collect();
        let solved: Vec<u32> = results.iter().flatten().copied().collect();
        println!(
            "{name}: {}/{seeds} seeds balanced within {max_failures} failures; median failures {:?}; range {:?}–{:?}",
            solved.len(),
            median(solved.clone()),
            solved.iter().min(),
            solved.iter().max()
        );
    }
}
