//! A run's size before it starts (issue 21: "long runs start blind"):
//! an order-of-magnitude count of the work and of the memory a validated
//! scenario asks for, so that `armyant run` and `armyant validate` can warn
//! above a threshold and refuse beyond a limit (unless `--force`) instead
//! of computing for hours or aborting on an allocation.
//!
//! **Work** is counted in *steps*: one environment (or integrator, or
//! training) step of one controller or agent — `seeds × trials × steps a
//! trial may take × controllers` (or agents × modes), with each family's
//! own step cap. **Memory** counts what grows with the settings: per-trial
//! records, rule populations (each thread holds one set at a time, and
//! final rules are kept), recorded trajectories and per-step traces, the
//! DCS's training points and units, the QPRS grid. Both are upper bounds of
//! the right order, not predictions: a run that reaches its goal early does
//! less. Arithmetic is in `f64`, so a product that overflows is `inf` and
//! refused, never wrapped.

use armyant_scenario::family::dcs::DcsTask;
use armyant_scenario::family::trials::ControllerKind;
use armyant_scenario::family::xcs::XcsTask;
use armyant_scenario::{Family, Scenario};

/// Steps above which a run is refused without `--force` (10¹²; at the
/// ~10⁶–10⁷ steps a second of these models, hours to days of CPU).
pub const WORK_LIMIT: f64 = 1e12;
/// Steps above which a warning is printed (10¹⁰).
pub const WORK_WARN: f64 = 1e10;
/// Bytes above which a run is refused without `--force` (16 GiB).
pub const MEMORY_LIMIT: f64 = 16.0 * GIB;
/// Bytes above which a warning is printed (2 GiB).
pub const MEMORY_WARN: f64 = 2.0 * GIB;

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;
/// Bytes of one recorded row (a trial's outcome, a sample of a curve).
const ROW: f64 = 64.0;
/// Bytes of one classifier (condition, action, strength, bookkeeping).
const RULE: f64 = 160.0;
/// Bytes of one recorded trajectory point (or per-step trace row).
const POINT: f64 = 48.0;

/// The estimated size of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Steps (see the module docs).
    pub work: f64,
    /// Bytes.
    pub memory: f64,
    /// How the work was counted, for messages (e.g.
    /// `seeds × trials × max_steps × controllers`).
    pub formula: &'static str,
}

/// What to do with a run of a given [`Budget`].
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Below both thresholds.
    Fine,
    /// Above a warning threshold: run, but say so.
    Warn(String),
    /// Beyond a limit: refuse unless forced.
    Refuse(String),
}

fn n(x: usize) -> f64 {
    x as f64
}

/// Readable count: `1.2e12`.
fn count(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2e}")
    } else {
        "more than 1e308".into()
    }
}

/// Readable bytes: `24.0 GiB`.
fn bytes(x: f64) -> String {
    if !x.is_finite() {
        "more than 1e308 bytes".into()
    } else if x >= GIB {
        format!("{:.1} GiB", x / GIB)
    } else {
        format!("{:.1} MiB", x / (1024.0 * 1024.0))
    }
}

impl Budget {
    /// The verdict against [`WORK_LIMIT`], [`MEMORY_LIMIT`] and the
    /// warning thresholds.
    pub fn verdict(&self) -> Verdict {
        let work = format!("about {} steps ({})", count(self.work), self.formula);
        let mem = format!("about {} of memory", bytes(self.memory));
        // NaN counts as over.
        let over_work = self.work.is_nan() || self.work > WORK_LIMIT;
        let over_mem = self.memory.is_nan() || self.memory > MEMORY_LIMIT;
        if over_work || over_mem {
            let mut why = Vec::new();
            if over_work {
                why.push(format!("{work}, beyond the limit of {}", count(WORK_LIMIT)));
            }
            if over_mem {
                why.push(format!(
                    "{mem}, beyond the limit of {}",
                    bytes(MEMORY_LIMIT)
                ));
            }
            return Verdict::Refuse(why.join("; "));
        }
        let mut why = Vec::new();
        if self.work > WORK_WARN {
            why.push(work);
        }
        if self.memory > MEMORY_WARN {
            why.push(mem);
        }
        if why.is_empty() {
            Verdict::Fine
        } else {
            Verdict::Warn(why.join("; "))
        }
    }
}

/// Rules a trials controller holds.
fn controller_rules(kind: &ControllerKind) -> f64 {
    match kind {
        ControllerKind::Rules { rules, .. } => n(rules.rules.len()),
        ControllerKind::Random => 0.0,
        ControllerKind::Lcs { params, .. } | ControllerKind::Qlcs { params, .. } => {
            n(params.population)
        }
    }
}

/// The estimated size of a run of `s` (see the module docs).
pub fn estimate(s: &Scenario) -> Budget {
    let (seeds, trials, traj) = (n(s.seeds), n(s.trials), n(s.trajectory_reps.min(s.seeds)));
    // Every family keeps at least a row per seed and trial.
    let rows = seeds * trials.max(1.0) * ROW;
    match &s.family {
        Family::Trials(c) => {
            let armyant_scenario::family::trials::EnvironmentConfig::Animat { params, .. } =
                &c.environment;
            let steps = f64::from(params.max_steps);
            // A step casts the obstacle rays: count every 8 rays (the
            // shipped animats cast 7) as one more step's work, so that
            // 2³² rays a step is refused, not run for ever (found by
            // bench/boundary.sh).
            let rays = (n(params.sensors.obstacle_rays) / 8.0).ceil().max(1.0);
            let units = n(c.controllers.len()).max(1.0);
            let rules: f64 = c
                .controllers
                .iter()
                .map(|k| controller_rules(&k.kind))
                .sum();
            Budget {
                work: seeds * trials * steps * units * rays,
                // rules: one set per thread at a time and the kept final
                // sets (bounded by 2 here); first and last trials' paths.
                memory: rows * units + 2.0 * rules * RULE + traj * 2.0 * steps * units * POINT,
                formula: "seeds × trials × max_steps × controllers × ⌈obstacle_rays/8⌉",
            }
        }
        Family::Dlcs(c) => {
            let modes =
                1.0 + f64::from(u8::from(c.compare_isolated)) + f64::from(u8::from(c.run_faulty));
            let agents = n(c.agents);
            let steps = f64::from(c.animat.max_steps);
            Budget {
                work: seeds * trials * steps * agents * modes,
                memory: rows * agents * modes
                    + 2.0 * modes * agents * n(c.lcs.population) * RULE
                    + traj * modes * agents * 2.0 * steps * POINT,
                formula: "seeds × trials × max_steps × agents × modes",
            }
        }
        Family::Xcs(c) => {
            let steps = match &c.task {
                XcsTask::Multiplexer { .. } => 1.0,
                XcsTask::Woods { max_steps, .. } => n(*max_steps),
            };
            let pop = n(c.params.n);
            Budget {
                work: seeds * trials * steps,
                memory: rows + 2.0 * pop * RULE * (1.0 + f64::from(u8::from(c.save_populations))),
                formula: "seeds × problems × max_steps",
            }
        }
        Family::Dcs(c) => {
            let units = n(c.units_max);
            let (work, points, formula) = match c.task {
                DcsTask::Ring { points } => (
                    seeds * n(points) * units.max(1.0),
                    n(points),
                    "seeds × points × units_max",
                ),
                DcsTask::CartPole {
                    max_failures,
                    balance_steps,
                    ..
                } => (
                    seeds * n(max_failures).max(1.0) * n(balance_steps),
                    0.0,
                    "seeds × max_failures × balance_steps",
                ),
                DcsTask::Labmate => (
                    seeds * (trials + n(c.test_trials)) * n(c.units_max).max(1.0) * 1000.0,
                    0.0,
                    "seeds × (trials + test_trials) × units_max × 1000",
                ),
            };
            Budget {
                work,
                // points (x, y) twice (drawn, shuffled); units with their
                // edges (a dense matrix in the worst case).
                memory: rows + 2.0 * points * 16.0 + seeds.min(64.0) * units * units * 8.0,
                formula,
            }
        }
        Family::Heartbeat(c) => {
            let steps = c.duration / c.dt;
            let agents = n(c.omega2.len()).max(1.0);
            let variants = n(c.sweep.len()).max(1.0)
                * n(c.forms.len()).max(1.0)
                * (n(c.starts.len()) + n(c.random_starts)).max(1.0)
                * n(c.forces.len()).max(1.0);
            Budget {
                work: seeds * steps * agents * variants,
                // The recorded states of one run (x and y per agent per step).
                memory: rows + steps * agents * 16.0 * 2.0,
                formula: "seeds × duration/dt × oscillators × variants",
            }
        }
        Family::Tracking(c) => {
            let axes = &c.sweep;
            let cells = n(axes.speed_mm_s.len()).max(1.0)
                * n(axes.extra_lag_ms.len()).max(1.0)
                * n(axes.u_jitter_ms.len()).max(1.0)
                * n(axes.q_ms.len()).max(1.0)
                * n(axes.velocity_sd_mm_s.len()).max(1.0)
                * n(c.speeds_mm_s.len()).max(1.0);
            let frames = n(c.frames).max(1.0);
            Budget {
                work: seeds * trials.max(1.0) * frames * cells,
                memory: rows * cells + frames * POINT * cells.min(1e3),
                formula: "seeds × trials × frames × sweep cells",
            }
        }
        Family::Qprs(c) => {
            let grid: f64 = c.nodes.iter().map(|&k| n(k)).product();
            Budget {
                // Learning trials, then the test episodes.
                work: seeds * (trials + n(c.test_episodes)) * n(c.max_steps),
                memory: rows + seeds.min(64.0) * n(c.test_episodes) * 8.0 + 2.0 * grid * 2.0 * 8.0,
                formula: "seeds × (trials + test_episodes) × max_steps",
            }
        }
        Family::Navigation(c) => {
            // A course or cave run is bounded by its own time limit; count
            // 10⁴ control steps a vehicle and trial.
            let units = n(c.vehicles.len()).max(1.0);
            Budget {
                work: seeds * trials.max(1.0) * units * 1e4 + seeds * n(c.lcs_training_caves) * 1e4,
                memory: rows * units + traj * units * 1e4 * POINT,
                formula: "seeds × trials × vehicles × 10⁴",
            }
        }
        Family::Docking(c) => {
            let variants = n(c.variants.len()).max(1.0);
            let per = n(c.approach_trials) + n(c.locate_trials) + n(c.combiner_trials) + trials;
            let steps = f64::from(c.env.max_steps);
            Budget {
                work: seeds * variants * per * steps,
                memory: rows * variants + seeds * variants * per * ROW,
                formula: "seeds × variants × trials × max_steps",
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn budget(work: f64, memory: f64) -> Budget {
        Budget {
            work,
            memory,
            formula: "test",
        }
    }

    #[test]
    fn the_verdict_follows_the_thresholds() {
        assert_eq!(budget(1.0, 1.0).verdict(), Verdict::Fine);
        assert!(matches!(
            budget(WORK_WARN * 2.0, 1.0).verdict(),
            Verdict::Warn(_)
        ));
        assert!(matches!(
            budget(1.0, MEMORY_WARN * 2.0).verdict(),
            Verdict::Warn(_)
        ));
        assert!(matches!(
            budget(WORK_LIMIT * 2.0, 1.0).verdict(),
            Verdict::Refuse(_)
        ));
        assert!(matches!(
            budget(1.0, MEMORY_LIMIT * 2.0).verdict(),
            Verdict::Refuse(_)
        ));
        assert!(matches!(
            budget(f64::INFINITY, 1.0).verdict(),
            Verdict::Refuse(_)
        ));
        assert!(matches!(
            budget(f64::NAN, 1.0).verdict(),
            Verdict::Refuse(_)
        ));
        let Verdict::Refuse(m) = budget(2e12, 20.0 * GIB).verdict() else {
            panic!()
        };
        assert!(
            m.contains("2.00e12 steps (test)") && m.contains("20.0 GiB"),
            "{m}"
        );
    }
}
