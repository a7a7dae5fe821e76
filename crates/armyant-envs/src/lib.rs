//! armyant-envs (under construction).
#![warn(missing_docs)]
