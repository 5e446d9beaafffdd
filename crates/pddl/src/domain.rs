//! `(define (domain ...))`: requirements, types, constants, predicates, functions, actions.

use crate::ast::*;
use crate::error::{ErrorKind, Result};
use crate::formula::Scope;
use crate::reader::Reader;
use crate::sexpr::{self, SExpr};
use crate::source::Source;
use std::collections::HashMap;

/// Requirement flags that are PDDL but not implemented here, and why a user would want them.
const UNSUPPORTED: &[&str] = &[
    ":durative-actions",
    ":duration-inequalities",
    ":continuous-effects",
    ":fluents",
    ":numeric-fluents",
    ":object-fluents",
    ":derived-predicates",
    ":timed-initial-literals",
    ":preferences",
    ":constraints",
];

pub(crate) fn requirement(r: &Reader<'_>, e: &SExpr) -> Result<Vec<Requirement>> {
    let flag =
        e.as_atom().ok_or_else(|| r.error(e.span(), ErrorKind::Syntax, "expected a requirement flag"))?;
    use Requirement::*;
    Ok(match flag {
        ":strips" => vec![Strips],
        ":typing" => vec![Typing],
        ":negative-preconditions" => vec![NegativePreconditions],
        ":disjunctive-preconditions" => vec![DisjunctivePreconditions],
        ":equality" => vec![Equality],
        ":existential-preconditions" => vec![ExistentialPreconditions],
        ":universal-preconditions" => vec![UniversalPreconditions],
        ":quantified-preconditions" => vec![QuantifiedPreconditions],
        ":conditional-effects" => vec![ConditionalEffects],
        ":adl" => vec![Adl],
        ":action-costs" => vec![ActionCosts],
        f if UNSUPPORTED.contains(&f) => {
            return Err(r.error(
                e.span(),
                ErrorKind::UnsupportedRequirement,
                format!("requirement `{f}` is not supported"),
            ))
        }
        f => return Err(r.error(e.span(), ErrorKind::Syntax, format!("unknown requirement `{f}`"))),
    })
}

/// Parses and checks a domain.
pub fn parse_domain(src: &Source) -> Result<Domain> {
    let r = Reader { src };
    let top = sexpr::parse_one(src)?;
    let items = r.list(&top, "`(define (domain NAME) ...)`")?;
    if items.first().and_then(SExpr::as_atom) != Some("define") || items.len() < 2 {
        return Err(r.error(top.span(), ErrorKind::Syntax, "expected `(define (domain NAME) ...)`"));
    }
    let name = r.named(&items[1], "domain")?.to_string();
    let mut domain = Domain {
        name,
        requirements: Vec::new(),
        types: Vec::new(),
        constants: Vec::new(),
        predicates: Vec::new(),
        functions: Vec::new(),
        actions: Vec::new(),
        index: Default::default(),
    };
    let mut objects: HashMap<String, TypeList> = HashMap::new();
    let mut action_exprs = Vec::new();
    for section in &items[2..] {
        let parts = r.list(section, "a domain section such as `(:predicates ...)`")?;
        let head = parts.first().and_then(SExpr::as_atom).unwrap_or("");
        let body = parts.get(1..).unwrap_or(&[]);
        match head {
            ":requirements" => {
                for f in body {
                    domain.requirements.extend(requirement(&r, f)?);
                }
            }
            ":types" => read_types(&r, body, &mut domain)?,
            ":constants" => read_constants(&r, body, &mut domain, &mut objects)?,
            ":predicates" => {
                for p in body {
                    let decl = read_signature(&r, &domain, &objects, p)?;
                    if domain.predicate(&decl.name).is_some() {
                        return Err(r.error(
                            p.span(),
                            ErrorKind::Duplicate,
                            format!("predicate `{}` is declared twice", decl.name),
                        ));
                    }
                    domain.index.predicates.insert(decl.name.clone(), domain.predicates.len());
                    domain.predicates.push(PredicateDecl { name: decl.name, params: decl.params });
                }
            }
            ":functions" => read_functions(&r, body, &mut domain, &objects)?,
            ":action" => action_exprs.push(section),
            ":derived" => {
                return Err(r.error(
                    section.span(),
                    ErrorKind::UnsupportedRequirement,
                    "derived predicates (`:derived-predicates`) are not supported",
                ))
            }
            ":durative-action" => {
                return Err(r.error(
                    section.span(),
                    ErrorKind::UnsupportedRequirement,
                    "durative actions (`:durative-actions`) are not supported",
                ))
            }
            _ => {
                return Err(r.error(
                    section.span(),
                    ErrorKind::Syntax,
                    format!("unknown domain section `{head}`"),
                ))
            }
        }
    }
    for a in action_exprs {
        let action = read_action(&r, &domain, &objects, a)?;
        if domain.action(&action.name).is_some() {
            return Err(r.error(
                a.span(),
                ErrorKind::Duplicate,
                format!("action `{}` is declared twice", action.name),
            ));
        }
        domain.index.actions.insert(action.name.clone(), domain.actions.len());
        domain.actions.push(action);
    }
    Ok(domain)
}

fn read_types(r: &Reader<'_>, body: &[SExpr], domain: &mut Domain) -> Result<()> {
    for (name, span, parent) in r.typed_list(body, |e| r.symbol(e, "a type name"))? {
        if name == "object" {
            continue;
        }
        if domain.types.iter().any(|t| t.name == name) {
            return Err(r.error(span, ErrorKind::Duplicate, format!("type `{name}` is declared twice")));
        }
        let parents = parent.map_or_else(|| vec!["object".to_string()], |(p, _)| p);
        domain.types.push(TypeDecl { name, parents });
    }
    // A supertype named only after `-` is declared by that use, below `object`.
    let implicit: Vec<String> = domain
        .types
        .iter()
        .flat_map(|t| t.parents.iter())
        .filter(|p| *p != "object")
        .filter(|p| !domain.types.iter().any(|t| &t.name == *p))
        .cloned()
        .collect();
    for p in implicit {
        if !domain.types.iter().any(|t| t.name == p) {
            domain.types.push(TypeDecl { name: p, parents: vec!["object".into()] });
        }
    }
    for t in &domain.types {
        if t.parents.iter().any(|p| domain.is_subtype(p, &t.name) && p != "object") {
            return Err(r.error(
                body[0].span(),
                ErrorKind::Syntax,
                format!("type `{}` is its own supertype", t.name),
            ));
        }
    }
    Ok(())
}

/// Reads a typed object list into `out`, checking types exist and names are fresh.
pub(crate) fn read_objects(
    scope: &Scope<'_>,
    body: &[SExpr],
    what: &str,
    known: &HashMap<String, TypeList>,
) -> Result<Vec<TypedObject>> {
    let r = scope.r;
    let mut out: Vec<TypedObject> = Vec::new();
    let mut named = std::collections::HashSet::new();
    for (name, span, ty) in r.typed_list(body, |e| r.symbol(e, &format!("a {what} name")))? {
        let types = match ty {
            Some((types, tspan)) => {
                scope.check_type_exists(&types, tspan)?;
                types
            }
            None => vec!["object".to_string()],
        };
        if !named.insert(name.clone()) {
            return Err(r.error(span, ErrorKind::Duplicate, format!("{what} `{name}` is declared twice")));
        }
        if let Some(prev) = known.get(&name) {
            if prev != &types {
                return Err(r.error(
                    span,
                    ErrorKind::Duplicate,
                    format!("`{name}` is already a constant of type `{}`", prev.join("|")),
                ));
            }
            continue;
        }
        out.push(TypedObject { name, types, span });
    }
    Ok(out)
}

fn read_constants(
    r: &Reader<'_>,
    body: &[SExpr],
    domain: &mut Domain,
    objects: &mut HashMap<String, TypeList>,
) -> Result<()> {
    let scope = Scope { r: *r, domain, objects, vars: Vec::new() };
    let consts = read_objects(&scope, body, "constant", &HashMap::new())?;
    for c in &consts {
        objects.insert(c.name.clone(), c.types.clone());
    }
    domain.constants.extend(consts);
    Ok(())
}

struct Signature {
    name: String,
    params: Vec<TypedVar>,
}

fn read_signature(
    r: &Reader<'_>,
    domain: &Domain,
    objects: &HashMap<String, TypeList>,
    e: &SExpr,
) -> Result<Signature> {
    let items = r.list(e, "a declaration such as `(on ?x ?y)`")?;
    let Some(head) = items.first() else {
        return Err(r.error(e.span(), ErrorKind::Syntax, "empty declaration"));
    };
    let name = r.symbol(head, "a name")?.to_string();
    let scope = Scope { r: *r, domain, objects, vars: Vec::new() };
    let params = scope.typed_vars_checked(&SExpr::List(items[1..].to_vec(), e.span()), false)?;
    Ok(Signature { name, params })
}

fn read_functions(
    r: &Reader<'_>,
    body: &[SExpr],
    domain: &mut Domain,
    objects: &HashMap<String, TypeList>,
) -> Result<()> {
    let mut i = 0;
    while i < body.len() {
        if body[i].as_atom() == Some("-") {
            match body.get(i + 1).and_then(SExpr::as_atom) {
                Some("number") => {}
                _ => {
                    let span = body.get(i + 1).unwrap_or(&body[i]).span();
                    return Err(r.error(
                        span,
                        ErrorKind::UnsupportedRequirement,
                        "only `number` functions are supported",
                    ));
                }
            }
            i += 2;
            continue;
        }
        let sig = read_signature(r, domain, objects, &body[i])?;
        if domain.functions.iter().any(|f| f.name == sig.name) {
            return Err(r.error(
                body[i].span(),
                ErrorKind::Duplicate,
                format!("function `{}` is declared twice", sig.name),
            ));
        }
        domain.functions.push(FunctionDecl { name: sig.name, params: sig.params });
        i += 1;
    }
    Ok(())
}

fn read_action(
    r: &Reader<'_>,
    domain: &Domain,
    objects: &HashMap<String, TypeList>,
    e: &SExpr,
) -> Result<Action> {
    let items = r.list(e, "an action")?;
    let name = r.symbol(items.get(1).unwrap_or(e), "an action name")?.to_string();
    let mut scope = Scope { r: *r, domain, objects, vars: Vec::new() };
    let mut params = Vec::new();
    let mut precondition = Condition::Bool(true);
    let mut effect = Effect::And(Vec::new());
    let mut i = 2;
    while i < items.len() {
        let key = items[i].as_atom().unwrap_or("");
        let Some(value) = items.get(i + 1) else {
            return Err(r.error(items[i].span(), ErrorKind::Syntax, format!("`{key}` has no value")));
        };
        match key {
            ":parameters" => {
                params = scope.typed_vars(value)?;
                scope.vars = params.iter().map(|v| (v.name.clone(), v.types.clone())).collect();
            }
            ":precondition" => {
                precondition = match value {
                    SExpr::List(v, _) if v.is_empty() => Condition::Bool(true),
                    _ => scope.condition(value)?,
                }
            }
            ":effect" => effect = scope.effect(value)?,
            _ => {
                return Err(r.error(
                    items[i].span(),
                    ErrorKind::Syntax,
                    format!(
                        "expected `:parameters`, `:precondition` or `:effect`, found `{}`",
                        r.src.slice(items[i].span())
                    ),
                ))
            }
        }
        i += 2;
    }
    Ok(Action { name, params, precondition, effect, span: e.span() })
}
