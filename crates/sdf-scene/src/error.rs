//! Errors of a scene file: where (line, column, field path) and what.

use std::fmt;

/// A scene file that cannot be used, with the place and the reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// 1-based line of the offending text (0 when unknown).
    pub line: usize,
    /// 1-based column (0 when unknown).
    pub col: usize,
    /// Path of the offending field (`shapes[2].radius`); empty for syntax errors.
    pub path: String,
    /// What is wrong, with the value and the accepted range.
    pub message: String,
}

impl SceneError {
    /// A syntax or type error reported by the RON parser.
    #[must_use]
    pub fn syntax(e: &ron::error::SpannedError) -> SceneError {
        SceneError {
            line: e.position.line,
            col: e.position.col,
            path: String::new(),
            message: e.code.to_string(),
        }
    }

    /// An error about the field at `path` (position filled in later from the text).
    #[must_use]
    pub fn field(path: &str, message: impl Into<String>) -> SceneError {
        SceneError {
            line: 0,
            col: 0,
            path: path.to_string(),
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}: ", self.line, self.col)?;
        }
        if !self.path.is_empty() {
            write!(f, "{}: ", self.path)?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for SceneError {}
