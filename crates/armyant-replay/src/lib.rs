//! # armyant-replay
//!
//! Watch a recorded run. From a run folder (`armyant run`'s output) this
//! crate makes
//!
//! - [`replay`]: one self-contained `replay.html` — the world of
//!   `world.json` drawn to scale, every robot's recorded poses with a trail,
//!   its sensors lit when they fired, a colour for the rule or layer in
//!   control, rule exchanges as marks, play / pause / step / seek / speed
//!   and a side panel with the step's observation, action and payoff. All
//!   data is embedded; the page needs no network and opens from `file://`.
//! - [`report`]: `report.html` for a run (description, resolved settings,
//!   metrics with their meanings, every plot, the replay embedded) and an
//!   index of every run under a folder with their metrics side by side.
//!
//! The pages draw what the run recorded (`steps.csv`, `trajectories.csv`,
//! `track.csv`, `course_steps.csv`, `cave_paths.csv`, `world.json`); no
//! world is re-simulated, in Rust or in JavaScript. The crate depends on no
//! other armyant crate: a run folder is its only input. It never prints;
//! errors are [`ReplayError`].
#![warn(missing_docs)]

mod csv;
mod error;
mod html;
pub mod replay;
pub mod report;
pub mod run_dir;

pub use error::ReplayError;
pub use html::write_atomic;
pub use replay::{Replay, Selection, build_replay, replay_html};
pub use report::{index_html, report_html};
pub use run_dir::RunDir;
