//! The runs of the experiment families, one file (or folder) each: a
//! [`FamilyRun`] impl on the family's validated config and a record type
//! implementing [`Recorded`]. [`RunResult`], [`run`] and [`jobs`] are
//! generated from [`armyant_scenario::for_each_family!`], the one list of
//! families.

use crate::recorded::Recorded;
use crate::run::{ExperimentError, RunCtx, RunOptions};
use armyant_core::Real;
use armyant_scenario::{Family, Scenario};
use std::collections::BTreeMap;

/// `impl FamilyRun for $config` by the family module's own
/// `run(scenario, config, opts, progress)` function (one progress step per
/// repetition).
macro_rules! family_run {
    ($config:ty => $record:ty) => {
        impl $crate::family::FamilyRun for $config {
            type Record = $record;

            fn run(
                &self,
                ctx: &$crate::run::RunCtx<'_>,
            ) -> Result<$record, $crate::run::ExperimentError> {
                run(ctx, self)
            }
        }
    };
}

pub mod dcs;
pub mod dlcs;
pub mod docking;
pub mod heartbeat;
pub mod navigation;
pub mod qprs;
pub mod tracking;
pub mod trials;
pub mod xcs;

/// The experiment side of a family, implemented on its validated config.
pub trait FamilyRun {
    /// What a run of the family records.
    type Record: Recorded + Clone + std::fmt::Debug;

    /// Runs the family's experiment. `progress(done, total)` is called as
    /// jobs finish, from worker threads; `total` is [`FamilyRun::jobs`].
    fn run(&self, ctx: &RunCtx<'_>) -> Result<Self::Record, ExperimentError>;

    /// How many progress steps [`FamilyRun::run`] reports (default: one per
    /// repetition).
    fn jobs(&self, scenario: &Scenario) -> usize {
        scenario.seeds
    }
}

macro_rules! define_run_result {
    ($( $(#[$doc:meta])* $variant:ident: $module:ident::{$config:ident, $wire:ident},
        table $table:ident, name $name:literal; )*) => {
        /// The record of a run of any family.
        #[derive(Debug, Clone)]
        pub enum RunResult {
            $(
                $(#[$doc])*
                $variant(<armyant_scenario::family::$module::$config as FamilyRun>::Record),
            )*
        }

        impl RunResult {
            /// The family's record behind the common trait.
            pub fn recorded(&self) -> &dyn Recorded {
                match self {
                    $( RunResult::$variant(r) => r, )*
                }
            }
        }

        /// Runs a scenario of any family.
        pub fn run(
            scenario: &Scenario,
            opts: &RunOptions,
            progress: &(dyn Fn(usize, usize) + Sync),
        ) -> Result<RunResult, ExperimentError> {
            run_ctx(&RunCtx::new(scenario, opts, progress))
        }

        /// Runs the scenario of `ctx` (with its job store, when it has one).
        pub fn run_ctx(ctx: &RunCtx<'_>) -> Result<RunResult, ExperimentError> {
            Ok(match &ctx.scenario.family {
                $( Family::$variant(c) => RunResult::$variant(c.run(ctx)?), )*
            })
        }

        /// How many progress steps [`run`] reports for a scenario.
        pub fn jobs(scenario: &Scenario) -> usize {
            match &scenario.family {
                $( Family::$variant(c) => c.jobs(scenario), )*
            }
        }
    };
}

armyant_scenario::for_each_family!(define_run_result);

impl RunResult {
    /// The trial record, when this was a trials run.
    pub fn trials(&self) -> Option<&trials::TrialsRecord> {
        match self {
            RunResult::Trials(r) => Some(r),
            _ => None,
        }
    }

    /// Summary metrics.
    pub fn summary(&self) -> BTreeMap<String, Real> {
        self.recorded().summary()
    }
}

/// Set-up shared by the families' unit tests.
#[cfg(test)]
pub(crate) mod test_support {
    use crate::run::RunOptions;
    use armyant_scenario::{Scenario, load_str};
    use std::path::Path;

    /// The scenario in `text` (a test's inline TOML), which must load.
    pub(crate) fn scenario(text: &str) -> Scenario {
        load_str(text, "test.toml", Path::new("."), &[])
            .unwrap_or_else(|e| panic!("test scenario must load: {e}"))
            .scenario
    }

    /// Run options with the run seed of the file and `threads` workers.
    pub(crate) fn opts(threads: usize) -> RunOptions {
        RunOptions {
            seed: None,
            threads: Some(threads),
        }
    }

    /// The scenario in `text` and its family's configuration, which must be
    /// `Family::$variant`.
    macro_rules! scenario_of {
        ($text:expr, $variant:ident) => {{
            let s = crate::family::test_support::scenario($text);
            let armyant_scenario::Family::$variant(c) = s.family.clone() else {
                panic!("not {}: {:?}", stringify!($variant), s.family)
            };
            (s, c)
        }};
    }
    pub(crate) use scenario_of;

    /// `run(ctx, config)` on the scenario in `text`, whose family must be
    /// `Family::$variant`, with `threads` workers: the record it returns.
    macro_rules! run_of {
        ($text:expr, $variant:ident, $threads:expr, $run:expr) => {{
            let (s, c) = crate::family::test_support::scenario_of!($text, $variant);
            let opts = crate::family::test_support::opts($threads);
            $run(&crate::run::RunCtx::new(&s, &opts, &|_, _| {}), &c).unwrap()
        }};
    }
    pub(crate) use run_of;
}
