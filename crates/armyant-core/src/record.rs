//! Recorder sinks: everything observable leaves a library through here.

/// One recorded value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// An integer count or index.
    Int(i64),
    /// A real number.
    Real(f64),
    /// A flag.
    Bool(bool),
    /// A label.
    Text(String),
}

/// A sink for rows of named values, grouped into named tables
/// (`"trials"`, `"trajectory"`).
pub trait Recorder {
    /// Records one row of `table`.
    fn record(&mut self, table: &str, row: &[(&str, Value)]);
}

/// A recorder that keeps every row in memory, for tests and for building
/// plots after a run.
#[derive(Debug, Default, Clone)]
pub struct MemoryRecorder {
    /// `(table, row)` in the order recorded.
    pub rows: Vec<(String, Vec<(String, Value)>)>,
}

impl Recorder for MemoryRecorder {
    fn record(&mut self, table: &str, row: &[(&str, Value)]) {
        self.rows.push((
            table.to_string(),
            row.iter()
                .map(|(k, v)| (k.to_string(), v.clone()))
                .collect(),
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_recorder_keeps_rows_in_order() {
        let mut r = MemoryRecorder::default();
        r.record("t", &[("a", Value::Int(1))]);
        r.record("u", &[("b", Value::Bool(true))]);
        assert_eq!(r.rows.len(), 2);
        assert_eq!(r.rows[0].0, "t");
        assert_eq!(r.rows[1].1[0], ("b".to_string(), Value::Bool(true)));
    }
}
