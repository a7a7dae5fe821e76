//! Errors of scenario loading. Every one names where and what.

/// A broken validation rule. One variant per rule; the message says what
/// was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Violation {
    /// Counts such as `seeds`, `trials`, `max_steps`, `population` must be ≥ 1.
    #[error("must be at least 1, got {got}")]
    MustBeAtLeastOne {
        /// The value found.
        got: i64,
    },
    /// Values with an upper bound, such as `navigation.rocks` (a denser
    /// cave is rarely passable, and drawing one that is never ends) or
    /// `dcs.min_speed` (at most the Labmate's top speed).
    #[error("must be at most {max}, got {got}")]
    MustBeAtMost {
        /// The largest value accepted.
        max: f64,
        /// The value found.
        got: f64,
    },
    /// Counts with a lower bound above 1, such as `dcs.points` and
    /// `dcs.units_max` (at least 2).
    #[error("must be at least {min}, got {got}")]
    MustBeAtLeast {
        /// The smallest value accepted.
        min: i64,
        /// The value found.
        got: i64,
    },
    /// Counts and amounts that may be zero (jitter, noise, `trajectory_reps`)
    /// must still not be negative.
    #[error("must not be negative, got {got}")]
    MustNotBeNegative {
        /// The value found.
        got: f64,
    },
    /// Lengths, ranges and temperatures must be finite and > 0.
    #[error("must be a positive number, got {got}")]
    MustBePositive {
        /// The value found.
        got: f64,
    },
    /// Weights and other reals must at least be finite.
    #[error("must be a finite number, got {got}")]
    MustBeFinite {
        /// The value found.
        got: f64,
    },
    /// Rates such as crossover, mutation, `w_pen`, `dont_care_probability`.
    #[error("must be a probability in [0, 1], got {got}")]
    MustBeAProbability {
        /// The value found.
        got: f64,
    },
    /// The bid coefficient `b` of `B = b·S`.
    #[error("the bid coefficient must be in (0, 1], got {got}")]
    BidCoefficientMustBeInUnitInterval {
        /// The value found.
        got: f64,
    },
    /// Strengths must start above the floor they are clamped to.
    #[error("initial_strength ({initial}) must exceed strength_floor ({floor})")]
    InitialStrengthMustExceedFloor {
        /// `initial_strength`.
        initial: f64,
        /// `strength_floor`.
        floor: f64,
    },
    /// Names become file names and metric prefixes.
    #[error("`{got}` is not a name: use letters, digits, `-` and `_`, starting with a letter")]
    MustBeAName {
        /// The name found.
        got: String,
    },
    /// A scenario file holds exactly one experiment family.
    #[error("holds {found}; a scenario holds exactly one of {expected}")]
    ExactlyOneFamily {
        /// The family tables found (comma separated, or "none").
        found: String,
        /// Every family table ([`crate::Family::tables_listed`]).
        expected: String,
    },
    /// A scenario must run something.
    #[error("at least one controller is needed, e.g. [controllers.baseline] type = \"rules\"")]
    NeedsAController,
    /// A `type` key with an unknown value.
    #[error("unknown {family} type `{got}`, expected one of: {expected}")]
    UnknownType {
        /// `"environment"` or `"controller"`.
        family: &'static str,
        /// The value found.
        got: String,
        /// The accepted values.
        expected: String,
    },
    /// A reconstruction choice (issue 14) with an unknown value, e.g.
    /// `environment.crash = "bounce"`.
    #[error("unknown {choice} `{got}`, expected one of: {expected}")]
    UnknownChoice {
        /// What is chosen, e.g. `"crash model"`.
        choice: &'static str,
        /// The value found.
        got: String,
        /// The accepted values.
        expected: String,
    },
    /// A key that means nothing for this `type`.
    #[error("does not apply to a `{kind}` {family}")]
    KeyDoesNotApply {
        /// `"environment"` or `"controller"`.
        family: &'static str,
        /// The `type` it was given for.
        kind: String,
    },
    /// A key that this `type` needs.
    #[error("is required for a `{kind}` {family}")]
    KeyRequired {
        /// `"environment"` or `"controller"`.
        family: &'static str,
        /// The `type` that needs it.
        kind: String,
    },
    /// A map name that is not built in.
    #[error("unknown map `{got}`, expected one of: {expected}")]
    UnknownMap {
        /// The value found.
        got: String,
        /// The built-in maps.
        expected: String,
    },
    /// SPEC §5: the goal detectors see much further than the obstacle detectors.
    #[error("goal_range ({goal}) must exceed obstacle_range ({obstacle})")]
    GoalRangeMustExceedObstacleRange {
        /// `goal_range`.
        goal: f64,
        /// `obstacle_range`.
        obstacle: f64,
    },
    /// Sector spans and overlaps are angles of one side: (0, 180] degrees.
    #[error("must be an angle in (0, 180] degrees, got {got}")]
    AngleMustBeWithinHalfCircle {
        /// The value found.
        got: f64,
    },
    /// A rules file that could not be read.
    #[error("cannot read rules file `{path}`: {reason}")]
    RulesUnreadable {
        /// The path as resolved.
        path: String,
        /// The I/O error.
        reason: String,
    },
    /// A rules file with a syntax error.
    #[error("rules `{source_name}` line {line}: {reason}")]
    RulesMustParse {
        /// The rules source.
        source_name: String,
        /// 1-based line in the rules file.
        line: usize,
        /// What was wrong.
        reason: String,
    },
    /// A rule base whose words do not fit the environment's interface.
    #[error(
        "rules `{source_name}` have l={got_len}, k={got_k}; the environment needs l={want_len}, k={want_k}"
    )]
    RulesMustFitTheInterface {
        /// The rules source.
        source_name: String,
        /// Their message length.
        got_len: usize,
        /// Their conditions per rule.
        got_k: usize,
        /// The interface's message length.
        want_len: usize,
        /// The interface's conditions per rule.
        want_k: usize,
    },
    /// A setting that must agree with the task or with the others: one
    /// value per oscillator or state variable, an oscillator number that
    /// exists, a window inside the run, a multiplexer length `k + 2^k`, a
    /// threshold that is either relative or absolute, a grid small enough to
    /// store.
    #[error("must be {expected}, got {got}")]
    MustFit {
        /// What was expected, e.g. "3 values, one per oscillator".
        expected: String,
        /// What was found.
        got: String,
    },
    /// The classifier-system engine rejected the settings.
    #[error("classifier system settings rejected: {reason}")]
    LcsRejected {
        /// The engine's message.
        reason: String,
    },
    /// The intercept needs the object to move less than one sub-motion's
    /// reach per command (SPEC §9, the seed's equation 5: `v·c < d`).
    #[error(
        "the intercept needs v·c < d: an object at {speed} mm/s moves {per_command} mm per {c} ms sub-motion, but a sub-motion covers at most d = {d} mm"
    )]
    InterceptNeedsVcBelowD {
        /// The fastest conveyor speed (mm/s).
        speed: f64,
        /// `v·c` (mm).
        per_command: f64,
        /// `c` (ms).
        c: f64,
        /// `d` (mm).
        d: f64,
    },
    /// The DCS actor-critic's σ clamp must be an interval: `0 < sigma_min ≤
    /// sigma_max`.
    #[error("sigma_min = {min} must not exceed sigma_max = {max}")]
    SigmaClampReversed {
        /// `sigma_min`.
        min: f64,
        /// `sigma_max`.
        max: f64,
    },
    /// The docking robot's start circle must lie between the dock's contact
    /// distance and the arena wall (SPEC §4):
    /// `contact < start_distance − jitter` and `start_distance + jitter < arena_radius`.
    #[error(
        "the docking start distance {start} ± {jitter} must lie {}",
        docking_start_span(*contact, *radius)
    )]
    DockingStartOutsideArena {
        /// `start_distance`.
        start: f64,
        /// `start_jitter_distance`.
        jitter: f64,
        /// `contact`.
        contact: f64,
        /// `arena_radius` (infinite in the open scene).
        radius: f64,
    },
    /// A vehicle's cruise speed above the course's speed limit (SPEC §5.5).
    #[error("must not exceed the speed limit: cruise {cruise} km/h > limit {limit} km/h")]
    CruiseMustNotExceedSpeedLimit {
        /// The cruise speed (km/h).
        cruise: f64,
        /// The limit (km/h).
        limit: f64,
    },
    /// A fuzzy term or rule of `[navigation.fuzzy]` that cannot be used.
    #[error("{item}: {reason}")]
    FuzzyRuleBaseInvalid {
        /// Which entry, e.g. "rule 3 `IF range IS nearr THEN turn IS soft_left`".
        item: String,
        /// What is wrong and what was expected.
        reason: String,
    },
}

/// Why a scenario could not be loaded. Nothing has been run or written.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: cannot read the scenario: {reason}")]
    Read {
        /// The scenario file.
        file: String,
        /// The I/O error.
        reason: String,
    },
    /// TOML syntax, an unknown key, a wrong type, a missing key.
    #[error("{file}:{line}:{column}: {}{message}", key_prefix(key))]
    Syntax {
        /// The scenario file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The dotted key path, when known.
        key: Option<String>,
        /// The parser's message (what was expected).
        message: String,
    },
    /// A value that parses but breaks a rule.
    #[error("{file}:{line}:{column}: key `{key}` {violation}")]
    Invalid {
        /// The scenario file.
        file: String,
        /// 1-based line (0 when the value is a default).
        line: usize,
        /// 1-based column.
        column: usize,
        /// The dotted key path.
        key: String,
        /// The rule broken (boxed: keeps `Result`s small).
        violation: Box<Violation>,
    },
    /// A `--set key.path=value` that is malformed, unknown or invalid.
    #[error("--set {assignment}: {message}")]
    Override {
        /// The assignment as given.
        assignment: String,
        /// What was wrong.
        message: String,
    },
}

fn key_prefix(key: &Option<String>) -> String {
    match key {
        Some(k) => format!("key `{k}`: "),
        None => String::new(),
    }
}

impl ScenarioError {
    /// The violated rule, if this is a validation error.
    pub fn violation(&self) -> Option<&Violation> {
        match self {
            ScenarioError::Invalid { violation, .. } => Some(violation),
            _ => None,
        }
    }
}

/// Where a docking start may lie: between the contact distance and the
/// arena wall, or (the open scene, no wall) beyond the contact distance.
fn docking_start_span(contact: f64, radius: f64) -> String {
    if radius.is_finite() {
        format!("between the contact distance {contact} and the arena radius {radius}")
    } else {
        format!("beyond the contact distance {contact} (the open scene has no wall)")
    }
}
