//! `experiment = "load-error"`: five agents, one gain changed, ring against
//! full coupling (the seed's Fig. 14, Table IV).

use super::*;

/// One topology of the load experiment: fault-free and faulty runs.
struct LoadRun {
    detectors: usize,
    threshold: Real,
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
    let threshold = base_e.iter().copied().fold(0.0, Real::max) + c.margin * base_y;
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
    Ok(HeartbeatRecord {
        extra_files: Vec::new(),
        metrics,
        table: ("topology,agent,peak_error,threshold,flagged".into(), rows),
        waves: vec![ring.wave, full.wave],
        sweep: Vec::new(),
        natural_mean: Real::NAN,
        info: serde_json::json!({ "experiment": "load-error" }),
    })
}
