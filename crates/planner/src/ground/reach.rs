//! Relaxed reachability: the fixpoint over lifted actions that finds which atoms can ever
//! become true and which action instances can ever apply, ignoring deletes (as Fast Downward's
//! translator does). Only what this finds is grounded.
//!
//! Only the positive atoms of each precondition's top-level conjunction constrain the search;
//! the rest of the formula is left to instantiation, which checks it exactly. That keeps this an
//! over-approximation: nothing reachable is ever missed.

use super::lifted::*;
use super::GroundError;
use rustc_hash::{FxHashMap, FxHashSet};

/// Atoms of one kind (static or fluent), indexed for joins.
#[derive(Default)]
struct AtomTable {
    by_pred: FxHashMap<PredId, Vec<AtomKey>>,
    /// (pred, argument position, object) -> indexes into `by_pred[pred]`.
    by_arg: FxHashMap<(PredId, u32, ObjId), Vec<u32>>,
    set: FxHashSet<AtomKey>,
}

impl AtomTable {
    fn insert(&mut self, key: AtomKey) -> bool {
        if !self.set.insert(key.clone()) {
            return false;
        }
        let list = self.by_pred.entry(key[0]).or_default();
        let idx = list.len() as u32;
        for (pos, &o) in key[1..].iter().enumerate() {
            self.by_arg.entry((key[0], pos as u32, o)).or_default().push(idx);
        }
        list.push(key);
        true
    }
}

/// What reachability found.
pub struct Reachable {
    /// Reachable fluent atoms, in discovery order (this order becomes the fact numbering).
    pub fluents: Vec<AtomKey>,
    /// Reachable action instances: (action index, parameter objects), in discovery order.
    pub instances: Vec<(usize, Box<[ObjId]>)>,
}

/// The atoms that constrain a condition: positive atoms of its top-level conjunction, and
/// top-level (in)equalities.
fn core(c: &LCond, atoms: &mut Vec<LAtom>, eqs: &mut Vec<(LTerm, LTerm, bool)>) {
    match c {
        LCond::And(cs) => cs.iter().for_each(|c| core(c, atoms, eqs)),
        LCond::Atom(a) => atoms.push(a.clone()),
        LCond::Eq(a, b) => eqs.push((*a, *b, true)),
        LCond::Not(inner) => {
            if let LCond::Eq(a, b) = inner.as_ref() {
                eqs.push((*a, *b, false));
            }
        }
        _ => {}
    }
}

fn only_params(terms: &[LTerm], n: usize) -> bool {
    terms.iter().all(|t| !matches!(t, LTerm::Var(v) if *v as usize >= n))
}

/// A join plan for one action: its core atoms in the order they are matched.
struct JoinPlan {
    atoms: Vec<LAtom>,
    eqs: Vec<(LTerm, LTerm, bool)>,
    /// For each parameter, which objects its type allows.
    allowed: Vec<FxHashSet<ObjId>>,
}

fn plan_join(a: &LAction, u: &Universe) -> JoinPlan {
    let n = a.params.len();
    let (mut atoms, mut eqs) = (Vec::new(), Vec::new());
    core(&a.pre, &mut atoms, &mut eqs);
    atoms.retain(|x| only_params(&x.args, n));
    eqs.retain(|(x, y, _)| only_params(&[*x, *y], n));
    // Greedy order: next the atom sharing most variables with those already bound; statics first.
    let mut bound = vec![false; n];
    let mut ordered = Vec::new();
    while !atoms.is_empty() {
        let score = |x: &LAtom| {
            let shared = x
                .args
                .iter()
                .filter(|t| matches!(t, LTerm::Var(v) if bound[*v as usize]) || matches!(t, LTerm::Obj(_)))
                .count();
            (shared, u.is_static[x.pred as usize])
        };
        let best = (0..atoms.len()).max_by_key(|&i| (score(&atoms[i]), std::cmp::Reverse(i))).unwrap();
        let x = atoms.remove(best);
        for t in &x.args {
            if let LTerm::Var(v) = t {
                bound[*v as usize] = true;
            }
        }
        ordered.push(x);
    }
    let allowed = a.params.iter().map(|objs| objs.iter().copied().collect()).collect();
    JoinPlan { atoms: ordered, eqs, allowed }
}

struct Join<'a> {
    plan: &'a JoinPlan,
    statics: &'a AtomTable,
    fluents: &'a AtomTable,
    u: &'a Universe,
    params: &'a [std::rc::Rc<[ObjId]>],
}

impl Join<'_> {
    fn table(&self, pred: PredId) -> &AtomTable {
        if self.u.is_static[pred as usize] {
            self.statics
        } else {
            self.fluents
        }
    }

    /// Calls `out` for each instance the atoms allow; stops (and says false) once `out` does.
    fn run(&self, i: usize, binding: &mut Vec<ObjId>, out: &mut dyn FnMut(&[ObjId]) -> bool) -> bool {
        if i == self.plan.atoms.len() {
            return self.free_params(0, binding, out);
        }
        let atom = &self.plan.atoms[i];
        let table = self.table(atom.pred);
        let Some(list) = table.by_pred.get(&atom.pred) else { return true };
        let bound_arg = atom.args.iter().enumerate().find_map(|(p, &t)| match t {
            LTerm::Obj(o) => Some((p, o)),
            LTerm::Var(v) if binding[v as usize] != u32::MAX => Some((p, binding[v as usize])),
            LTerm::Var(_) => None,
        });
        let mut try_key = |key: &AtomKey, binding: &mut Vec<ObjId>| {
            let mut newly = Vec::new();
            let mut ok = true;
            for (&t, &o) in atom.args.iter().zip(&key[1..]) {
                match t {
                    LTerm::Obj(x) => ok = x == o,
                    LTerm::Var(v) => {
                        let b = &mut binding[v as usize];
                        if *b == u32::MAX {
                            if self.plan.allowed[v as usize].contains(&o) {
                                *b = o;
                                newly.push(v);
                            } else {
                                ok = false;
                            }
                        } else {
                            ok = *b == o;
                        }
                    }
                }
                if !ok {
                    break;
                }
            }
            let go_on = !ok || self.run(i + 1, binding, out);
            for v in newly {
                binding[v as usize] = u32::MAX;
            }
            go_on
        };
        match bound_arg {
            Some((p, o)) => match table.by_arg.get(&(atom.pred, p as u32, o)) {
                Some(idxs) => idxs.iter().all(|&k| try_key(&list[k as usize], binding)),
                None => true,
            },
            None => list.iter().all(|key| try_key(key, binding)),
        }
    }

    fn free_params(&self, p: usize, binding: &mut Vec<ObjId>, out: &mut dyn FnMut(&[ObjId]) -> bool) -> bool {
        if p == self.params.len() {
            let ok = self.plan.eqs.iter().all(|&(a, b, eq)| (value(a, binding) == value(b, binding)) == eq);
            return !ok || out(&binding[..self.params.len()]);
        }
        if binding[p] != u32::MAX {
            return self.free_params(p + 1, binding, out);
        }
        for &o in self.params[p].iter() {
            binding[p] = o;
            if !self.free_params(p + 1, binding, out) {
                binding[p] = u32::MAX;
                return false;
            }
        }
        binding[p] = u32::MAX;
        true
    }
}

/// Adds every atom `e` could add under `binding` (conditions checked only on their core atoms).
fn reachable_adds(
    e: &LEffect,
    binding: &mut Vec<ObjId>,
    has: &dyn Fn(&AtomKey) -> bool,
    out: &mut Vec<AtomKey>,
) {
    match e {
        LEffect::And(es) => es.iter().for_each(|e| reachable_adds(e, binding, has, out)),
        LEffect::Add(a) => out.push(key(a, binding)),
        LEffect::Del(_) | LEffect::Cost(_) => {}
        LEffect::When(c, e) => {
            let (mut atoms, mut eqs) = (Vec::new(), Vec::new());
            core(c, &mut atoms, &mut eqs);
            let ok = atoms.iter().all(|a| has(&key(a, binding)))
                && eqs.iter().all(|&(a, b, eq)| (value(a, binding) == value(b, binding)) == eq);
            if ok {
                reachable_adds(e, binding, has, out);
            }
        }
        LEffect::Forall(vars, e) => forall(vars, binding, &mut |b| reachable_adds(e, b, has, out)),
    }
}

fn has_when(e: &LEffect) -> bool {
    match e {
        LEffect::And(es) => es.iter().any(has_when),
        LEffect::Forall(_, e) => has_when(e),
        LEffect::When(..) => true,
        _ => false,
    }
}

/// Calls `f` once per assignment of `vars`.
pub fn forall(
    vars: &[(VarId, std::rc::Rc<[ObjId]>)],
    binding: &mut Vec<ObjId>,
    f: &mut dyn FnMut(&mut Vec<ObjId>),
) {
    let Some(((v, objs), rest)) = vars.split_first() else {
        return f(binding);
    };
    for &o in objs.iter() {
        binding[*v as usize] = o;
        forall(rest, binding, f);
    }
    binding[*v as usize] = u32::MAX;
}

/// Runs the fixpoint, stopping with an error once more than `max_instances` action instances
/// are reachable (checked as they are found, so the bound also bounds time and memory).
pub fn reach(u: &Universe, actions: &[LAction], max_instances: usize) -> Result<Reachable, GroundError> {
    let mut statics = AtomTable::default();
    for k in &u.static_init {
        statics.insert(k.clone());
    }
    let mut fluents = AtomTable::default();
    let mut order = Vec::new();
    for k in &u.init_fluents {
        if fluents.insert(k.clone()) {
            order.push(k.clone());
        }
    }
    let plans: Vec<JoinPlan> = actions.iter().map(|a| plan_join(a, u)).collect();
    let mut seen: FxHashSet<(usize, Box<[ObjId]>)> = FxHashSet::default();
    let mut instances = Vec::new();
    // Instances per action: a conditional effect may become reachable rounds after its action
    // instance was first found, so those actions' instances are revisited every round.
    let mut per_action: Vec<Vec<Box<[ObjId]>>> = vec![Vec::new(); actions.len()];
    let conditional: Vec<bool> = actions.iter().map(|a| has_when(&a.effect)).collect();
    loop {
        let mut changed = false;
        for (ai, a) in actions.iter().enumerate() {
            let mut found = Vec::new();
            {
                let join =
                    Join { plan: &plans[ai], statics: &statics, fluents: &fluents, u, params: &a.params };
                let mut binding = vec![u32::MAX; a.num_vars];
                let within = join.run(0, &mut binding, &mut |params| {
                    let k: Box<[ObjId]> = params.into();
                    if !seen.contains(&(ai, k.clone())) {
                        found.push(k);
                    }
                    seen.len() + found.len() <= max_instances
                });
                if !within {
                    let bound = a.params.iter().fold(1u128, |n, objs| n.saturating_mul(objs.len() as u128));
                    return Err(GroundError::TooManyInstances {
                        action: a.name.clone(),
                        limit: max_instances,
                        bound: bound.to_string(),
                    });
                }
            }
            let mut adds = Vec::new();
            let old = per_action[ai].len();
            for params in found {
                if seen.insert((ai, params.clone())) {
                    instances.push((ai, params.clone()));
                    per_action[ai].push(params);
                }
            }
            let from = if conditional[ai] { 0 } else { old };
            let has = |k: &AtomKey| statics.set.contains(k) || fluents.set.contains(k);
            for params in &per_action[ai][from..] {
                let mut binding = vec![u32::MAX; a.num_vars];
                binding[..params.len()].copy_from_slice(params);
                reachable_adds(&a.effect, &mut binding, &has, &mut adds);
            }
            for k in adds {
                if !u.is_static[k[0] as usize] && fluents.insert(k.clone()) {
                    order.push(k);
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    Ok(Reachable { fluents: order, instances })
}
