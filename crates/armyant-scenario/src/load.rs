//! Loading: text → wire → overrides → validation → [`LoadedScenario`].

use crate::checks::Ctx;
use crate::config::{Family, Scenario};
use crate::error::{ScenarioError, Violation};
use crate::family;
use crate::wire::{MetaWire, ScenarioWire};
use std::ops::Range;
use std::path::Path;

/// Default repetitions when `[scenario] seeds` is absent.
pub const DEFAULT_SEEDS: usize = 30;
/// Default trials per repetition.
pub const DEFAULT_TRIALS: usize = 20;
/// Default number of repetitions whose paths are recorded.
pub const DEFAULT_TRAJECTORY_REPS: usize = 3;
/// A scenario ready to run, with the text that reproduces it.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The validated scenario.
    pub scenario: Scenario,
    /// Every setting spelt out, defaults included: `scenario.resolved.toml`.
    pub resolved_toml: String,
    /// The file it came from, as given.
    pub file: String,
}

/// One `--set key.path=value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The assignment as typed.
    pub assignment: String,
    /// The dotted key path, split.
    pub path: Vec<String>,
    /// The value: TOML syntax (`3`, `0.5`, `true`, `"x"`, `{ type = "ga" }`);
    /// anything that is not valid TOML is taken as a bare string.
    pub value: toml::Value,
}

/// The most parts a `--set` key path may have.
pub const MAX_KEY_PARTS: usize = 16;

impl Override {
    /// Parses `key.path=value`.
    pub fn parse(assignment: &str) -> Result<Override, ScenarioError> {
        let bad = |message: &str| ScenarioError::Override {
            assignment: assignment.to_string(),
            message: message.to_string(),
        };
        let (key, raw) = assignment
            .split_once('=')
            .ok_or_else(|| bad("expected key.path=value"))?;
        let path: Vec<String> = key
            .trim()
            .split('.')
            .map(|s| s.trim().to_string())
            .collect();
        if path.iter().any(|p| p.is_empty()) {
            return Err(bad("expected a dotted key path such as scenario.seeds"));
        }
        // No scenario key is nested this deep; a longer path is a mistake
        // (and a 30,000-part one used to overflow the stack).
        if path.len() > MAX_KEY_PARTS {
            return Err(bad(&format!(
                "a key path has at most {MAX_KEY_PARTS} parts, this one has {}",
                path.len()
            )));
        }
        let raw = raw.trim();
        let value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
            Ok(mut t) => t
                .remove("v")
                .unwrap_or(toml::Value::String(raw.to_string())),
            Err(_) => toml::Value::String(raw.to_string()),
        };
        Ok(Override {
            assignment: assignment.to_string(),
            path,
            value,
        })
    }

    fn apply(&self, table: &mut toml::Table) -> Result<(), ScenarioError> {
        let mut cur = table;
        let (last, parents) = self.path.split_last().expect("path is non-empty");
        for p in parents {
            let entry = cur
                .entry(p.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            cur = match entry {
                toml::Value::Table(t) => t,
                _ => {
                    return Err(ScenarioError::Override {
                        assignment: self.assignment.clone(),
                        message: format!("`{p}` is a value, not a table"),
                    });
                }
            };
        }
        cur.insert(last.clone(), self.value.clone());
        Ok(())
    }

    pub(crate) fn touches(&self, key: &str) -> bool {
        let mine = self.path.join(".");
        key == mine || key.starts_with(&format!("{mine}.")) || mine.starts_with(&format!("{key}."))
    }
}

/// Reads and loads a scenario file; rule files are resolved relative to it.
pub fn load_file(path: &Path, overrides: &[Override]) -> Result<LoadedScenario, ScenarioError> {
    let file = path.display().to_string();
    let text = armyant_core::input::read_text(path, armyant_core::input::MAX_INPUT_BYTES).map_err(
        |e| ScenarioError::Read {
            file: file.clone(),
            reason: e.to_string(),
        },
    )?;
    let base = path.parent().unwrap_or(Path::new("."));
    load_str(&text, &file, base, overrides)
}

/// Loads a scenario from text. `file` names it in errors; `base_dir` is
/// where relative rule-file paths start.
pub fn load_str(
    text: &str,
    file: &str,
    base_dir: &Path,
    overrides: &[Override],
) -> Result<LoadedScenario, ScenarioError> {
    let spans = Spans::parse(text);
    let mut wire: ScenarioWire =
        toml::from_str(text).map_err(|e| syntax_error(file, text, &spans, &e))?;
    if !overrides.is_empty() {
        let table: toml::Table =
            toml::from_str(text).map_err(|e| syntax_error(file, text, &spans, &e))?;
        // All overrides are applied before the scenario is read again, so
        // that several `--set`s may change one table together (switching a
        // variant and its fields) through states that are not valid alone.
        let mut t = table;
        for o in overrides {
            o.apply(&mut t)?;
        }
        let last = &overrides[overrides.len() - 1];
        let again = toml::to_string(&t).map_err(|e| ScenarioError::Override {
            assignment: last.assignment.clone(),
            message: e.to_string(),
        })?;
        wire = toml::from_str(&again).map_err(|e| {
            // Name the overrides that set the key the error is at (they
            // are read together), else the last one.
            let at = e
                .span()
                .and_then(|s| Spans::parse(&again).key_at(s.start).map(str::to_string));
            let named: Vec<&str> = at
                .map(|key| {
                    overrides
                        .iter()
                        .filter(|o| o.touches(&key))
                        .map(|o| o.assignment.as_str())
                        .collect()
                })
                .unwrap_or_default();
            let culprit = if named.is_empty() {
                last.assignment.clone()
            } else {
                named.join(" --set ")
            };
            ScenarioError::Override {
                assignment: culprit,
                message: humanize(e.message()),
            }
        })?;
    }
    let ctx = Ctx {
        file,
        text,
        spans: &spans,
        overrides,
        base_dir,
    };
    let scenario = validate(&wire, &ctx)?;
    let resolved_toml = toml::to_string(&resolve(&scenario)).map_err(|e| ScenarioError::Read {
        file: file.to_string(),
        reason: format!("cannot write the resolved scenario: {e}"),
    })?;
    Ok(LoadedScenario {
        scenario,
        resolved_toml,
        file: file.to_string(),
    })
}

// ---------------------------------------------------------------- locations

/// Key spans of the original text, for pointing at the offending key.
pub(crate) struct Spans {
    /// `(dotted key path, key span, value span)` for every key in the file.
    keys: Vec<(String, Range<usize>, Range<usize>)>,
}

impl Spans {
    fn parse(text: &str) -> Spans {
        let mut keys = Vec::new();
        if let Ok(doc) = toml::de::DeTable::parse(text) {
            collect(doc.get_ref(), "", &mut keys);
        }
        Spans { keys }
    }

    pub(crate) fn key_span(&self, path: &str) -> Option<Range<usize>> {
        self.keys
            .iter()
            .find(|(k, _, _)| k == path)
            .map(|(_, s, _)| s.clone())
    }

    /// The deepest key whose key or value span contains `offset`.
    fn key_at(&self, offset: usize) -> Option<&str> {
        self.keys
            .iter()
            .filter(|(_, k, v)| k.contains(&offset) || v.contains(&offset) || k.start == offset)
            .max_by_key(|(p, _, _)| p.matches('.').count())
            .map(|(p, _, _)| p.as_str())
    }
}

fn collect(
    table: &toml::de::DeTable<'_>,
    prefix: &str,
    out: &mut Vec<(String, Range<usize>, Range<usize>)>,
) {
    for (k, v) in table.iter() {
        let name: &str = k.get_ref().as_ref();
        let path = if prefix.is_empty() {
            name.to_string()
        } else {
            format!("{prefix}.{name}")
        };
        out.push((path.clone(), k.span(), v.span()));
        if let toml::de::DeValue::Table(t) = v.get_ref() {
            collect(t, &path, out);
        }
    }
}

/// 1-based line and column of a byte offset in `text` (clamped to its
/// end), as every error of the loader and the sweep file reports them.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rfind('\n').map_or(offset, |i| offset - i - 1) + 1;
    (line, column)
}

fn syntax_error(file: &str, text: &str, spans: &Spans, e: &toml::de::Error) -> ScenarioError {
    let start = e.span().map_or(0, |s| s.start);
    let (line, column) = line_col(text, start);
    let message = humanize(e.message().trim());
    let mut key = spans.key_at(start).map(str::to_string);
    // An unknown field is named in backticks: point at that key itself.
    if let Some(field) = message
        .strip_prefix("unknown field `")
        .and_then(|r| r.split('`').next())
    {
        let parent = key.clone().unwrap_or_default();
        let candidates = [
            format!("{parent}.{field}"),
            field.to_string(),
            parent
                .rsplit_once('.')
                .map_or(String::new(), |(p, _)| format!("{p}.{field}")),
        ];
        if let Some((path, span)) = candidates
            .iter()
            .find_map(|c| spans.key_span(c).map(|s| (c.clone(), s)))
        {
            let (line, column) = line_col(text, span.start);
            return ScenarioError::Syntax {
                file: file.to_string(),
                line,
                column,
                key: Some(path),
                message,
            };
        }
    }
    if key.as_deref() == Some("") {
        key = None;
    }
    ScenarioError::Syntax {
        file: file.to_string(),
        line,
        column,
        key,
        message,
    }
}

/// Says serde's Rust type names the way a scenario author reads them.
fn humanize(message: &str) -> String {
    message
        .replace("expected i64", "expected an integer")
        .replace("expected f64", "expected a number")
        .replace("expected u64", "expected a non-negative integer")
        .replace("expected usize", "expected a non-negative integer")
}

// ---------------------------------------------------------------- validation

fn validate(wire: &ScenarioWire, ctx: &Ctx<'_>) -> Result<Scenario, ScenarioError> {
    let m = &wire.scenario;
    let name = ctx.name("scenario.name", &m.name)?;
    let seed = match m.seed {
        None => 1,
        Some(s) if s >= 0 => s as u64,
        Some(s) => {
            return Err(ctx.invalid(
                "scenario.seed",
                Violation::MustNotBeNegative { got: s as f64 },
            ));
        }
    };
    let seeds = ctx.at_least_one("scenario.seeds", m.seeds, DEFAULT_SEEDS)?;
    let trials = ctx.at_least_one("scenario.trials", m.trials, DEFAULT_TRIALS)?;
    let trajectory_reps = ctx.non_negative(
        "scenario.trajectory_reps",
        m.trajectory_reps,
        DEFAULT_TRAJECTORY_REPS,
    )?;
    let found = family::tables_present(wire);
    if found.len() != 1 {
        let key = found.get(1).copied().unwrap_or("scenario");
        let found = if found.is_empty() {
            "none".to_string()
        } else {
            found.join(", ")
        };
        return Err(ctx.invalid(
            key,
            Violation::ExactlyOneFamily {
                found,
                expected: Family::tables_listed(),
            },
        ));
    }
    let family = family::validate(wire, ctx)?.expect("exactly one family table was found above");
    if !matches!(family, Family::Trials(_))
        && let Some(name) = wire.controllers.keys().next()
    {
        return Err(ctx.invalid(
            &format!("controllers.{name}"),
            Violation::KeyDoesNotApply {
                family: "scenario",
                kind: family.name().to_string(),
            },
        ));
    }
    Ok(Scenario {
        name,
        description: m.description.clone().unwrap_or_default(),
        seed,
        seeds,
        trials,
        trajectory_reps,
        family,
    })
}

// ---------------------------------------------------------------- resolved form

fn resolve(s: &Scenario) -> ScenarioWire {
    let mut wire = ScenarioWire::new(MetaWire {
        name: s.name.clone(),
        description: Some(s.description.clone()),
        seed: Some(s.seed as i64),
        seeds: Some(s.seeds as i64),
        trials: Some(s.trials as i64),
        trajectory_reps: Some(s.trajectory_reps as i64),
    });
    family::resolve(&s.family, &mut wire);
    wire
}
