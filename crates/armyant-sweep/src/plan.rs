//! Planning: a [`SweepFile`] → a [`Manifest`] of cells, each checked by
//! loading the scenario with its overrides exactly as `armyant run --set`
//! does.

use crate::error::SweepError;
use crate::file::{Design, Setting, SweepFile};
use crate::manifest::{Cell, CellRun, FORMAT, Manifest, ScenarioRef};
use armyant_scenario::{LoadedScenario, Override, ScenarioError};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
/// equal) sharing runs. Nothing is written.
pub fn plan(sweep: &SweepFile, shipped: Shipped<'_>) -> Result<Manifest, SweepError> {
    let scenario = resolve_scenario(sweep, shipped)?;
    let specs = cell_specs(sweep);
    let keys: Vec<String> = match sweep.design {
        Design::Csv => sweep.csv_keys.clone(),
        _ => sweep.vary.iter().map(|a| a.key.clone()).collect(),
    };
    let width = specs.len().saturating_sub(1).to_string().len().max(3);
    let mut cells: Vec<Cell> = Vec::with_capacity(specs.len());
    let mut resolved_texts: Vec<String> = Vec::with_capacity(specs.len());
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
            .iter()
            .position(|t| *t == loaded.resolved_toml)
            .map(|j| cells[j].same_as.unwrap_or(j));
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
        resolved_texts.push(loaded.resolved_toml);
    }
    let sweep_file =
        std::fs::canonicalize(&sweep.file).unwrap_or_else(|_| PathBuf::from(&sweep.file));
    Ok(Manifest {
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
    })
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
