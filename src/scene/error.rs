//! Errors of scene files: every message names the key path (`ends.pl.rx.moment`),
//! the value and the rule it breaks.

use std::fmt;

/// A scene that cannot be read or built.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// Dotted key path of the offending entry (`""` for the file as a whole).
    pub key: String,
    /// What is wrong and the rule it breaks.
    pub message: String,
}

impl SceneError {
    /// An error at key path `key` with `message`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError {
            key: key.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.key, self.message)
        }
    }
}

impl std::error::Error for SceneError {}

/// Formats a number as the user would have typed it (`40`, `-2.5`, `1e-9`).
pub fn show(v: f64) -> String {
    if v.is_finite() && v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

/// A TOML syntax error as a scene error: the line and column (both from 1,
/// the column in characters) and the message, then the offending line with a
/// caret under the column.
pub fn toml_syntax(text: &str, e: &toml::de::Error) -> SceneError {
    let message = e.message().trim_end();
    let Some(span) = e.span() else {
        return SceneError::new("", format!("not valid TOML: {message}"));
    };
    let at = span.start.min(text.len());
    let at = (0..=at)
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[at..].find('\n').map_or(text.len(), |i| at + i);
    let line = text[..line_start].matches('\n').count() + 1;
    let column = text[line_start..at].chars().count() + 1;
    let shown = text[line_start..line_end].trim_end_matches('\r');
    let number = line.to_string();
    SceneError::new(
        "",
        format!(
            "not valid TOML at line {line}, column {column}: {message}\n  {number} | {shown}\n  {} | {}^",
            " ".repeat(number.len()),
            " ".repeat(column - 1)
        ),
    )
}
