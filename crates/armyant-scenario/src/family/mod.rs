//! The experiment families, one file each, and the one list of them.
//!
//! A family is the wire shape of its top-level table, its validated config,
//! `validate` (wire → config, with file/line/key errors through
//! [`crate::checks`]) and `resolve` (config → wire with every default spelt
//! out), joined by the crate-private `FamilySpec` trait. [`for_each_family!`]
//! is the only place that lists them: the [`crate::Family`] enum and its
//! names, the fields of [`crate::wire::ScenarioWire`], the
//! "exactly one family" check and its message, and the validate/resolve
//! dispatch are all generated from it — and so is the experiment side
//! (`armyant-experiment`'s `RunResult` and its run dispatch). Adding a
//! family is its own files plus one line there (`ARCHITECTURE.md` has the
//! recipe).

use crate::checks::Ctx;
use crate::error::ScenarioError;
use crate::wire::ScenarioWire;

mod classifier;
pub mod dcs;
pub mod dlcs;
pub mod docking;
pub mod heartbeat;
pub mod navigation;
pub mod qprs;
pub mod tracking;
pub mod trials;
pub mod xcs;

/// Calls `$callback! { … }` with every experiment family, one line each:
///
/// ```text
/// /// doc
/// Variant: module::{ConfigType, WireType}, table table_key, name "name";
/// ```
///
/// `module` is a module of [`crate::family`], `table_key` the family's
/// top-level TOML table (also the field of `ScenarioWire`), `name` the
/// family's name in docs, errors and `armyant list`. This is the one list of
/// families; everything that must name each family is generated from it.
#[macro_export]
macro_rules! for_each_family {
    ($callback:ident) => {
        $callback! {
            /// Controllers compared over trials in an environment
            /// (`[environment]` + `[controllers.*]`).
            Trials: trials::{TrialsConfig, EnvironmentWire}, table environment, name "trials";
            /// Coupled van der Pol oscillator networks (`[heartbeat]`, SPEC §6).
            Heartbeat: heartbeat::{HeartbeatConfig, HeartbeatWire}, table heartbeat, name "heartbeat";
            /// Vision tracking timing model and intercept (`[tracking]`, SPEC §9).
            Tracking: tracking::{TrackingConfig, TrackingWire}, table tracking, name "tracking";
            /// Dynamic cell structures with REINFORCE / adaptive critic (`[dcs]`, SPEC §8).
            Dcs: dcs::{DcsConfig, DcsWire}, table dcs, name "dcs";
            /// Behaviour-based navigation: subsumption and fuzzy control (`[navigation]`, SPEC §7).
            Navigation: navigation::{NavigationConfig, NavigationWire}, table navigation, name "navigation";
            /// XCS on the multiplexer and Woods (`[xcs]`, SPEC §2.4).
            Xcs: xcs::{XcsConfig, XcsWire}, table xcs, name "xcs";
            /// Interpolated Q against quantised Q on cart-pole (`[qprs]`, SPEC §2.3).
            Qprs: qprs::{QprsConfig, QprsWire}, table qprs, name "qprs";
            /// The distributed LCS (`[dlcs]`, SPEC §3).
            Dlcs: dlcs::{DlcsConfig, DlcsWire}, table dlcs, name "dlcs";
            /// Task decomposition on the docking task (`[docking]`, SPEC §4).
            Docking: docking::{DockingConfig, DockingWire}, table docking, name "docking";
        }
    };
}

/// The scenario side of a family: its config type validates its wire table
/// and spells itself out again.
pub(crate) trait FamilySpec: Sized {
    /// The family's top-level table as written.
    type Wire;
    /// Wire → config. `scenario` is the whole file, for the one family
    /// (trials) whose settings span two tables.
    fn validate(
        wire: &Self::Wire,
        scenario: &ScenarioWire,
        ctx: &Ctx<'_>,
    ) -> Result<Self, ScenarioError>;
    /// Config → wire, every default spelt out.
    fn resolve(&self) -> Self::Wire;
    /// Writes whatever else of the file the family owns (trials: the
    /// `[controllers.*]` tables). Nothing, by default.
    fn resolve_more(&self, _scenario: &mut ScenarioWire) {}
}

macro_rules! dispatch {
    ($( $(#[$doc:meta])* $variant:ident: $module:ident::{$config:ident, $wire:ident},
        table $table:ident, name $name:literal; )*) => {
        /// The family tables present in `wire`, in list order.
        pub(crate) fn tables_present(wire: &ScenarioWire) -> Vec<&'static str> {
            let mut found = Vec::new();
            $( if wire.$table.is_some() { found.push(stringify!($table)); } )*
            found
        }

        /// Validates the one family table present (the caller checked
        /// there is exactly one).
        pub(crate) fn validate(
            wire: &ScenarioWire,
            ctx: &Ctx<'_>,
        ) -> Result<Option<crate::Family>, ScenarioError> {
            $(
                if let Some(w) = &wire.$table {
                    return Ok(Some(crate::Family::$variant(
                        <$module::$config as FamilySpec>::validate(w, wire, ctx)?,
                    )));
                }
            )*
            Ok(None)
        }

        /// Writes `family`'s resolved table(s) into `wire`.
        pub(crate) fn resolve(family: &crate::Family, wire: &mut ScenarioWire) {
            match family {
                $(
                    crate::Family::$variant(c) => {
                        wire.$table = Some(FamilySpec::resolve(c));
                        FamilySpec::resolve_more(c, wire);
                    }
                )*
            }
        }
    };
}

crate::for_each_family!(dispatch);
