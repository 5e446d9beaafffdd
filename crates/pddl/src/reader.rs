//! Small readers shared by the domain and problem parsers: expect a list, a symbol, a typed list.

use crate::ast::TypeList;
use crate::error::{ErrorKind, PddlError, Result};
use crate::sexpr::SExpr;
use crate::source::{Source, Span};

/// The largest action cost (or cost function value) read: 2^40, so that plans of up to 2^23
/// steps add up exactly with room to spare below the heuristics' infinity (`u64::MAX`).
pub const MAX_ACTION_COST: u64 = 1 << 40;

/// A name, where it is written, and its type with where that is written (if it has one).
pub(crate) type TypedName = (String, Span, Option<(TypeList, Span)>);

/// A reader over one source: turns shape mismatches into located errors.
#[derive(Clone, Copy)]
pub(crate) struct Reader<'s> {
    pub src: &'s Source,
}

impl<'s> Reader<'s> {
    pub fn error(&self, span: Span, kind: ErrorKind, msg: impl Into<String>) -> PddlError {
        PddlError::at(self.src, span, kind, msg)
    }

    pub fn list<'e>(&self, e: &'e SExpr, what: &str) -> Result<&'e [SExpr]> {
        match e {
            SExpr::List(items, _) => Ok(items),
            SExpr::Atom(_, span) => {
                Err(self.error(*span, ErrorKind::Syntax, format!("expected {what} in parentheses")))
            }
        }
    }

    pub fn symbol<'e>(&self, e: &'e SExpr, what: &str) -> Result<&'e str> {
        match e {
            SExpr::Atom(t, span) if t.starts_with(':') || t.starts_with('?') => {
                Err(self.error(*span, ErrorKind::Syntax, format!("expected {what}, found `{t}`")))
            }
            SExpr::Atom(t, _) => Ok(t),
            SExpr::List(_, span) => {
                Err(self.error(*span, ErrorKind::Syntax, format!("expected {what}, found a list")))
            }
        }
    }

    pub fn variable<'e>(&self, e: &'e SExpr) -> Result<&'e str> {
        match e {
            SExpr::Atom(t, _) if t.starts_with('?') && t.len() > 1 => Ok(t),
            _ => Err(self.error(e.span(), ErrorKind::Syntax, "expected a variable such as `?x`")),
        }
    }

    /// `(head NAME)`, e.g. `(domain gripper)`.
    pub fn named<'e>(&self, e: &'e SExpr, head: &str) -> Result<&'e str> {
        let items = self.list(e, &format!("`({head} NAME)`"))?;
        match items {
            [SExpr::Atom(h, _), name] if h == head => self.symbol(name, &format!("a {head} name")),
            _ => Err(self.error(e.span(), ErrorKind::Syntax, format!("expected `({head} NAME)`"))),
        }
    }

    /// A type after `-`: a name or `(either a b ...)`.
    pub fn type_spec(&self, e: &SExpr) -> Result<(TypeList, Span)> {
        match e {
            SExpr::Atom(..) => Ok((vec![self.symbol(e, "a type name")?.to_string()], e.span())),
            SExpr::List(items, span) => {
                let ok = items.len() >= 2 && items[0].as_atom() == Some("either");
                if !ok {
                    return Err(self.error(
                        *span,
                        ErrorKind::Syntax,
                        "expected a type name or `(either t1 t2 ...)`",
                    ));
                }
                let types = items[1..].iter().map(|t| self.symbol(t, "a type name").map(str::to_string));
                Ok((types.collect::<Result<_>>()?, *span))
            }
        }
    }

    /// `a b - t c - (either u v) d`: names with their types (`object` when none is given).
    /// The third element is where the type was written, if it was.
    pub fn typed_list<'e>(
        &self,
        items: &'e [SExpr],
        mut name: impl FnMut(&'e SExpr) -> Result<&'e str>,
    ) -> Result<Vec<TypedName>> {
        let mut out = Vec::new();
        let mut pending: Vec<(String, Span)> = Vec::new();
        let mut i = 0;
        while i < items.len() {
            if items[i].as_atom() == Some("-") {
                let Some(t) = items.get(i + 1) else {
                    return Err(self.error(
                        items[i].span(),
                        ErrorKind::Syntax,
                        "`-` must be followed by a type",
                    ));
                };
                if pending.is_empty() {
                    return Err(self.error(
                        items[i].span(),
                        ErrorKind::Syntax,
                        "`-` with no names before it",
                    ));
                }
                let ty = self.type_spec(t)?;
                out.extend(pending.drain(..).map(|(n, s)| (n, s, Some(ty.clone()))));
                i += 2;
            } else {
                pending.push((name(&items[i])?.to_string(), items[i].span()));
                i += 1;
            }
        }
        out.extend(pending.into_iter().map(|(n, s)| (n, s, None)));
        Ok(out)
    }

    /// A non-negative integer, as action costs must be.
    pub fn cost_number(&self, text: &str, span: Span) -> Result<u64> {
        let too_large = || {
            self.error(
                span,
                ErrorKind::Value,
                format!("`{text}`: action costs must be at most {MAX_ACTION_COST}"),
            )
        };
        if let Ok(n) = text.parse::<u64>() {
            return if n <= MAX_ACTION_COST { Ok(n) } else { Err(too_large()) };
        }
        match text.parse::<f64>() {
            Ok(x) if x >= 0.0 && x.fract() == 0.0 && x > MAX_ACTION_COST as f64 => Err(too_large()),
            Ok(x) if x >= 0.0 && x.fract() == 0.0 => Ok(x as u64),
            Ok(_) => Err(self.error(
                span,
                ErrorKind::Value,
                format!("`{text}`: action costs must be non-negative integers"),
            )),
            Err(_) => Err(self.error(span, ErrorKind::Syntax, format!("expected a number, found `{text}`"))),
        }
    }
}
