//! `(define (problem ...))`: objects, initial state, goal and metric, checked against a domain.

use crate::ast::*;
use crate::domain::{read_objects, requirement};
use crate::error::{ErrorKind, Result};
use crate::formula::Scope;
use crate::reader::Reader;
use crate::sexpr::{self, SExpr};
use crate::source::Source;
use std::collections::HashMap;

/// Parses and checks a problem for `domain`.
pub fn parse_problem(src: &Source, domain: &Domain) -> Result<Problem> {
    let r = Reader { src };
    let top = sexpr::parse_one(src)?;
    let items = r.list(&top, "`(define (problem NAME) ...)`")?;
    if items.first().and_then(SExpr::as_atom) != Some("define") || items.len() < 2 {
        return Err(r.error(top.span(), ErrorKind::Syntax, "expected `(define (problem NAME) ...)`"));
    }
    let name = r.named(&items[1], "problem")?.to_string();
    let mut objects: HashMap<String, TypeList> =
        domain.constants.iter().map(|c| (c.name.clone(), c.types.clone())).collect();
    let mut problem = Problem {
        name,
        domain_name: String::new(),
        objects: Vec::new(),
        init: Vec::new(),
        function_values: Vec::new(),
        goal: Condition::Bool(true),
        metric: Metric::None,
    };
    let mut seen_goal = false;
    // Sections are read in the order the grammar fixes; objects must precede init and goal.
    for section in &items[2..] {
        let parts = r.list(section, "a problem section such as `(:init ...)`")?;
        let head = parts.first().and_then(SExpr::as_atom).unwrap_or("");
        let body = parts.get(1..).unwrap_or(&[]);
        match head {
            ":domain" => {
                let d = r.symbol(body.first().unwrap_or(section), "a domain name")?;
                if d != domain.name {
                    return Err(r.error(
                        section.span(),
                        ErrorKind::Syntax,
                        format!("problem is for domain `{d}`, but the domain given is `{}`", domain.name),
                    ));
                }
                problem.domain_name = d.to_string();
            }
            ":requirements" => {
                for f in body {
                    requirement(&r, f)?;
                }
            }
            ":objects" => {
                let scope = Scope { r, domain, objects: &objects, vars: Vec::new() };
                let new = read_objects(&scope, body, "object", &objects)?;
                for o in &new {
                    objects.insert(o.name.clone(), o.types.clone());
                }
                problem.objects.extend(new);
            }
            ":init" => {
                let scope = Scope { r, domain, objects: &objects, vars: Vec::new() };
                let (mut negated, mut given) = (Vec::new(), ValuesGiven::new());
                for fact in body {
                    negated.extend(read_init_fact(&scope, fact, &mut problem, &mut given)?);
                }
                // Under the closed world a negative fact says what is so anyway; one that
                // contradicts a positive fact is a mistake, not a choice between them.
                let positive: HashMap<(&str, &[Term]), &Atom> = if negated.is_empty() {
                    HashMap::new()
                } else {
                    problem
                        .init
                        .iter()
                        .map(|a| ((a.predicate.as_str(), a.args.as_slice()), a))
                        .rev()
                        .collect()
                };
                for not in &negated {
                    if let Some(pos) = positive.get(&(not.predicate.as_str(), not.args.as_slice())) {
                        let (line, _) = r.src.line_col(pos.span.start);
                        return Err(r.error(
                            not.span,
                            ErrorKind::Value,
                            format!(
                                "`(not {})` contradicts `{}` (line {line}): the initial state cannot hold both",
                                r.src.slice(not.span),
                                r.src.slice(pos.span)
                            ),
                        ));
                    }
                }
            }
            ":goal" => {
                let mut scope = Scope { r, domain, objects: &objects, vars: Vec::new() };
                let g = body
                    .first()
                    .ok_or_else(|| r.error(section.span(), ErrorKind::Syntax, "`(:goal CONDITION)`"))?;
                problem.goal = scope.condition(g)?;
                seen_goal = true;
            }
            ":metric" => {
                let ok = body.len() == 2
                    && body[0].as_atom() == Some("minimize")
                    && body[1].head() == Some("total-cost");
                if !ok {
                    return Err(r.error(
                        section.span(),
                        ErrorKind::UnsupportedRequirement,
                        "only `(:metric minimize (total-cost))` is supported",
                    ));
                }
                problem.metric = Metric::MinimizeTotalCost;
            }
            _ => {
                return Err(r.error(
                    section.span(),
                    ErrorKind::Syntax,
                    format!("unknown problem section `{head}`"),
                ))
            }
        }
    }
    if !seen_goal {
        return Err(r.error(top.span(), ErrorKind::Syntax, "the problem has no `(:goal ...)`"));
    }
    Ok(problem)
}

/// Where each function value of the init was given, to refuse a second one.
type ValuesGiven = HashMap<(String, Vec<String>), crate::source::Span>;

/// Reads one fact of `:init` into `problem`; a negative one is checked and returned.
fn read_init_fact(
    scope: &Scope<'_>,
    fact: &SExpr,
    problem: &mut Problem,
    given: &mut ValuesGiven,
) -> Result<Option<Atom>> {
    let r = scope.r;
    let items = r.list(fact, "an initial fact")?;
    match items.first().and_then(SExpr::as_atom) {
        Some("=") => {
            let [_, f, v] = items else {
                return Err(r.error(fact.span(), ErrorKind::Syntax, "`(= (FUNCTION ARGS) NUMBER)`"));
            };
            let fitems = r.list(f, "a function term")?;
            let fname = r.symbol(fitems.first().unwrap_or(f), "a function name")?;
            let Some(decl) = scope.domain.functions.iter().find(|d| d.name == fname) else {
                return Err(r.error(
                    f.span(),
                    ErrorKind::Undeclared,
                    format!("undeclared function `{fname}`"),
                ));
            };
            if fitems.len() - 1 != decl.params.len() {
                return Err(r.error(
                    f.span(),
                    ErrorKind::Arity,
                    format!("`{fname}` takes {} argument(s), {} given", decl.params.len(), fitems.len() - 1),
                ));
            }
            let mut args = Vec::new();
            for a in &fitems[1..] {
                let name = r.symbol(a, "an object")?;
                if !scope.objects.contains_key(name) {
                    return Err(r.error(
                        a.span(),
                        ErrorKind::Undeclared,
                        format!("undeclared object `{name}`"),
                    ));
                }
                args.push(name.to_string());
            }
            let text =
                v.as_atom().ok_or_else(|| r.error(v.span(), ErrorKind::Syntax, "expected a number"))?;
            let value = r.cost_number(text, v.span())?;
            if let Some(first) = given.insert((fname.to_string(), args.clone()), fact.span()) {
                let (line, _) = r.src.line_col(first.start);
                return Err(r.error(
                    fact.span(),
                    ErrorKind::Duplicate,
                    format!("`({fname} {})` already has a value (line {line})", args.join(" ")),
                ));
            }
            problem.function_values.push(FunctionValue { function: fname.to_string(), args, value });
        }
        // Closed world: a negative initial fact says what is already so.
        Some("not") => {
            let [_, atom] = items else {
                return Err(r.error(fact.span(), ErrorKind::Syntax, "`(not ATOM)`"));
            };
            return Ok(Some(scope.atom(atom)?));
        }
        _ => problem.init.push(scope.atom(fact)?),
    }
    Ok(None)
}
