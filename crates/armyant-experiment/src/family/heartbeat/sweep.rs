//! `experiment = "coupling-sweep"`: entrained/natural frequency and
//! amplitude against coupling, from several starts and in several coupling
//! forms (the seed's Figs. 5–8 and the multistability).

use super::*;
use armyant_heartbeat::nodes::NODE_NAMES;

/// Span of a random sweep start: positions drawn uniformly in [−2, 2], the
/// range of the μ = 1 limit cycle.
const RANDOM_START_SPAN: Real = 2.0;

pub(super) fn sweep(ctx: &RunCtx<'_>, c: &HeartbeatConfig, streams: &SeedStreams) -> Made {
    let n = c.omega2.len();
    let free = natural(c);
    let natural_mean = mean(free.iter().copied());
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
    let rows: Vec<SweepRow> = ctx.par_map(&jobs, |&(form, s, lambda)| {
        let mut net = network(c, form, lambda, &starts[s].1)?;
        with_channel(
            &mut net,
            c,
            streams,
            &format!("{}/{}/{lambda}", form_name(form), starts[s].0),
        );
        let m = measure(&mut net, c.dt, c.duration, c.window, &mut |_| {});
        let locked = m.locked(c.lock_tolerance);
        Ok(SweepRow {
            form,
            start: starts[s].0.clone(),
            coupling: lambda,
            measurement: m,
            locked,
        })
    })?;
    let mut metrics = BTreeMap::new();
    let mut table = Vec::new();
    for r in &rows {
        let w = r.measurement.mean_omega();
        let a = r.measurement.node_amplitudes(&[]);
        let per_agent: Vec<String> = r.measurement.peaks.iter().map(|p| p.to_string()).collect();
        table.push(format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            form_name(r.form),
            r.start,
            r.coupling,
            u8::from(r.locked),
            u8::from(r.measurement.diverged),
            w,
            w / natural_mean,
            r.measurement.amplitude,
            a.v,
            a.x_over_omega,
            a.junction,
            a.coupling,
            per_agent.join(",")
        ));
    }
    // Node amplitude trends per form, from x0, over the longest run of
    // neighbouring locked couplings on one branch.
    for &form in &c.forms {
        let from_x0: Vec<&SweepRow> = rows
            .iter()
            .filter(|r| r.form == form && r.start == "x0")
            .collect();
        let branch = longest_branch(&from_x0);
        if branch.len() < 2 {
            continue;
        }
        let name = form_name(form);
        let (lo, hi) = (branch[0], branch[branch.len() - 1]);
        metrics.insert(format!("amplitude.{name}.branch_from"), lo.coupling);
        metrics.insert(format!("amplitude.{name}.branch_to"), hi.coupling);
        // The five nodes (means over agents), then oscillator 1's peak |x|
        // alone (the seed's Figs. 5–8 plot oscillator 1).
        let amps: Vec<[Real; 6]> = branch
            .iter()
            .map(|r| {
                let v = r.measurement.node_amplitudes(&[]).values();
                [v[0], v[1], v[2], v[3], v[4], r.measurement.peaks[0]]
            })
            .collect();
        for (k, node) in NODE_NAMES.iter().chain(&["x_osc1"]).enumerate() {
            let (a0, a1) = (amps[0][k], amps[amps.len() - 1][k]);
            metrics.insert(format!("amplitude.{name}.{node}.change"), a1 / a0 - 1.0);
            let pts: Vec<(Real, Real)> = branch
                .iter()
                .zip(&amps)
                .map(|(r, a)| (r.coupling, a[k]))
                .collect();
            metrics.insert(format!("amplitude.{name}.{node}.slope"), slope(&pts));
        }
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
    Ok(HeartbeatRecord {
        extra_files: Vec::new(),
        metrics,
        table: (
            format!(
                "form,start,coupling,locked,diverged,omega,omega_ratio,amplitude,amp_v,amp_x_over_omega,amp_junction,amp_coupling,{}",
                (1..=n)
                    .map(|i| format!("peak_x_{i}"))
                    .collect::<Vec<_>>()
                    .join(",")
            ),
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
    })
}

/// The longest run of neighbouring locked points of one start on one
/// branch (no ω jump above [`BRANCH_JUMP`]); the first of equal length.
fn longest_branch<'a>(rows: &[&'a SweepRow]) -> Vec<&'a SweepRow> {
    let mut best: Vec<&SweepRow> = Vec::new();
    let mut cur: Vec<&SweepRow> = Vec::new();
    for &r in rows {
        let w = r.measurement.mean_omega();
        let joins = r.locked
            && cur
                .last()
                .is_none_or(|p| (w - p.measurement.mean_omega()).abs() <= BRANCH_JUMP * w.abs());
        if !joins {
            if cur.len() > best.len() {
                best = std::mem::take(&mut cur);
            }
            cur.clear();
        }
        if r.locked {
            cur.push(r);
        }
    }
    if cur.len() > best.len() {
        best = cur;
    }
    best
}

/// Least-squares slope of `y` against `x`.
fn slope(pts: &[(Real, Real)]) -> Real {
    let k = pts.len() as Real;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<Real>() / k,
        pts.iter().map(|p| p.1).sum::<Real>() / k,
    );
    let sxy: Real = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: Real = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}
