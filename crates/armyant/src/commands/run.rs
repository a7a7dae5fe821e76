//! `armyant run`.

use crate::CliError;
use crate::args::RunArgs;
use anyhow::anyhow;
use armyant_experiment::{Claim, Meta, RunOptions, output};
use std::io::Write as _;

/// Runs a scenario and writes its run folder.
pub fn run(a: RunArgs) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    // `--seed N` is the override `scenario.seed=N`, so that
    // `scenario.resolved.toml` runs again as is with the same results.
    let mut sets = a.set.clone();
    if let Some(seed) = a.seed {
        if i64::try_from(seed).is_err() {
            return Err(CliError::BadInput(anyhow!(
                "--seed {seed}: a run seed is at most {} (it is written as a TOML integer)",
                i64::MAX
            )));
        }
        sets.push(format!("scenario.seed={seed}"));
    }
    let loaded = super::load(&a.scenario, &sets)?;
    let scenario = &loaded.scenario;
    // Before claiming or computing anything: refuse what is too large.
    super::check_budget(scenario, a.force)?;
    let opts = RunOptions {
        seed: a.seed,
        threads: a.threads,
    };
    let seed = armyant_experiment::run::run_seed(scenario, &opts);
    let started_secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let started = output::rfc3339_utc(started_secs);
    // Claim the destination before computing: a taken, concurrently
    // written or unwritable folder fails now, not after the whole run.
    let claim = match &a.out {
        Some(d) => Claim::new(d),
        None => Claim::new_default(&a.runs_dir, &scenario.name, &started, seed),
    }
    .map_err(|e| match e {
        output::OutputError::Io { .. } => CliError::Failed(e.into()),
        _ => CliError::BadInput(e.into()),
    })?;

    let jobs = armyant_experiment::jobs(scenario);
    let bar = super::progress_bar(jobs, &scenario.name)?;
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let record = match (&scenario.family, a.processes) {
        (armyant_scenario::Family::Dlcs(cfg), true) => {
            let runs = crate::agent::run_processes(&loaded, seed)?;
            armyant_experiment::family::dlcs::run_with(
                &armyant_experiment::RunCtx::new(scenario, &opts, &progress),
                cfg,
                Some(runs),
            )
            .map(armyant_experiment::RunResult::Dlcs)
        }
        (_, true) => {
            return Err(CliError::BadInput(anyhow!(
                "--processes runs `[dlcs]` scenarios only; `{}` is `{}`",
                scenario.name,
                scenario.family.name()
            )));
        }
        _ => armyant_experiment::run(scenario, &opts, &progress),
    }
    .map_err(|e| CliError::Failed(e.into()))?;
    bar.finish_and_clear();

    let commit = env!("ARMYANT_GIT_COMMIT");
    let meta = Meta {
        armyant_version: env!("CARGO_PKG_VERSION").to_string(),
        git_commit: (!commit.is_empty()).then(|| commit.to_string()),
        scenario: scenario.name.clone(),
        scenario_file: loaded.file.clone(),
        seed,
        config_hash: output::config_hash(&loaded.resolved_toml, seed),
        started,
        threads: a.threads,
        timing: record.recorded().timing(),
    };
    let report = a.report;
    let run_id = claim
        .destination()
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let done = output::write_run_folder(
        scenario,
        &record,
        &meta,
        &loaded.resolved_toml,
        claim,
        |dir| {
            if report {
                super::report::write_run_pages(dir, &run_id)
                    .map_err(|e| format!("cannot write the report: {e}"))?;
            }
            Ok(())
        },
    )
    .map_err(|e| CliError::Failed(e.into()))?;

    writeln!(out, "run folder: {}", done.display())?;
    writeln!(
        out,
        "scenario `{}` ({}): seed {seed}, {} seeds",
        scenario.name,
        scenario.family.name(),
        scenario.seeds
    )?;
    for (k, v) in record.summary() {
        writeln!(out, "  {k:<34} {v:.4}")?;
    }
    Ok(())
}
