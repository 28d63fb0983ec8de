//! Scenario errors with `file:line:column`, the offending source line and
//! a hint saying what is allowed.

use std::fmt;
use std::ops::Range;

use super::locate::{Key, line_column, locate};

/// A scenario file that does not parse or validate.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// File name as given on the command line (or `<built-in NAME>`).
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// What is allowed, or the nearest field name.
    pub help: Option<String>,
    /// The source line, for display.
    pub source_line: String,
}

impl ScenarioError {
    /// An error at byte offset `span.start` of `text`.
    pub fn at_span(
        file: &str,
        text: &str,
        span: Option<Range<usize>>,
        message: String,
        help: Option<String>,
    ) -> Self {
        let offset = span.map(|s| s.start).unwrap_or(0).min(text.len());
        let (line, column) = line_column(text, offset);
        let source_line = text.lines().nth(line - 1).unwrap_or("").to_string();
        ScenarioError {
            file: file.to_string(),
            line,
            column,
            message,
            help,
            source_line,
        }
    }

    /// An error at the value of the key path `path` (or the nearest
    /// enclosing table that is written in the file).
    pub fn at_path(
        file: &str,
        text: &str,
        path: &[Key],
        message: String,
        help: Option<String>,
    ) -> Self {
        Self::at_span(file, text, locate(text, path), message, help)
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}:{}:{}: error: {}",
            self.file, self.line, self.column, self.message
        )?;
        if !self.source_line.is_empty() {
            let gutter = self.line.to_string().len();
            writeln!(f, "{:gutter$} |", "")?;
            writeln!(f, "{} | {}", self.line, self.source_line)?;
            let pad: String = self
                .source_line
                .chars()
                .take(self.column.saturating_sub(1))
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            write!(f, "{:gutter$} | {pad}^", "")?;
        }
        if let Some(h) = &self.help {
            write!(f, "\n  = help: {h}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioError {}

/// Levenshtein distance between two strings (by characters).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (diagonal + usize::from(ca != cb))
                .min(row[j] + 1)
                .min(above + 1);
            diagonal = above;
        }
    }
    row[b.len()]
}

/// The candidate nearest to `word`, if it is close enough to be a typo
/// (distance at most a third of the longer name, and at least 1 allowed).
pub fn nearest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|(d, c)| *d <= (word.len().max(c.len()) / 3).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Rewrites serde's messages into a message and a hint: unknown fields get
/// the nearest allowed name, other messages pass through.
pub fn explain_serde(message: &str) -> (String, Option<String>) {
    let message = message.trim();
    if let Some(rest) = message.strip_prefix("unknown field `") {
        let (field, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let allowed: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
        let list = allowed
            .iter()
            .map(|a| format!("`{a}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let help = match nearest(field, &allowed) {
            Some(n) => format!("did you mean `{n}`? allowed fields: {list}"),
            None if allowed.is_empty() => "this table takes no fields".to_string(),
            None => format!("allowed fields: {list}"),
        };
        return (format!("unknown field `{field}`"), Some(help));
    }
    if message.starts_with("missing field") {
        return (
            format!("{message} in this table"),
            Some("see docs/SCENARIO.md for the required fields".to_string()),
        );
    }
    if message.starts_with("invalid type") {
        return (message.to_string(), None);
    }
    (message.to_string(), None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_insertions_deletions_substitutions() {
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("sample_rate_hz", "sample_rate_hz"), 0);
        assert_eq!(edit_distance("sampel_rate_hz", "sample_rate_hz"), 2);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn nearest_finds_typos_and_ignores_unrelated_words() {
        let c = ["samples_per_chirp", "sample_rate_hz", "chirps_per_frame"];
        assert_eq!(nearest("sample_rate", &c), Some("sample_rate_hz"));
        assert_eq!(nearest("chirp_per_frame", &c), Some("chirps_per_frame"));
        assert_eq!(nearest("colour", &c), None);
    }

    #[test]
    fn unknown_field_message_gets_a_suggestion() {
        let (m, h) = explain_serde(
            "unknown field `sample_rate`, expected one of `sample_rate_hz`, `samples_per_chirp`",
        );
        assert_eq!(m, "unknown field `sample_rate`");
        assert!(h.unwrap().starts_with("did you mean `sample_rate_hz`?"));
    }
}
