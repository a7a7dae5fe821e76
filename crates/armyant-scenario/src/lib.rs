//! armyant-scenario (under construction).
#![warn(missing_docs)]
