//! The run folder's CSV files: comma-separated, a header line, no quoting
//! (armyant writes no field with a comma in it).

use crate::error::ReplayError;
use std::collections::HashMap;
use std::path::Path;

/// A parsed CSV file.
pub(crate) struct Table {
    cols: HashMap<String, usize>,
    pub(crate) rows: Vec<Vec<String>>,
}

impl Table {
    pub(crate) fn parse(path: &Path, text: &str) -> Result<Table, ReplayError> {
        let mut lines = text.lines();
        let header = lines.next().ok_or_else(|| ReplayError::BadFile {
            path: path.to_path_buf(),
            why: "empty file (no header line)".into(),
        })?;
        let cols: HashMap<String, usize> = header
            .split(',')
            .enumerate()
            .map(|(i, c)| (c.trim().to_string(), i))
            .collect();
        let n = cols.len();
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            if line.is_empty() {
                continue;
            }
            let row: Vec<String> = line.split(',').map(str::to_string).collect();
            if row.len() != n {
                return Err(ReplayError::BadFile {
                    path: path.to_path_buf(),
                    why: format!("line {} has {} fields, the header {n}", k + 2, row.len()),
                });
            }
            rows.push(row);
        }
        Ok(Table { cols, rows })
    }

    /// `(index, name)` of every column.
    pub(crate) fn names(&self) -> Vec<(usize, String)> {
        self.cols.iter().map(|(k, &i)| (i, k.clone())).collect()
    }

    pub(crate) fn has(&self, col: &str) -> bool {
        self.cols.contains_key(col)
    }

    pub(crate) fn idx(&self, path: &Path, col: &str) -> Result<usize, ReplayError> {
        self.cols
            .get(col)
            .copied()
            .ok_or_else(|| ReplayError::BadFile {
                path: path.to_path_buf(),
                why: format!("no column `{col}`"),
            })
    }
}

/// A number, or `None` for an empty field.
pub(crate) fn num(path: &Path, s: &str) -> Result<Option<f64>, ReplayError> {
    if s.is_empty() {
        return Ok(None);
    }
    s.parse::<f64>()
        .map(Some)
        .map_err(|_| ReplayError::BadFile {
            path: path.to_path_buf(),
            why: format!("`{s}` is not a number"),
        })
}
