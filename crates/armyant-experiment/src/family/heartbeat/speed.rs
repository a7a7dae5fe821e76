//! `experiment = "speed-control"`: the global speed controller — the speed
//! step when coupling switches on, and one agent lowering its coupling
//! (the seed's Figs. 12–13, Tables II–III).

use super::*;

pub(super) fn speed_control(c: &HeartbeatConfig, streams: &SeedStreams) -> Made {
    let n = c.omega2.len();
    let free = natural(c);
    let conv = SpeedConverter::above_free(&free, c.trip_margin, c.speed_gain);
    // Coupling switches on at `couple_at` (default a third of the run).
    let on_at = if c.couple_at > 0.0 {
        c.couple_at
    } else {
        c.duration / 3.0
    };
    let mut net = network(c, c.form, 0.0, &c.x0)?;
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
                sums[p].0 += mean(speeds.iter().copied());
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
    Ok(HeartbeatRecord {
        extra_files: Vec::new(),
        metrics,
        table: ("agent,natural_omega,final_speed".into(), rows),
        waves: vec![rec.wave("speed", title, "speed command", agent_labels(n, "agent"))],
        sweep: Vec::new(),
        natural_mean: mean(free.iter().copied()),
        info: serde_json::json!({ "experiment": "speed-control", "trip": conv.trip, "gain": conv.gain }),
    })
}
