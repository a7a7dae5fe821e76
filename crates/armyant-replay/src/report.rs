//! The report page of a run and the index of a folder of runs.

use crate::error::ReplayError;
use crate::html::esc;
use crate::replay::{Selection, build_replay, replay_html};
use crate::run_dir::RunDir;
use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const STYLE: &str = include_str!("../templates/report.css");

/// The meaning of `metric` from `metric_docs`: an entry named like the
/// metric, like its part after the first dot (`<controller>.`), or a
/// pattern entry (`<vehicle>[_glare].x`) with the same last part.
pub fn meaning(docs: &serde_json::Map<String, Value>, metric: &str) -> Option<String> {
    let text = |k: &str| docs.get(k).and_then(Value::as_str).map(str::to_string);
    if let Some(t) = text(metric) {
        return Some(t);
    }
    if let Some((_, rest)) = metric.split_once('.')
        && let Some(t) = text(rest)
    {
        return Some(t);
    }
    let last = metric.rsplit('.').next().unwrap_or(metric);
    docs.iter()
        .filter(|(k, _)| k.contains('<') || k.contains('['))
        .find(|(k, _)| k.rsplit('.').next() == Some(last))
        .and_then(|(_, v)| v.as_str().map(str::to_string))
}

fn metric_value(v: &Value) -> String {
    match v.as_f64() {
        Some(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{x}"),
        Some(x) => format!("{x:.4}"),
        None => v.to_string(),
    }
}

/// `report.html` of a run: description, provenance, metrics with their
/// meanings, every plot (inline SVG), the replay (embedded, when the run
/// has trajectories) and the resolved settings.
pub fn report_html(run: &RunDir) -> Result<String, ReplayError> {
    let mut h = String::new();
    let title = format!("{} — {}", run.scenario(), run.id());
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n<p class=\"description\">{}</p>\n",
        esc(&title),
        esc(&title),
        esc(&run.description())
    );
    h.push_str("<h2>Run</h2>\n<table class=\"meta\">\n");
    for k in [
        "scenario",
        "scenario_file",
        "seed",
        "armyant_version",
        "git_commit",
        "config_hash",
        "started",
        "threads",
    ] {
        let v = &run.meta[k];
        let s = match v {
            Value::String(s) => s.clone(),
            Value::Null => "—".into(),
            v => v.to_string(),
        };
        let _ = writeln!(h, "<tr><th>{k}</th><td>{}</td></tr>", esc(&s));
    }
    h.push_str("</table>\n<h2>Metrics</h2>\n");
    let empty = serde_json::Map::new();
    let docs = run.summary["metric_docs"].as_object().unwrap_or(&empty);
    match run.summary["metrics"].as_object() {
        Some(m) if !m.is_empty() => {
            h.push_str(
                "<table class=\"metrics\">\n<tr><th>metric</th><th>value</th><th>meaning</th></tr>\n",
            );
            for (k, v) in m {
                let _ = writeln!(
                    h,
                    "<tr><td><code>{}</code></td><td class=\"num\">{}</td><td>{}</td></tr>",
                    esc(k),
                    esc(&metric_value(v)),
                    esc(&meaning(docs, k).unwrap_or_else(|| "—".into()))
                );
            }
            h.push_str("</table>\n");
        }
        _ => h.push_str("<p>No metrics.</p>\n"),
    }
    h.push_str("<h2>Plots</h2>\n");
    let plots = list(&run.path.join("plots"), "svg")?;
    if plots.is_empty() {
        h.push_str("<p>No plots.</p>\n");
    }
    for p in plots {
        let svg = std::fs::read_to_string(&p).map_err(|source| ReplayError::Io {
            path: p.clone(),
            source,
        })?;
        // The SVG's own XML declaration is not allowed inline in HTML.
        let body = match svg.find("<svg") {
            Some(i) => &svg[i..],
            None => svg.as_str(),
        };
        let name = p
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let _ = write!(
            h,
            "<figure><figcaption>{}</figcaption>\n{body}\n</figure>\n",
            esc(&name)
        );
    }
    h.push_str("<h2>Replay</h2>\n");
    match build_replay(run, &Selection::default()) {
        Ok(r) => {
            let alone = if run.path.join("replay.html").is_file() {
                " <a href=\"replay.html\">replay.html</a> is a replay on its own."
            } else {
                ""
            };
            let _ = write!(
                h,
                "<p>{} frames, {} robot(s).{alone}</p>\n<iframe class=\"replay\" title=\"replay\" srcdoc=\"{}\"></iframe>\n",
                r.frames,
                r.robots,
                esc(&replay_html(&r))
            );
        }
        Err(e) if e.is_bad_input() => {
            let _ = writeln!(h, "<p>No replay: {}</p>", esc(&e.to_string()));
        }
        Err(e) => return Err(e),
    }
    let _ = write!(
        h,
        "<h2>Resolved settings</h2>\n<details open><summary><code>scenario.resolved.toml</code></summary>\n<pre>{}</pre>\n</details>\n</body>\n</html>\n",
        esc(&run.resolved)
    );
    Ok(h)
}

fn list(dir: &Path, ext: &str) -> Result<Vec<PathBuf>, ReplayError> {
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let rd = std::fs::read_dir(dir).map_err(|source| ReplayError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    Ok(v)
}

/// Every run folder under `root` (itself included), sorted by path; hidden
/// folders (a run being written, `.<id>.partial`) are skipped.
pub fn find_runs(root: &Path) -> Result<Vec<PathBuf>, ReplayError> {
    let mut out = Vec::new();
    let mut stack = vec![(root.to_path_buf(), 0usize)];
    while let Some((dir, depth)) = stack.pop() {
        if RunDir::is_run(&dir) {
            out.push(dir);
            continue;
        }
        if depth >= 6 {
            continue;
        }
        let Ok(rd) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            let hidden = e.file_name().to_string_lossy().starts_with('.');
            if p.is_dir() && !hidden {
                stack.push((p, depth + 1));
            }
        }
    }
    out.sort();
    Ok(out)
}

/// The resolved settings flattened to `key.path = value`.
fn flat(resolved: &str) -> BTreeMap<String, String> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut BTreeMap<String, String>) {
        match v {
            toml::Value::Table(t) => {
                for (k, x) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, x, out);
                }
            }
            x => {
                out.insert(prefix.to_string(), x.to_string());
            }
        }
    }
    let mut out = BTreeMap::new();
    if let Ok(t) = resolved.parse::<toml::Table>() {
        walk("", &toml::Value::Table(t), &mut out);
    }
    out
}

/// The index of every run under `root`: per scenario, one row per run with
/// the settings that differ between its runs and every metric side by side
/// (a value that differs from the first run's is marked). Links go to each
/// run's `report.html` when it has one, else to its `summary.json`.
pub fn index_html(root: &Path) -> Result<String, ReplayError> {
    let runs = find_runs(root)?;
    if runs.is_empty() {
        return Err(ReplayError::NoRuns(root.to_path_buf()));
    }
    let mut groups: BTreeMap<String, Vec<RunDir>> = BTreeMap::new();
    for p in &runs {
        let r = RunDir::open(p)?;
        groups.entry(r.scenario()).or_default().push(r);
    }
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>armyant runs — {}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<h1>armyant runs under {}</h1>\n<p>{} run(s) in {} scenario(s). Settings columns are those that differ between a scenario's runs; <span class=\"diff\">marked</span> values differ from the first run's.</p>\n",
        esc(&root.display().to_string()),
        esc(&root.display().to_string()),
        runs.len(),
        groups.len()
    );
    for (scenario, rs) in &groups {
        let flats: Vec<BTreeMap<String, String>> = rs.iter().map(|r| flat(&r.resolved)).collect();
        let mut keys: Vec<String> = flats.iter().flat_map(|f| f.keys().cloned()).collect();
        keys.sort();
        keys.dedup();
        let differing: Vec<String> = keys
            .into_iter()
            .filter(|k| flats.iter().any(|f| f.get(k) != flats[0].get(k)))
            .collect();
        let mut metrics: Vec<String> = rs
            .iter()
            .flat_map(|r| {
                r.summary["metrics"]
                    .as_object()
                    .map(|m| m.keys().cloned().collect::<Vec<_>>())
                    .unwrap_or_default()
            })
            .collect();
        metrics.sort();
        metrics.dedup();
        let _ = write!(
            h,
            "<h2>{}</h2>\n<p class=\"description\">{}</p>\n<div class=\"wide\"><table class=\"index\">\n<tr><th>run</th><th>seed</th>",
            esc(scenario),
            esc(&rs[0].description())
        );
        for k in &differing {
            let _ = write!(h, "<th class=\"setting\">{}</th>", esc(k));
        }
        for m in &metrics {
            let _ = write!(h, "<th>{}</th>", esc(m));
        }
        h.push_str("</tr>\n");
        let first: Vec<Option<String>> = metrics
            .iter()
            .map(|m| rs[0].summary["metrics"].get(m).map(metric_value))
            .collect();
        for (r, f) in rs.iter().zip(&flats) {
            let rel = r.path.strip_prefix(root).unwrap_or(&r.path);
            let target = if r.path.join("report.html").is_file() {
                rel.join("report.html")
            } else {
                rel.join("summary.json")
            };
            let _ = write!(
                h,
                "<tr><td><a href=\"{}\">{}</a></td><td>{}</td>",
                esc(&target.to_string_lossy()),
                esc(&r.id()),
                esc(&r.meta["seed"].to_string())
            );
            for k in &differing {
                let _ = write!(
                    h,
                    "<td class=\"setting\">{}</td>",
                    esc(f.get(k).map_or("—", String::as_str))
                );
            }
            for (m, f0) in metrics.iter().zip(&first) {
                let v = r.summary["metrics"].get(m).map(metric_value);
                let class = if &v != f0 {
                    " class=\"num diff\""
                } else {
                    " class=\"num\""
                };
                let _ = write!(h, "<td{class}>{}</td>", esc(v.as_deref().unwrap_or("—")));
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</table></div>\n");
    }
    h.push_str("</body>\n</html>\n");
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meanings_match_exact_suffix_and_pattern_entries() {
        let docs: serde_json::Map<String, Value> = serde_json::from_str(
            r#"{"success_rate": "a", "x.y": "b", "<vehicle>[_glare].completion_rate": "c"}"#,
        )
        .unwrap();
        assert_eq!(meaning(&docs, "lcs.success_rate").as_deref(), Some("a"));
        assert_eq!(meaning(&docs, "x.y").as_deref(), Some("b"));
        assert_eq!(
            meaning(&docs, "calvin_glare.completion_rate").as_deref(),
            Some("c")
        );
        assert_eq!(meaning(&docs, "lcs.unknown"), None);
    }

    #[test]
    fn flat_spells_every_leaf() {
        let f = flat("[scenario]\nseeds = 2\n[a.b]\nc = \"x\"\n");
        assert_eq!(f["scenario.seeds"], "2");
        assert_eq!(f["a.b.c"], "\"x\"");
    }
}
