//! The shipped scenarios, embedded so `armyant list` and `armyant run NAME`
//! work from any folder.

/// `(name, TOML text)` of every shipped scenario.
pub const SCENARIOS: &[(&str, &str)] = &[
    ("animat", include_str!("../../../scenarios/animat.toml")),
    (
        "animat-lab",
        include_str!("../../../scenarios/animat-lab.toml"),
    ),
    // heartbeat (SPEC §6)
    (
        "heartbeat",
        include_str!("../../../scenarios/heartbeat.toml"),
    ),
    (
        "heartbeat-four",
        include_str!("../../../scenarios/heartbeat-four.toml"),
    ),
    (
        "heartbeat-leader",
        include_str!("../../../scenarios/heartbeat-leader.toml"),
    ),
    (
        "heartbeat-sweep",
        include_str!("../../../scenarios/heartbeat-sweep.toml"),
    ),
    (
        "heartbeat-sweep-forms",
        include_str!("../../../scenarios/heartbeat-sweep-forms.toml"),
    ),
    (
        "heartbeat-channel",
        include_str!("../../../scenarios/heartbeat-channel.toml"),
    ),
    (
        "heartbeat-speed",
        include_str!("../../../scenarios/heartbeat-speed.toml"),
    ),
    (
        "heartbeat-load",
        include_str!("../../../scenarios/heartbeat-load.toml"),
    ),
    (
        "heartbeat-pallet",
        include_str!("../../../scenarios/heartbeat-pallet.toml"),
    ),
    (
        "heartbeat-leave",
        include_str!("../../../scenarios/heartbeat-leave.toml"),
    ),
    // tracking (SPEC §9)
    (
        "tracking-timeline",
        include_str!("../../../scenarios/tracking-timeline.toml"),
    ),
    ("catch", include_str!("../../../scenarios/catch.toml")),
    (
        "catch-sweep",
        include_str!("../../../scenarios/catch-sweep.toml"),
    ),
    // dcs (SPEC §8)
    (
        "labmate-ideal",
        include_str!("../../../scenarios/labmate-ideal.toml"),
    ),
    (
        "labmate-realistic",
        include_str!("../../../scenarios/labmate-realistic.toml"),
    ),
    (
        "labmate-smoke",
        include_str!("../../../scenarios/labmate-smoke.toml"),
    ),
    // navigation (SPEC §7)
    (
        "course-bob",
        include_str!("../../../scenarios/course-bob.toml"),
    ),
    (
        "course-calvin",
        include_str!("../../../scenarios/course-calvin.toml"),
    ),
    (
        "navigation-compare",
        include_str!("../../../scenarios/navigation-compare.toml"),
    ),
    (
        "ssx-fuzzy",
        include_str!("../../../scenarios/ssx-fuzzy.toml"),
    ),
];

/// The embedded text of a shipped scenario.
pub fn find(name: &str) -> Option<&'static str> {
    SCENARIOS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
