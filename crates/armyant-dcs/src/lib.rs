//! armyant-dcs (under construction).
#![warn(missing_docs)]
