//! Check once, at the boundary (linfa's `ParamGuard` pattern): parameters
//! are checked by [`Validate::check`], which returns a [`Valid`] wrapper
//! that no other code can make. Components take `Valid<Params>` where their
//! parameters can be wrong, so past the boundary nothing re-checks them and
//! no constructor fails on them.

/// Types whose invariants can be checked once, where they enter the system
/// (after a scenario is parsed, say).
pub trait Validate: Sized {
    /// The error describing the first violated rule.
    type Error;

    /// Checks every invariant; `Ok(())` means the value is safe to use.
    fn validate(&self) -> Result<(), Self::Error>;

    /// Checks and wraps: the only way to make a [`Valid`].
    fn check(self) -> Result<Valid<Self>, Self::Error> {
        self.validate()?;
        Ok(Valid(self))
    }
}

/// A value of `P` that passed [`Validate::check`]. Read it through
/// `Deref`; [`Valid::into_inner`] gives the value back (and with it the duty
/// to check it again before the next `Valid`).
#[derive(Debug, Clone, PartialEq)]
pub struct Valid<P>(P);

impl<P> Valid<P> {
    /// The checked value.
    pub fn into_inner(self) -> P {
        self.0
    }
}

impl<P> std::ops::Deref for Valid<P> {
    type Target = P;

    fn deref(&self) -> &P {
        &self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, PartialEq)]
    struct Rate(f64);

    impl Validate for Rate {
        type Error = String;
        fn validate(&self) -> Result<(), String> {
            if (0.0..=1.0).contains(&self.0) {
                Ok(())
            } else {
                Err(format!("{} is not a probability", self.0))
            }
        }
    }

    #[test]
    fn only_checked_values_become_valid() {
        assert_eq!(Rate(0.5).check().map(|v| v.0.0), Ok(0.5));
        assert_eq!(
            Rate(2.0).check().map(|v| v.into_inner().0),
            Err("2 is not a probability".to_string())
        );
    }
}
