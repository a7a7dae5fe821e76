//! `armyant rules show`.

use crate::CliError;
use crate::args::RulesShowArgs;
use anyhow::anyhow;
use armyant_lcs::RuleBase;
use std::io::Write as _;

/// Prints a rule base, strongest first, with each rule's reading for the
/// animat word format when it fits.
pub fn show(a: RulesShowArgs) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    let text = armyant_core::input::read_text(&a.file, armyant_core::input::MAX_INPUT_BYTES)
        .map_err(|e| CliError::BadInput(anyhow!("{}: cannot read: {e}", a.file.display())))?;
    let base = RuleBase::parse(&text)
        .map_err(|e| CliError::BadInput(anyhow!("{}: {e}", a.file.display())))?;
    let mut order: Vec<usize> = (0..base.rules.len()).collect();
    order.sort_by(|&i, &j| base.rules[j].strength.total_cmp(&base.rules[i].strength));
    let total: f64 = base.rules.iter().map(|r| r.strength).sum();
    let mut distinct: Vec<String> = base.rules.iter().map(rule_text).collect();
    distinct.sort();
    distinct.dedup();
    writeln!(
        out,
        "{}: l={} k={} n={} distinct={} total strength={total:.3}",
        a.file.display(),
        base.message_len,
        base.conditions_per_rule,
        base.rules.len(),
        distinct.len()
    )?;
    let animat = base.message_len == armyant_envs::animat::interface::MESSAGE_LEN
        && base.conditions_per_rule == 1;
    writeln!(
        out,
        "{:>4}  {:<20} {:>10} {:>6} {:>7}  {}",
        "rank",
        "rule",
        "strength",
        "fired",
        "spec",
        if animat { "animat reading" } else { "" }
    )?;
    for (rank, &i) in order.iter().enumerate() {
        let r = &base.rules[i];
        let spec = r.conditions.iter().map(|c| c.specificity()).sum::<f64>()
            / r.conditions.len().max(1) as f64;
        let reading = if animat {
            armyant_envs::animat::interface::describe(&r.conditions[0], &r.action)
        } else {
            String::new()
        };
        writeln!(
            out,
            "{:>4}  {:<20} {:>10.3} {:>6} {:>7.2}  {}",
            rank + 1,
            rule_text(r),
            r.strength,
            r.fired,
            spec,
            reading
        )?;
    }
    Ok(())
}

fn rule_text(r: &armyant_lcs::Classifier) -> String {
    let conds: Vec<String> = r.conditions.iter().map(|c| c.to_string()).collect();
    format!("{} : {}", conds.join(" "), r.action)
}
