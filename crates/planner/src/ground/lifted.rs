//! The lifted task with names resolved to indexes: objects, predicates, variables. Grounding
//! works on this form so that binding a variable is an array store, not a string lookup.

use courtesy_pddl::{self as pddl, Condition, CostExpr, Effect, Term};
use rustc_hash::{FxHashMap, FxHashSet};

/// Index of an object (or constant).
pub type ObjId = u32;
/// Index of a predicate.
pub type PredId = u32;
/// Index of a variable within one action (parameters first, then quantified variables).
pub type VarId = u16;

/// A ground atom as a key: predicate first, then arguments.
pub type AtomKey = Box<[u32]>;

/// An argument after name resolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LTerm {
    /// A variable of the action.
    Var(VarId),
    /// An object.
    Obj(ObjId),
}

/// A lifted atom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LAtom {
    pub pred: PredId,
    pub args: Vec<LTerm>,
}

/// Variables bound by a quantifier, each with the objects it ranges over.
pub type Quantified = Vec<(VarId, std::rc::Rc<[ObjId]>)>;

/// A condition with resolved names.
#[derive(Debug, Clone)]
pub enum LCond {
    Bool(bool),
    Atom(LAtom),
    Eq(LTerm, LTerm),
    Not(Box<LCond>),
    And(Vec<LCond>),
    Or(Vec<LCond>),
    Exists(Quantified, Box<LCond>),
    Forall(Quantified, Box<LCond>),
}

/// A cost amount with resolved names.
#[derive(Debug, Clone)]
pub enum LCost {
    Const(u64),
    Function(String, Vec<LTerm>),
}

/// An effect with resolved names.
#[derive(Debug, Clone)]
pub enum LEffect {
    And(Vec<LEffect>),
    Add(LAtom),
    Del(LAtom),
    Forall(Quantified, Box<LEffect>),
    When(LCond, Box<LEffect>),
    Cost(LCost),
}

/// An action schema with resolved names.
#[derive(Debug, Clone)]
pub struct LAction {
    pub name: String,
    /// The objects each parameter ranges over.
    pub params: Vec<std::rc::Rc<[ObjId]>>,
    /// All variables, parameters first.
    pub num_vars: usize,
    pub pre: LCond,
    pub effect: LEffect,
}

/// Objects, predicates and the static part of the initial state.
#[derive(Debug, Clone)]
pub struct Universe {
    pub objects: Vec<String>,
    pub object_index: FxHashMap<String, ObjId>,
    pub predicates: Vec<String>,
    pub predicate_index: FxHashMap<String, PredId>,
    /// A predicate is static when no action adds or deletes it.
    pub is_static: Vec<bool>,
    /// True static atoms of the initial state, for look-ups.
    pub static_atoms: FxHashSet<AtomKey>,
    /// The same, in the order the problem lists them. Anything whose order reaches the output
    /// iterates this, never the hash set: hashes differ between 64-bit and wasm32 targets.
    pub static_init: Vec<AtomKey>,
    /// Fluent atoms of the initial state.
    pub init_fluents: Vec<AtomKey>,
    /// Values of static functions, e.g. road lengths.
    pub function_values: FxHashMap<(String, Vec<ObjId>), u64>,
    /// Objects of each type, by type name (subtypes included).
    type_objects: FxHashMap<String, Vec<ObjId>>,
}

impl Universe {
    /// `fluent` names predicates to treat as fluents even though no action changes them: the
    /// caller will vary them between searches (who acts, who is present).
    pub fn new(domain: &pddl::Domain, problem: &pddl::Problem, fluent: &[&str]) -> Universe {
        let all: Vec<&pddl::TypedObject> = problem.all_objects(domain).collect();
        let objects: Vec<String> = all.iter().map(|o| o.name.clone()).collect();
        let object_index = objects.iter().enumerate().map(|(i, o)| (o.clone(), i as ObjId)).collect();
        let predicates: Vec<String> = domain.predicates.iter().map(|p| p.name.clone()).collect();
        let predicate_index: FxHashMap<String, PredId> =
            predicates.iter().enumerate().map(|(i, p)| (p.clone(), i as PredId)).collect();
        let mut is_static = vec![true; predicates.len()];
        for a in &domain.actions {
            mark_fluents(&a.effect, &predicate_index, &mut is_static);
        }
        for f in fluent {
            if let Some(&p) = predicate_index.get(*f) {
                is_static[p as usize] = false;
            }
        }
        let mut type_objects: FxHashMap<String, Vec<ObjId>> = FxHashMap::default();
        let type_names =
            std::iter::once("object".to_string()).chain(domain.types.iter().map(|t| t.name.clone()));
        for t in type_names {
            let objs = all
                .iter()
                .enumerate()
                .filter(|(_, o)| domain.fits(&o.types, std::slice::from_ref(&t)))
                .map(|(i, _)| i as ObjId)
                .collect();
            type_objects.insert(t, objs);
        }
        let mut u = Universe {
            objects,
            object_index,
            predicates,
            predicate_index,
            is_static,
            static_atoms: FxHashSet::default(),
            static_init: Vec::new(),
            init_fluents: Vec::new(),
            function_values: FxHashMap::default(),
            type_objects,
        };
        let mut seen = FxHashSet::default();
        for atom in &problem.init {
            let key = u.ground_key(atom);
            if u.is_static[key[0] as usize] {
                if u.static_atoms.insert(key.clone()) {
                    u.static_init.push(key);
                }
            } else if seen.insert(key.clone()) {
                u.init_fluents.push(key);
            }
        }
        for fv in &problem.function_values {
            let args = fv.args.iter().map(|a| u.object_index[a]).collect();
            u.function_values.insert((fv.function.clone(), args), fv.value);
        }
        u
    }

    /// The key of an atom whose arguments are all objects.
    pub fn ground_key(&self, atom: &pddl::Atom) -> AtomKey {
        std::iter::once(self.predicate_index[&atom.predicate])
            .chain(atom.args.iter().map(|t| match t {
                Term::Object(o) => self.object_index[o],
                Term::Var(v) => unreachable!("ground atom with variable {v}"),
            }))
            .collect()
    }

    /// The objects of a (union) type.
    pub fn objects_of(&self, types: &[String]) -> std::rc::Rc<[ObjId]> {
        let mut v: Vec<ObjId> = types.iter().flat_map(|t| self.type_objects[t].iter().copied()).collect();
        v.sort_unstable();
        v.dedup();
        v.into()
    }

    /// `(pred a b)` for a key.
    pub fn atom_name(&self, key: &[u32]) -> String {
        let mut s = format!("({}", self.predicates[key[0] as usize]);
        for &o in &key[1..] {
            s.push(' ');
            s.push_str(&self.objects[o as usize]);
        }
        s.push(')');
        s
    }

    /// Resolves an action schema.
    pub fn action(&self, a: &pddl::Action) -> LAction {
        let mut r = Resolver { u: self, vars: Vec::new(), next: 0 };
        let params = a.params.iter().map(|p| self.objects_of(&p.types)).collect();
        for p in &a.params {
            r.bind(&p.name);
        }
        let pre = r.cond(&a.precondition);
        let effect = r.effect(&a.effect);
        LAction { name: a.name.clone(), params, num_vars: r.next as usize, pre, effect }
    }

    /// Resolves a ground condition (a goal).
    pub fn condition(&self, c: &Condition) -> (LCond, usize) {
        let mut r = Resolver { u: self, vars: Vec::new(), next: 0 };
        let c = r.cond(c);
        (c, r.next as usize)
    }
}

fn mark_fluents(e: &Effect, index: &FxHashMap<String, PredId>, is_static: &mut [bool]) {
    match e {
        Effect::And(es) => es.iter().for_each(|e| mark_fluents(e, index, is_static)),
        Effect::Add(a) | Effect::Delete(a) => is_static[index[&a.predicate] as usize] = false,
        Effect::Forall(_, e) | Effect::When(_, e) => mark_fluents(e, index, is_static),
        Effect::IncreaseCost(_) => {}
    }
}

struct Resolver<'u> {
    u: &'u Universe,
    vars: Vec<(String, VarId)>,
    next: VarId,
}

impl Resolver<'_> {
    fn bind(&mut self, name: &str) -> VarId {
        let id = self.next;
        self.next += 1;
        self.vars.push((name.to_string(), id));
        id
    }

    fn quantified(&mut self, vars: &[pddl::TypedVar]) -> Quantified {
        vars.iter().map(|v| (self.bind(&v.name), self.u.objects_of(&v.types))).collect()
    }

    fn term(&self, t: &Term) -> LTerm {
        match t {
            Term::Var(v) => {
                LTerm::Var(self.vars.iter().rev().find(|(n, _)| n == v).expect("checked by the parser").1)
            }
            Term::Object(o) => LTerm::Obj(self.u.object_index[o]),
        }
    }

    fn atom(&self, a: &pddl::Atom) -> LAtom {
        LAtom {
            pred: self.u.predicate_index[&a.predicate],
            args: a.args.iter().map(|t| self.term(t)).collect(),
        }
    }

    fn scoped<T>(&mut self, f: impl FnOnce(&mut Self) -> T) -> T {
        let n = self.vars.len();
        let out = f(self);
        self.vars.truncate(n);
        out
    }

    fn cond(&mut self, c: &Condition) -> LCond {
        match c {
            Condition::Bool(b) => LCond::Bool(*b),
            Condition::Atom(a) => LCond::Atom(self.atom(a)),
            Condition::Equal(a, b, _) => LCond::Eq(self.term(a), self.term(b)),
            Condition::Not(c) => LCond::Not(Box::new(self.cond(c))),
            Condition::And(cs) => LCond::And(cs.iter().map(|c| self.cond(c)).collect()),
            Condition::Or(cs) => LCond::Or(cs.iter().map(|c| self.cond(c)).collect()),
            Condition::Imply(a, b) => LCond::Or(vec![LCond::Not(Box::new(self.cond(a))), self.cond(b)]),
            Condition::Exists(vs, c) => self.scoped(|r| {
                let q = r.quantified(vs);
                LCond::Exists(q, Box::new(r.cond(c)))
            }),
            Condition::Forall(vs, c) => self.scoped(|r| {
                let q = r.quantified(vs);
                LCond::Forall(q, Box::new(r.cond(c)))
            }),
        }
    }

    fn effect(&mut self, e: &Effect) -> LEffect {
        match e {
            Effect::And(es) => LEffect::And(es.iter().map(|e| self.effect(e)).collect()),
            Effect::Add(a) => LEffect::Add(self.atom(a)),
            Effect::Delete(a) => LEffect::Del(self.atom(a)),
            Effect::Forall(vs, e) => self.scoped(|r| {
                let q = r.quantified(vs);
                LEffect::Forall(q, Box::new(r.effect(e)))
            }),
            Effect::When(c, e) => {
                let c = self.cond(c);
                LEffect::When(c, Box::new(self.effect(e)))
            }
            Effect::IncreaseCost(CostExpr::Const(n)) => LEffect::Cost(LCost::Const(*n)),
            Effect::IncreaseCost(CostExpr::Function(f, args, _)) => {
                LEffect::Cost(LCost::Function(f.clone(), args.iter().map(|t| self.term(t)).collect()))
            }
        }
    }
}

/// The value of a term under a binding.
#[inline]
pub fn value(t: LTerm, binding: &[ObjId]) -> ObjId {
    match t {
        LTerm::Obj(o) => o,
        LTerm::Var(v) => binding[v as usize],
    }
}

/// The key of an atom under a binding.
pub fn key(a: &LAtom, binding: &[ObjId]) -> AtomKey {
    std::iter::once(a.pred).chain(a.args.iter().map(|&t| value(t, binding))).collect()
}

/// `f` of the key of an atom under a binding, the key kept on the stack when the atom has
/// fewer than 8 arguments: grounding looks up an atom per literal of every instance, and
/// allocating each key for a lookup was a tenth of grounding's time.
#[inline]
pub fn with_key<R>(a: &LAtom, binding: &[ObjId], f: impl FnOnce(&[u32]) -> R) -> R {
    let mut buf = [0u32; 8];
    if a.args.len() >= buf.len() {
        return f(&key(a, binding));
    }
    buf[0] = a.pred;
    for (slot, &t) in buf[1..].iter_mut().zip(&a.args) {
        *slot = value(t, binding);
    }
    f(&buf[..=a.args.len()])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_atom_has_the_same_key_on_the_stack_as_allocated_whatever_its_arity() {
        let binding: Vec<ObjId> = (100..120).collect();
        for arity in [0, 1, 3, 7, 8, 12] {
            let args = (0..arity)
                .map(|i| if i % 2 == 0 { LTerm::Var(i) } else { LTerm::Obj(u32::from(i) + 50) })
                .collect();
            let atom = LAtom { pred: 4, args };
            let allocated = key(&atom, &binding);
            assert_eq!(with_key(&atom, &binding, |k| k.to_vec()), allocated.to_vec(), "arity {arity}");
            assert_eq!(allocated.len(), arity as usize + 1);
        }
    }
}
