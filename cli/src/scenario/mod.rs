//! Scenario files: parsing, validation with positions, and the physics
//! checks that run before any work.
//!
//! The format is documented field by field in `docs/SCENARIO.md`.

mod check;
mod error;
pub mod file;
mod locate;
pub mod model;
pub mod physics;
mod resolve;

pub use check::Ctx;
pub use error::{ScenarioError, edit_distance, nearest};
pub use locate::{Key, line_column, locate};
pub use model::Resolved;
pub use resolve::{MAX_POSITION_M, MAX_SEED, MAX_SPEED_MPS, WINDOWS, resolve};

/// Parses and resolves scenario text; `file` names it in errors.
///
/// # Errors
/// A [`ScenarioError`] with the position of the first problem: TOML syntax,
/// an unknown field (with the nearest allowed name), a wrong type, a value
/// out of range or an inconsistent combination.
pub fn load_str(file: &str, text: &str) -> Result<Resolved, ScenarioError> {
    let parsed = parse_str(file, text)?;
    resolve(&Ctx { file, text }, &parsed)
}

/// Parses scenario text into the file structs without resolving it.
///
/// # Errors
/// As [`load_str`] for syntax, unknown fields and types.
pub fn parse_str(file: &str, text: &str) -> Result<file::Scenario, ScenarioError> {
    toml::from_str::<file::Scenario>(text).map_err(|e| {
        let (mut message, mut help) = error::explain_serde(e.message());
        let key = e.span().and_then(|s| text.get(s)).map(str::trim);
        if let (Some(key), true) = (key, message == "duplicate key") {
            message = format!("duplicate key `{key}`");
            help = Some(format!(
                "`{key}` is already given in this table; keep one of them"
            ));
        }
        ScenarioError::at_span(file, text, e.span(), message, help)
    })
}

/// Writes a scenario as TOML text (the inverse of [`parse_str`]).
///
/// # Errors
/// A message if serialization fails (not expected for valid scenarios).
pub fn to_toml(s: &file::Scenario) -> Result<String, String> {
    toml::to_string(s).map_err(|e| e.to_string())
}
