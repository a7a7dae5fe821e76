//! The sweep file: text → [`SweepFile`], every problem named by file, line,
//! column and key.
//!
//! ```toml
//! scenario = "dlcs-animat"          # shipped name or a path (relative to the sweep file)
//! seeds = [101, 102, 103]           # run seeds; every cell runs once per seed
//! design = "one-at-a-time"          # or "grid"; or `design_csv = "design.csv"` instead of [vary]
//! metrics = ["dlcs.success_rate"]   # summary.json metric keys to collect (default: all)
//! [set]                             # fixed overrides applied to every cell (TOML values)
//! "scenario.seeds" = 20
//! [vary]                            # key -> list of alternatives (TOML values)
//! "environment.crash" = ["block", "slide", "pass"]
//! ```

use crate::error::SweepError;
use serde::Deserialize;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// How the cells are made from the swept keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Design {
    /// A base cell with every key at the scenario's own value (after
    /// `[set]`), then one cell per (key, alternative) with the other keys at
    /// the base.
    OneAtATime,
    /// The full factorial over `[vary]`, the last key changing fastest.
    Grid,
    /// One cell per row of a CSV of override columns (`design_csv`).
    Csv,
}

impl Design {
    /// The name in the sweep file and the manifest.
    pub fn name(self) -> &'static str {
        match self {
            Design::OneAtATime => "one-at-a-time",
            Design::Grid => "grid",
            Design::Csv => "csv",
        }
    }

    /// The design named `s` in a manifest.
    pub fn from_name(s: &str) -> Option<Design> {
        [Design::OneAtATime, Design::Grid, Design::Csv]
            .into_iter()
            .find(|d| d.name() == s)
    }
}

/// Where a value came from, to point at it in an error.
#[derive(Debug, Clone, PartialEq)]
pub struct Origin {
    /// The file (the sweep file or the design CSV).
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// The key as the sweep author reads it: `set."scenario.seeds"`,
    /// `vary."environment.crash"`, or a CSV column.
    pub key: String,
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}:{}:{}: key `{}`",
            self.file, self.line, self.column, self.key
        )
    }
}

/// One override with the place it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The scenario's dotted key path.
    pub key: String,
    /// The value (TOML).
    pub value: toml::Value,
    /// Where it was written.
    pub origin: Origin,
}

/// A swept key and its alternatives.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The scenario's dotted key path.
    pub key: String,
    /// The alternatives in file order, each with its place.
    pub alternatives: Vec<Setting>,
}

/// A validated sweep file.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFile {
    /// The sweep file as given.
    pub file: String,
    /// The sweep's name: `name = "..."`, or the file's stem.
    pub name: String,
    /// `scenario` as written.
    pub scenario: String,
    /// Where `scenario` was written.
    pub scenario_origin: Origin,
    /// The folder the sweep file is in (relative paths start here).
    pub base_dir: PathBuf,
    /// Run seeds; every cell runs once per seed.
    pub seeds: Vec<u64>,
    /// The design.
    pub design: Design,
    /// Metric keys to collect (`None`: all).
    pub metrics: Option<Vec<String>>,
    /// `[set]`: applied to every cell, in file order.
    pub set: Vec<Setting>,
    /// `[vary]` (one-at-a-time and grid), in file order.
    pub vary: Vec<Axis>,
    /// The design CSV's rows (design `csv`): each row's settings, empty
    /// fields left out.
    pub csv_rows: Vec<Vec<Setting>>,
    /// The design CSV's columns (design `csv`).
    pub csv_keys: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepWire {
    name: Option<String>,
    scenario: String,
    seeds: Vec<i64>,
    design: Option<String>,
    design_csv: Option<String>,
    metrics: Option<Vec<String>>,
    #[serde(default)]
    set: toml::Table,
    vary: Option<toml::Table>,
}

/// Key spans of the sweep file.
struct Spans {
    keys: Vec<KeySpan>,
}

/// `(path, key span, value span, element spans for an array)`.
type KeySpan = (Vec<String>, Range<usize>, Range<usize>, Vec<Range<usize>>);

impl Spans {
    fn parse(text: &str) -> Spans {
        let mut keys = Vec::new();
        if let Ok(doc) = toml::de::DeTable::parse(text) {
            collect(doc.get_ref(), &[], &mut keys);
        }
        Spans { keys }
    }

    fn find(&self, path: &[&str]) -> Option<&KeySpan> {
        self.keys
            .iter()
            .find(|(p, ..)| p.len() == path.len() && p.iter().zip(path).all(|(a, b)| a == b))
    }
}

fn collect(table: &toml::de::DeTable<'_>, prefix: &[String], out: &mut Vec<KeySpan>) {
    for (k, v) in table.iter() {
        let mut path = prefix.to_vec();
        path.push(k.get_ref().to_string());
        let elements = match v.get_ref() {
            toml::de::DeValue::Array(a) => a.iter().map(|e| e.span()).collect(),
            _ => Vec::new(),
        };
        out.push((path.clone(), k.span(), v.span(), elements));
        if let toml::de::DeValue::Table(t) = v.get_ref() {
            collect(t, &path, out);
        }
    }
}

/// The key as a sweep author reads it: `vary."environment.crash"`.
fn shown(path: &[&str]) -> String {
    path.iter()
        .map(|p| {
            if p.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                (*p).to_string()
            } else {
                format!("\"{p}\"")
            }
        })
        .collect::<Vec<_>>()
        .join(".")
}

struct Reader<'a> {
    file: &'a str,
    text: &'a str,
    spans: Spans,
}

impl Reader<'_> {
    fn origin_at(&self, offset: usize, key: String) -> Origin {
        let (line, column) = armyant_scenario::load::line_col(self.text, offset);
        Origin {
            file: self.file.to_string(),
            line,
            column,
            key,
        }
    }

    /// Where `path` is written (its key), or line 0 when it is not.
    fn origin(&self, path: &[&str]) -> Origin {
        match self.spans.find(path) {
            Some((_, k, ..)) => self.origin_at(k.start, shown(path)),
            None => Origin {
                file: self.file.to_string(),
                line: 0,
                column: 0,
                key: shown(path),
            },
        }
    }

    /// Where element `i` of the array at `path` is written.
    fn element_origin(&self, path: &[&str], i: usize) -> Origin {
        match self.spans.find(path).and_then(|(_, _, _, e)| e.get(i)) {
            Some(span) => self.origin_at(span.start, shown(path)),
            None => self.origin(path),
        }
    }

    fn bad(&self, path: &[&str], message: impl Into<String>) -> SweepError {
        SweepError::Sweep {
            origin: Box::new(self.origin(path)),
            message: message.into(),
        }
    }
}

/// Reads and checks a sweep file.
pub fn read(path: &Path) -> Result<SweepFile, SweepError> {
    let file = path.display().to_string();
    let text = armyant_core::input::read_text(path, armyant_core::input::MAX_INPUT_BYTES).map_err(
        |e| SweepError::Read {
            path: path.to_path_buf(),
            reason: e.to_string(),
        },
    )?;
    let stem = path
        .file_stem()
        .map_or_else(|| "sweep".to_string(), |s| s.to_string_lossy().into_owned());
    let base = path
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    parse(&text, &file, &stem, &base)
}

/// Checks a sweep file's text. `file` names it in errors, `stem` is the
/// default name, `base_dir` is where relative paths start.
pub fn parse(text: &str, file: &str, stem: &str, base_dir: &Path) -> Result<SweepFile, SweepError> {
    let r = Reader {
        file,
        text,
        spans: Spans::parse(text),
    };
    let wire: SweepWire = toml::from_str(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        let (line, column) = armyant_scenario::load::line_col(text, offset);
        SweepError::Syntax {
            file: file.to_string(),
            line,
            column,
            message: e.message().trim().to_string(),
        }
    })?;

    let name = wire.name.clone().unwrap_or_else(|| stem.to_string());
    if name.is_empty()
        || !name.starts_with(|c: char| c.is_ascii_alphanumeric())
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.')
    {
        return Err(r.bad(
            &["name"],
            format!(
                "`{name}` is not a sweep name (it names the sweep folder): use letters, digits, `-`, `_` and `.`{}",
                if wire.name.is_none() {
                    "; the file's name is used when `name` is absent"
                } else {
                    ""
                }
            ),
        ));
    }

    if wire.seeds.is_empty() {
        return Err(r.bad(
            &["seeds"],
            "needs at least one run seed, e.g. seeds = [1, 2, 3]",
        ));
    }
    let mut seeds = Vec::with_capacity(wire.seeds.len());
    for (i, &s) in wire.seeds.iter().enumerate() {
        let at = || r.element_origin(&["seeds"], i);
        if s < 0 {
            return Err(SweepError::Sweep {
                origin: Box::new(at()),
                message: format!("a run seed must not be negative, got {s}"),
            });
        }
        if seeds.contains(&(s as u64)) {
            return Err(SweepError::Sweep {
                origin: Box::new(at()),
                message: format!("seed {s} is listed twice"),
            });
        }
        seeds.push(s as u64);
    }

    if let Some(m) = &wire.metrics {
        if m.is_empty() {
            return Err(r.bad(
                &["metrics"],
                "is empty; leave it out to collect every metric",
            ));
        }
        for (i, k) in m.iter().enumerate() {
            if m[..i].contains(k) {
                return Err(SweepError::Sweep {
                    origin: Box::new(r.element_origin(&["metrics"], i)),
                    message: format!("metric `{k}` is listed twice"),
                });
            }
        }
    }

    let mut set = Vec::new();
    for (k, v) in &wire.set {
        check_key(&r, &["set", k], k)?;
        set.push(Setting {
            key: k.clone(),
            value: v.clone(),
            origin: r.origin(&["set", k]),
        });
    }

    let design = match (&wire.design, &wire.vary, &wire.design_csv) {
        (_, Some(_), Some(_)) => {
            return Err(r.bad(
                &["design_csv"],
                "a sweep has either [vary] or `design_csv`, not both",
            ));
        }
        (None, None, None) => {
            return Err(r.bad(
                &["vary"],
                "nothing is swept: add [vary] (with design = \"grid\" or \"one-at-a-time\") or design_csv = \"design.csv\"",
            ));
        }
        (Some(d), None, None) => {
            return Err(r.bad(
                &["design"],
                format!("design `{d}` needs a [vary] table of key = [alternatives]"),
            ));
        }
        (None, Some(_), None) => {
            return Err(r.bad(
                &["vary"],
                "needs design = \"grid\" (full factorial) or design = \"one-at-a-time\"",
            ));
        }
        (Some(d), Some(_), None) => match d.as_str() {
            "grid" => Design::Grid,
            "one-at-a-time" => Design::OneAtATime,
            other => {
                return Err(r.bad(
                    &["design"],
                    format!("unknown design `{other}`, expected one of: grid, one-at-a-time (or design_csv = \"FILE\" instead of [vary])"),
                ));
            }
        },
        (d, None, Some(_)) => match d.as_deref() {
            None | Some("csv") => Design::Csv,
            Some(other) => {
                return Err(r.bad(
                    &["design"],
                    format!("design `{other}` does not go with design_csv (leave `design` out, or write \"csv\")"),
                ));
            }
        },
    };

    let mut vary = Vec::new();
    if let Some(table) = &wire.vary {
        if table.is_empty() {
            return Err(r.bad(
                &["vary"],
                "is empty: the grid has no cells; add key = [alternatives]",
            ));
        }
        for (k, v) in table {
            check_key(&r, &["vary", k], k)?;
            let toml::Value::Array(alts) = v else {
                return Err(r.bad(
                    &["vary", k],
                    format!(
                        "must be a list of alternatives, e.g. \"{k}\" = [a, b]; got {} (write dotted keys in quotes)",
                        kind(v)
                    ),
                ));
            };
            if alts.is_empty() {
                return Err(r.bad(&["vary", k], "has no alternatives: the grid is empty"));
            }
            let mut alternatives: Vec<Setting> = Vec::with_capacity(alts.len());
            for (i, a) in alts.iter().enumerate() {
                let origin = r.element_origin(&["vary", k], i);
                if alternatives.iter().any(|b| &b.value == a) {
                    return Err(SweepError::Sweep {
                        origin: Box::new(origin),
                        message: format!("alternative {a} is listed twice"),
                    });
                }
                alternatives.push(Setting {
                    key: k.clone(),
                    value: a.clone(),
                    origin,
                });
            }
            if set.iter().any(|s| s.key == *k) {
                return Err(r.bad(
                    &["vary", k],
                    "is also in [set]; a key is either fixed or swept",
                ));
            }
            vary.push(Axis {
                key: k.clone(),
                alternatives,
            });
        }
    }

    let (mut csv_rows, mut csv_keys) = (Vec::new(), Vec::new());
    if let Some(csv_file) = &wire.design_csv {
        let path = base_dir.join(csv_file);
        let (rows, keys) = read_design_csv(&path, &r)?;
        for k in &keys {
            if set.iter().any(|s| s.key == *k) {
                return Err(r.bad(
                    &["design_csv"],
                    format!(
                        "column `{k}` of {} is also in [set]; a key is either fixed or swept",
                        path.display()
                    ),
                ));
            }
        }
        csv_rows = rows;
        csv_keys = keys;
    }

    Ok(SweepFile {
        file: file.to_string(),
        name,
        scenario: wire.scenario.clone(),
        scenario_origin: r.origin(&["scenario"]),
        base_dir: base_dir.to_path_buf(),
        seeds,
        design,
        metrics: wire.metrics,
        set,
        vary,
        csv_rows,
        csv_keys,
    })
}

fn kind(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "a list",
        toml::Value::Table(_) => "a table",
    }
}

fn check_key(r: &Reader<'_>, path: &[&str], key: &str) -> Result<(), SweepError> {
    if key.split('.').any(|p| p.trim().is_empty()) {
        return Err(r.bad(
            path,
            "expected a dotted key path such as \"scenario.seeds\"",
        ));
    }
    Ok(())
}

/// A design CSV: a header of scenario key paths, a row per cell; each
/// field a TOML value as `--set` takes it (a bare word is a string), an
/// empty field the scenario's own value.
fn read_design_csv(
    path: &Path,
    r: &Reader<'_>,
) -> Result<(Vec<Vec<Setting>>, Vec<String>), SweepError> {
    let shown_path = path.display().to_string();
    let text = armyant_core::input::read_text(path, armyant_core::input::MAX_INPUT_BYTES)
        .map_err(|e| r.bad(&["design_csv"], format!("cannot read {shown_path}: {e}")))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let at = |line: u64, key: &str, message: String| SweepError::Sweep {
        origin: Box::new(Origin {
            file: shown_path.clone(),
            line: line as usize,
            column: 0,
            key: key.to_string(),
        }),
        message,
    };
    let headers = reader
        .headers()
        .map_err(|e| at(1, "header", e.to_string()))?
        .clone();
    let keys: Vec<String> = headers.iter().map(str::to_string).collect();
    if keys.is_empty() || keys.iter().all(String::is_empty) {
        return Err(at(
            1,
            "header",
            "needs a header of scenario keys, e.g. environment.crash,scenario.seeds".into(),
        ));
    }
    for (i, k) in keys.iter().enumerate() {
        if k.split('.').any(|p| p.trim().is_empty()) {
            return Err(at(
                1,
                k,
                "is not a dotted key path such as scenario.seeds".into(),
            ));
        }
        if keys[..i].contains(k) {
            return Err(at(1, k, "is a column twice".into()));
        }
    }
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, csv::Position::line);
            at(line, "row", e.to_string())
        })?;
        let line = record.position().map_or(0, csv::Position::line);
        if rows.len() == crate::plan::MAX_CELLS {
            return Err(at(
                line,
                "row",
                format!(
                    "more than {} rows: a sweep may have at most {} cells",
                    crate::plan::MAX_CELLS,
                    crate::plan::MAX_CELLS
                ),
            ));
        }
        let mut row = Vec::new();
        for (k, field) in keys.iter().zip(record.iter()) {
            if field.is_empty() {
                continue;
            }
            let value = match toml::from_str::<toml::Table>(&format!("v = {field}")) {
                Ok(mut t) => t
                    .remove("v")
                    .unwrap_or(toml::Value::String(field.to_string())),
                Err(_) => toml::Value::String(field.to_string()),
            };
            row.push(Setting {
                key: k.clone(),
                value,
                origin: Origin {
                    file: shown_path.clone(),
                    line: line as usize,
                    column: 0,
                    key: k.clone(),
                },
            });
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(r.bad(
            &["design_csv"],
            format!("{shown_path} has a header but no rows: the design is empty"),
        ));
    }
    Ok((rows, keys))
}
