//! The CLI's error type and its exit codes.

use std::fmt;

use crate::scenario::ScenarioError;

/// Everything that can stop a command.
#[derive(Debug)]
pub enum CliError {
    /// Bad command-line usage (exit code 2).
    Usage(String),
    /// A scenario file that does not parse or validate (exit code 2).
    Scenario(ScenarioError),
    /// A scenario that violates a physical limit (exit code 2); each entry
    /// is a full message (`file:line:column: error: …`) stating the limit
    /// and the value.
    Physics(Vec<String>),
    /// Reading or writing a file failed (exit code 1).
    Io {
        /// The file or directory.
        path: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The simulation or processing failed while running (exit code 1).
    Run(String),
}

impl CliError {
    /// The process exit code: 2 for bad usage or a bad scenario, 1 for a
    /// failure while running.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Usage(_) | CliError::Scenario(_) | CliError::Physics(_) => 2,
            CliError::Io { .. } | CliError::Run(_) => 1,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl AsRef<std::path::Path>, source: std::io::Error) -> Self {
        CliError::Io {
            path: path.as_ref().display().to_string(),
            source,
        }
    }

    /// A core error raised while running, with what was being done.
    pub fn run(context: &str, e: impl fmt::Display) -> Self {
        CliError::Run(format!("{context}: {e}"))
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(m) => write!(f, "error: {m}"),
            CliError::Scenario(e) => write!(f, "{e}"),
            CliError::Physics(list) => {
                for (i, m) in list.iter().enumerate() {
                    if i > 0 {
                        writeln!(f)?;
                    }
                    write!(f, "{m}")?;
                }
                Ok(())
            }
            CliError::Io { path, source } => write!(f, "error: {path}: {source}"),
            CliError::Run(m) => write!(f, "error: {m}"),
        }
    }
}

impl std::error::Error for CliError {}

impl From<ScenarioError> for CliError {
    fn from(e: ScenarioError) -> Self {
        CliError::Scenario(e)
    }
}
