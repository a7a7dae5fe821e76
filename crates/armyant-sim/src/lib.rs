//! armyant-sim (under construction).
#![warn(missing_docs)]
