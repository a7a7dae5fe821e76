//! armyant-lcs (under construction).
#![warn(missing_docs)]
