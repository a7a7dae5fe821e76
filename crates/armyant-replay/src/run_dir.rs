//! A run folder, read.

use crate::csv::Table;
use crate::error::ReplayError;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The common files of a run folder.
#[derive(Debug, Clone)]
pub struct RunDir {
    /// The folder.
    pub path: PathBuf,
    /// `meta.json`.
    pub meta: Value,
    /// `summary.json`.
    pub summary: Value,
    /// `scenario.resolved.toml` (empty when absent).
    pub resolved: String,
    /// `world.json`, when the family writes one.
    pub world: Option<Value>,
    /// The run id when the folder is not yet at its final name (a run's
    /// pages are written while it is staged); else the folder's name.
    pub id: Option<String>,
}

fn read_json(path: &Path) -> Result<Value, ReplayError> {
    let text = std::fs::read_to_string(path).map_err(|source| ReplayError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| ReplayError::BadFile {
        path: path.to_path_buf(),
        why: e.to_string(),
    })
}

impl RunDir {
    /// True when `path` looks like a run folder (`meta.json` and `summary.json`).
    pub fn is_run(path: &Path) -> bool {
        path.join("meta.json").is_file() && path.join("summary.json").is_file()
    }

    /// Reads a run folder.
    pub fn open(path: &Path) -> Result<RunDir, ReplayError> {
        if !Self::is_run(path) {
            return Err(ReplayError::NotARun(path.to_path_buf()));
        }
        let world_path = path.join("world.json");
        Ok(RunDir {
            path: path.to_path_buf(),
            meta: read_json(&path.join("meta.json"))?,
            summary: read_json(&path.join("summary.json"))?,
            resolved: std::fs::read_to_string(path.join("scenario.resolved.toml"))
                .unwrap_or_default(),
            world: if world_path.is_file() {
                Some(read_json(&world_path)?)
            } else {
                None
            },
            id: None,
        })
    }

    /// The scenario name (`meta.json`).
    pub fn scenario(&self) -> String {
        self.meta["scenario"].as_str().unwrap_or("run").to_string()
    }

    /// The run id: [`RunDir::id`] when set, else the folder's name.
    pub fn id(&self) -> String {
        self.id.clone().unwrap_or_else(|| {
            self.path
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        })
    }

    /// The scenario's description (`[scenario] description` of the resolved file).
    pub fn description(&self) -> String {
        self.resolved
            .parse::<toml::Table>()
            .ok()
            .and_then(|t| {
                t.get("scenario")?
                    .get("description")?
                    .as_str()
                    .map(str::to_string)
            })
            .unwrap_or_default()
    }

    /// A CSV file of the folder, when present.
    pub(crate) fn table(&self, name: &str) -> Result<Option<(PathBuf, Table)>, ReplayError> {
        let p = self.path.join(name);
        if !p.is_file() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&p).map_err(|source| ReplayError::Io {
            path: p.clone(),
            source,
        })?;
        let t = Table::parse(&p, &text)?;
        Ok(Some((p, t)))
    }
}
