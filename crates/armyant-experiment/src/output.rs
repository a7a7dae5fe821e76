//! The run folder, written whole or not at all.
//!
//! ```text
//! runs/<scenario>/<run-id>/
//!   scenario.resolved.toml   every setting, defaults included; re-runnable
//!   meta.json                armyant version, git commit, seed, config hash
//!   metrics.csv              a row per trial
//!   trajectories.csv         the recorded paths
//!   summary.json             {"metrics": {"<controller>.<metric>": number, …}, …}
//!   rules/<controller>/rep-NNN.rules   learned (or fixed) rule bases
//!   plots/                   added by the caller before commit
//! ```
//! Everything is written under a hidden `.<run-id>.partial` folder beside
//! the destination and renamed into place by [`StagedRun::commit`], so an
//! interrupted run never leaves a folder that looks complete.

use crate::recorded::Recorded;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Provenance of a run (`meta.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Meta {
    /// armyant's version.
    pub armyant_version: String,
    /// The git commit of the source, when known.
    pub git_commit: Option<String>,
    /// The scenario name.
    pub scenario: String,
    /// The scenario file as given.
    pub scenario_file: String,
    /// The run seed.
    pub seed: u64,
    /// SHA-256 of `scenario.resolved.toml` (with the run seed), hex.
    pub config_hash: String,
    /// UTC start time, RFC 3339.
    pub started: String,
    /// Worker threads asked for (results do not depend on it).
    pub threads: Option<usize>,
}

/// SHA-256 hex of a resolved scenario and its seed.
pub fn config_hash(resolved_toml: &str, seed: u64) -> String {
    let mut h = Sha256::new();
    h.update(resolved_toml.as_bytes());
    h.update(seed.to_le_bytes());
    h.finalize().iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// A run folder being written.
#[derive(Debug)]
pub struct StagedRun {
    partial: PathBuf,
    dest: PathBuf,
}

impl StagedRun {
    /// The folder being written (add more files here before committing).
    pub fn path(&self) -> &Path {
        &self.partial
    }

    /// Where the run will appear.
    pub fn destination(&self) -> &Path {
        &self.dest
    }

    /// Renames the finished folder into place.
    pub fn commit(self) -> std::io::Result<PathBuf> {
        std::fs::rename(&self.partial, &self.dest)?;
        Ok(self.dest)
    }

    /// Removes the partial folder.
    pub fn abandon(self) {
        let _ = std::fs::remove_dir_all(&self.partial);
    }
}

/// Why a run folder could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// `--out` names a folder that already has content.
    #[error("output folder {0} already exists and is not empty")]
    Exists(PathBuf),
    /// A file system error.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The default destination `runs/<scenario>/<run-id>` under `root`; the run
/// id is the UTC start time and seed, with a counter if taken.
pub fn default_destination(root: &Path, scenario: &str, started: &str, seed: u64) -> PathBuf {
    let stamp: String = started
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect();
    let base = root.join(scenario).join(format!("{stamp}-s{seed}"));
    let mut candidate = base.clone();
    let mut n = 2;
    while candidate.exists() {
        candidate = PathBuf::from(format!("{}-{n}", base.display()));
        n += 1;
    }
    candidate
}

fn write(dir: &Path, name: &str, contents: &[u8]) -> Result<(), OutputError> {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    let mut f = std::fs::File::create(&path).map_err(io(&path))?;
    f.write_all(contents).map_err(io(&path))?;
    f.sync_all().map_err(io(&path))
}

/// `summary.json`: `{"metrics": {...}, "metric_docs": {...}, ...}` plus the
/// family's own fields.
pub fn summary_json(record: &dyn Recorded, meta: &Meta) -> String {
    let docs: serde_json::Map<String, serde_json::Value> = record
        .metric_docs()
        .iter()
        .map(|(k, v)| {
            (
                (*k).to_string(),
                serde_json::Value::String((*v).to_string()),
            )
        })
        .collect();
    let mut v = serde_json::json!({
        "scenario": meta.scenario,
        "seed": meta.seed,
        "config_hash": meta.config_hash,
        "metrics": record.summary(),
        "metric_docs": docs,
    });
    if let (Some(obj), serde_json::Value::Object(extra)) = (v.as_object_mut(), record.info()) {
        for (k, x) in extra {
            obj.entry(k).or_insert(x);
        }
    }
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

/// Writes everything but the plots into a partial folder for `dest`.
pub fn stage(
    record: &dyn Recorded,
    meta: &Meta,
    resolved_toml: &str,
    dest: &Path,
) -> Result<StagedRun, OutputError> {
    if dest.exists() && std::fs::read_dir(dest).map_err(io(dest))?.next().is_some() {
        return Err(OutputError::Exists(dest.to_path_buf()));
    }
    if dest.exists() {
        std::fs::remove_dir(dest).map_err(io(dest))?;
    }
    let parent = dest.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(io(parent))?;
    let name = dest
        .file_name()
        .map_or_else(|| "run".into(), |n| n.to_string_lossy().into_owned());
    let partial = parent.join(format!(".{name}.partial"));
    if partial.exists() {
        std::fs::remove_dir_all(&partial).map_err(io(&partial))?;
    }
    std::fs::create_dir_all(&partial).map_err(io(&partial))?;
    let staged = StagedRun {
        partial,
        dest: dest.to_path_buf(),
    };
    let result = (|| {
        let dir = staged.path();
        write(dir, "scenario.resolved.toml", resolved_toml.as_bytes())?;
        let meta_json = serde_json::to_string_pretty(meta).unwrap_or_default() + "\n";
        write(dir, "meta.json", meta_json.as_bytes())?;
        for (name, contents) in record.files() {
            write(dir, &name, &contents)?;
        }
        write(dir, "summary.json", summary_json(record, meta).as_bytes())?;
        std::fs::create_dir_all(dir.join("plots")).map_err(io(dir))?;
        Ok(())
    })();
    match result {
        Ok(()) => Ok(staged),
        Err(e) => {
            staged.abandon();
            Err(e)
        }
    }
}

/// Why [`write_run_folder`] failed; nothing was left at the destination.
#[derive(Debug, thiserror::Error)]
pub enum RunFolderError {
    /// Staging the run folder failed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// `world.json` could not be written.
    #[error("cannot write world.json: {0}")]
    World(std::io::Error),
    /// A figure could not be drawn.
    #[error("cannot draw the plots: {0}")]
    Plots(armyant_plot::PlotError),
    /// The caller's extra files could not be written.
    #[error("{0}")]
    Extra(String),
    /// The finished folder could not be renamed into place.
    #[error("cannot move the run folder into place: {0}")]
    Commit(std::io::Error),
}

/// Writes a whole run folder for `record` at `dest`, as `armyant run` does:
/// [`stage`] (resolved scenario, `meta.json`, data files, `summary.json`),
/// `world.json` for the spatial families, the figures, then `extra` (more
/// files into the staged folder, e.g. report pages), and renames the folder
/// into place. On any failure the partial folder is removed.
pub fn write_run_folder(
    scenario: &armyant_scenario::Scenario,
    record: &crate::RunResult,
    meta: &Meta,
    resolved_toml: &str,
    dest: &Path,
    extra: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<PathBuf, RunFolderError> {
    let staged = stage(record.recorded(), meta, resolved_toml, dest)?;
    let result = (|| {
        // The world's geometry (issue 17), for the replay and anything else that draws it.
        if let Some(world) = crate::world::world_json(scenario, record) {
            std::fs::write(staged.path().join("world.json"), world)
                .map_err(RunFolderError::World)?;
        }
        record
            .recorded()
            .render(scenario, &staged.path().join("plots"))
            .map_err(RunFolderError::Plots)?;
        extra(staged.path()).map_err(RunFolderError::Extra)
    })();
    match result {
        Ok(()) => staged.commit().map_err(RunFolderError::Commit),
        Err(e) => {
            staged.abandon();
            Err(e)
        }
    }
}

/// RFC 3339 UTC time for a Unix timestamp (seconds).
pub fn rfc3339_utc(unix_secs: u64) -> String {
    let days = (unix_secs / 86_400) as i64;
    let secs = unix_secs % 86_400;
    // Civil-from-days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1_460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        secs / 3600,
        (secs / 60) % 60,
        secs % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc3339_formats_known_instants() {
        assert_eq!(rfc3339_utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(rfc3339_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(rfc3339_utc(1_797_183_600), "2026-12-13T17:40:00Z");
    }

    #[test]
    fn config_hash_depends_on_text_and_seed() {
        let a = config_hash("x", 1);
        assert_eq!(a.len(), 64);
        assert_ne!(a, config_hash("x", 2));
        assert_ne!(a, config_hash("y", 1));
    }

    #[test]
    fn an_existing_non_empty_destination_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("x"), "1").unwrap();
        let meta = Meta {
            armyant_version: "0".into(),
            git_commit: None,
            scenario: "s".into(),
            scenario_file: "s.toml".into(),
            seed: 1,
            config_hash: "h".into(),
            started: "t".into(),
            threads: None,
        };
        let err = stage(&crate::TrialsRecord::default(), &meta, "", dir.path()).unwrap_err();
        assert!(matches!(err, OutputError::Exists(_)));
    }
}
