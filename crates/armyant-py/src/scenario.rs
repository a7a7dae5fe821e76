//! Scenarios by name or path, loaded as the CLI loads them.

use crate::ScenarioError;
use armyant_scenario::{LoadedScenario, Override, Scenario};
use pyo3::prelude::*;
use std::path::Path;

/// The shipped scenarios the Python environments are built from, embedded
/// as the CLI embeds them (`crates/armyant/src/builtin.rs`), under the same
/// names and with the same `<shipped>/NAME.toml` file name in errors.
const SHIPPED: &[(&str, &str)] = &[
    ("animat", include_str!("../../../scenarios/animat.toml")),
    (
        "animat-lab",
        include_str!("../../../scenarios/animat-lab.toml"),
    ),
    (
        "animat-qlcs",
        include_str!("../../../scenarios/animat-qlcs.toml"),
    ),
    (
        "cartpole-qprs",
        include_str!("../../../scenarios/cartpole-qprs.toml"),
    ),
    (
        "labmate-ideal",
        include_str!("../../../scenarios/labmate-ideal.toml"),
    ),
    (
        "labmate-realistic",
        include_str!("../../../scenarios/labmate-realistic.toml"),
    ),
    ("docking", include_str!("../../../scenarios/docking.toml")),
    (
        "dlcs-animat",
        include_str!("../../../scenarios/dlcs-animat.toml"),
    ),
    (
        "ssx-fuzzy",
        include_str!("../../../scenarios/ssx-fuzzy.toml"),
    ),
    (
        "course-calvin",
        include_str!("../../../scenarios/course-calvin.toml"),
    ),
    (
        "course-bob",
        include_str!("../../../scenarios/course-bob.toml"),
    ),
];

/// Loads `scenario` (an existing path, else a shipped name) with
/// `key.path=value` overrides, with the CLI's rules and error text
/// (`crates/armyant/src/commands/mod.rs`).
pub fn load(scenario: &str, sets: &[String]) -> Result<LoadedScenario, anyhow::Error> {
    let overrides = sets
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    let path = Path::new(scenario);
    if path.exists() {
        return Ok(armyant_scenario::load_file(path, &overrides)?);
    }
    let name = scenario
        .trim_end_matches(".toml")
        .rsplit('/')
        .next()
        .unwrap_or(scenario);
    match SHIPPED.iter().find(|(n, _)| *n == name) {
        Some((_, text)) => Ok(armyant_scenario::load_str(
            text,
            &format!("<shipped>/{name}.toml"),
            Path::new("."),
            &overrides,
        )?),
        None => Err(anyhow::anyhow!(
            "{scenario}: no such file, and not a shipped scenario (see `armyant list`)"
        )),
    }
}

/// The error as a Python `ScenarioError` with the CLI's text (`{:#}`).
pub fn to_py(e: anyhow::Error) -> PyErr {
    ScenarioError::new_err(format!("{e:#}"))
}

/// Loads and validates a scenario; returns its resolved TOML (every default
/// spelt out, as `armyant validate --print`). Raises `ScenarioError`.
#[pyfunction]
#[pyo3(signature = (scenario, overrides = Vec::new()))]
pub fn validate(scenario: &str, overrides: Vec<String>) -> PyResult<String> {
    load(scenario, &overrides)
        .map(|l| l.resolved_toml)
        .map_err(to_py)
}

/// The names of the shipped scenarios this module embeds.
#[pyfunction]
pub fn shipped() -> Vec<&'static str> {
    SHIPPED.iter().map(|(n, _)| *n).collect()
}

/// The error for scenario `s` of `file` when its family is not the one an
/// environment is built from; `needs` says which it needs.
pub fn wrong_family(file: &str, s: &Scenario, needs: &str) -> PyErr {
    ScenarioError::new_err(format!(
        "{file}: scenario `{}` is a `{}` scenario; {needs}",
        s.name,
        s.family.name()
    ))
}

/// Loads `$scenario` with the overrides `$sets` (see [`load`]) and takes its
/// family's configuration, which must match `$pat` (a clone of `$c`); else
/// returns the [`wrong_family`] error saying what the environment `$needs`.
/// Gives the scenario and the configuration.
macro_rules! load_family {
    ($scenario:expr, $sets:expr, $pat:pat $(if $guard:expr)? => $c:expr, $needs:expr) => {{
        let loaded = crate::scenario::load($scenario, $sets).map_err(crate::scenario::to_py)?;
        let s = loaded.scenario;
        let c = match &s.family {
            $pat $(if $guard)? => $c.clone(),
            _ => return Err(crate::scenario::wrong_family(&loaded.file, &s, $needs)),
        };
        (s, c)
    }};
}
pub(crate) use load_family;
