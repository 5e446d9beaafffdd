//! Tokens and parenthesised lists: the layer below PDDL, where unbalanced parentheses are found.
//!
//! PDDL is case-insensitive, so every symbol is lower-cased here, once.

use crate::error::{ErrorKind, PddlError, Result};
use crate::source::{Source, Span};

/// Deeper nesting than this is refused rather than risk the stack of the recursive readers above.
pub const MAX_DEPTH: usize = 200;

/// A symbol or a parenthesised list of s-expressions.
#[derive(Debug, Clone, PartialEq)]
pub enum SExpr {
    /// A symbol, variable (`?x`), keyword (`:action`) or number, lower-cased.
    Atom(String, Span),
    /// `( ... )`; the span covers both parentheses.
    List(Vec<SExpr>, Span),
}

impl SExpr {
    /// Where this expression is in the source.
    pub fn span(&self) -> Span {
        match self {
            SExpr::Atom(_, s) | SExpr::List(_, s) => *s,
        }
    }

    /// The symbol, if this is one.
    pub fn as_atom(&self) -> Option<&str> {
        match self {
            SExpr::Atom(t, _) => Some(t),
            SExpr::List(..) => None,
        }
    }

    /// The first symbol of a list, e.g. `and` in `(and ...)`.
    pub fn head(&self) -> Option<&str> {
        match self {
            SExpr::List(items, _) => items.first().and_then(SExpr::as_atom),
            SExpr::Atom(..) => None,
        }
    }
}

fn is_delimiter(c: char) -> bool {
    is_space(c) || c == '(' || c == ')' || c == ';'
}

/// White space, and a byte-order mark (which editors on some systems put first in a file).
fn is_space(c: char) -> bool {
    c.is_whitespace() || c == '\u{feff}'
}

/// Reads exactly one top-level list from `source`; anything after it is an error.
pub fn parse_one(source: &Source) -> Result<SExpr> {
    let text = source.text.as_str();
    let mut stack: Vec<(Vec<SExpr>, usize)> = Vec::new();
    let mut done: Option<SExpr> = None;
    let mut chars = text.char_indices().peekable();
    while let Some(&(i, c)) = chars.peek() {
        if is_space(c) {
            chars.next();
        } else if c == ';' {
            // A comment ends with its line, whichever the line ending (old Macs used `\r`).
            while let Some(&(_, c)) = chars.peek() {
                if c == '\n' || c == '\r' {
                    break;
                }
                chars.next();
            }
        } else if done.is_some() {
            let span = Span { start: i, end: text.len() };
            let msg = if c == ')' {
                "`)` without a matching `(`"
            } else {
                "unexpected text after the closing `)` of the definition"
            };
            return Err(PddlError::at(source, span, ErrorKind::UnbalancedParens, msg));
        } else if c == '(' {
            chars.next();
            if stack.len() >= MAX_DEPTH {
                let span = Span { start: i, end: i + 1 };
                return Err(PddlError::at(
                    source,
                    span,
                    ErrorKind::Syntax,
                    format!("nesting deeper than {MAX_DEPTH} levels"),
                ));
            }
            stack.push((Vec::new(), i));
        } else if c == ')' {
            chars.next();
            let Some((items, start)) = stack.pop() else {
                let span = Span { start: i, end: i + 1 };
                return Err(PddlError::at(
                    source,
                    span,
                    ErrorKind::UnbalancedParens,
                    "`)` without a matching `(`",
                ));
            };
            let list = SExpr::List(items, Span { start, end: i + 1 });
            match stack.last_mut() {
                Some((parent, _)) => parent.push(list),
                None => done = Some(list),
            }
        } else {
            let start = i;
            let mut end = i;
            while let Some(&(j, c)) = chars.peek() {
                if is_delimiter(c) {
                    break;
                }
                end = j + c.len_utf8();
                chars.next();
            }
            let span = Span { start, end };
            let atom = SExpr::Atom(text[start..end].to_lowercase(), span);
            match stack.last_mut() {
                Some((parent, _)) => parent.push(atom),
                None => {
                    return Err(PddlError::at(
                        source,
                        span,
                        ErrorKind::Syntax,
                        "expected `(` to start a PDDL definition",
                    ));
                }
            }
        }
    }
    if let Some((_, start)) = stack.last() {
        let span = Span { start: *start, end: start + 1 };
        return Err(PddlError::at(source, span, ErrorKind::UnbalancedParens, "`(` is never closed"));
    }
    done.ok_or_else(|| {
        PddlError::at(
            source,
            Span { start: 0, end: 0 },
            ErrorKind::Syntax,
            "empty input: expected `(define ...)`",
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(t: &str) -> Result<SExpr> {
        parse_one(&Source::new("t", t))
    }

    #[test]
    fn lists_atoms_and_comments() {
        let e = parse("(Define ; comment (\n (a ?X))").unwrap();
        let SExpr::List(items, span) = e else { panic!() };
        assert_eq!(span, Span { start: 0, end: 28 });
        assert_eq!(items[0].as_atom(), Some("define"));
        assert_eq!(items[1].head(), Some("a"));
    }

    #[test]
    fn unbalanced_parentheses_are_located() {
        let e = parse("(define\n  (a (b)").unwrap_err();
        assert_eq!((e.kind, e.line, e.column), (ErrorKind::UnbalancedParens, 2, 3));
        let e = parse("(define (a))\n)").unwrap_err();
        assert_eq!((e.kind, e.line, e.column), (ErrorKind::UnbalancedParens, 2, 1));
        let e = parse("(a))").unwrap_err();
        assert_eq!(e.kind, ErrorKind::UnbalancedParens);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let deep = "(".repeat(100_000);
        assert_eq!(parse(&deep).unwrap_err().kind, ErrorKind::Syntax);
    }

    #[test]
    fn empty_input_is_an_error() {
        assert!(parse("  ; nothing\n").is_err());
    }
}
