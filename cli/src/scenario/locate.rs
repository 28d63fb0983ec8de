//! Positions in the scenario text: byte offsets to line and column, and key
//! paths (`radar.waveform.sample_rate_hz`, `targets[2].rcs`) to the span of
//! their value, found with the TOML parser's spanned document.

use std::fmt;
use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// One step of a key path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Key {
    /// A table key.
    Field(&'static str),
    /// An array index.
    Index(usize),
}

/// Formats a key path the way a user writes it: `targets[2].rcs.model`.
pub struct DisplayPath<'a>(pub &'a [Key]);

impl fmt::Display for DisplayPath<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, k) in self.0.iter().enumerate() {
            match k {
                Key::Field(name) if i == 0 => write!(f, "{name}")?,
                Key::Field(name) => write!(f, ".{name}")?,
                Key::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// 1-based line and column (in characters) of byte offset `offset`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    (line, text[line_start..offset].chars().count() + 1)
}

/// The span of the value at `path`, or of the deepest enclosing value that
/// is present (a missing key points at its table); `None` when the text
/// does not parse or nothing of the path is present.
pub fn locate(text: &str, path: &[Key]) -> Option<Range<usize>> {
    let doc = DeTable::parse(text).ok()?;
    let root = DeValue::Table(doc.into_inner());
    let mut best: Option<Range<usize>> = None;
    let mut value: &DeValue<'_> = &root;
    for key in path {
        let next = match key {
            Key::Field(name) => value.get(*name),
            Key::Index(i) => value.get(*i),
        };
        let Some(next) = next else { break };
        let span = next.span();
        // Tables defined by a header may carry an empty span; keep the parent's.
        if span.end > span.start || best.is_none() {
            best = Some(span);
        }
        value = next.get_ref();
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based() {
        let t = "a = 1\nbb = 2\n";
        assert_eq!(line_column(t, 0), (1, 1));
        assert_eq!(line_column(t, 6), (2, 1));
        assert_eq!(line_column(t, 11), (2, 6));
    }

    #[test]
    fn locate_finds_nested_values_and_array_elements() {
        let t = "[radar.waveform]\nsample_rate_hz = 5\n\n[[targets]]\nposition_m = [1, 2, 3]\n[[targets]]\nposition_m = [4, 5, 6]\n";
        let s = locate(
            t,
            &[
                Key::Field("radar"),
                Key::Field("waveform"),
                Key::Field("sample_rate_hz"),
            ],
        )
        .unwrap();
        assert_eq!(line_column(t, s.start), (2, 18));
        let s = locate(
            t,
            &[
                Key::Field("targets"),
                Key::Index(1),
                Key::Field("position_m"),
            ],
        )
        .unwrap();
        assert_eq!(line_column(t, s.start).0, 7);
        let s = locate(
            t,
            &[
                Key::Field("targets"),
                Key::Index(1),
                Key::Field("position_m"),
                Key::Index(2),
            ],
        )
        .unwrap();
        assert_eq!(&t[s], "6");
    }
}
