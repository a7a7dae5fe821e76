//! Errors of the DCS crate.

/// What went wrong in a DCS call.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DcsError {
    /// A setting is out of its range.
    #[error("invalid DCS settings: {0}")]
    Invalid(&'static str),
    /// A vector has the wrong length.
    #[error("{what} has {got} components, expected {expected}")]
    Dimension {
        /// Which vector.
        what: &'static str,
        /// The length the network was built for.
        expected: usize,
        /// The length passed.
        got: usize,
    },
    /// The network has no unit yet, so it has no output.
    #[error("the network has no unit; insert a prior rule first")]
    Empty,
}
