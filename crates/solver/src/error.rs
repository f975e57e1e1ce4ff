//! Typed errors of the solver: invalid model input is an error; derailment and divergence are
//! outcomes of a run (see [`crate::Outcome`]), never errors.

use thiserror::Error;

/// An invalid value in a model, scenario or options, named by its key path.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{key}: {message}")]
pub struct InputError {
    /// Dotted key path of the offending value, e.g. `vehicle.carbody.mass_kg`.
    pub key: String,
    /// What is wrong and which range is allowed.
    pub message: String,
}

impl InputError {
    /// Build an error for `key` with a message stating the allowed range.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// Collects validation checks on a model, each naming its key.
#[derive(Debug, Default)]
pub struct Checker {
    prefix: Vec<String>,
    errors: Vec<InputError>,
}

impl Checker {
    /// A checker with no errors yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Run `f` with `name` appended to the key path.
    pub fn scope<F: FnOnce(&mut Self)>(&mut self, name: &str, f: F) {
        self.prefix.push(name.to_string());
        f(self);
        self.prefix.pop();
    }

    fn key(&self, name: &str) -> String {
        let mut k = self.prefix.join(".");
        if !name.is_empty() {
            if !k.is_empty() {
                k.push('.');
            }
            k.push_str(name);
        }
        k
    }

    /// Record an error at `name` (relative to the current scope).
    pub fn fail(&mut self, name: &str, message: impl Into<String>) {
        let key = self.key(name);
        self.errors.push(InputError::new(key, message));
    }

    /// `value` must be finite and >= 0.
    pub fn non_negative(&mut self, name: &str, value: f64) {
        if !value.is_finite() || value < 0.0 {
            self.fail(name, format!("must be a finite number >= 0, got {value}"));
        }
    }

    /// `value` must be finite and inside `[lo, hi]`.
    pub fn range(&mut self, name: &str, value: f64, lo: f64, hi: f64) {
        if !value.is_finite() || value < lo || value > hi {
            self.fail(
                name,
                format!("must be a finite number in [{lo}, {hi}], got {value}"),
            );
        }
    }

    /// `value` must be finite and inside `[lo, hi]`, the plausible range of its quantity (wide:
    /// ~1000× around common values). Values beyond it are typing slips that would make the model
    /// singular or too stiff for any time step.
    pub fn plausible(&mut self, name: &str, value: f64, lo: f64, hi: f64) {
        if !value.is_finite() || value < lo || value > hi {
            self.fail(
                name,
                format!(
                    "must be a finite number in [{lo:e}, {hi:e}] (the plausible range of this \
                     quantity), got {value}"
                ),
            );
        }
    }

    /// `value` must be finite (any sign).
    pub fn finite(&mut self, name: &str, value: f64) {
        if !value.is_finite() {
            self.fail(name, format!("must be a finite number, got {value}"));
        }
    }

    /// Finish: the first error, if any.
    pub fn finish(self) -> Result<(), InputError> {
        match self.errors.into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// All errors found so far.
    pub fn errors(&self) -> &[InputError] {
        &self.errors
    }
}
