//! armyant-control (under construction).
#![warn(missing_docs)]
