//! The `[heartbeat]` family's run (SPEC §6): entrainment, the coupling
//! sweep, global speed control and load-error detection.
//!
//! Randomness: `SeedStreams::new(seed)` → child `sweep`, stream `start-<k>`
//! (the k-th random start of a sweep, the same for every coupling and
//! form), and child `channel`, stream `<run>` (channel noise and dropouts of
//! that run). Sweep points run on the pool and are collected in order, so
//! results do not depend on the number of threads.

use crate::result::Recorded;
use crate::run::{ExperimentError, RunOptions, in_pool, run_seed};
use armyant_core::{Real, SeedStreams};
use armyant_heartbeat::run::{Measurement, measure};
use armyant_heartbeat::speed::SpeedConverter;
use armyant_heartbeat::{CouplingForm, Network, NetworkParams, Topology, entrain, load};
use armyant_plot::{LearningCurve, PlotError, Series, learning_curve};
use armyant_scenario::Scenario;
use armyant_scenario::family::heartbeat::{Experiment, HeartbeatConfig, form_name};
use rand::Rng as _;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Points kept per recorded waveform: enough to draw a few hundred cycles
/// smoothly, small enough for a CSV a reader can open.
const WAVE_POINTS: usize = 6000;
/// Length of the zoomed waveform at the end of a run: about five cycles at
/// ω ≈ 1.1, so phases can be read off (the seed's Figs. 9 and 11 show a few
/// cycles).
const ZOOM: Real = 30.0;
/// Relative jump between neighbouring sweep points taken as a change of
/// branch (not drawn as a line): the branches of `reference/heartbeat.md`
/// differ by 30% or more, a branch changes by under 10% per 0.1 of coupling.
const BRANCH_JUMP: Real = 0.15;
/// Span of a random sweep start: positions drawn uniformly in [−2, 2], the
/// range of the μ = 1 limit cycle.
const RANDOM_START_SPAN: Real = 2.0;

/// A recorded time series: one column per named line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Wave {
    /// File stem (`waveforms`, `speed`, `errors_ring`, …).
    pub name: String,
    /// Figure title.
    pub title: String,
    /// Y-axis label.
    pub y_label: String,
    /// Sample times.
    pub t: Vec<Real>,
    /// `(label, values)` per line.
    pub lines: Vec<(String, Vec<Real>)>,
}

/// One point of a coupling sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// Coupling form.
    pub form: CouplingForm,
    /// Start label (`x0`, `start-2`, `random-1`, …).
    pub start: String,
    /// Coupling λ.
    pub coupling: Real,
    /// What the window showed.
    pub measurement: Measurement,
    /// Whether it locked.
    pub locked: bool,
}

/// What a `[heartbeat]` run recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HeartbeatRecord {
    /// Summary metrics.
    pub metrics: BTreeMap<String, Real>,
    /// `metrics.csv`: header and rows.
    pub table: (String, Vec<String>),
    /// Time series (CSV and plots).
    pub waves: Vec<Wave>,
    /// Sweep points (`coupling-sweep` only).
    pub sweep: Vec<SweepRow>,
    /// Mean natural frequency of the oscillators (sweep ratio denominator).
    pub natural_mean: Real,
    /// The scenario's form and the info to print.
    pub info: serde_json::Value,
    /// More data files, `(name, contents)`: the pallet's `pallet_steps.csv`
    /// (for the replay).
    pub extra_files: Vec<(String, Vec<u8>)>,
}

/// Runs a `[heartbeat]` scenario.
pub fn run(
    scenario: &Scenario,
    config: &HeartbeatConfig,
    opts: &RunOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<HeartbeatRecord, ExperimentError> {
    let seed = run_seed(scenario, opts);
    let streams = SeedStreams::new(seed);
    let record = match config.experiment {
        Experiment::Entrainment => entrainment(config, &streams),
        Experiment::CouplingSweep => in_pool(opts.threads, || Ok(sweep(config, &streams)))?,
        Experiment::SpeedControl => speed_control(config, &streams),
        Experiment::LoadError => load_error(config, &streams),
        Experiment::Pallet => pallet(config, &streams),
    };
    progress(scenario.seeds, scenario.seeds);
    Ok(record)
}

fn topology(ring: bool, lambda: Real) -> Topology {
    if ring {
        Topology::Ring { lambda }
    } else {
        Topology::Full { lambda }
    }
}

fn network(c: &HeartbeatConfig, form: CouplingForm, lambda: Real, x0: &[Real]) -> Network {
    let mut p = NetworkParams::new(c.omega2.clone(), topology(c.ring, lambda), form);
    p.mu = vec![c.mu; c.omega2.len()];
    Network::new(p, x0).expect("validated: one x0 per oscillator")
}

fn with_channel(net: &mut Network, c: &HeartbeatConfig, streams: &SeedStreams, run: &str) {
    if let Some(ch) = c.channel {
        net.set_channel(Some(ch), c.dt, Some(streams.child("channel").stream(run)));
    }
}

/// Natural (uncoupled) frequency of every oscillator over the window.
fn natural(c: &HeartbeatConfig) -> Vec<Real> {
    c.omega2
        .iter()
        .map(|&w2| {
            let mut p = NetworkParams::new(vec![w2], Topology::Full { lambda: 0.0 }, c.form);
            p.mu = vec![c.mu];
            let mut net = Network::new(p, &[1.0]).expect("one oscillator");
            measure(&mut net, c.dt, c.duration, c.window, &mut |_| {}).omegas[0]
        })
        .collect()
}

fn mean(xs: &[Real]) -> Real {
    xs.iter().sum::<Real>() / xs.len().max(1) as Real
}

/// Records every `stride`-th step of chosen signals.
struct Recorder {
    stride: usize,
    k: usize,
    t: Vec<Real>,
    lines: Vec<Vec<Real>>,
}

impl Recorder {
    fn new(c: &HeartbeatConfig, lines: usize) -> Self {
        let steps = (c.duration / c.dt).round() as usize;
        Self {
            stride: (steps / WAVE_POINTS).max(1),
            k: 0,
            t: Vec::new(),
            lines: vec![Vec::new(); lines],
        }
    }

    fn push(&mut self, t: Real, values: impl IntoIterator<Item = Real>) {
        if self.k.is_multiple_of(self.stride) {
            self.t.push(t);
            for (line, v) in self.lines.iter_mut().zip(values) {
                line.push(v);
            }
        }
        self.k += 1;
    }

    fn wave(self, name: &str, title: String, y_label: &str, labels: Vec<String>) -> Wave {
        Wave {
            name: name.into(),
            title,
            y_label: y_label.into(),
            t: self.t,
            lines: labels.into_iter().zip(self.lines).collect(),
        }
    }
}

fn agent_labels(n: usize, prefix: &str) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix} {i}")).collect()
}

fn entrainment(c: &HeartbeatConfig, streams: &SeedStreams) -> HeartbeatRecord {
    let n = c.omega2.len();
    let free = natural(c);
    let start_lambda = if c.couple_at > 0.0 { 0.0 } else { c.coupling };
    let mut net = network(c, c.form, start_lambda, &c.x0);
    with_channel(&mut net, c, streams, "entrainment");
    let mut coupled = c.couple_at <= 0.0;
    let mut led = false;
    if let Some(k) = c.leader
        && c.leader_at <= 0.0
    {
        net.set_listening(k, 0.0);
        led = true;
    }
    let mut rec = Recorder::new(c, n);
    rec.push(0.0, net.x().to_vec());
    let (mut left, mut joined) = (false, false);
    let mut zoom = Recorder {
        stride: 1,
        k: 0,
        t: Vec::new(),
        lines: vec![Vec::new(); n],
    };
    let half = 0.5 * c.dt;
    let m = measure(&mut net, c.dt, c.duration, c.window, &mut |net| {
        let t = net.time();
        if t > c.duration - ZOOM - half {
            zoom.push(t, net.x().to_vec());
        }
        if !coupled && t >= c.couple_at - half {
            net.set_topology(topology(c.ring, c.coupling));
            coupled = true;
        }
        if let Some(k) = c.leader
            && !led
            && t >= c.leader_at - half
        {
            net.set_listening(k, 0.0);
            led = true;
        }
        if let Some(k) = c.leave_agent {
            if !left && t >= c.leave_at - half {
                net.set_active(k, false);
                left = true;
            }
            if let Some(j) = c.join_at
                && left
                && !joined
                && t >= j - half
            {
                // A returning heartbeat restarts from a kick.
                net.set_active(k, true);
                let mut x = net.x().to_vec();
                x[k] = 1.0;
                net.set_state(&x, None);
                joined = true;
            }
        }
        rec.push(t, net.x().to_vec());
    });
    // Agents silent at the end are out of the network: measure the others.
    let live: Vec<usize> = (0..n).filter(|&i| net.is_active(i)).collect();
    let mut m = m;
    let live_omegas: Vec<Real> = live.iter().map(|&i| m.omegas[i]).collect();
    let locked = !m.diverged && entrain::locked(&live_omegas, c.lock_tolerance);
    m.omegas = live_omegas.clone();
    if !m.diverged {
        m.amplitude = mean(&live.iter().map(|&i| m.peaks[i]).collect::<Vec<_>>());
    }
    let natural_mean = mean(&free);
    let mut metrics = BTreeMap::new();
    metrics.insert("network.locked".into(), Real::from(u8::from(locked)));
    metrics.insert("network.diverged".into(), Real::from(u8::from(m.diverged)));
    metrics.insert("network.omega".into(), m.mean_omega());
    metrics.insert("network.omega_ratio".into(), m.mean_omega() / natural_mean);
    metrics.insert("network.amplitude".into(), m.amplitude);
    metrics.insert("network.natural_omega".into(), natural_mean);
    metrics.insert("network.active".into(), live.len() as Real);
    if let Some(k) = c.leader
        && let Some(pos) = live.iter().position(|&i| i == k)
    {
        metrics.insert("leader.omega".into(), m.omegas[pos]);
        metrics.insert("leader.natural_omega".into(), free[k]);
    }
    if n >= 2
        && let Some(p) = entrain::phase_difference(&m.crossings[0], &m.crossings[1])
    {
        metrics.insert("network.phase_1_2".into(), p);
    }
    let rows = (0..n)
        .map(|i| {
            let w = live
                .iter()
                .position(|&j| j == i)
                .map_or(Real::NAN, |p| m.omegas[p]);
            format!("{},{},{},{}", i + 1, w, free[i], m.amplitude)
        })
        .collect();
    let mut title = format!(
        "{} oscillators, {} {} λ = {}",
        n,
        form_name(c.form),
        if c.ring { "ring" } else { "full" },
        c.coupling
    );
    if let Some(k) = c.leader {
        let _ = write!(title, ", leader {} at {}", k + 1, c.leader_at);
    }
    if c.couple_at > 0.0 {
        let _ = write!(title, ", on at {}", c.couple_at);
    }
    if let Some(k) = c.leave_agent {
        let _ = write!(title, ", {} leaves at {}", k + 1, c.leave_at);
        if let Some(j) = c.join_at {
            let _ = write!(title, ", back at {j}");
        }
    }
    HeartbeatRecord {
        extra_files: Vec::new(),
        metrics,
        table: ("agent,omega,natural_omega,network_amplitude".into(), rows),
        waves: vec![
            rec.wave(
                "waveforms",
                title.clone(),
                "x",
                agent_labels(n, "oscillator"),
            ),
            zoom.wave(
                "waveforms_end",
                format!(
                    "{n} oscillators, {} λ = {}: last {ZOOM} time units",
                    form_name(c.form),
                    c.coupling
                ),
                "x",
                agent_labels(n, "oscillator"),
            ),
        ],
        sweep: Vec::new(),
        natural_mean,
        info: serde_json::json!({ "experiment": "entrainment", "form": form_name(c.form) }),
    }
}

fn sweep(c: &HeartbeatConfig, streams: &SeedStreams) -> HeartbeatRecord {
    let n = c.omega2.len();
    let free = natural(c);
    let natural_mean = mean(&free);
    let mut starts: Vec<(String, Vec<Real>)> = c
        .starts
        .iter()
        .enumerate()
        .map(|(k, s)| {
            (
                if k == 0 {
                    "x0".to_string()
                } else {
                    format!("start-{}", k + 1)
                },
                s.clone(),
            )
        })
        .collect();
    let child = streams.child("sweep");
    for k in 0..c.random_starts {
        let mut rng = child.stream(&format!("start-{k}"));
        let s: Vec<Real> = (0..n)
            .map(|_| rng.random_range(-RANDOM_START_SPAN..=RANDOM_START_SPAN))
            .collect();
        starts.push((format!("random-{}", k + 1), s));
    }
    let jobs: Vec<(CouplingForm, usize, Real)> = c
        .forms
        .iter()
        .flat_map(|&f| (0..starts.len()).flat_map(move |s| c.sweep.iter().map(move |&l| (f, s, l))))
        .collect();
    let rows: Vec<SweepRow> = jobs
        .par_iter()
        .map(|&(form, s, lambda)| {
            let mut net = network(c, form, lambda, &starts[s].1);
            with_channel(
                &mut net,
                c,
                streams,
                &format!("{}/{}/{lambda}", form_name(form), starts[s].0),
            );
            let m = measure(&mut net, c.dt, c.duration, c.window, &mut |_| {});
            let locked = m.locked(c.lock_tolerance);
            SweepRow {
                form,
                start: starts[s].0.clone(),
                coupling: lambda,
                measurement: m,
                locked,
            }
        })
        .collect();
    let mut metrics = BTreeMap::new();
    let mut table = Vec::new();
    for r in &rows {
        let w = r.measurement.mean_omega();
        table.push(format!(
            "{},{},{},{},{},{},{},{}",
            form_name(r.form),
            r.start,
            r.coupling,
            u8::from(r.locked),
            u8::from(r.measurement.diverged),
            w,
            w / natural_mean,
            r.measurement.amplitude
        ));
    }
    // The headline: the first start (x0) with the scenario's form.
    let first: Vec<&SweepRow> = rows
        .iter()
        .filter(|r| r.form == c.form && r.start == "x0")
        .collect();
    let locked_ratios: Vec<(Real, Real)> = first
        .iter()
        .filter(|r| r.locked)
        .map(|r| (r.coupling, r.measurement.mean_omega() / natural_mean))
        .collect();
    metrics.insert(
        "sweep.locked_fraction".into(),
        first.iter().filter(|r| r.locked).count() as Real / first.len().max(1) as Real,
    );
    metrics.insert(
        "sweep.diverged".into(),
        first.iter().filter(|r| r.measurement.diverged).count() as Real,
    );
    if let (Some(lo), Some(hi)) = (locked_ratios.first(), locked_ratios.last()) {
        metrics.insert("sweep.ratio_at_lowest_lock".into(), lo.1);
        metrics.insert("sweep.ratio_at_highest_lock".into(), hi.1);
        if locked_ratios.len() >= 2 {
            let (sx, sy) = locked_ratios
                .iter()
                .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
            let k = locked_ratios.len() as Real;
            let (mx, my) = (sx / k, sy / k);
            let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
            for p in &locked_ratios {
                sxy += (p.0 - mx) * (p.1 - my);
                sxx += (p.0 - mx) * (p.0 - mx);
                syy += (p.1 - my) * (p.1 - my);
            }
            metrics.insert("sweep.ratio_slope".into(), sxy / sxx);
            if syy > 0.0 {
                metrics.insert("sweep.ratio_linearity_r2".into(), sxy * sxy / (sxx * syy));
            }
        }
    }
    // Distinct locked branches over all starts at each coupling: 2+ = multistable.
    let mut branches = 0usize;
    for &l in &c.sweep {
        let mut ws: Vec<Real> = rows
            .iter()
            .filter(|r| r.form == c.form && r.coupling == l && r.locked)
            .map(|r| r.measurement.mean_omega())
            .collect();
        ws.sort_by(Real::total_cmp);
        ws.dedup_by(|a, b| (*a - *b).abs() < 1e-3 * b.abs());
        branches = branches.max(ws.len());
    }
    metrics.insert("sweep.max_branches".into(), branches as Real);
    metrics.insert("network.natural_omega".into(), natural_mean);
    HeartbeatRecord {
        extra_files: Vec::new(),
        metrics,
        table: (
            "form,start,coupling,locked,diverged,omega,omega_ratio,amplitude".into(),
            table,
        ),
        waves: Vec::new(),
        sweep: rows,
        natural_mean,
        info: serde_json::json!({
            "experiment": "coupling-sweep",
            "forms": c.forms.iter().map(|f| form_name(*f)).collect::<Vec<_>>(),
            "starts": starts.iter().map(|s| serde_json::json!({"name": s.0, "x0": s.1})).collect::<Vec<_>>(),
        }),
    }
}

/// The latest cycle frequency of every agent, from live zero crossings.
struct LiveFrequency {
    prev: Vec<Real>,
    last: Vec<Option<Real>>,
    omega: Vec<Real>,
    cycles: Vec<usize>,
}

impl LiveFrequency {
    fn new(x: &[Real]) -> Self {
        Self {
            prev: x.to_vec(),
            last: vec![None; x.len()],
            omega: vec![0.0; x.len()],
            cycles: vec![0; x.len()],
        }
    }

    fn update(&mut self, t: Real, dt: Real, x: &[Real]) {
        for (i, &b) in x.iter().enumerate() {
            let a = self.prev[i];
            if a < 0.0 && b >= 0.0 {
                let tc = t - dt + dt * (-a) / (b - a);
                if let Some(tp) = self.last[i] {
                    self.omega[i] = std::f64::consts::TAU / (tc - tp);
                }
                self.last[i] = Some(tc);
                self.cycles[i] += 1;
            }
            self.prev[i] = b;
        }
    }
}

fn speed_control(c: &HeartbeatConfig, streams: &SeedStreams) -> HeartbeatRecord {
    let n = c.omega2.len();
    let free = natural(c);
    let conv = SpeedConverter::above_free(&free, c.trip_margin, c.speed_gain);
    // Coupling switches on at `couple_at` (default a third of the run).
    let on_at = if c.couple_at > 0.0 {
        c.couple_at
    } else {
        c.duration / 3.0
    };
    let mut net = network(c, c.form, 0.0, &c.x0);
    with_channel(&mut net, c, streams, "speed-control");
    let mut live = LiveFrequency::new(net.x());
    let mut rec = Recorder::new(c, n);
    let (mut coupled, mut slowed) = (false, false);
    let half = 0.5 * c.dt;
    // Mean speed over the last quarter of each phase (free, coupled, slowed).
    let phases = [(0.0, on_at), (on_at, c.slow_at), (c.slow_at, c.duration)];
    let mut sums = [(0.0, 0usize); 3];
    let _ = measure(&mut net, c.dt, c.duration, c.window, &mut |net| {
        let t = net.time();
        live.update(t, c.dt, net.x());
        if !coupled && t >= on_at - half {
            net.set_topology(topology(c.ring, c.coupling));
            coupled = true;
        }
        if let Some(k) = c.slow_agent
            && !slowed
            && t >= c.slow_at - half
        {
            net.set_listening(k, c.slow_listening);
            slowed = true;
        }
        let speeds: Vec<Real> = live.omega.iter().map(|&w| conv.speed(w)).collect();
        for (p, &(a, b)) in phases.iter().enumerate() {
            if t > b - 0.25 * (b - a) && t <= b {
                sums[p].0 += mean(&speeds);
                sums[p].1 += 1;
            }
        }
        rec.push(t, speeds);
    });
    let avg = |p: usize| {
        if sums[p].1 > 0 {
            sums[p].0 / sums[p].1 as Real
        } else {
            Real::NAN
        }
    };
    let mut metrics = BTreeMap::new();
    metrics.insert("speed.before".into(), avg(0));
    metrics.insert("speed.after".into(), avg(1));
    if c.slow_agent.is_some() {
        metrics.insert("speed.slowed".into(), avg(2));
    }
    metrics.insert("speed.trip_omega".into(), conv.trip);
    let last: Vec<Real> = rec
        .lines
        .iter()
        .map(|l| *l.last().unwrap_or(&0.0))
        .collect();
    let spread = last.iter().copied().fold(Real::NEG_INFINITY, Real::max)
        - last.iter().copied().fold(Real::INFINITY, Real::min);
    metrics.insert("speed.final_spread".into(), spread);
    let rows = (0..n)
        .map(|i| format!("{},{},{}", i + 1, free[i], last[i]))
        .collect();
    let title = format!(
        "Speed: {} λ = {} on at t = {on_at}{}",
        form_name(c.form),
        c.coupling,
        c.slow_agent.map_or(String::new(), |k| format!(
            ", agent {} ×{} at {}",
            k + 1,
            c.slow_listening,
            c.slow_at
        ))
    );
    HeartbeatRecord {
        extra_files: Vec::new(),
        metrics,
        table: ("agent,natural_omega,final_speed".into(), rows),
        waves: vec![rec.wave("speed", title, "speed command", agent_labels(n, "agent"))],
        sweep: Vec::new(),
        natural_mean: mean(&free),
        info: serde_json::json!({ "experiment": "speed-control", "trip": conv.trip, "gain": conv.gain }),
    }
}

/// One topology of the load experiment: fault-free and faulty runs.
struct LoadRun {
    detectors: usize,
    threshold: Real,
    error: Real,
    time_to_lock: Real,
    peaks: Vec<Real>,
    wave: Wave,
}

fn load_run(c: &HeartbeatConfig, ring: bool, lambda: Real, streams: &SeedStreams) -> LoadRun {
    let n = c.omega2.len();
    let name = if ring { "ring" } else { "full" };
    let go = |faulty: bool, rec: Option<&mut Recorder>| {
        let mut cc = c.clone();
        cc.ring = ring;
        let mut net = network(&cc, c.form, lambda, &c.x0);
        with_channel(&mut net, c, streams, &format!("load/{name}/{faulty}"));
        for i in 0..n {
            let f = if faulty && i == c.fault_agent {
                c.fault_force
            } else {
                c.forces[i]
            };
            net.set_gain(i, load::gain_from_force(f));
        }
        let mut peak_e = vec![0.0; n];
        let mut peak_y: Real = 0.0;
        let mut rec = rec;
        let m = measure(&mut net, c.dt, c.duration, (0.0, c.duration), &mut |net| {
            let y: Vec<Real> = (0..n).map(|i| net.broadcast(i)).collect();
            let e = load::error_signals(&y, ring);
            let t = net.time();
            if t >= c.window.0 && t <= c.window.1 {
                for i in 0..n {
                    peak_e[i] = Real::max(peak_e[i], e[i].abs());
                    peak_y = peak_y.max(y[i].abs());
                }
            }
            if let Some(r) = rec.as_deref_mut() {
                r.push(t, e);
            }
        });
        (m, peak_e, peak_y)
    };
    let (_, base_e, base_y) = go(false, None);
    let mut rec = Recorder::new(c, n);
    let (m, peaks, _) = go(true, Some(&mut rec));
    let threshold = base_e.iter().copied().fold(0.0, Real::max) + c.margin * base_y;
    let detectors = peaks.iter().filter(|&&p| p > threshold).count();
    let time_to_lock = entrain::time_to_lock(&m.crossings, c.lock_tolerance).unwrap_or(Real::NAN);
    let title = format!(
        "Errors, {name} λ = {lambda}, agent {} gain {:.2}: {detectors} detect",
        c.fault_agent + 1,
        load::gain_from_force(c.fault_force)
    );
    LoadRun {
        detectors,
        threshold,
        error: mean(&peaks),
        time_to_lock,
        wave: rec.wave(
            &format!("errors_{name}"),
            title,
            "e_i",
            agent_labels(n, "agent"),
        ),
        peaks,
    }
}

fn load_error(c: &HeartbeatConfig, streams: &SeedStreams) -> HeartbeatRecord {
    let ring = load_run(c, true, c.ring_coupling, streams);
    let full = load_run(c, false, c.full_coupling, streams);
    let mut metrics = BTreeMap::new();
    let mut rows = Vec::new();
    for (name, r) in [("ring", &ring), ("full", &full)] {
        metrics.insert(format!("{name}.detectors"), r.detectors as Real);
        metrics.insert(format!("{name}.time_to_lock"), r.time_to_lock);
        metrics.insert(format!("{name}.error"), r.error);
        metrics.insert(format!("{name}.threshold"), r.threshold);
        for (i, p) in r.peaks.iter().enumerate() {
            rows.push(format!(
                "{name},{},{p},{},{}",
                i + 1,
                r.threshold,
                u8::from(*p > r.threshold)
            ));
        }
    }
    HeartbeatRecord {
        extra_files: Vec::new(),
        metrics,
        table: ("topology,agent,peak_error,threshold,flagged".into(), rows),
        waves: vec![ring.wave, full.wave],
        sweep: Vec::new(),
        natural_mean: Real::NAN,
        info: serde_json::json!({ "experiment": "load-error" }),
    }
}

/// Metres per second of ground speed per unit of speed command: puts the
/// entrained command (≈ 16) at ≈ 0.16 m/s, a small robot's carrying pace.
const METRES_PER_COMMAND: Real = 0.01;
/// Robot radius and half track (m), a small Army Ant.
pub const ROBOT_RADIUS: Real = 0.1;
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
pub fn pallet_wall(c: &HeartbeatConfig) -> armyant_sim::Shape {
    armyant_sim::Shape::Rect {
        x: c.obstacle_distance + 0.5,
        y: 0.0,
        half_width: 0.5,
        half_height: 3.0,
        angle: 0.0,
    }
}

fn pallet(c: &HeartbeatConfig, streams: &SeedStreams) -> HeartbeatRecord {
    use armyant_sim::{Pose, Swarm, World};
    let n = c.omega2.len();
    let free = natural(c);
    let conv = SpeedConverter::above_free(&free, c.trip_margin, c.speed_gain);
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
    let mut swarm = Swarm::new(&poses, ROBOT_RADIUS, HALF_TRACK).expect("valid robots");
    let wall_x = c.obstacle_distance + 0.5;
    let wall = pallet_wall(c);
    let world = World::new(vec![wall]).expect("one wall");
    // The front row sees ahead.
    let front_x = |sw: &Swarm| sw.xs().iter().copied().fold(Real::NEG_INFINITY, Real::max);
    let mut net = network(c, c.form, 0.0, &c.x0);
    with_channel(&mut net, c, streams, "pallet");
    let mut live = LiveFrequency::new(net.x());
    let mut rec = Recorder::new(c, 2 * n);
    let (mut coupled, mut detect_at, mut contact_at) = (false, None::<Real>, None::<Real>);
    let mut start_at: Vec<Option<Real>> = vec![None; n];
    let mut slowed_at: Vec<Option<Real>> = vec![None; n];
    let mut cruise = (0.0, 0usize);
    let mut max_spread: Real = 0.0;
    let (mut moving, mut above, mut seen) = (vec![false; n], vec![0usize; n], vec![0usize; n]);
    let mut sum_prev: Real = 0.0;
    let half = 0.5 * c.dt;
    // Replay (issue 17): every robot's pose and speed at the waves' times.
    let mut steps = String::from("robot,rep,trial,step,t,x,y,theta,v,sight_m\n");
    let _ = measure(&mut net, c.dt, c.duration, c.window, &mut |net| {
        let t = net.time();
        live.update(t, c.dt, net.x());
        if !coupled && t >= on_at - half {
            net.set_topology(topology(c.ring, c.coupling));
            coupled = true;
        }
        let cmd: Vec<Real> = live.omega.iter().map(|&w| conv.speed(w)).collect();
        // The heartbeat as a trigger: a robot whose own frequency has stayed
        // above the trip point for START_CYCLES cycles starts on the next
        // upward crossing of the broadcast sum, which every robot hears
        // alike — so robots ready in the same cycle start at the same step.
        let sum: Real = (0..n).map(|j| net.broadcast(j)).sum();
        let sum_up = sum_prev < 0.0 && sum >= 0.0;
        sum_prev = sum;
        for i in 0..n {
            if live.cycles[i] != seen[i] {
                seen[i] = live.cycles[i];
                above[i] = if live.omega[i] > conv.trip {
                    above[i] + 1
                } else {
                    0
                };
            }
            if !moving[i] && above[i] >= START_CYCLES && sum_up {
                moving[i] = true;
            }
        }
        let stopped = contact_at.is_some();
        let v: Vec<Real> = (0..n)
            .map(|i| {
                if stopped || !moving[i] {
                    0.0
                } else {
                    cmd[i] * METRES_PER_COMMAND
                }
            })
            .collect();
        if !stopped && swarm.step_differential(&world, &v, &v, c.dt) > 0 {
            contact_at = Some(t);
        }
        if !stopped && front_x(&swarm) + ROBOT_RADIUS >= wall_x - 0.5 - 0.02 {
            contact_at.get_or_insert(t);
        }
        for i in 0..n {
            if v[i] > 0.0 && start_at[i].is_none() {
                start_at[i] = Some(t);
            }
        }
        // The front robots look ahead; one that sees the wall listens less.
        if detect_at.is_none() {
            for i in (0..n).filter(|&i| i < 2) {
                let p = swarm.pose(i).expect("robot exists");
                if world.cast_ray(p.x, p.y, p.theta, c.sight).is_some() {
                    detect_at = Some(t);
                    net.set_listening(i, c.slow_listening);
                    break;
                }
            }
        }
        let mean_v = mean(&v);
        if detect_at.is_none() && coupled && t > on_at + 0.5 * (c.duration - on_at) * 0.2 {
            cruise.0 += mean_v;
            cruise.1 += 1;
        }
        let cruise_v = if cruise.1 > 0 {
            cruise.0 / cruise.1 as Real
        } else {
            0.0
        };
        if detect_at.is_some() && contact_at.is_none() {
            for i in 0..n {
                if slowed_at[i].is_none() && v[i] < SLOWED * cruise_v {
                    slowed_at[i] = Some(t);
                }
            }
        }
        // Formation error: spread of the robots' progress along the carry.
        let dx: Vec<Real> = (0..n).map(|i| swarm.xs()[i] - poses[i].x).collect();
        let spread = dx.iter().copied().fold(Real::NEG_INFINITY, Real::max)
            - dx.iter().copied().fold(Real::INFINITY, Real::min);
        max_spread = max_spread.max(spread);
        if rec.k.is_multiple_of(rec.stride) {
            let k = rec.k / rec.stride;
            for (i, vi) in v.iter().enumerate() {
                let p = swarm.pose(i).expect("robot exists");
                // The front robots' forward sight: the wall's distance when within `sight`.
                let sight = (i < 2)
                    .then(|| world.cast_ray(p.x, p.y, p.theta, c.sight))
                    .flatten()
                    .map(|d| d.to_string())
                    .unwrap_or_default();
                let _ = writeln!(
                    steps,
                    "robot-{},0,0,{k},{t},{},{},{},{vi},{sight}",
                    i + 1,
                    p.x,
                    p.y,
                    p.theta
                );
            }
        }
        rec.push(t, v.iter().copied().chain(dx.iter().copied()));
    });
    let cruise_v = if cruise.1 > 0 {
        cruise.0 / cruise.1 as Real
    } else {
        Real::NAN
    };
    let starts: Vec<Real> = start_at.iter().map(|s| s.unwrap_or(Real::NAN)).collect();
    let start_spread = starts.iter().copied().fold(Real::NEG_INFINITY, Real::max)
        - starts.iter().copied().fold(Real::INFINITY, Real::min);
    let all_slowed = slowed_at.iter().all(|s| s.is_some());
    let last_slowed = slowed_at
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
    metrics.insert("pallet.max_spread".into(), max_spread);
    metrics.insert("pallet.detect_time".into(), detect_at.unwrap_or(Real::NAN));
    metrics.insert(
        "pallet.contact_time".into(),
        contact_at.unwrap_or(Real::NAN),
    );
    metrics.insert(
        "pallet.slowed_before_contact".into(),
        Real::from(u8::from(all_slowed)),
    );
    if all_slowed {
        metrics.insert("pallet.all_slowed_time".into(), last_slowed);
    }
    // Speed just before contact (or the end), over the robots.
    let end_v = rec.lines[..n].iter().map(|l| {
        let m = l.iter().rposition(|&x| x > 0.0).unwrap_or(0);
        l[m]
    });
    metrics.insert(
        "pallet.speed_before_contact".into(),
        mean(&end_v.collect::<Vec<_>>()),
    );
    let rows = (0..n)
        .map(|i| {
            format!(
                "{},{},{},{}",
                i + 1,
                starts[i],
                slowed_at[i].unwrap_or(Real::NAN),
                swarm.xs()[i]
            )
        })
        .collect();
    let mut labels = agent_labels(n, "robot");
    labels.extend((1..=n).map(|i| format!("progress {i}")));
    let mut wave = rec.wave(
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
        t: wave.t.clone(),
        lines: progress_lines,
    };
    HeartbeatRecord {
        extra_files: vec![("pallet_steps.csv".into(), steps.into_bytes())],
        metrics,
        table: ("robot,start_time,slowed_time,final_x".into(), rows),
        waves: vec![wave, progress_wave],
        sweep: Vec::new(),
        natural_mean: mean(&free),
        info: serde_json::json!({
            "experiment": "pallet",
            "wall_x": wall_x,
        }),
    }
}

fn wave_csv(w: &Wave) -> String {
    let mut s = String::from("t");
    for (label, _) in &w.lines {
        let _ = write!(s, ",{}", label.replace(' ', "_"));
    }
    s.push('\n');
    for (k, t) in w.t.iter().enumerate() {
        let _ = write!(s, "{t}");
        for (_, v) in &w.lines {
            let _ = write!(s, ",{}", v[k]);
        }
        s.push('\n');
    }
    s
}

impl Recorded for HeartbeatRecord {
    fn summary(&self) -> BTreeMap<String, Real> {
        self.metrics
            .iter()
            .filter(|(_, v)| v.is_finite())
            .map(|(k, v)| (k.clone(), *v))
            .collect()
    }

    fn metric_docs(&self) -> Vec<(&'static str, &'static str)> {
        vec![
            (
                "network.locked",
                "1 if every oscillator's ω over the window agrees to lock_tolerance",
            ),
            (
                "network.diverged",
                "1 if the state blew up or stopped oscillating beyond |x| = 5",
            ),
            (
                "network.omega",
                "mean ω over the window, rad per time unit (upward zero crossings)",
            ),
            (
                "network.omega_ratio",
                "network.omega / mean natural (uncoupled) ω",
            ),
            (
                "network.amplitude",
                "mean over oscillators of the peak |x| in the window",
            ),
            ("network.natural_omega", "mean natural (uncoupled) ω"),
            (
                "network.active",
                "oscillators still broadcasting at the end",
            ),
            (
                "network.phase_1_2",
                "phase of oscillator 2 behind oscillator 1, in cycles",
            ),
            ("leader.omega", "the leader's ω over the window"),
            ("leader.natural_omega", "the leader's natural ω"),
            (
                "sweep.locked_fraction",
                "fraction of sweep couplings that lock (start x0, the scenario's form)",
            ),
            ("sweep.diverged", "sweep couplings that diverge (start x0)"),
            (
                "sweep.ratio_slope",
                "least-squares slope of the ω ratio against coupling over the locked points",
            ),
            (
                "sweep.ratio_linearity_r2",
                "r² of that fit (1 = exactly linear)",
            ),
            (
                "sweep.ratio_at_lowest_lock",
                "ω ratio at the smallest locking coupling",
            ),
            (
                "sweep.ratio_at_highest_lock",
                "ω ratio at the largest locking coupling",
            ),
            (
                "sweep.max_branches",
                "most distinct locked frequencies at one coupling over all starts (2+ = multistable)",
            ),
            (
                "speed.before",
                "mean speed command before coupling switches on (0 = do nothing)",
            ),
            (
                "speed.after",
                "mean speed command once coupled (last quarter before the slow-down)",
            ),
            (
                "speed.slowed",
                "mean speed command after one agent lowered its coupling",
            ),
            ("speed.trip_omega", "the trip point, rad per time unit"),
            (
                "speed.final_spread",
                "largest minus smallest agent speed at the end",
            ),
            (
                "ring.detectors",
                "agents whose |e| passed the ring threshold (faulty run)",
            ),
            (
                "full.detectors",
                "agents whose |e| passed the full threshold (faulty run)",
            ),
            (
                "ring.time_to_lock",
                "time from which every agent's cycle period agrees to lock_tolerance (ring)",
            ),
            ("full.time_to_lock", "the same, full coupling"),
            (
                "ring.error",
                "mean over agents of the peak |e| in the window, faulty run (ring)",
            ),
            ("full.error", "the same, full coupling"),
            (
                "ring.threshold",
                "warning threshold: fault-free peak |e| + margin × heartbeat amplitude",
            ),
            ("full.threshold", "the same, full coupling"),
            (
                "pallet.start_time",
                "first time a robot moves (its heartbeat passed the trip point)",
            ),
            (
                "pallet.start_spread",
                "last robot's start minus the first's",
            ),
            (
                "pallet.cruise_speed",
                "mean robot speed (m/s) while carrying, before the obstacle is seen",
            ),
            (
                "pallet.max_spread",
                "largest difference in distance travelled between robots (m)",
            ),
            (
                "pallet.detect_time",
                "when a front robot's ray first saw the obstacle",
            ),
            (
                "pallet.contact_time",
                "when a robot reached the obstacle (NaN: never)",
            ),
            (
                "pallet.slowed_before_contact",
                "1 if every robot fell below 97% of cruise speed before contact",
            ),
            ("pallet.all_slowed_time", "when the last robot had slowed"),
            (
                "pallet.speed_before_contact",
                "mean robot speed (m/s) at its last moving step",
            ),
        ]
    }

    fn info(&self) -> serde_json::Value {
        self.info.clone()
    }

    fn files(&self) -> Vec<(String, Vec<u8>)> {
        let (header, rows) = &self.table;
        let mut csv = format!("{header}\n");
        for r in rows {
            csv.push_str(r);
            csv.push('\n');
        }
        let mut files = vec![("metrics.csv".to_string(), csv.into_bytes())];
        for w in &self.waves {
            files.push((format!("{}.csv", w.name), wave_csv(w).into_bytes()));
        }
        files.extend(self.extra_files.iter().cloned());
        files
    }

    fn render(&self, _scenario: &Scenario, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
        let mut out = Vec::new();
        for w in &self.waves {
            let fig = LearningCurve {
                title: w.title.clone(),
                x_label: "time".into(),
                y_label: w.y_label.clone(),
                series: w
                    .lines
                    .iter()
                    .map(|(label, v)| Series {
                        name: label.clone(),
                        x: w.t.clone(),
                        mean: v.clone(),
                        sd: None,
                    })
                    .collect(),
            };
            out.extend(learning_curve(&fig, dir, &w.name)?);
        }
        if !self.sweep.is_empty() {
            let mut keys: Vec<(CouplingForm, String)> = Vec::new();
            for r in &self.sweep {
                let k = (r.form, r.start.clone());
                if !keys.contains(&k) {
                    keys.push(k);
                }
            }
            let series = |f: &dyn Fn(&SweepRow) -> Real| -> Vec<Series> {
                keys.iter()
                    .map(|(form, start)| {
                        let rows: Vec<&SweepRow> = self
                            .sweep
                            .iter()
                            .filter(|r| r.form == *form && &r.start == start)
                            .collect();
                        // Unlocked or diverged points break the line, and so
                        // does a jump to another branch (> 15% between
                        // neighbouring couplings): branches are not joined.
                        let (mut x, mut y) = (Vec::new(), Vec::new());
                        let mut prev: Option<Real> = None;
                        for r in rows {
                            let v = if r.locked { f(r) } else { Real::NAN };
                            // Branches are told apart by frequency, for
                            // every plotted quantity.
                            let w = r.measurement.mean_omega();
                            if let Some(p) = prev
                                && v.is_finite()
                                && (w - p).abs() > BRANCH_JUMP * p.abs()
                            {
                                x.push(r.coupling);
                                y.push(Real::NAN);
                            }
                            x.push(r.coupling);
                            y.push(v);
                            prev = v.is_finite().then_some(w);
                        }
                        Series {
                            name: format!("{} from {start}", form_name(*form)),
                            x,
                            mean: y,
                            sd: None,
                        }
                    })
                    .collect()
            };
            let nm = self.natural_mean;
            let ratio = LearningCurve {
                title: "Entrained / mean natural frequency against coupling (gaps: no lock)".into(),
                x_label: "coupling λ".into(),
                y_label: "ω ratio".into(),
                series: series(&|r| r.measurement.mean_omega() / nm),
            };
            out.extend(learning_curve(&ratio, dir, "omega_ratio")?);
            let amp = LearningCurve {
                title: "Amplitude against coupling (locked points)".into(),
                x_label: "coupling λ".into(),
                y_label: "peak |x|".into(),
                series: series(&|r| r.measurement.amplitude),
            };
            out.extend(learning_curve(&amp, dir, "amplitude")?);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use armyant_scenario::Family;

    fn scenario(extra: &str) -> (Scenario, HeartbeatConfig) {
        let text = format!(
            "[scenario]\nname = \"t\"\nseeds = 1\n\n[heartbeat]\n{extra}\nduration = 120.0\nwindow = [60.0, 120.0]\n"
        );
        let s = crate::family::test_support::scenario(&text);
        let Family::Heartbeat(h) = s.family.clone() else {
            panic!("not heartbeat")
        };
        (s, h)
    }

    fn files(s: &Scenario, h: &HeartbeatConfig, threads: usize) -> Vec<(String, Vec<u8>)> {
        let opts = crate::family::test_support::opts(threads);
        run(s, h, &opts, &|_, _| {}).unwrap().files()
    }

    #[test]
    fn a_noisy_sweep_gives_the_same_bytes_whatever_the_thread_count() {
        let (s, h) = scenario(
            "experiment = \"coupling-sweep\"\nform = \"diffusive\"\nsweep = [0.3, 0.6]\nrandom_starts = 2\nchannel = { noise = 0.05, dropout = 0.05 }",
        );
        let one = files(&s, &h, 1);
        assert_eq!(one, files(&s, &h, 2));
        let csv = String::from_utf8(one[0].1.clone()).unwrap();
        assert_eq!(csv.lines().count(), 1 + 2 * 4, "{csv}");
    }

    #[test]
    fn pallet_robots_all_slow_down_before_they_reach_the_obstacle() {
        let (s, mut h) = scenario(
            "experiment = \"pallet\"\nform = \"subtractive\"\ncoupling = 0.3\nomega2 = [1.2, 1.3, 1.4, 1.25]\nx0 = [1.0, 0.0, 0.0, 0.0]\ncouple_at = 20.0\nslow_listening = 0.7\nobstacle_distance = 40.0",
        );
        h.duration = 400.0;
        h.window = (200.0, 400.0);
        let r = run(&s, &h, &RunOptions::default(), &|_, _| {}).unwrap();
        let m = &r.metrics;
        assert_eq!(m["pallet.slowed_before_contact"], 1.0, "{m:?}");
        assert!(
            m["pallet.all_slowed_time"] < m["pallet.contact_time"],
            "{m:?}"
        );
        assert!(
            m["pallet.start_time"] > 20.0,
            "nobody moves before coupling: {m:?}"
        );
    }

    #[test]
    fn a_failed_heartbeat_only_excludes_its_own_agent() {
        let (s, mut h) = scenario(
            "experiment = \"entrainment\"\nform = \"diffusive\"\ncoupling = 0.3\nleave_agent = 3\nleave_at = 150.0",
        );
        h.duration = 400.0;
        h.window = (300.0, 400.0);
        let r = run(&s, &h, &RunOptions::default(), &|_, _| {}).unwrap();
        assert_eq!(r.metrics["network.active"], 2.0, "{:?}", r.metrics);
        assert_eq!(r.metrics["network.locked"], 1.0, "{:?}", r.metrics);
    }

    #[test]
    fn the_speed_command_is_zero_until_coupling_switches_on() {
        let (s, h) = scenario(
            "experiment = \"speed-control\"\nform = \"diffusive\"\ncoupling = 0.5\nx0 = [1.0, 0.5, -0.5]\ncouple_at = 40.0\nslow_agent = 0",
        );
        let r = run(&s, &h, &RunOptions::default(), &|_, _| {}).unwrap();
        assert_eq!(r.metrics["speed.before"], 0.0);
        assert!(
            r.metrics["speed.after"] > 10.0 * r.metrics["speed.trip_omega"],
            "{:?}",
            r.metrics
        );
    }
}
