//! Integration tests of armyant-lcs, one module per purpose.

mod allocation;
mod common;
mod credit;
mod ga;
mod properties;
mod rulefile;
mod selection;
mod system;
mod validation;
