//! Conditions and effects, read against the declarations in scope: every predicate, object and
//! variable must be declared, every atom must have the right arity and argument types.

use crate::ast::*;
use crate::error::{ErrorKind, Result};
use crate::reader::Reader;
use crate::sexpr::SExpr;
use std::collections::HashMap;

/// What formulas may refer to.
pub(crate) struct Scope<'a> {
    pub r: Reader<'a>,
    pub domain: &'a Domain,
    /// Constants (and, in a problem, objects) with their types.
    pub objects: &'a HashMap<String, TypeList>,
    /// Variables in scope, innermost last.
    pub vars: Vec<(String, TypeList)>,
}

impl Scope<'_> {
    pub fn check_type_exists(&self, types: &[String], span: crate::source::Span) -> Result<()> {
        for t in types {
            if t != "object" && !self.domain.types.iter().any(|d| &d.name == t) {
                return Err(self.r.error(span, ErrorKind::Undeclared, format!("undeclared type `{t}`")));
            }
        }
        Ok(())
    }

    /// `(?a ?b - t)` after `forall`/`exists`/`:parameters`.
    pub fn typed_vars(&self, e: &SExpr) -> Result<Vec<TypedVar>> {
        self.typed_vars_checked(e, true)
    }

    /// Like [`typed_vars`](Self::typed_vars); `distinct` refuses a repeated name. Predicate
    /// declarations may repeat one (IPC's logistics writes `(in ?obj ?obj)`).
    pub fn typed_vars_checked(&self, e: &SExpr, distinct: bool) -> Result<Vec<TypedVar>> {
        let items = self.r.list(e, "a parameter list")?;
        let list = self.r.typed_list(items, |x| self.r.variable(x))?;
        let mut out: Vec<TypedVar> = Vec::new();
        for (name, span, ty) in list {
            if distinct && out.iter().any(|v| v.name == name) {
                return Err(self.r.error(
                    span,
                    ErrorKind::Duplicate,
                    format!("variable `{name}` is declared twice"),
                ));
            }
            let types = match ty {
                Some((types, tspan)) => {
                    self.check_type_exists(&types, tspan)?;
                    types
                }
                None => vec!["object".to_string()],
            };
            out.push(TypedVar { name, types, span });
        }
        Ok(out)
    }

    fn with_vars<T>(&mut self, vars: &[TypedVar], f: impl FnOnce(&mut Self) -> Result<T>) -> Result<T> {
        let n = self.vars.len();
        self.vars.extend(vars.iter().map(|v| (v.name.clone(), v.types.clone())));
        let out = f(self);
        self.vars.truncate(n);
        out
    }

    fn term(&self, e: &SExpr) -> Result<(Term, TypeList)> {
        let SExpr::Atom(t, span) = e else {
            return Err(self.r.error(
                e.span(),
                ErrorKind::Syntax,
                "expected a variable or an object, found a list",
            ));
        };
        if t.starts_with('?') {
            match self.vars.iter().rev().find(|(v, _)| v == t) {
                Some((_, types)) => Ok((Term::Var(t.clone()), types.clone())),
                None => {
                    Err(self.r.error(*span, ErrorKind::Undeclared, format!("variable `{t}` is not in scope")))
                }
            }
        } else {
            match self.objects.get(t) {
                Some(types) => Ok((Term::Object(t.clone()), types.clone())),
                None => Err(self.r.error(
                    *span,
                    ErrorKind::Undeclared,
                    format!("undeclared object or constant `{t}`"),
                )),
            }
        }
    }

    /// `(p t1 ... tn)` checked against p's declaration.
    pub fn atom(&self, e: &SExpr) -> Result<Atom> {
        let items = self.r.list(e, "an atom")?;
        let Some(head) = items.first() else {
            return Err(self.r.error(e.span(), ErrorKind::Syntax, "empty `()` where an atom was expected"));
        };
        let name = self.r.symbol(head, "a predicate name")?;
        let Some(decl) = self.domain.predicate(name) else {
            return Err(self.r.error(
                head.span(),
                ErrorKind::Undeclared,
                format!("undeclared predicate `{name}`"),
            ));
        };
        let args = &items[1..];
        if args.len() != decl.params.len() {
            return Err(self.r.error(
                e.span(),
                ErrorKind::Arity,
                format!("`{name}` takes {} argument(s), {} given", decl.params.len(), args.len()),
            ));
        }
        let mut terms = Vec::with_capacity(args.len());
        for (arg, param) in args.iter().zip(&decl.params) {
            let (term, types) = self.term(arg)?;
            let ok = match term {
                Term::Object(_) => self.domain.fits(&types, &param.types),
                // A variable may be narrower or wider than the slot; only unrelated types are wrong.
                Term::Var(_) => {
                    self.domain.fits(&types, &param.types) || self.domain.fits(&param.types, &types)
                }
            };
            if !ok {
                return Err(self.r.error(
                    arg.span(),
                    ErrorKind::TypeMismatch,
                    format!(
                        "`{term}` is of type `{}` but `{name}` expects `{}` here",
                        types.join("|"),
                        param.types.join("|")
                    ),
                ));
            }
            terms.push(term);
        }
        Ok(Atom { predicate: name.to_string(), args: terms, span: e.span() })
    }

    pub fn condition(&mut self, e: &SExpr) -> Result<Condition> {
        let items = self.r.list(e, "a condition")?;
        let head = items.first().and_then(SExpr::as_atom);
        let arity = |n: usize, form: &str| -> Result<()> {
            if items.len() == n + 1 {
                Ok(())
            } else {
                Err(self.r.error(e.span(), ErrorKind::Syntax, format!("`{form}`")))
            }
        };
        Ok(match head {
            Some("and") | Some("or") => {
                let parts = items[1..].iter().map(|c| self.condition(c)).collect::<Result<Vec<_>>>()?;
                match (head, parts.is_empty()) {
                    (Some("and"), true) => Condition::Bool(true),
                    (Some("or"), true) => Condition::Bool(false),
                    (Some("and"), false) => Condition::And(parts),
                    _ => Condition::Or(parts),
                }
            }
            Some("not") => {
                arity(1, "(not CONDITION)")?;
                Condition::Not(Box::new(self.condition(&items[1])?))
            }
            Some("imply") => {
                arity(2, "(imply CONDITION CONDITION)")?;
                let a = self.condition(&items[1])?;
                Condition::Imply(Box::new(a), Box::new(self.condition(&items[2])?))
            }
            Some(q @ ("exists" | "forall")) => {
                arity(2, &format!("({q} (VARIABLES) CONDITION)"))?;
                let vars = self.typed_vars(&items[1])?;
                let body = self.with_vars(&vars, |s| s.condition(&items[2]))?;
                if q == "exists" {
                    Condition::Exists(vars, Box::new(body))
                } else {
                    Condition::Forall(vars, Box::new(body))
                }
            }
            Some("=") => {
                arity(2, "(= TERM TERM)")?;
                let (a, _) = self.term(&items[1])?;
                let (b, _) = self.term(&items[2])?;
                Condition::Equal(a, b, e.span())
            }
            Some(op @ ("<" | ">" | "<=" | ">=")) => {
                return Err(self.r.error(
                    items[0].span(),
                    ErrorKind::UnsupportedRequirement,
                    format!("numeric comparison `{op}` needs `:numeric-fluents`, which is not supported"),
                ))
            }
            _ => Condition::Atom(self.atom(e)?),
        })
    }

    pub fn effect(&mut self, e: &SExpr) -> Result<Effect> {
        let items = self.r.list(e, "an effect")?;
        let head = items.first().and_then(SExpr::as_atom);
        Ok(match head {
            Some("and") => Effect::And(items[1..].iter().map(|x| self.effect(x)).collect::<Result<_>>()?),
            Some("not") => {
                if items.len() != 2 {
                    return Err(self.r.error(e.span(), ErrorKind::Syntax, "`(not ATOM)`"));
                }
                Effect::Delete(self.atom(&items[1])?)
            }
            Some("forall") => {
                if items.len() != 3 {
                    return Err(self.r.error(e.span(), ErrorKind::Syntax, "`(forall (VARIABLES) EFFECT)`"));
                }
                let vars = self.typed_vars(&items[1])?;
                let body = self.with_vars(&vars, |s| s.effect(&items[2]))?;
                Effect::Forall(vars, Box::new(body))
            }
            Some("when") => {
                if items.len() != 3 {
                    return Err(self.r.error(e.span(), ErrorKind::Syntax, "`(when CONDITION EFFECT)`"));
                }
                let c = self.condition(&items[1])?;
                Effect::When(c, Box::new(self.effect(&items[2])?))
            }
            Some("increase") => self.increase(e, items)?,
            Some(op @ ("decrease" | "assign" | "scale-up" | "scale-down")) => {
                return Err(self.r.error(
                    items[0].span(),
                    ErrorKind::UnsupportedRequirement,
                    format!("numeric effect `{op}` needs `:numeric-fluents`, which is not supported"),
                ))
            }
            _ => Effect::Add(self.atom(e)?),
        })
    }

    fn increase(&self, e: &SExpr, items: &[SExpr]) -> Result<Effect> {
        if items.len() != 3 {
            return Err(self.r.error(e.span(), ErrorKind::Syntax, "`(increase (total-cost) AMOUNT)`"));
        }
        if items[1].head() != Some("total-cost") || self.r.list(&items[1], "")?.len() != 1 {
            return Err(self.r.error(
                items[1].span(),
                ErrorKind::UnsupportedRequirement,
                "only `(total-cost)` may be increased (`:action-costs`); other numeric fluents are not supported",
            ));
        }
        Ok(Effect::IncreaseCost(match &items[2] {
            SExpr::Atom(t, span) => CostExpr::Const(self.r.cost_number(t, *span)?),
            SExpr::List(f, span) => {
                let name = self.r.symbol(f.first().unwrap_or(&items[2]), "a function name")?;
                let Some(decl) = self.domain.functions.iter().find(|d| d.name == name) else {
                    return Err(self.r.error(
                        *span,
                        ErrorKind::Undeclared,
                        format!("undeclared function `{name}`"),
                    ));
                };
                if f.len() - 1 != decl.params.len() {
                    return Err(self.r.error(
                        *span,
                        ErrorKind::Arity,
                        format!("`{name}` takes {} argument(s), {} given", decl.params.len(), f.len() - 1),
                    ));
                }
                let args = f[1..].iter().map(|a| self.term(a).map(|(t, _)| t)).collect::<Result<_>>()?;
                CostExpr::Function(name.to_string(), args, *span)
            }
        }))
    }
}
