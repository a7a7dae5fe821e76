//! Collecting: every finished run's `summary.json` metrics into one
//! `sweep.csv`, a figure of a metric against each swept key, and for the
//! one-at-a-time design `sensitivity.md`.

use crate::error::SweepError;
use crate::execute::is_finished;
use crate::manifest::{Manifest, write_atomic};
use armyant_experiment::stats::{Spread, mean_sd};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// One row of `sweep.csv`: a cell run on one seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The cell.
    pub cell: usize,
    /// The run seed.
    pub seed: u64,
    /// The run's metrics (`summary.json`'s `metrics`).
    pub metrics: BTreeMap<String, f64>,
}

/// What `collect` wrote and found.
#[derive(Debug, Clone, PartialEq)]
pub struct Collected {
    /// `sweep.csv`.
    pub csv: PathBuf,
    /// The figures (SVG and PNG).
    pub plots: Vec<PathBuf>,
    /// `sensitivity.md` (one-at-a-time only).
    pub sensitivity: Option<PathBuf>,
    /// The metric drawn.
    pub metric: String,
    /// Cells with every run finished.
    pub cells_finished: usize,
    /// Runs collected (rows of `sweep.csv`).
    pub rows: usize,
    /// Runs still missing (only with `partial`).
    pub missing: Vec<(usize, u64)>,
}

/// Reads a run's `summary.json` metrics.
pub fn read_metrics(dir: &Path) -> Result<BTreeMap<String, f64>, SweepError> {
    let path = dir.join("summary.json");
    let text = armyant_core::input::read_text(&path, armyant_core::input::MAX_INPUT_BYTES)
        .map_err(|e| SweepError::Read {
            path: path.clone(),
            reason: e.to_string(),
        })?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| SweepError::Read {
        path: path.clone(),
        reason: format!("not JSON: {e}"),
    })?;
    let Some(m) = v.get("metrics").and_then(|m| m.as_object()) else {
        return Err(SweepError::Read {
            path,
            reason: "has no `metrics` object".into(),
        });
    };
    Ok(m.iter()
        .filter_map(|(k, x)| x.as_f64().map(|x| (k.clone(), x)))
        .collect())
}

/// A number as `sweep.csv` writes it: the shortest text that reads back to
/// the same `f64`.
fn number(x: f64) -> String {
    format!("{x}")
}

/// Collects the sweep in `sweep_dir`. `metric` is the metric drawn and
/// tabled (default: the first of the sweep's `metrics`, else the first
/// metric by name). With `partial`, missing runs are left out and listed;
/// without it they are an error naming them.
pub fn collect(
    manifest: &Manifest,
    sweep_dir: &Path,
    metric: Option<&str>,
    partial: bool,
) -> Result<Collected, SweepError> {
    // Which runs are finished.
    let mut missing: Vec<(usize, u64)> = Vec::new();
    let mut cells_finished = 0;
    for c in &manifest.cells {
        let gaps: Vec<u64> = c
            .runs
            .iter()
            .filter(|r| !is_finished(sweep_dir, r))
            .map(|r| r.seed)
            .collect();
        if gaps.is_empty() {
            cells_finished += 1;
        }
        missing.extend(gaps.into_iter().map(|s| (c.index, s)));
    }
    let runs_total: usize = manifest.cells.iter().map(|c| c.runs.len()).sum();
    if !missing.is_empty() && !partial {
        let mut by_cell: BTreeMap<usize, Vec<u64>> = BTreeMap::new();
        for (c, s) in &missing {
            by_cell.entry(*c).or_default().push(*s);
        }
        let mut named: Vec<String> = by_cell
            .iter()
            .take(8)
            .map(|(c, seeds)| {
                format!(
                    "cell {c} ({}) seeds {}",
                    manifest.cells[*c].label,
                    seeds
                        .iter()
                        .map(u64::to_string)
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect();
        if by_cell.len() > 8 {
            named.push(format!("and {} more cells", by_cell.len() - 8));
        }
        return Err(SweepError::Incomplete {
            finished: cells_finished,
            cells: manifest.cells.len(),
            runs_done: runs_total - missing.len(),
            runs: runs_total,
            missing: format!(
                "{} (run them with `armyant sweep --local` or `armyant sweep run-one MANIFEST --index K`; `collect --partial` collects what is there)",
                named.join("; ")
            ),
        });
    }

    // The rows.
    let mut rows = Vec::new();
    for c in &manifest.cells {
        for r in &c.runs {
            if is_finished(sweep_dir, r) {
                rows.push(Row {
                    cell: c.index,
                    seed: r.seed,
                    metrics: read_metrics(&sweep_dir.join(&r.dir))?,
                });
            }
        }
    }
    let available: BTreeSet<&String> = rows.iter().flat_map(|r| r.metrics.keys()).collect();
    let list = |set: &BTreeSet<&String>| {
        set.iter()
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let columns: Vec<String> = match &manifest.metrics {
        Some(ms) => {
            for m in ms {
                if !rows.is_empty() && !available.contains(m) {
                    return Err(SweepError::UnknownMetric {
                        context: format!("{}: key `metrics`", manifest.sweep_file.display()),
                        metric: m.clone(),
                        available: list(&available),
                    });
                }
            }
            ms.clone()
        }
        None => available.iter().map(|s| (*s).clone()).collect(),
    };
    let metric = match metric {
        Some(m) => {
            if !rows.is_empty() && !available.contains(&m.to_string()) {
                return Err(SweepError::UnknownMetric {
                    context: "--metric".into(),
                    metric: m.to_string(),
                    available: list(&available),
                });
            }
            m.to_string()
        }
        None => columns.first().cloned().unwrap_or_default(),
    };

    // sweep.csv
    let mut w = csv::Writer::from_writer(Vec::new());
    let header: Vec<&str> = ["cell", "seed"]
        .into_iter()
        .chain(manifest.keys.iter().map(String::as_str))
        .chain(columns.iter().map(String::as_str))
        .collect();
    let csv_err = |e: csv::Error| SweepError::Write {
        path: sweep_dir.join("sweep.csv"),
        reason: e.to_string(),
    };
    w.write_record(&header).map_err(csv_err)?;
    for r in &rows {
        let cell = &manifest.cells[r.cell];
        let mut record = vec![r.cell.to_string(), r.seed.to_string()];
        record.extend(
            manifest
                .keys
                .iter()
                .map(|k| cell.values.get(k).cloned().unwrap_or_default()),
        );
        record.extend(
            columns
                .iter()
                .map(|m| r.metrics.get(m).map_or_else(String::new, |x| number(*x))),
        );
        w.write_record(&record).map_err(csv_err)?;
    }
    let bytes = w.into_inner().map_err(|e| SweepError::Write {
        path: sweep_dir.join("sweep.csv"),
        reason: e.to_string(),
    })?;
    let csv_path = sweep_dir.join("sweep.csv");
    write_atomic(&csv_path, &bytes)?;

    // Figures.
    let mut plots = Vec::new();
    if !metric.is_empty() {
        for key in &manifest.keys {
            let groups = groups(manifest, &rows, key, &metric);
            if groups.is_empty() {
                continue;
            }
            plots.extend(plot(key, &metric, &groups, &sweep_dir.join("plots"))?);
        }
    }

    // sensitivity.md
    let sensitivity = if manifest.design == "one-at-a-time" && !metric.is_empty() {
        let path = sweep_dir.join("sensitivity.md");
        write_atomic(&path, sensitivity_md(manifest, &rows, &metric).as_bytes())?;
        Some(path)
    } else {
        None
    };

    Ok(Collected {
        csv: csv_path,
        plots,
        sensitivity,
        metric,
        cells_finished,
        rows: rows.len(),
        missing,
    })
}

/// The metric's values per value of `key`, in order of first appearance:
/// one-at-a-time, the base cell and the cells varying `key`; otherwise every
/// cell (the mean over the other keys).
fn groups(manifest: &Manifest, rows: &[Row], key: &str, metric: &str) -> Vec<(String, Vec<f64>)> {
    let oat = manifest.design == "one-at-a-time";
    let mut out: Vec<(String, Vec<f64>)> = Vec::new();
    for c in &manifest.cells {
        // A twin (`same_as`) has the same resolved scenario, so the same
        // values and runs as its earlier cell: count them once.
        if c.same_as.is_some()
            || (oat && !(c.varied.is_empty() || c.varied.iter().any(|k| k == key)))
        {
            continue;
        }
        let v = c.values.get(key).cloned().unwrap_or_default();
        let xs: Vec<f64> = rows
            .iter()
            .filter(|r| r.cell == c.index)
            .filter_map(|r| r.metrics.get(metric).copied())
            .collect();
        match out.iter_mut().find(|(k, _)| *k == v) {
            Some((_, ys)) => ys.extend(xs),
            None => out.push((v, xs)),
        }
    }
    out
}

fn plot(
    key: &str,
    metric: &str,
    groups: &[(String, Vec<f64>)],
    dir: &Path,
) -> Result<Vec<PathBuf>, SweepError> {
    let numeric: Option<Vec<f64>> = groups.iter().map(|(v, _)| v.parse::<f64>().ok()).collect();
    let mut points: Vec<(f64, f64, f64)> = Vec::new();
    let x_label = match &numeric {
        Some(xs) => {
            for (x, (_, ys)) in xs.iter().zip(groups) {
                let (m, sd) = mean_sd(ys, Spread::Sample);
                points.push((*x, m, sd));
            }
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            key.to_string()
        }
        None => {
            for (i, (_, ys)) in groups.iter().enumerate() {
                let (m, sd) = mean_sd(ys, Spread::Sample);
                points.push((i as f64, m, sd));
            }
            let legend: Vec<String> = groups
                .iter()
                .enumerate()
                .map(|(i, (v, _))| format!("{i} = {v}"))
                .collect();
            format!("{key} ({})", legend.join(", "))
        }
    };
    let fig = armyant_plot::LearningCurve {
        title: format!("{metric} against {key}"),
        x_label,
        y_label: format!("{metric} (mean ± sd over the runs)"),
        series: vec![armyant_plot::Series {
            name: metric.to_string(),
            x: points.iter().map(|p| p.0).collect(),
            mean: points.iter().map(|p| p.1).collect(),
            sd: Some(points.iter().map(|p| p.2).collect()),
        }],
    };
    let stem = format!("{metric}-vs-{key}");
    armyant_plot::learning_curve(&fig, dir, &stem).map_err(|e| SweepError::Write {
        path: dir.join(&stem),
        reason: e.to_string(),
    })
}

/// Markdown table `key | alternative | metric mean ± sd (n)`, the base
/// first, one row per alternative in file order.
pub fn sensitivity_md(manifest: &Manifest, rows: &[Row], metric: &str) -> String {
    let stat = |cell: usize| {
        let xs: Vec<f64> = rows
            .iter()
            .filter(|r| r.cell == cell)
            .filter_map(|r| r.metrics.get(metric).copied())
            .collect();
        if xs.is_empty() {
            return "— (0)".to_string();
        }
        let (m, sd) = mean_sd(&xs, Spread::Sample);
        format!("{m:.3} ± {sd:.3} ({})", xs.len())
    };
    let mut s = String::new();
    s.push_str(&format!(
        "Sensitivity of `{metric}` in sweep `{}` (scenario `{}`, one key at a time, seeds {}):\n\n",
        manifest.name,
        manifest.scenario_name,
        manifest
            .seeds
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    ));
    s.push_str(&format!(
        "| key | alternative | {metric} mean ± sd (n) |\n|---|---|---|\n"
    ));
    let base = manifest.cells.iter().find(|c| c.varied.is_empty());
    if let Some(b) = base {
        s.push_str(&format!(
            "| (base) | the scenario's own values | {} |\n",
            stat(b.index)
        ));
    }
    for c in manifest.cells.iter().filter(|c| !c.varied.is_empty()) {
        let key = &c.varied[0];
        let value = c.values.get(key).cloned().unwrap_or_default();
        let twin = c.same_as.unwrap_or(c.index);
        let note = if base.is_some_and(|b| b.index == twin) {
            " (the base value)"
        } else {
            ""
        };
        s.push_str(&format!("| `{key}` | `{value}`{note} | {} |\n", stat(twin)));
    }
    s.push_str(&format!(
        "\nmean ± sample sd (divisor n − 1) of `{metric}` over the runs of each cell (n runs, one per seed; the seeds are the same in every cell); every other key at the base. Written by `armyant sweep collect`.\n"
    ));
    s
}
