//! armyant-experiment (under construction).
#![warn(missing_docs)]
