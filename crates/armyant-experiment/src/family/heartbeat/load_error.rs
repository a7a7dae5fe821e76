//! `experiment = "load-error"`: five agents, one gain changed, ring against
//! full coupling (the seed's Fig. 14, Table IV).

use super::*;

/// One topology of the load experiment: fault-free and faulty runs.
struct LoadRun {
    detectors: usize,
    threshold: Real,
    /// Largest fault-free peak |e| (the threshold at margin 0).
    base_error: Real,
    /// Fault-free peak |A x| (the scale of the margin).
    base_amplitude: Real,
    error: Real,
    time_to_lock: Real,
    peaks: Vec<Real>,
    wave: Wave,
}

fn load_run(
    c: &HeartbeatConfig,
    ring: bool,
    lambda: Real,
    streams: &SeedStreams,
) -> Result<LoadRun, ExperimentError> {
    let n = c.omega2.len();
    let name = if ring { "ring" } else { "full" };
    let go = |faulty: bool, rec: Option<&mut Recorder>| {
        let mut cc = c.clone();
        cc.ring = ring;
        let mut net = network(&cc, c.form, lambda, &c.x0)?;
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
        Ok::<_, ExperimentError>((m, peak_e, peak_y))
    };
    let (_, base_e, base_y) = go(false, None)?;
    let mut rec = Recorder::new(c, n);
    let (m, peaks, _) = go(true, Some(&mut rec))?;
    let base_error = base_e.iter().copied().fold(0.0, Real::max);
    let threshold = base_error + c.margin * base_y;
    let detectors = peaks.iter().filter(|&&p| p > threshold).count();
    let time_to_lock = entrain::time_to_lock(&m.crossings, c.lock_tolerance).unwrap_or(Real::NAN);
    let title = format!(
        "Errors, {name} λ = {lambda}, agent {} gain {:.2}: {detectors} detect",
        c.fault_agent + 1,
        load::gain_from_force(c.fault_force)
    );
    Ok(LoadRun {
        detectors,
        threshold,
        base_error,
        base_amplitude: base_y,
        error: mean(peaks.iter().copied()),
        time_to_lock,
        wave: rec.wave(
            &format!("errors_{name}"),
            title,
            "e_i",
            agent_labels(n, "agent"),
        ),
        peaks,
    })
}

pub(super) fn load_error(c: &HeartbeatConfig, streams: &SeedStreams) -> Made {
    let ring = load_run(c, true, c.ring_coupling, streams)?;
    let full = load_run(c, false, c.full_coupling, streams)?;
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
    // The detector count over a range of margins (issue 15: the count at
    // one margin says little when the seed gives no threshold).
    let mut extra_files = Vec::new();
    let mut waves = vec![ring.wave.clone(), full.wave.clone()];
    if !c.margins.is_empty() {
        let count = |r: &LoadRun, m: Real| {
            let th = r.base_error + m * r.base_amplitude;
            (th, r.peaks.iter().filter(|&&p| p > th).count())
        };
        let mut csv =
            String::from("margin,ring_threshold,ring_detectors,full_threshold,full_detectors\n");
        let mut lines = vec![Vec::new(), Vec::new()];
        for &m in &c.margins {
            let (rt, rd) = count(&ring, m);
            let (ft, fd) = count(&full, m);
            let _ = writeln!(csv, "{m},{rt},{rd},{ft},{fd}");
            lines[0].push(rd as Real);
            lines[1].push(fd as Real);
        }
        for (name, r) in [("ring", &ring), ("full", &full)] {
            let two = c
                .margins
                .iter()
                .copied()
                .filter(|&m| count(r, m).1 >= 2)
                .fold(Real::NAN, Real::max);
            metrics.insert(format!("{name}.max_margin_two"), two);
            // The margin at which fewer than two agents first detect: the
            // fault's peak error over the fault-free level, as a fraction of
            // the amplitude (second-largest peak among the agents).
            let mut p = r.peaks.clone();
            p.sort_by(|a, b| b.total_cmp(a));
            let second = p.get(1).copied().unwrap_or(Real::NAN);
            metrics.insert(
                format!("{name}.margin_limit_two"),
                (second - r.base_error) / r.base_amplitude,
            );
        }
        extra_files.push(("margins.csv".to_string(), csv.into_bytes()));
        waves.push(Wave {
            name: "detectors_vs_margin".into(),
            title: format!(
                "Agents flagging agent {}'s gain {:.2}, against the warning margin",
                c.fault_agent + 1,
                load::gain_from_force(c.fault_force)
            ),
            y_label: "detectors".into(),
            x_label: "warning margin (fraction of the amplitude)".into(),
            t: c.margins.clone(),
            lines: vec![
                (format!("ring λ = {}", c.ring_coupling), lines.remove(0)),
                (format!("full λ = {}", c.full_coupling), lines.remove(0)),
            ],
        });
    }
    Ok(HeartbeatRecord {
        extra_files,
        metrics,
        table: ("topology,agent,peak_error,threshold,flagged".into(), rows),
        waves,
        sweep: Vec::new(),
        natural_mean: Real::NAN,
        info: serde_json::json!({ "experiment": "load-error" }),
    })
}
