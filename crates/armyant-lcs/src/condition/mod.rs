//! Condition (and action) word representations. Today: the bit-parallel
//! ternary alphabet {0, 1, #} ([`ternary`]); later issues add real-valued
//! intervals beside it.

pub mod ternary;

pub use ternary::{Symbol, Ternary};
