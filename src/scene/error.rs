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
