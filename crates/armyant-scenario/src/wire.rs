//! The TOML shapes of a scenario file, exactly as written: every key known
//! (`deny_unknown_fields`), everything with a default optional. No meaning
//! is checked here; see [`crate::load`]. Each family's own table is in its
//! file under [`crate::family`].
//!
//! ```toml
//! [scenario]            # MetaWire
//! name = "animat"
//! seeds = 100
//! [environment]         # family::trials::EnvironmentWire
//! type = "animat"
//! [controllers.lcs]     # family::trials::ControllerWire, keyed by controller name
//! type = "lcs"
//! ```

use crate::family::trials::ControllerWire;
use indexmap::IndexMap;
use serde::{Deserialize, Serialize};

macro_rules! define_scenario_wire {
    ($( $(#[$doc:meta])* $variant:ident: $module:ident::{$config:ident, $wire:ident},
        table $table:ident, name $name:literal; )*) => {
        /// A whole scenario file: `[scenario]`, one family table (generated
        /// from [`crate::for_each_family!`]) and, for trials, the controllers.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct ScenarioWire {
            /// `[scenario]`: name, seeds, trials.
            pub scenario: MetaWire,
            $(
                $(#[$doc])*
                #[serde(default, skip_serializing_if = "Option::is_none")]
                pub $table: Option<crate::family::$module::$wire>,
            )*
            /// `[controllers.NAME]`: what a trials scenario compares, in file order.
            #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
            pub controllers: IndexMap<String, ControllerWire>,
        }

        impl ScenarioWire {
            /// `[scenario]` alone: no family table, no controllers.
            pub fn new(scenario: MetaWire) -> ScenarioWire {
                ScenarioWire {
                    scenario,
                    $( $table: None, )*
                    controllers: IndexMap::new(),
                }
            }
        }
    };
}

crate::for_each_family!(define_scenario_wire);

/// `[scenario]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetaWire {
    /// Scenario name: the run folder is `runs/<name>/`.
    pub name: String,
    /// One line for `armyant list`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The run seed (default 1); `--seed` overrides it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<i64>,
    /// Independent repetitions, each with its own derived streams (default 30).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<i64>,
    /// Trials per repetition; learning carries over between trials (default 20).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trials: Option<i64>,
    /// Repetitions whose paths are recorded for the trajectory plot (default 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory_reps: Option<i64>,
}
