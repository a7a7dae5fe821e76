//! What the binary's end-to-end tests share: running `armyant`, reading
//! its output, finding the repository. (Each test file uses a part.)
#![allow(dead_code)]

use std::ffi::OsStr;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};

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

/// What a spawned `armyant` finds as `ARMYANT_SWARM_KEY`.
#[derive(Debug, Clone, Copy)]
pub enum KeyEnv<'a> {
    /// Whatever the test's environment has.
    Inherit,
    /// This passphrase.
    Set(&'a str),
    /// None.
    Unset,
}

/// The binary under test as a command with `args` and the swarm key
/// variable as `key` (the one way the tests build an `armyant` process).
pub fn armyant_command<S: AsRef<OsStr>>(args: &[S], key: KeyEnv<'_>) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_armyant"));
    c.args(args);
    match key {
        KeyEnv::Inherit => {}
        KeyEnv::Set(k) => {
            c.env("ARMYANT_SWARM_KEY", k);
        }
        KeyEnv::Unset => {
            c.env_remove("ARMYANT_SWARM_KEY");
        }
    }
    c
}

/// [`armyant_command`] started in the background with `stdout` and
/// `stderr` as given.
pub fn spawn_armyant<S: AsRef<OsStr>>(
    args: &[S],
    key: KeyEnv<'_>,
    stdout: Stdio,
    stderr: Stdio,
) -> Child {
    armyant_command(args, key)
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
        .expect("the binary starts")
}
