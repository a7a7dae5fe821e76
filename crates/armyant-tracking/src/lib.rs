//! armyant-tracking (under construction).
#![warn(missing_docs)]
