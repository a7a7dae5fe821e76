//! A closed set of named alternatives, read from a scenario by name: a
//! declared reconstruction choice (the animat's crash model, the classifier
//! system's no-match policy, …).

/// An enum whose alternatives have wire names. Implement `ALL` and `name`;
/// `from_name` and `names` follow.
pub trait Choice: Copy + Sized + 'static {
    /// Every alternative, in documentation order.
    const ALL: &'static [Self];

    /// The wire name.
    fn name(self) -> &'static str;

    /// The alternative with this wire name.
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|c| c.name() == name)
    }

    /// The wire names, comma separated (for error messages).
    fn names() -> String {
        Self::ALL
            .iter()
            .map(|c| c.name())
            .collect::<Vec<_>>()
            .join(", ")
    }
}
