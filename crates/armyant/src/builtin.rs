//! The shipped scenarios, embedded so `armyant list` and `armyant run NAME`
//! work from any folder.

/// `(name, TOML text)` of every shipped scenario.
pub const SCENARIOS: [(&str, &str); 2] = [
    ("animat", include_str!("../../../scenarios/animat.toml")),
    (
        "animat-lab",
        include_str!("../../../scenarios/animat-lab.toml"),
    ),
];

/// The embedded text of a shipped scenario.
pub fn find(name: &str) -> Option<&'static str> {
    SCENARIOS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
