//! Errors that name file, line, column and the offending text.

use crate::source::{Source, Span};
use std::fmt;

/// What went wrong, by category, so callers and tests can match on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// A `(` without its `)`, or a `)` too many.
    UnbalancedParens,
    /// Well-formed parentheses but not the PDDL expected here.
    Syntax,
    /// A predicate, type, object, constant, function, action or variable that was never declared.
    Undeclared,
    /// Something declared twice.
    Duplicate,
    /// An atom with the wrong number of arguments.
    Arity,
    /// An argument whose type does not fit the parameter.
    TypeMismatch,
    /// A requirement flag this planner does not implement (e.g. `:durative-actions`).
    UnsupportedRequirement,
    /// A number where a non-negative integer was required, and similar value errors.
    Value,
}

/// A located PDDL error. `Display` prints `file:line:col: message`; [`PddlError::render`] adds
/// the source line with the offending text underlined. Its fields are those of [`ErrorDetails`],
/// boxed so that `Result`s stay small.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct PddlError(Box<ErrorDetails>);

impl std::ops::Deref for PddlError {
    type Target = ErrorDetails;
    fn deref(&self) -> &ErrorDetails {
        &self.0
    }
}

/// What a [`PddlError`] says.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ErrorDetails {
    /// The category.
    pub kind: ErrorKind,
    /// What is wrong, for a person.
    pub message: String,
    /// The source's name (usually its file path).
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// The offending text (may be cut short).
    pub text: String,
    source_line: String,
    width: usize,
}

impl ErrorDetails {
    /// How many characters of the line, from `column`, the offending text covers (at least 1):
    /// what an editor underlines.
    pub fn width(&self) -> usize {
        self.width
    }
}

impl PddlError {
    /// An error of `kind` at `span` of `source`.
    pub fn at(source: &Source, span: Span, kind: ErrorKind, message: impl Into<String>) -> Self {
        let (line, column) = source.line_col(span.start);
        let full = source.slice(span);
        let first_line = full.lines().next().unwrap_or("");
        let text: String = first_line.chars().take(80).collect();
        PddlError(Box::new(ErrorDetails {
            kind,
            message: message.into(),
            file: source.name.clone(),
            line,
            column,
            width: text.chars().count().max(1),
            text,
            source_line: source.line_text(line).to_string(),
        }))
    }

    /// A multi-line, rustc-style report: message, location, the line, a caret under the text.
    pub fn render(&self) -> String {
        let gutter = self.line.to_string().len();
        let pad = " ".repeat(gutter);
        let indent: String = self
            .source_line
            .chars()
            .take(self.column.saturating_sub(1))
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        format!(
            "error: {msg}\n{pad}--> {file}:{line}:{col}\n{pad} |\n{line} | {src}\n{pad} | {indent}{carets}\n",
            msg = self.message,
            file = self.file,
            line = self.line,
            col = self.column,
            src = self.source_line,
            carets = "^".repeat(self.width),
        )
    }
}

impl fmt::Display for PddlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: {}", self.file, self.line, self.column, self.message)?;
        if !self.text.is_empty() {
            write!(f, " (at `{}`)", self.text)?;
        }
        Ok(())
    }
}

/// Results of this crate.
pub type Result<T> = std::result::Result<T, PddlError>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_underlines_the_offending_text() {
        let src = Source::new("d.pddl", "(define\n  (holdingg ?x))");
        let e = PddlError::at(
            &src,
            Span { start: 11, end: 19 },
            ErrorKind::Undeclared,
            "undeclared predicate `holdingg`",
        );
        assert_eq!((e.line, e.column), (2, 4));
        assert_eq!(e.text, "holdingg");
        let r = e.render();
        assert!(r.contains("--> d.pddl:2:4"), "{r}");
        assert!(r.contains("   ^^^^^^^^"), "{r}");
        assert_eq!(e.to_string(), "d.pddl:2:4: undeclared predicate `holdingg` (at `holdingg`)");
    }
}
