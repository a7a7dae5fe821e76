//! `armyant validate`.

use crate::CliError;
use crate::args::ValidateArgs;
use std::io::Write as _;

/// Loads and checks a scenario; prints a one-line verdict (or the resolved TOML).
pub fn validate(a: ValidateArgs) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    let loaded = super::load(&a.scenario, &a.set)?;
    super::check_budget(&loaded.scenario, a.force)?;
    if a.print {
        write!(out, "{}", loaded.resolved_toml)?;
    } else {
        let s = &loaded.scenario;
        let what = match s.trials_config() {
            Some(t) => format!(
                "{} controllers, {} seeds × {} trials",
                t.controllers.len(),
                s.seeds,
                s.trials
            ),
            None => format!("{} seeds", s.seeds),
        };
        writeln!(
            out,
            "{}: ok — scenario `{}` ({}), {what}",
            loaded.file,
            s.name,
            s.family.name()
        )?;
    }
    Ok(())
}
