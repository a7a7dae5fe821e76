//! What the binary's end-to-end tests share: running `armyant`, reading
//! its output, finding the repository. (Each test file uses a part.)
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the binary under test with `args` in `cwd`.
pub fn armyant(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armyant"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

/// The repository's root (for shipped scenarios and files).
pub fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Output bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Asserts that a command was refused as bad input: exit 2, and its
/// stderr says `needle`.
pub fn assert_refused(o: &Output, needle: &str) {
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "expected {needle:?} in: {err}");
}
