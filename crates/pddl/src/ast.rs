//! The checked syntax tree of a domain and a problem. Every name is declared, every atom has the
//! right arity and argument types; nothing here is grounded yet.

use crate::source::Span;

/// A type name, or the union written `(either a b)`.
pub type TypeList = Vec<String>;

/// A requirement flag this crate accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Requirement {
    Strips,
    Typing,
    NegativePreconditions,
    DisjunctivePreconditions,
    Equality,
    ExistentialPreconditions,
    UniversalPreconditions,
    QuantifiedPreconditions,
    ConditionalEffects,
    Adl,
    ActionCosts,
}

/// `?name - type`.
#[derive(Debug, Clone, PartialEq)]
pub struct TypedVar {
    /// Variable name with its `?`.
    pub name: String,
    /// Its type (a union for `either`).
    pub types: TypeList,
    /// Where it is declared.
    pub span: Span,
}

/// An object or constant with its type.
#[derive(Debug, Clone, PartialEq)]
pub struct TypedObject {
    /// The name.
    pub name: String,
    /// Its type (a union for `either`).
    pub types: TypeList,
    /// Where it is declared.
    pub span: Span,
}

/// `(:predicates (name ?a - t ...))` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct PredicateDecl {
    /// The name.
    pub name: String,
    /// Its parameters.
    pub params: Vec<TypedVar>,
}

/// `(:functions (name ?a - t ...) - number)` entry. Only used for action costs.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionDecl {
    /// The name, e.g. `total-cost` or `road-length`.
    pub name: String,
    /// Its parameters.
    pub params: Vec<TypedVar>,
}

/// An argument: a variable in scope or an object/constant.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Term {
    /// `?x`
    Var(String),
    /// An object or constant name.
    Object(String),
}

/// `(predicate term ...)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Atom {
    /// Predicate name.
    pub predicate: String,
    /// Arguments.
    pub args: Vec<Term>,
    /// Where it is written.
    pub span: Span,
}

/// A precondition or goal formula.
#[derive(Debug, Clone, PartialEq)]
pub enum Condition {
    /// `(and)` is `True`; `(or)` is `False`.
    Bool(bool),
    /// A predicate atom.
    Atom(Atom),
    /// `(= a b)`.
    Equal(Term, Term, Span),
    /// `(not c)`.
    Not(Box<Condition>),
    /// `(and c ...)`.
    And(Vec<Condition>),
    /// `(or c ...)`.
    Or(Vec<Condition>),
    /// `(imply a b)`.
    Imply(Box<Condition>, Box<Condition>),
    /// `(exists (vars) c)`.
    Exists(Vec<TypedVar>, Box<Condition>),
    /// `(forall (vars) c)`.
    Forall(Vec<TypedVar>, Box<Condition>),
}

/// The amount in `(increase (total-cost) amount)`.
#[derive(Debug, Clone, PartialEq)]
pub enum CostExpr {
    /// A non-negative integer.
    Const(u64),
    /// A static function term, e.g. `(road-length ?from ?to)`, valued in the problem's init.
    Function(String, Vec<Term>, Span),
}

/// An action effect.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// `(and e ...)`.
    And(Vec<Effect>),
    /// Makes an atom true.
    Add(Atom),
    /// `(not atom)`: makes it false.
    Delete(Atom),
    /// `(forall (vars) e)`.
    Forall(Vec<TypedVar>, Box<Effect>),
    /// `(when c e)`.
    When(Condition, Box<Effect>),
    /// `(increase (total-cost) amount)`.
    IncreaseCost(CostExpr),
}

/// A lifted action schema.
#[derive(Debug, Clone, PartialEq)]
pub struct Action {
    /// The name.
    pub name: String,
    /// The parameters.
    pub params: Vec<TypedVar>,
    /// The precondition (`Bool(true)` when absent).
    pub precondition: Condition,
    /// The effect.
    pub effect: Effect,
    /// Where `(:action ...)` is written.
    pub span: Span,
}

/// A type and its declared supertypes (more than one only through `either`).
#[derive(Debug, Clone, PartialEq)]
pub struct TypeDecl {
    /// The type.
    pub name: String,
    /// Its supertypes; `object` at the top.
    pub parents: TypeList,
}

/// A checked domain.
#[derive(Debug, Clone, PartialEq)]
pub struct Domain {
    /// `(domain NAME)`.
    pub name: String,
    /// Declared requirements.
    pub requirements: Vec<Requirement>,
    /// All types except `object`, in declaration order.
    pub types: Vec<TypeDecl>,
    /// Domain constants.
    pub constants: Vec<TypedObject>,
    /// Predicate declarations.
    pub predicates: Vec<PredicateDecl>,
    /// Function declarations (for action costs).
    pub functions: Vec<FunctionDecl>,
    /// Action schemas.
    pub actions: Vec<Action>,
    /// Where each predicate and action is, by name, so that reading a domain of many
    /// declarations takes linear time, not quadratic.
    pub(crate) index: NameIndex,
}

/// Positions in [`Domain::predicates`] and [`Domain::actions`] by name, kept by the parser.
/// Lookups check the position they find and trust a miss only while the index covers the
/// whole list, so a list changed since costs a scan, never a wrong answer.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct NameIndex {
    pub predicates: std::collections::HashMap<String, usize>,
    pub actions: std::collections::HashMap<String, usize>,
}

/// `(:metric minimize (total-cost))` or none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// No metric: every action costs 1.
    None,
    /// `(:metric minimize (total-cost))`: actions cost what their effects say.
    MinimizeTotalCost,
}

/// A value `(= (f a b) 5)` of a static function in the problem's init.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionValue {
    /// The function.
    pub function: String,
    /// Its (object) arguments.
    pub args: Vec<String>,
    /// Its value.
    pub value: u64,
}

/// A checked problem, for one domain.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// `(problem NAME)`.
    pub name: String,
    /// `(:domain NAME)`.
    pub domain_name: String,
    /// Objects (the domain's constants are not repeated here).
    pub objects: Vec<TypedObject>,
    /// True atoms of the initial state (all arguments are objects).
    pub init: Vec<Atom>,
    /// Function values of the initial state.
    pub function_values: Vec<FunctionValue>,
    /// The goal.
    pub goal: Condition,
    /// The metric.
    pub metric: Metric,
}

impl Domain {
    /// The predicate declaration called `name`.
    pub fn predicate(&self, name: &str) -> Option<&PredicateDecl> {
        let indexed = self.index.predicates.get(name).and_then(|&i| self.predicates.get(i));
        match indexed {
            Some(p) if p.name == name => Some(p),
            None if self.index.predicates.len() == self.predicates.len() => None,
            _ => self.predicates.iter().find(|p| p.name == name),
        }
    }

    /// The action called `name`.
    pub fn action(&self, name: &str) -> Option<&Action> {
        let indexed = self.index.actions.get(name).and_then(|&i| self.actions.get(i));
        match indexed {
            Some(a) if a.name == name => Some(a),
            None if self.index.actions.len() == self.actions.len() => None,
            _ => self.actions.iter().find(|a| a.name == name),
        }
    }

    /// Whether `sub` is `sup` or below it in the type hierarchy.
    pub fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        let mut todo = vec![sub];
        let mut seen = Vec::new();
        while let Some(t) = todo.pop() {
            if t == sup || sup == "object" {
                return true;
            }
            if seen.contains(&t) {
                continue;
            }
            seen.push(t);
            if let Some(decl) = self.types.iter().find(|d| d.name == t) {
                todo.extend(decl.parents.iter().map(String::as_str));
            }
        }
        false
    }

    /// Whether a value typed `value` may stand where `slot` is expected: some alternative of
    /// the value's union lies below some alternative of the slot's.
    pub fn fits(&self, value: &[String], slot: &[String]) -> bool {
        value.iter().any(|v| slot.iter().any(|s| self.is_subtype(v, s)))
    }
}

impl Problem {
    /// Every object of the task, the domain's constants first, with its type.
    pub fn all_objects<'a>(&'a self, domain: &'a Domain) -> impl Iterator<Item = &'a TypedObject> {
        domain.constants.iter().chain(self.objects.iter())
    }
}

impl std::fmt::Display for Term {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Term::Var(v) | Term::Object(v) => f.write_str(v),
        }
    }
}

impl std::fmt::Display for Atom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}", self.predicate)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        write!(f, ")")
    }
}
