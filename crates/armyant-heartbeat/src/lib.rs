//! armyant-heartbeat (under construction).
#![warn(missing_docs)]
