//! `experiment = "entrainment"`: one network measured — the cases of
//! `reference/heartbeat.md` and the seed's Figs. 3, 9 and 11 (leader,
//! leaving and rejoining agents).

use super::*;
use armyant_heartbeat::nodes::{NODE_NAMES, NodePeaks};

pub(super) fn entrainment(c: &HeartbeatConfig, streams: &SeedStreams) -> Made {
    let n = c.omega2.len();
    let free = natural(c);
    let start_lambda = if c.couple_at > 0.0 { 0.0 } else { c.coupling };
    let mut net = network(c, c.form, start_lambda, &c.x0)?;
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
    // Node amplitudes between events (coupling on, a leader, leaving,
    // rejoining), each over the second half of its span (issue 15: the
    // seed's Fig. 3 notes "the change in amplitude due to decoupling").
    let mut events: Vec<Real> = vec![0.0, c.duration];
    if c.couple_at > 0.0 {
        events.push(c.couple_at);
    }
    if c.leader.is_some() && c.leader_at > 0.0 {
        events.push(c.leader_at);
    }
    if c.leave_agent.is_some() {
        events.push(c.leave_at);
        events.extend(c.join_at);
    }
    events.retain(|&e| (0.0..=c.duration).contains(&e));
    events.sort_by(Real::total_cmp);
    events.dedup();
    let spans: Vec<(Real, Real)> = events
        .windows(2)
        .map(|w| (0.5 * (w[0] + w[1]), w[1]))
        .collect();
    let mut seg_cross: Vec<entrain::Crossings> = spans
        .iter()
        .map(|&w| entrain::Crossings::new(n, w))
        .collect();
    let mut seg_nodes: Vec<NodePeaks> = spans.iter().map(|&w| NodePeaks::new(n, w)).collect();
    let mut seg_prev = net.x().to_vec();
    let m = measure(&mut net, c.dt, c.duration, c.window, &mut |net| {
        let t = net.time();
        for (cr, nodes) in seg_cross.iter_mut().zip(seg_nodes.iter_mut()) {
            if nodes.covers(t) || nodes.covers(t - c.dt) {
                cr.observe(t - c.dt, c.dt, &seg_prev, net.x());
                nodes.observe(net);
            }
        }
        seg_prev.copy_from_slice(net.x());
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
        m.amplitude = mean(live.iter().map(|&i| m.peaks[i]));
    }
    let natural_mean = mean(free.iter().copied());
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
    let mut node_rows = Vec::new();
    for (k, ((span, cr), nodes)) in spans.iter().zip(&seg_cross).zip(&seg_nodes).enumerate() {
        let omegas = cr.omegas();
        // Agents oscillating in the span (a failed heartbeat rests).
        let agents: Vec<usize> = (0..n).filter(|&i| omegas[i].is_finite()).collect();
        if agents.is_empty() {
            continue;
        }
        let a = nodes.amplitudes(&agents, &omegas);
        metrics.insert(format!("segment.{k}.from"), span.0);
        metrics.insert(format!("segment.{k}.to"), span.1);
        metrics.insert(
            format!("segment.{k}.omega"),
            mean(agents.iter().map(|&i| omegas[i])),
        );
        for (node, v) in NODE_NAMES.iter().zip(a.values()) {
            metrics.insert(format!("segment.{k}.{node}"), v);
        }
        for i in (0..n).map(Some).chain([None]) {
            let (label, vals, w) = match i {
                Some(i) if agents.contains(&i) => (
                    (i + 1).to_string(),
                    nodes.amplitudes(&[i], &omegas).values(),
                    omegas[i],
                ),
                Some(_) => continue,
                None => (
                    "mean".to_string(),
                    a.values(),
                    mean(agents.iter().map(|&i| omegas[i])),
                ),
            };
            let vals: Vec<String> = vals.iter().map(|v| v.to_string()).collect();
            node_rows.push(format!(
                "{k},{},{},{label},{w},{}",
                span.0,
                span.1,
                vals.join(",")
            ));
        }
    }
    let nodes_csv = format!(
        "segment,from,to,agent,omega,{}\n{}",
        NODE_NAMES.join(","),
        node_rows
            .iter()
            .map(|r| format!("{r}\n"))
            .collect::<String>()
    );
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
    Ok(HeartbeatRecord {
        extra_files: vec![("nodes.csv".into(), nodes_csv.into_bytes())],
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
    })
}
