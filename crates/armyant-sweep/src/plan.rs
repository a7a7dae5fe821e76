//! Planning: a [`SweepFile`] → a [`Manifest`] of cells, each checked by
//! loading the scenario with its overrides exactly as `armyant run --set`
//! does.

use crate::error::SweepError;
use crate::file::{Design, Setting, SweepFile};
use crate::manifest::{Cell, CellRun, FORMAT, Manifest, ScenarioRef};
use armyant_experiment::budget::{Budget, estimate};
use armyant_scenario::{LoadedScenario, Override, ScenarioError};
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// The most cells a sweep may have (10⁴): a sweep file or design CSV of a
/// million cells is refused before any cell is built, so that planning
/// takes seconds and bounded memory.
pub const MAX_CELLS: usize = 10_000;
/// The most runs (cells × seeds) a sweep may have (10⁵).
pub const MAX_RUNS: usize = 100_000;

/// How many cells `sweep`'s design makes, counted without building them
/// (`None` if the count overflows).
pub fn cell_count(sweep: &SweepFile) -> Option<usize> {
    match sweep.design {
        Design::OneAtATime => sweep
            .vary
            .iter()
            .try_fold(1usize, |n, a| n.checked_add(a.alternatives.len())),
        Design::Grid => sweep
            .vary
            .iter()
            .try_fold(1usize, |n, a| n.checked_mul(a.alternatives.len())),
        Design::Csv => Some(sweep.csv_rows.len()),
    }
}

/// Refuses a sweep of more than [`MAX_CELLS`] cells or [`MAX_RUNS`] runs.
fn check_size(sweep: &SweepFile) -> Result<(), SweepError> {
    let cells = cell_count(sweep);
    let runs = cells.and_then(|c| c.checked_mul(sweep.seeds.len()));
    let too_large = |what: String| SweepError::TooLarge {
        file: sweep.file.clone(),
        message: what,
    };
    match (cells, runs) {
        (Some(c), _) if c > MAX_CELLS => Err(too_large(format!(
            "{c} cells, more than the {MAX_CELLS} a sweep may have"
        ))),
        (None, _) => Err(too_large(format!(
            "more cells than can be counted, more than the {MAX_CELLS} a sweep may have"
        ))),
        (Some(c), Some(r)) if r > MAX_RUNS => Err(too_large(format!(
            "{c} cells × {} seeds = {r} runs, more than the {MAX_RUNS} a sweep may have",
            sweep.seeds.len()
        ))),
        (Some(c), None) => Err(too_large(format!(
            "{c} cells × {} seeds: more runs than can be counted, more than the {MAX_RUNS} a sweep may have",
            sweep.seeds.len()
        ))),
        _ => Ok(()),
    }
}

/// Looks a shipped scenario up by name (the binary embeds them).
pub type Shipped<'a> = &'a dyn Fn(&str) -> Option<&'static str>;

/// `key=value` as `--set` takes it.
pub fn assignment(key: &str, value: &toml::Value) -> String {
    format!("{key}={value}")
}

/// A value as `sweep.csv` shows it: strings bare, anything else as TOML.
pub fn display(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => s.clone(),
        v => v.to_string(),
    }
}

/// Loads the scenario `r` with `overrides` (as `armyant run` does).
pub fn load(
    r: &ScenarioRef,
    overrides: &[Override],
    shipped: Shipped<'_>,
) -> Result<LoadedScenario, ScenarioError> {
    match r {
        ScenarioRef::File(path) => armyant_scenario::load_file(path, overrides),
        ScenarioRef::Shipped(name) => match shipped(name) {
            Some(text) => armyant_scenario::load_str(
                text,
                &format!("<shipped>/{name}.toml"),
                Path::new("."),
                overrides,
            ),
            None => Err(ScenarioError::Read {
                file: format!("<shipped>/{name}.toml"),
                reason: "this armyant ships no such scenario (see `armyant list`)".into(),
            }),
        },
    }
}

/// Parses a manifest's override strings.
pub fn parse_overrides(assignments: &[String]) -> Result<Vec<Override>, ScenarioError> {
    assignments.iter().map(|a| Override::parse(a)).collect()
}

/// SHA-256 hex of a resolved scenario.
pub fn sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The value at a dotted path of a TOML table.
fn lookup<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.').map(str::trim);
    let mut cur = table.get(parts.next()?)?;
    for p in parts {
        cur = cur.as_table()?.get(p)?;
    }
    Some(cur)
}

/// Which scenario `sweep.scenario` names: a file relative to the sweep
/// file, or a shipped scenario.
fn resolve_scenario(sweep: &SweepFile, shipped: Shipped<'_>) -> Result<ScenarioRef, SweepError> {
    let path = sweep.base_dir.join(&sweep.scenario);
    if path.is_file() {
        let abs = std::fs::canonicalize(&path).unwrap_or(path);
        return Ok(ScenarioRef::File(abs));
    }
    let name = sweep.scenario.trim_end_matches(".toml");
    if !name.contains('/') && shipped(name).is_some() {
        return Ok(ScenarioRef::Shipped(name.to_string()));
    }
    Err(SweepError::Sweep {
        origin: Box::new(sweep.scenario_origin.clone()),
        message: format!(
            "`{}`: no such file ({}), and not a shipped scenario (see `armyant list`)",
            sweep.scenario,
            path.display()
        ),
    })
}

struct CellSpec {
    label: String,
    varied: Vec<String>,
    settings: Vec<Setting>,
}

fn cell_specs(sweep: &SweepFile) -> Vec<CellSpec> {
    let with_set = |own: Vec<Setting>| sweep.set.iter().cloned().chain(own).collect::<Vec<_>>();
    match sweep.design {
        Design::OneAtATime => {
            let mut cells = vec![CellSpec {
                label: "base".into(),
                varied: Vec::new(),
                settings: with_set(Vec::new()),
            }];
            for axis in &sweep.vary {
                for alt in &axis.alternatives {
                    cells.push(CellSpec {
                        label: format!("{}={}", axis.key, display(&alt.value)),
                        varied: vec![axis.key.clone()],
                        settings: with_set(vec![alt.clone()]),
                    });
                }
            }
            cells
        }
        Design::Grid => {
            let mut combos: Vec<Vec<Setting>> = vec![Vec::new()];
            for axis in &sweep.vary {
                combos = combos
                    .into_iter()
                    .flat_map(|c| {
                        axis.alternatives.iter().map(move |a| {
                            let mut c = c.clone();
                            c.push(a.clone());
                            c
                        })
                    })
                    .collect();
            }
            combos
                .into_iter()
                .map(|own| CellSpec {
                    label: own
                        .iter()
                        .map(|s| format!("{}={}", s.key, display(&s.value)))
                        .collect::<Vec<_>>()
                        .join(", "),
                    varied: own.iter().map(|s| s.key.clone()).collect(),
                    settings: with_set(own),
                })
                .collect()
        }
        Design::Csv => sweep
            .csv_rows
            .iter()
            .map(|row| CellSpec {
                label: format!("row {}", row.first().map_or(0, |s| s.origin.line)),
                varied: row.iter().map(|s| s.key.clone()).collect(),
                settings: with_set(row.clone()),
            })
            .collect(),
    }
}

/// Plans a sweep: every cell's overrides checked against the scenario, the
/// cells numbered in file order, twins (cells whose resolved scenarios are
/// equal) sharing runs. Nothing is written. A sweep of more than
/// [`MAX_CELLS`] cells or [`MAX_RUNS`] runs is refused before any cell is
/// built.
pub fn plan(sweep: &SweepFile, shipped: Shipped<'_>) -> Result<Manifest, SweepError> {
    plan_sized(sweep, shipped).map(|(m, _)| m)
}

/// [`plan()`], with the whole sweep's estimated size: the work of every
/// cell that owns its runs ([`armyant_experiment::budget::estimate`] of the
/// cell's scenario) times the seeds, summed; the memory of the largest run
/// (a sweep's runs go one after another). Callers judge it with
/// [`Budget::verdict`] as `armyant run` judges one run.
pub fn plan_sized(
    sweep: &SweepFile,
    shipped: Shipped<'_>,
) -> Result<(Manifest, Budget), SweepError> {
    check_size(sweep)?;
    let scenario = resolve_scenario(sweep, shipped)?;
    let mut budget = Budget {
        work: 0.0,
        memory: 0.0,
        formula: "Σ over cells of seeds × the cell's steps",
    };
    let specs = cell_specs(sweep);
    let keys: Vec<String> = match sweep.design {
        Design::Csv => sweep.csv_keys.clone(),
        _ => sweep.vary.iter().map(|a| a.key.clone()).collect(),
    };
    let width = specs.len().saturating_sub(1).to_string().len().max(3);
    let mut cells: Vec<Cell> = Vec::with_capacity(specs.len());
    // Resolved scenario text → the first cell with it (twins found in
    // O(1) each, not by comparing with every earlier cell).
    let mut resolved_texts: HashMap<String, usize> = HashMap::with_capacity(specs.len());
    let mut scenario_name = String::new();
    for (index, spec) in specs.into_iter().enumerate() {
        let mut overrides = Vec::with_capacity(spec.settings.len());
        for s in &spec.settings {
            let a = assignment(&s.key, &s.value);
            let o = Override::parse(&a).map_err(|e| SweepError::Sweep {
                origin: Box::new(s.origin.clone()),
                message: e.to_string(),
            })?;
            if o.value != s.value {
                return Err(SweepError::Sweep {
                    origin: Box::new(s.origin.clone()),
                    message: format!("the value {} does not survive as `--set {a}`", s.value),
                });
            }
            overrides.push(o);
        }
        let loaded = load(&scenario, &overrides, shipped).map_err(|e| {
            let blamed = match &e {
                ScenarioError::Override { assignment: a, .. } => spec
                    .settings
                    .iter()
                    .find(|s| assignment(&s.key, &s.value) == *a),
                _ => None,
            };
            match (blamed, e) {
                (Some(s), ScenarioError::Override { message, .. }) => SweepError::Override {
                    origin: Box::new(s.origin.clone()),
                    value: s.value.to_string(),
                    message,
                    cell: index,
                    scenario: sweep.scenario.clone(),
                },
                (_, e) => SweepError::Cell {
                    file: sweep.file.clone(),
                    cell: index,
                    label: spec.label.clone(),
                    source: Box::new(e),
                },
            }
        })?;
        scenario_name.clone_from(&loaded.scenario.name);
        let resolved: toml::Table = toml::from_str(&loaded.resolved_toml).unwrap_or_default();
        let values: BTreeMap<String, String> = keys
            .iter()
            .map(|k| {
                let v = lookup(&resolved, k)
                    .map(display)
                    .or_else(|| {
                        spec.settings
                            .iter()
                            .rev()
                            .find(|s| &s.key == k)
                            .map(|s| display(&s.value))
                    })
                    .unwrap_or_default();
                (k.clone(), v)
            })
            .collect();
        let same_as = resolved_texts
            .get(&loaded.resolved_toml)
            .map(|&j| cells[j].same_as.unwrap_or(j));
        if same_as.is_none() {
            let one = estimate(&loaded.scenario);
            budget.work += one.work * sweep.seeds.len() as f64;
            // NaN (an estimate that could not be made) stays NaN, refused.
            budget.memory = if budget.memory.is_nan() || one.memory.is_nan() {
                f64::NAN
            } else {
                budget.memory.max(one.memory)
            };
        }
        let runs = match same_as {
            Some(j) => cells[j].runs.clone(),
            None => sweep
                .seeds
                .iter()
                .map(|&seed| CellRun {
                    seed,
                    dir: PathBuf::from("cells")
                        .join(format!("cell-{index:0width$}"))
                        .join(format!("seed-{seed}")),
                })
                .collect(),
        };
        cells.push(Cell {
            index,
            label: spec.label,
            varied: spec.varied,
            values,
            overrides: overrides.iter().map(|o| o.assignment.clone()).collect(),
            config_sha256: sha256(&loaded.resolved_toml),
            same_as,
            runs,
        });
        resolved_texts.entry(loaded.resolved_toml).or_insert(index);
    }
    let sweep_file =
        std::fs::canonicalize(&sweep.file).unwrap_or_else(|_| PathBuf::from(&sweep.file));
    let manifest = Manifest {
        format: FORMAT.to_string(),
        name: sweep.name.clone(),
        sweep_file,
        scenario,
        scenario_name,
        design: sweep.design.name().to_string(),
        seeds: sweep.seeds.clone(),
        keys,
        metrics: sweep.metrics.clone(),
        cells,
    };
    Ok((manifest, budget))
}

/// Writes the manifest into `dir` (atomically). A manifest already there
/// must be the same plan (then the sweep resumes); a different one is
/// refused. Returns the manifest's path.
pub fn write_manifest(manifest: &Manifest, dir: &Path) -> Result<PathBuf, SweepError> {
    let path = dir.join(crate::manifest::MANIFEST);
    if path.exists() {
        let old = Manifest::read(&path).map_err(|e| SweepError::DifferentPlan {
            path: path.clone(),
            reason: e.to_string(),
        })?;
        if let Some(reason) = manifest.first_difference(&old) {
            return Err(SweepError::DifferentPlan { path, reason });
        }
        return Ok(path);
    }
    crate::manifest::write_atomic(&path, manifest.to_json().as_bytes())?;
    Ok(path)
}
