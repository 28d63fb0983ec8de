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

/// A number as a message shows it: plain decimal when short, otherwise
/// scientific (`1e155`, not 156 digits).
pub fn num(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() > 12 {
        format!("{v:e}")
    } else {
        plain
    }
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
                format!(
                    "{} = {} must be a positive number",
                    DisplayPath(path),
                    num(value)
                ),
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
                format!(
                    "{} = {} must not be negative",
                    DisplayPath(path),
                    num(value)
                ),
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

    /// Every component finite and at most `max` in magnitude.
    pub fn bounded3(
        &self,
        path: &[Key],
        v: [f64; 3],
        max: f64,
        unit: &str,
    ) -> Result<[f64; 3], ScenarioError> {
        for (i, x) in v.iter().enumerate() {
            self.within(&join(path, &[Key::Index(i)]), *x, -max, max, unit)?;
        }
        Ok(v)
    }

    /// Of the fields `given` (name, present) of `table`, only those in
    /// `allowed` may be present; the first other one is an error saying
    /// `why`.
    pub fn only(
        &self,
        table: &[Key],
        given: &[(&'static str, bool)],
        allowed: &[&str],
        why: &str,
    ) -> Result<(), ScenarioError> {
        match given
            .iter()
            .find(|(name, present)| *present && !allowed.contains(name))
        {
            Some((name, _)) => self.forbidden(table, name, &Some(()), why),
            None => Ok(()),
        }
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
                format!("{} = {} is out of range", DisplayPath(path), num(value)),
                Some(format!("allowed: {} to {}{unit}", num(min), num(max))),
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
