//! The validated, typed scenario the experiment runs.

/// A scenario that passed validation.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Scenario name (an identifier).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Run seed.
    pub seed: u64,
    /// Number of independent repetitions.
    pub seeds: usize,
    /// Trials per repetition.
    pub trials: usize,
    /// Repetitions whose trajectories are recorded.
    pub trajectory_reps: usize,
    /// What kind of experiment, with its settings.
    pub family: Family,
}

macro_rules! define_family {
    ($( $(#[$doc:meta])* $variant:ident: $module:ident::{$config:ident, $wire:ident},
        table $table:ident, name $name:literal; )*) => {
        /// The kinds of experiment a scenario file can hold, each with its
        /// own top-level table; a file holds exactly one. Generated from
        /// [`crate::for_each_family!`], the one list of families.
        #[derive(Debug, Clone, PartialEq)]
        #[allow(clippy::large_enum_variant)] // built once per run; boxing would buy nothing
        pub enum Family {
            $( $(#[$doc])* $variant(crate::family::$module::$config), )*
        }

        impl Family {
            /// Every family's name, in list order.
            pub const NAMES: &'static [&'static str] = &[$($name),*];
            /// Every family's top-level table, in list order.
            pub const TABLES: &'static [&'static str] = &[$(stringify!($table)),*];

            /// The family's name as used in docs and errors.
            pub fn name(&self) -> &'static str {
                match self {
                    $( Family::$variant(_) => $name, )*
                }
            }
        }
    };
}

crate::for_each_family!(define_family);

impl Family {
    /// The tables a scenario may hold, as the "exactly one family" error
    /// lists them: `[environment] (with [controllers.*]), [heartbeat], …`.
    pub fn tables_listed() -> String {
        Family::TABLES
            .iter()
            .map(|t| {
                if *t == "environment" {
                    "[environment] (with [controllers.*])".to_string()
                } else {
                    format!("[{t}]")
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Scenario {
    /// The trial settings, when this is a trial-based scenario.
    pub fn trials_config(&self) -> Option<&crate::family::trials::TrialsConfig> {
        match &self.family {
            Family::Trials(t) => Some(t),
            _ => None,
        }
    }
}
