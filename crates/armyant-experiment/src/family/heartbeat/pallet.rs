//! `experiment = "pallet"`: robots under a pallet in the simulator start
//! together on the heartbeat and keep a common speed; the one that sees an
//! obstacle lowers its coupling and the group slows.

use super::*;
use armyant_sim::{Pose, Shape, Swarm, World};

/// Metres per second of ground speed per unit of speed command: puts the
/// entrained command (≈ 16) at ≈ 0.16 m/s, a small robot's carrying pace.
const METRES_PER_COMMAND: Real = 0.01;
/// Robot radius and half track (m), a small Army Ant.
pub(crate) const ROBOT_RADIUS: Real = 0.1;
/// See [`ROBOT_RADIUS`].
const HALF_TRACK: Real = 0.08;
/// Spacing of the robots under the pallet (m), rows of two abreast.
const PALLET_SPACING: Real = 0.4;
/// Cycles a robot's heartbeat must be above the trip point before it is
/// ready to start. Waiting longer (2, 5) made the start spread worse on
/// `heartbeat-pallet` (8.8 s against 4.4 s): the slowest heartbeat then
/// misses the common trigger cycle of the others.
const START_CYCLES: usize = 1;
/// A robot counts as slowed once below this fraction of the cruise speed.
const SLOWED: Real = 0.97;

/// The pallet's obstacle: a wall 1 m thick and 6 m long whose face is
/// `obstacle_distance` ahead of the front robots' start.
pub(crate) fn pallet_wall(c: &HeartbeatConfig) -> Shape {
    Shape::Rect {
        x: c.obstacle_distance + 0.5,
        y: 0.0,
        half_width: 0.5,
        half_height: 3.0,
        angle: 0.0,
    }
}

/// The carry's state between heartbeat steps: the robots and their world,
/// each robot's start/slow-down bookkeeping, and what is recorded.
struct Carry<'a> {
    c: &'a HeartbeatConfig,
    /// Robots under the pallet.
    n: usize,
    conv: SpeedConverter,
    /// When coupling switches on.
    on_at: Real,
    poses: Vec<Pose>,
    swarm: Swarm,
    world: World,
    /// The wall's near face is at `wall_x − 0.5`.
    wall_x: Real,
    live: LiveFrequency,
    rec: Recorder,
    coupled: bool,
    detect_at: Option<Real>,
    contact_at: Option<Real>,
    start_at: Vec<Option<Real>>,
    slowed_at: Vec<Option<Real>>,
    /// Sum and count of the mean speed while cruising.
    cruise: (Real, usize),
    max_spread: Real,
    moving: Vec<bool>,
    /// Cycles each robot's heartbeat has stayed above the trip point.
    above: Vec<usize>,
    /// Cycles of each robot's heartbeat counted so far.
    seen: Vec<usize>,
    /// The broadcast sum at the previous step.
    sum_prev: Real,
    /// Replay (issue 17): every robot's pose and speed at the waves' times
    /// (`pallet_steps.csv`).
    steps: String,
}

impl<'a> Carry<'a> {
    fn new(c: &'a HeartbeatConfig, free: &[Real], net: &Network) -> Self {
        let n = c.omega2.len();
        let conv = SpeedConverter::above_free(free, c.trip_margin, c.speed_gain);
        let on_at = if c.couple_at > 0.0 {
            c.couple_at
        } else {
            c.duration / 10.0
        };
        let poses: Vec<Pose> = (0..n)
            .map(|i| {
                Pose::new(
                    -PALLET_SPACING * (i / 2) as Real,
                    PALLET_SPACING * (i % 2) as Real,
                    0.0,
                )
            })
            .collect();
        let swarm = Swarm::new(&poses, ROBOT_RADIUS, HALF_TRACK).expect("valid robots");
        let wall_x = c.obstacle_distance + 0.5;
        let world = World::new(vec![pallet_wall(c)]).expect("one wall");
        Carry {
            c,
            n,
            conv,
            on_at,
            poses,
            swarm,
            world,
            wall_x,
            live: LiveFrequency::new(net.x()),
            rec: Recorder::new(c, 2 * n),
            coupled: false,
            detect_at: None,
            contact_at: None,
            start_at: vec![None; n],
            slowed_at: vec![None; n],
            cruise: (0.0, 0),
            max_spread: 0.0,
            moving: vec![false; n],
            above: vec![0; n],
            seen: vec![0; n],
            sum_prev: 0.0,
            steps: String::from("robot,rep,trial,step,t,x,y,theta,v,sight_m\n"),
        }
    }

    /// The front row's leading x.
    fn front_x(&self) -> Real {
        self.swarm
            .xs()
            .iter()
            .copied()
            .fold(Real::NEG_INFINITY, Real::max)
    }

    /// Mean speed while cruising (0 before any cruising step).
    fn cruise_speed(&self) -> Real {
        if self.cruise.1 > 0 {
            self.cruise.0 / self.cruise.1 as Real
        } else {
            0.0
        }
    }

    /// One heartbeat step: couple, start robots on the heartbeat, drive,
    /// look ahead, and record.
    fn step(&mut self, net: &mut Network) {
        let (c, n) = (self.c, self.n);
        let t = net.time();
        self.live.update(t, c.dt, net.x());
        if !self.coupled && t >= self.on_at - 0.5 * c.dt {
            net.set_topology(topology(c.ring, c.coupling));
            self.coupled = true;
        }
        let cmd: Vec<Real> = self
            .live
            .omega
            .iter()
            .map(|&w| self.conv.speed(w))
            .collect();
        // The heartbeat as a trigger: a robot whose own frequency has stayed
        // above the trip point for START_CYCLES cycles starts on the next
        // upward crossing of the broadcast sum, which every robot hears
        // alike — so robots ready in the same cycle start at the same step.
        let sum: Real = (0..n).map(|j| net.broadcast(j)).sum();
        let sum_up = self.sum_prev < 0.0 && sum >= 0.0;
        self.sum_prev = sum;
        for i in 0..n {
            if self.live.cycles[i] != self.seen[i] {
                self.seen[i] = self.live.cycles[i];
                self.above[i] = if self.live.omega[i] > self.conv.trip {
                    self.above[i] + 1
                } else {
                    0
                };
            }
            if !self.moving[i] && self.above[i] >= START_CYCLES && sum_up {
                self.moving[i] = true;
            }
        }
        let stopped = self.contact_at.is_some();
        let v: Vec<Real> = (0..n)
            .map(|i| {
                if stopped || !self.moving[i] {
                    0.0
                } else {
                    cmd[i] * METRES_PER_COMMAND
                }
            })
            .collect();
        if !stopped && self.swarm.step_differential(&self.world, &v, &v, c.dt) > 0 {
            self.contact_at = Some(t);
        }
        if !stopped && self.front_x() + ROBOT_RADIUS >= self.wall_x - 0.5 - 0.02 {
            self.contact_at.get_or_insert(t);
        }
        for (start, &vi) in self.start_at.iter_mut().zip(&v) {
            if vi > 0.0 && start.is_none() {
                *start = Some(t);
            }
        }
        // The front robots look ahead; one that sees the wall listens less.
        if self.detect_at.is_none() {
            for i in (0..n).filter(|&i| i < 2) {
                let p = self.swarm.pose(i).expect("robot exists");
                if self.world.cast_ray(p.x, p.y, p.theta, c.sight).is_some() {
                    self.detect_at = Some(t);
                    net.set_listening(i, c.slow_listening);
                    break;
                }
            }
        }
        let mean_v = mean(v.iter().copied());
        if self.detect_at.is_none()
            && self.coupled
            && t > self.on_at + 0.5 * (c.duration - self.on_at) * 0.2
        {
            self.cruise.0 += mean_v;
            self.cruise.1 += 1;
        }
        let cruise_v = self.cruise_speed();
        if self.detect_at.is_some() && self.contact_at.is_none() {
            for (slowed, &vi) in self.slowed_at.iter_mut().zip(&v) {
                if slowed.is_none() && vi < SLOWED * cruise_v {
                    *slowed = Some(t);
                }
            }
        }
        // Formation error: spread of the robots' progress along the carry.
        let dx: Vec<Real> = (0..n)
            .map(|i| self.swarm.xs()[i] - self.poses[i].x)
            .collect();
        let spread = dx.iter().copied().fold(Real::NEG_INFINITY, Real::max)
            - dx.iter().copied().fold(Real::INFINITY, Real::min);
        self.max_spread = self.max_spread.max(spread);
        if self.rec.k.is_multiple_of(self.rec.stride) {
            let k = self.rec.k / self.rec.stride;
            for (i, vi) in v.iter().enumerate() {
                let p = self.swarm.pose(i).expect("robot exists");
                // The front robots' forward sight: the wall's distance when within `sight`.
                let sight = (i < 2)
                    .then(|| self.world.cast_ray(p.x, p.y, p.theta, c.sight))
                    .flatten()
                    .map(|d| d.to_string())
                    .unwrap_or_default();
                let _ = writeln!(
                    self.steps,
                    "robot-{},0,0,{k},{t},{},{},{},{vi},{sight}",
                    i + 1,
                    p.x,
                    p.y,
                    p.theta
                );
            }
        }
        self.rec
            .push(t, v.iter().copied().chain(dx.iter().copied()));
    }

    /// The record of the carry: metrics, the per-robot table, the speed and
    /// progress waveforms.
    fn finish(self, free: &[Real]) -> HeartbeatRecord {
        let (c, n) = (self.c, self.n);
        let cruise_v = if self.cruise.1 > 0 {
            self.cruise_speed()
        } else {
            Real::NAN
        };
        let starts: Vec<Real> = self
            .start_at
            .iter()
            .map(|s| s.unwrap_or(Real::NAN))
            .collect();
        let start_spread = starts.iter().copied().fold(Real::NEG_INFINITY, Real::max)
            - starts.iter().copied().fold(Real::INFINITY, Real::min);
        let all_slowed = self.slowed_at.iter().all(|s| s.is_some());
        let last_slowed = self
            .slowed_at
            .iter()
            .flatten()
            .copied()
            .fold(Real::NEG_INFINITY, Real::max);
        let mut metrics = BTreeMap::new();
        metrics.insert("pallet.start_spread".into(), start_spread);
        metrics.insert(
            "pallet.start_time".into(),
            starts.iter().copied().fold(Real::INFINITY, Real::min),
        );
        metrics.insert("pallet.cruise_speed".into(), cruise_v);
        metrics.insert("pallet.max_spread".into(), self.max_spread);
        metrics.insert(
            "pallet.detect_time".into(),
            self.detect_at.unwrap_or(Real::NAN),
        );
        metrics.insert(
            "pallet.contact_time".into(),
            self.contact_at.unwrap_or(Real::NAN),
        );
        metrics.insert(
            "pallet.slowed_before_contact".into(),
            Real::from(u8::from(all_slowed)),
        );
        if all_slowed {
            metrics.insert("pallet.all_slowed_time".into(), last_slowed);
        }
        // Speed just before contact (or the end), over the robots.
        let end_v = self.rec.lines[..n].iter().map(|l| {
            let m = l.iter().rposition(|&x| x > 0.0).unwrap_or(0);
            l.get(m).copied().unwrap_or(0.0)
        });
        metrics.insert("pallet.speed_before_contact".into(), mean(end_v));
        let rows = (0..n)
            .map(|i| {
                format!(
                    "{},{},{},{}",
                    i + 1,
                    starts[i],
                    self.slowed_at[i].unwrap_or(Real::NAN),
                    self.swarm.xs()[i]
                )
            })
            .collect();
        let mut labels = agent_labels(n, "robot");
        labels.extend((1..=n).map(|i| format!("progress {i}")));
        let wall_x = self.wall_x;
        let mut wave = self.rec.wave(
            "pallet_speed",
            format!(
                "Pallet: {} robots, {} λ = {}",
                n,
                form_name(c.form),
                c.coupling
            ),
            "speed (m/s)",
            labels,
        );
        let progress_lines = wave.lines.split_off(n);
        let progress_wave = Wave {
            name: "pallet_progress".into(),
            title: "Pallet: distance travelled by each robot".into(),
            y_label: "x − x_start (m)".into(),
            x_label: String::new(),
            t: wave.t.clone(),
            lines: progress_lines,
        };
        HeartbeatRecord {
            extra_files: vec![("pallet_steps.csv".into(), self.steps.into_bytes())],
            metrics,
            table: ("robot,start_time,slowed_time,final_x".into(), rows),
            waves: vec![wave, progress_wave],
            sweep: Vec::new(),
            natural_mean: mean(free.iter().copied()),
            info: serde_json::json!({
                "experiment": "pallet",
                "wall_x": wall_x,
            }),
        }
    }
}

pub(super) fn pallet(c: &HeartbeatConfig, streams: &SeedStreams) -> Made {
    let free = natural(c);
    let mut net = network(c, c.form, 0.0, &c.x0)?;
    with_channel(&mut net, c, streams, "pallet");
    let mut carry = Carry::new(c, &free, &net);
    let _ = measure(&mut net, c.dt, c.duration, c.window, &mut |net| {
        carry.step(net)
    });
    Ok(carry.finish(&free))
}
