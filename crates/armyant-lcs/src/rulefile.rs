//! [`RuleBase`] and its versioned, human-readable text format.
//!
//! ```text
//! # armyant rules v1
//! # l=6 k=1 n=2
//! 0100## : 110001  S=12.3 age=40 exp=3 fired=2
//! 01##1# : 11##10  S=10 age=0 exp=0 fired=0
//! ```
//!
//! - The first non-blank line is the version line `# armyant rules v1`.
//! - The next non-blank line is the header: `# l=<bits> k=<conditions per rule> n=<rules>`
//!   (`l` and `k` required, `n` optional but checked when present).
//! - Then one rule a line: `k` condition words separated by spaces, a ` : `,
//!   the action word, then fields `S=<strength>` (required) and `age=`, `exp=`,
//!   `fired=` (optional, default 0), in any order.
//! - Blank lines are ignored, and so are comment lines: lines starting with
//!   `#` followed by a space (or a lone `#`). Because `#` is also a symbol,
//!   when `l = 1` a line that starts with `# ` but contains a ` : ` token is
//!   read as a rule.
//!
//! Strengths are written with Rust's shortest round-trip `{}` formatting, so
//! `RuleBase::parse(&rb.to_text()) == Ok(rb)` exactly.

use crate::Real;
use crate::classifier::Classifier;
use crate::condition::Ternary;
use crate::error::RuleFileError;
use serde::{Deserialize, Serialize};
use std::str::FromStr;

/// The first line of every rule file.
pub const VERSION_LINE: &str = "# armyant rules v1";

/// A saved rule base: the word length, the conditions per rule and the rules
/// (with strengths and counters).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleBase {
    /// l, the length of every word.
    pub message_len: usize,
    /// k, the number of condition words of every rule.
    pub conditions_per_rule: usize,
    /// The rules.
    pub rules: Vec<Classifier>,
}

impl RuleBase {
    /// Parses the text format (see the [module docs](self)).
    pub fn parse(text: &str) -> Result<RuleBase, RuleFileError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l))
            .filter(|(_, l)| !l.trim().is_empty());
        let last_line = text.lines().count().max(1);

        let (vline, version) = lines.next().ok_or_else(|| {
            err(
                1,
                None,
                format!("the version line `{VERSION_LINE}`"),
                "an empty file",
            )
        })?;
        if version.trim_end() != VERSION_LINE {
            let expected = format!("the version line `{VERSION_LINE}`");
            return Err(err(vline, Some(1), expected, quote(version.trim_end())));
        }

        let header_expected = "a header `# l=<bits> k=<conditions> n=<rules>`";
        let (hline, header) = lines
            .next()
            .ok_or_else(|| err(last_line, None, header_expected, "end of file"))?;
        let (l, k, n) = parse_header(hline, header)?;

        let mut rules = Vec::new();
        for (no, line) in lines {
            if is_comment(line, l) {
                continue;
            }
            rules.push(parse_rule(no, line, l, k)?);
        }
        if let Some((n, col)) = n
            && n != rules.len()
        {
            return Err(err(
                hline,
                Some(col),
                format!("n={n} rules"),
                format!("{} rules", rules.len()),
            ));
        }
        Ok(RuleBase {
            message_len: l,
            conditions_per_rule: k,
            rules,
        })
    }

    /// The text format (see the [module docs](self)); ends with a newline.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{VERSION_LINE}\n# l={} k={} n={}\n",
            self.message_len,
            self.conditions_per_rule,
            self.rules.len()
        );
        for r in &self.rules {
            s.push_str(&r.to_string());
            s.push('\n');
        }
        s
    }
}

impl FromStr for RuleBase {
    type Err = RuleFileError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        RuleBase::parse(s)
    }
}

fn err(
    line: usize,
    column: Option<usize>,
    expected: impl Into<String>,
    found: impl Into<String>,
) -> RuleFileError {
    RuleFileError {
        line,
        column,
        expected: expected.into(),
        found: found.into(),
    }
}

/// What was found, quoted for an error message: at most 32 characters, so
/// an error never echoes a long line (or the start of a file that is not a
/// rule file at all) back to the terminal.
fn quote(s: &str) -> String {
    const MAX: usize = 32;
    if s.chars().count() <= MAX {
        format!("`{s}`")
    } else {
        let head: String = s.chars().take(MAX).collect();
        format!("`{head}…`")
    }
}

/// Whitespace-separated tokens with their 1-based character columns.
fn tokens(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start: Option<(usize, usize)> = None; // (byte, column)
    let mut col = 0;
    for (byte, c) in line.char_indices() {
        col += 1;
        if c.is_whitespace() {
            if let Some((b, cl)) = start.take() {
                out.push((cl, &line[b..byte]));
            }
        } else if start.is_none() {
            start = Some((byte, col));
        }
    }
    if let Some((b, cl)) = start {
        out.push((cl, &line[b..]));
    }
    out
}

fn is_comment(line: &str, l: usize) -> bool {
    let t = line.trim_start();
    let commentish = t == "#" || (t.starts_with('#') && t[1..].starts_with(char::is_whitespace));
    if !commentish {
        return false;
    }
    !(l == 1 && tokens(t).iter().any(|(_, tok)| *tok == ":"))
}

/// `(l, k, Some((n, column of n)))` from the header line.
type Header = (usize, usize, Option<(usize, usize)>);

/// The longest message a rule file may declare (`l`), in bits.
pub const MAX_MESSAGE_BITS: usize = 4096;
/// The most condition words a rule file's rules may have (`k`).
pub const MAX_CONDITIONS: usize = 64;

fn parse_header(no: usize, line: &str) -> Result<Header, RuleFileError> {
    let expected = "a header `# l=<bits> k=<conditions> n=<rules>`";
    let toks = tokens(line);
    match toks.first() {
        Some((_, "#")) => {}
        _ => return Err(err(no, Some(1), expected, quote(line.trim()))),
    }
    let (mut l, mut k, mut n) = (None, None, None);
    for &(col, tok) in &toks[1..] {
        let (key, value) = tok
            .split_once('=')
            .ok_or_else(|| err(no, Some(col), "`key=value` with key l, k or n", quote(tok)))?;
        let slot = match key {
            "l" => &mut l,
            "k" => &mut k,
            "n" => &mut n,
            _ => return Err(err(no, Some(col), "a header key l, k or n", quote(key))),
        };
        if slot.is_some() {
            return Err(err(
                no,
                Some(col),
                format!("`{key}` once"),
                "a repeated key",
            ));
        }
        let v: usize = value.parse().map_err(|_| {
            err(
                no,
                Some(col + key.len() + 1),
                "a whole number",
                quote(value),
            )
        })?;
        *slot = Some((v, col));
    }
    let end = line.chars().count() + 1;
    let (l, lcol) = l.ok_or_else(|| err(no, Some(end), "the key `l=<bits>`", "end of line"))?;
    let (k, kcol) =
        k.ok_or_else(|| err(no, Some(end), "the key `k=<conditions>`", "end of line"))?;
    for (key, v, col, max) in [
        ("l", l, lcol, MAX_MESSAGE_BITS),
        ("k", k, kcol, MAX_CONDITIONS),
    ] {
        if v == 0 {
            return Err(err(no, Some(col), format!("{key} ≥ 1"), format!("{key}=0")));
        }
        if v > max {
            return Err(err(
                no,
                Some(col),
                format!("{key} ≤ {max}"),
                format!("{key}={v}"),
            ));
        }
    }
    Ok((l, k, n))
}

fn parse_word(
    no: usize,
    col: usize,
    tok: &str,
    l: usize,
    what: &str,
) -> Result<Ternary, RuleFileError> {
    let expected = format!("{what} of {l} symbols from 0, 1, #");
    let word: Ternary = tok.parse().map_err(|e: crate::error::ParseSymbolsError| {
        err(
            no,
            Some(col + e.position),
            expected.clone(),
            format!("`{}`", e.found),
        )
    })?;
    if word.len() != l {
        return Err(err(
            no,
            Some(col),
            expected,
            format!("{} symbols `{tok}`", word.len()),
        ));
    }
    Ok(word)
}

fn parse_rule(no: usize, line: &str, l: usize, k: usize) -> Result<Classifier, RuleFileError> {
    let toks = tokens(line);
    let end = line.chars().count() + 1;
    let at = |i: usize| toks.get(i).copied();
    let mut conditions = Vec::with_capacity(k);
    for c in 0..k {
        match at(c) {
            Some((col, ":")) => {
                return Err(err(
                    no,
                    Some(col),
                    format!("{k} condition word(s) before `:`"),
                    format!("{c}"),
                ));
            }
            Some((col, tok)) => conditions.push(parse_word(no, col, tok, l, "a condition")?),
            None => {
                return Err(err(
                    no,
                    Some(end),
                    format!("{k} condition word(s) and `:`"),
                    "end of line",
                ));
            }
        }
    }
    match at(k) {
        Some((_, ":")) => {}
        Some((col, tok)) => return Err(err(no, Some(col), "`:` after the conditions", quote(tok))),
        None => {
            return Err(err(
                no,
                Some(end),
                "`:` after the conditions",
                "end of line",
            ));
        }
    }
    let action = match at(k + 1) {
        Some((col, tok)) => parse_word(no, col, tok, l, "an action")?,
        None => return Err(err(no, Some(end), "an action word", "end of line")),
    };
    let mut strength: Option<Real> = None;
    let (mut age, mut exp, mut fired) = (None, None, None);
    for &(col, tok) in &toks[k + 2..] {
        let expected_field = "a field S=, age=, exp= or fired=";
        let (key, value) = tok
            .split_once('=')
            .ok_or_else(|| err(no, Some(col), expected_field, quote(tok)))?;
        let vcol = Some(col + key.chars().count() + 1);
        if key == "S" {
            if strength.is_some() {
                return Err(err(no, Some(col), "`S=` once", "a repeated field"));
            }
            let s: Real = value
                .parse()
                .map_err(|_| err(no, vcol, "a number", quote(value)))?;
            if !s.is_finite() {
                return Err(err(no, vcol, "a finite strength", quote(value)));
            }
            strength = Some(s);
            continue;
        }
        let slot = match key {
            "age" => &mut age,
            "exp" => &mut exp,
            "fired" => &mut fired,
            _ => return Err(err(no, Some(col), expected_field, quote(key))),
        };
        if slot.is_some() {
            return Err(err(
                no,
                Some(col),
                format!("`{key}=` once"),
                "a repeated field",
            ));
        }
        *slot = Some(
            value
                .parse::<u64>()
                .map_err(|_| err(no, vcol, "a whole number", quote(value)))?,
        );
    }
    let strength =
        strength.ok_or_else(|| err(no, Some(end), "the field `S=<strength>`", "end of line"))?;
    Ok(Classifier {
        conditions,
        action,
        strength,
        age: age.unwrap_or(0),
        experience: exp.unwrap_or(0),
        fired: fired.unwrap_or(0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_report_character_columns() {
        assert_eq!(tokens("  ab c"), vec![(3, "ab"), (6, "c")]);
    }

    #[test]
    fn a_one_bit_rule_starting_with_a_hash_is_not_a_comment() {
        let text = "# armyant rules v1\n# l=1 k=1\n# : 1  S=2\n# a comment\n";
        let rb = RuleBase::parse(text).unwrap();
        assert_eq!(rb.rules.len(), 1);
        assert_eq!(rb.rules[0].action.to_string(), "1");
    }
}
