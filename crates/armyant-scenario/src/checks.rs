//! The checks every family's validation uses: each turns a value that
//! breaks a rule into a [`ScenarioError`] naming the file, line, column and
//! key (or the `--set` that wrote it) through [`Ctx::invalid`].

use crate::error::{ScenarioError, Violation};
use crate::load::{Override, Spans, line_col};
use std::path::Path;

/// `Ctx` methods `name(key, v, default)` that check an optional value:
/// a count (`i64 => usize`) is `default` when absent; a real (`f64`) takes
/// `default` when absent and checks it as well. A value for which the
/// condition fails is the violation given, at `key`.
macro_rules! defaulted_checks {
    ($($(#[$doc:meta])* $name:ident($x:ident: $t:tt $(=> $count:tt)?) if $ok:expr, else $bad:expr;)*) => {
        $(defaulted_checks!(@one $(#[$doc])* $name($x: $t $(=> $count)?) $ok, $bad);)*
    };
    (@one $(#[$doc:meta])* $name:ident($x:ident: i64 => usize) $ok:expr, $bad:expr) => {
        $(#[$doc])*
        pub(crate) fn $name(
            &self,
            key: &str,
            v: Option<i64>,
            default: usize,
        ) -> Result<usize, ScenarioError> {
            match v {
                None => Ok(default),
                Some($x) if $ok => Ok($x as usize),
                Some($x) => Err(self.invalid(key, $bad)),
            }
        }
    };
    (@one $(#[$doc:meta])* $name:ident($x:ident: f64) $ok:expr, $bad:expr) => {
        $(#[$doc])*
        pub(crate) fn $name(
            &self,
            key: &str,
            v: Option<f64>,
            default: f64,
        ) -> Result<f64, ScenarioError> {
            let $x = v.unwrap_or(default);
            if $ok {
                Ok($x)
            } else {
                Err(self.invalid(key, $bad))
            }
        }
    };
}

/// The longest name [`Ctx::name`] accepts (file systems allow 255 bytes a
/// path component; run ids and suffixes are appended).
pub(crate) const MAX_NAME: usize = 128;

/// What validation knows about where values came from; family validators
/// use its checks so every error names file, line, column and key.
pub(crate) struct Ctx<'a> {
    pub(crate) file: &'a str,
    pub(crate) text: &'a str,
    pub(crate) spans: &'a Spans,
    pub(crate) overrides: &'a [Override],
    /// Where relative paths in the file (rule files) start.
    pub(crate) base_dir: &'a Path,
}

impl Ctx<'_> {
    /// The error for `violation` at `key`, blaming the last `--set` that
    /// touched the key, else the key's place in the file.
    pub(crate) fn invalid(&self, key: &str, violation: Violation) -> ScenarioError {
        if let Some(o) = self.overrides.iter().rev().find(|o| o.touches(key)) {
            return ScenarioError::Override {
                assignment: o.assignment.clone(),
                message: format!("key `{key}` {violation}"),
            };
        }
        // A default value has no place in the file: point at the nearest
        // enclosing key that is written there.
        let mut probe = key.to_string();
        let span = loop {
            if let Some(s) = self.spans.key_span(&probe) {
                break Some(s);
            }
            match probe.rsplit_once('.') {
                Some((p, _)) => probe = p.to_string(),
                None => break None,
            }
        };
        let (line, column) = span.map_or((0, 0), |s| line_col(self.text, s.start));
        ScenarioError::Invalid {
            file: self.file.to_string(),
            line,
            column,
            key: key.to_string(),
            violation: Box::new(violation),
        }
    }

    /// [`Ctx::invalid`] for a `key` that is missing from the file, placed
    /// at the written key `near` (the table it belongs beside).
    pub(crate) fn invalid_near(
        &self,
        key: &str,
        near: &str,
        violation: Violation,
    ) -> ScenarioError {
        match self.invalid(key, violation) {
            ScenarioError::Invalid {
                file,
                line: 0,
                key,
                violation,
                ..
            } => {
                let (line, column) = self
                    .spans
                    .key_span(near)
                    .map_or((0, 0), |s| line_col(self.text, s.start));
                ScenarioError::Invalid {
                    file,
                    line,
                    column,
                    key,
                    violation,
                }
            }
            other => other,
        }
    }

    defaulted_checks! {
        /// A count of at least one (`default` when absent).
        at_least_one(n: i64 => usize) if n >= 1, else Violation::MustBeAtLeastOne { got: n };
        /// A count that may be zero (`default` when absent).
        non_negative(n: i64 => usize) if n >= 0, else Violation::MustNotBeNegative { got: n as f64 };
        /// A finite real above zero (`default` when absent, and checked too).
        positive(x: f64) if x.is_finite() && x > 0.0, else Violation::MustBePositive { got: x };
        /// A finite real (`default` when absent, and checked too).
        finite(x: f64) if x.is_finite(), else Violation::MustBeFinite { got: x };
        /// An angle in (0°, 180°] (`default` when absent, and checked too).
        angle(x: f64) if x.is_finite() && x > 0.0 && x <= 180.0,
            else Violation::AngleMustBeWithinHalfCircle { got: x };
    }

    /// A checked count as the `u32` an engine stores: a count above
    /// `u32::MAX` is refused (it used to wrap silently, e.g. 2³² → 0).
    pub(crate) fn u32_count(&self, key: &str, n: usize) -> Result<u32, ScenarioError> {
        u32::try_from(n).map_err(|_| {
            self.invalid(
                key,
                Violation::MustFit {
                    expected: format!("at most {}", u32::MAX),
                    got: n.to_string(),
                },
            )
        })
    }

    /// A finite real that may be zero but not negative (`default` when absent).
    pub(crate) fn non_negative_real(
        &self,
        key: &str,
        v: Option<f64>,
        default: f64,
    ) -> Result<f64, ScenarioError> {
        let x = self.finite(key, v, default)?;
        if x < 0.0 {
            return Err(self.invalid(key, Violation::MustNotBeNegative { got: x }));
        }
        Ok(x)
    }

    pub(crate) fn probability(&self, key: &str, x: f64) -> Result<f64, ScenarioError> {
        if (0.0..=1.0).contains(&x) {
            Ok(x)
        } else {
            Err(self.invalid(key, Violation::MustBeAProbability { got: x }))
        }
    }

    /// The [`Violation::UnknownType`] error at `key`: `got` is not one of the
    /// `family` values listed in `expected`.
    pub(crate) fn unknown_type(
        &self,
        key: &str,
        family: &'static str,
        got: impl Into<String>,
        expected: impl Into<String>,
    ) -> ScenarioError {
        self.invalid(
            key,
            Violation::UnknownType {
                family,
                got: got.into(),
                expected: expected.into(),
            },
        )
    }

    /// A [`Violation::KeyDoesNotApply`] error at `{section}.{key}` for the
    /// first of `keys` that is written (`true`) although `kind` of `family`
    /// ignores it; `Ok` when none is.
    pub(crate) fn reject_given(
        &self,
        section: &str,
        keys: &[(&str, bool)],
        family: &'static str,
        kind: &str,
    ) -> Result<(), ScenarioError> {
        match keys.iter().find(|(_, given)| *given) {
            Some((key, _)) => Err(self.invalid(
                &format!("{section}.{key}"),
                Violation::KeyDoesNotApply {
                    family,
                    kind: kind.to_string(),
                },
            )),
            None => Ok(()),
        }
    }

    /// The value `got` names in `table` of `(name, value)` pairs; else an
    /// [`Violation::UnknownType`] for `family` at `key` listing the names.
    pub(crate) fn one_of<T: Copy>(
        &self,
        key: &str,
        got: &str,
        table: &[(&str, T)],
        family: &'static str,
    ) -> Result<T, ScenarioError> {
        table
            .iter()
            .find(|(n, _)| *n == got)
            .map(|(_, v)| *v)
            .ok_or_else(|| {
                let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
                self.unknown_type(key, family, got, names.join(", "))
            })
    }

    /// A name (of a scenario, controller, …), which becomes a folder or
    /// file name: letters, digits, `-` and `_`, starting with a letter, at
    /// most [`MAX_NAME`] characters (a 300-character scenario name passed
    /// validation and failed only when its run folder was created).
    pub(crate) fn name(&self, key: &str, s: &str) -> Result<String, ScenarioError> {
        if s.len() > MAX_NAME {
            return Err(self.invalid(
                key,
                Violation::MustFit {
                    expected: format!("a name of at most {MAX_NAME} characters"),
                    got: format!("{} characters", s.chars().count()),
                },
            ));
        }
        let mut chars = s.chars();
        let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        if ok {
            Ok(s.to_string())
        } else {
            Err(self.invalid(key, Violation::MustBeAName { got: s.to_string() }))
        }
    }
}
