//! Field checks that report `file:line:column` for a key path.

use super::error::{ScenarioError, nearest};
use super::locate::{DisplayPath, Key};

/// The file being validated: its name and text.
#[derive(Clone, Copy, Debug)]
pub struct Ctx<'a> {
    /// File name for messages.
    pub file: &'a str,
    /// Its text.
    pub text: &'a str,
}

/// A key path under construction.
pub type KeyPath = Vec<Key>;

/// `base` extended by `more`.
pub fn join(base: &[Key], more: &[Key]) -> KeyPath {
    base.iter().chain(more).cloned().collect()
}

impl<'a> Ctx<'a> {
    /// An error at `path`.
    pub fn err(&self, path: &[Key], message: String, help: Option<String>) -> ScenarioError {
        ScenarioError::at_path(self.file, self.text, path, message, help)
    }

    /// `value` must be finite and strictly positive.
    pub fn positive(&self, path: &[Key], value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.err(
                path,
                format!("{} = {value} must be a positive number", DisplayPath(path)),
                Some("allowed: any finite value > 0".into()),
            ))
        }
    }

    /// `value` must be finite and not negative.
    pub fn non_negative(&self, path: &[Key], value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(self.err(
                path,
                format!("{} = {value} must not be negative", DisplayPath(path)),
                Some("allowed: any finite value >= 0".into()),
            ))
        }
    }

    /// `value` must be finite.
    pub fn finite(&self, path: &[Key], value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.err(
                path,
                format!("{} must be a finite number", DisplayPath(path)),
                Some("allowed: any finite number (not nan or inf)".into()),
            ))
        }
    }

    /// Every component finite.
    pub fn finite3(&self, path: &[Key], v: [f64; 3]) -> Result<[f64; 3], ScenarioError> {
        for (i, x) in v.iter().enumerate() {
            self.finite(&join(path, &[Key::Index(i)]), *x)?;
        }
        Ok(v)
    }

    /// `value` must lie in `[min, max]`.
    pub fn within(
        &self,
        path: &[Key],
        value: f64,
        min: f64,
        max: f64,
        unit: &str,
    ) -> Result<f64, ScenarioError> {
        if value.is_finite() && value >= min && value <= max {
            Ok(value)
        } else {
            Err(self.err(
                path,
                format!("{} = {value} is out of range", DisplayPath(path)),
                Some(format!("allowed: {min} to {max}{unit}")),
            ))
        }
    }

    /// An integer count in `[min, max]`.
    pub fn count(
        &self,
        path: &[Key],
        value: usize,
        min: usize,
        max: usize,
    ) -> Result<usize, ScenarioError> {
        if (min..=max).contains(&value) {
            Ok(value)
        } else {
            Err(self.err(
                path,
                format!("{} = {value} is out of range", DisplayPath(path)),
                Some(format!("allowed: an integer from {min} to {max}")),
            ))
        }
    }

    /// `value` must be one of `allowed`; the index of the match.
    pub fn one_of(
        &self,
        path: &[Key],
        value: &str,
        allowed: &[&str],
    ) -> Result<usize, ScenarioError> {
        if let Some(i) = allowed.iter().position(|a| *a == value) {
            return Ok(i);
        }
        let list = allowed
            .iter()
            .map(|a| format!("\"{a}\""))
            .collect::<Vec<_>>()
            .join(", ");
        let help = match nearest(value, allowed) {
            Some(n) => format!("did you mean \"{n}\"? allowed: {list}"),
            None => format!("allowed: {list}"),
        };
        Err(self.err(
            path,
            format!("{} = \"{value}\" is not recognised", DisplayPath(path)),
            Some(help),
        ))
    }

    /// A field that must be given (because of another field's value).
    pub fn required<T: Clone>(
        &self,
        table: &[Key],
        field: &'static str,
        value: &Option<T>,
        why: &str,
    ) -> Result<T, ScenarioError> {
        value.clone().ok_or_else(|| {
            self.err(
                table,
                format!("missing field `{field}` in `{}`", DisplayPath(table)),
                Some(format!("`{field}` is required {why}")),
            )
        })
    }

    /// A field that must not be given (because of another field's value).
    pub fn forbidden<T>(
        &self,
        table: &[Key],
        field: &'static str,
        value: &Option<T>,
        why: &str,
    ) -> Result<(), ScenarioError> {
        if value.is_some() {
            Err(self.err(
                &join(table, &[Key::Field(field)]),
                format!("`{field}` does not apply here"),
                Some(format!("remove it: {why}")),
            ))
        } else {
            Ok(())
        }
    }
}
