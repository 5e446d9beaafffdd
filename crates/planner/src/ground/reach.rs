//! Relaxed reachability: the fixpoint over lifted actions that finds which atoms can ever
//! become true and which action instances can ever apply, ignoring deletes (as Fast Downward's
//! translator does). Only what this finds is grounded.
//!
//! Only the positive atoms of each precondition's top-level conjunction constrain the search;
//! the rest of the formula is left to instantiation, which checks it exactly. That keeps this an
//! over-approximation: nothing reachable is ever missed.

use super::budget::Budget;
use super::lifted::*;
use super::GroundError;
use hashbrown::HashTable;
use rustc_hash::{FxHashMap, FxHashSet, FxHasher};
use std::hash::Hasher;

/// Atoms of one kind (static or fluent), indexed for joins. Each key is stored once, in its
/// predicate's list; the hash set and the argument index refer to it by position.
#[derive(Default)]
struct AtomTable {
    by_pred: FxHashMap<PredId, Vec<AtomKey>>,
    /// (pred, argument position, object) -> indexes into `by_pred[pred]`.
    by_arg: FxHashMap<(PredId, u32, ObjId), Vec<u32>>,
    /// (pred, index into `by_pred[pred]`), hashed by the key.
    set: HashTable<(PredId, u32)>,
    /// Every atom as (pred, index), in insertion order.
    order: Vec<(PredId, u32)>,
}

fn hash_key(key: &[u32]) -> u64 {
    let mut h = FxHasher::default();
    key.iter().for_each(|&x| h.write_u32(x));
    h.finish()
}

impl AtomTable {
    fn key(&self, (pred, i): (PredId, u32)) -> &AtomKey {
        &self.by_pred[&pred][i as usize]
    }

    fn contains(&self, key: &[u32]) -> bool {
        self.set.find(hash_key(key), |&at| &self.key(at)[..] == key).is_some()
    }

    /// Adds `key` unless present; says whether it was new.
    fn insert(&mut self, key: AtomKey) -> bool {
        if self.contains(&key) {
            return false;
        }
        let pred = key[0];
        let list = self.by_pred.entry(pred).or_default();
        let idx = list.len() as u32;
        for (pos, &o) in key[1..].iter().enumerate() {
            self.by_arg.entry((pred, pos as u32, o)).or_default().push(idx);
        }
        let h = hash_key(&key);
        list.push(key);
        let by_pred = &self.by_pred;
        self.set.insert_unique(h, (pred, idx), |&(p, i)| hash_key(&by_pred[&p][i as usize]));
        self.order.push((pred, idx));
        true
    }

    /// The atoms, in insertion order.
    fn into_keys(mut self) -> Vec<AtomKey> {
        self.order
            .iter()
            .map(|&(p, i)| std::mem::take(&mut self.by_pred.get_mut(&p).expect("listed")[i as usize]))
            .collect()
    }
}

/// The action instances of one action, parameters packed in one vector (`arity` per instance)
/// and indexed by a hash table: millions of instances are millions of small arrays, which
/// would otherwise be as many allocations to make and to free.
struct Instances {
    arity: usize,
    params: Vec<ObjId>,
    table: HashTable<u32>,
}

impl Instances {
    fn new(arity: usize) -> Self {
        Instances { arity, params: Vec::new(), table: HashTable::new() }
    }

    fn len(&self) -> usize {
        self.table.len()
    }

    fn get(&self, i: usize) -> &[ObjId] {
        &self.params[i * self.arity..(i + 1) * self.arity]
    }

    fn contains(&self, p: &[ObjId]) -> bool {
        self.table.find(hash_key(p), |&i| self.get(i as usize) == p).is_some()
    }

    /// Adds `p` unless present; says whether it was new.
    fn insert(&mut self, p: &[ObjId]) -> bool {
        if self.contains(p) {
            return false;
        }
        let i = self.len() as u32;
        self.params.extend_from_slice(p);
        let (params, arity) = (&self.params, self.arity);
        self.table.insert_unique(hash_key(p), i, |&j| {
            hash_key(&params[j as usize * arity..(j as usize + 1) * arity])
        });
        true
    }
}

/// What reachability found.
pub struct Reachable {
    /// Reachable fluent atoms, in discovery order (this order becomes the fact numbering).
    pub fluents: Vec<AtomKey>,
    /// Reachable action instances: (action index, instance index), in discovery order.
    order: Vec<(u32, u32)>,
    per_action: Vec<Instances>,
}

impl Reachable {
    /// The reachable action instances, in discovery order: (action index, parameter objects).
    pub fn instances(&self) -> impl Iterator<Item = (usize, &[ObjId])> + '_ {
        self.order.iter().map(|&(a, i)| (a as usize, self.per_action[a as usize].get(i as usize)))
    }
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

/// Whether the atoms and (in)equalities that [`core`] takes from `c` all hold under `binding`,
/// `has` saying which atoms can be true: [`core`]'s check without collecting (and cloning) them
/// for every binding of a quantified effect.
fn core_holds(c: &LCond, binding: &[ObjId], has: &dyn Fn(&[u32]) -> bool) -> bool {
    match c {
        LCond::And(cs) => cs.iter().all(|c| core_holds(c, binding, has)),
        LCond::Atom(a) => with_key(a, binding, has),
        LCond::Eq(a, b) => value(*a, binding) == value(*b, binding),
        LCond::Not(inner) => match inner.as_ref() {
            LCond::Eq(a, b) => value(*a, binding) != value(*b, binding),
            _ => true,
        },
        _ => true,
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
    budget: &'a Budget,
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
            if !self.budget.step() {
                return false;
            }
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
        // (In)equalities are checked as soon as both sides are bound, so that a chain of them
        // prunes the enumeration instead of filtering its leaves.
        let unbound = u32::MAX;
        let consistent = self.plan.eqs.iter().all(|&(a, b, eq)| {
            let (x, y) = (value(a, binding), value(b, binding));
            x == unbound || y == unbound || (x == y) == eq
        });
        if !consistent {
            return true;
        }
        if p == self.params.len() {
            return out(&binding[..self.params.len()]);
        }
        if binding[p] != u32::MAX {
            return self.free_params(p + 1, binding, out);
        }
        for &o in self.params[p].iter() {
            if !self.budget.step() {
                binding[p] = u32::MAX;
                return false;
            }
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
    has: &dyn Fn(&[u32]) -> bool,
    out: &mut Vec<AtomKey>,
    budget: &Budget,
) {
    match e {
        LEffect::And(es) => es.iter().for_each(|e| reachable_adds(e, binding, has, out, budget)),
        LEffect::Add(_) if !budget.literal() => {}
        LEffect::Add(a) => out.push(key(a, binding)),
        LEffect::Del(_) | LEffect::Cost(_) => {}
        LEffect::When(c, e) => {
            if core_holds(c, binding, has) {
                reachable_adds(e, binding, has, out, budget);
            }
        }
        LEffect::Forall(vars, e) => {
            budget.forall(vars, binding, &mut |b| reachable_adds(e, b, has, out, budget))
        }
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

/// Runs the fixpoint, stopping with an error once more than the budget's instances are
/// reachable (checked as they are found, so the bound also bounds memory) or its work or time
/// is used up.
pub(crate) fn reach(u: &Universe, actions: &[LAction], budget: &Budget) -> Result<Reachable, GroundError> {
    let max_instances = budget.max_instances();
    let mut statics = AtomTable::default();
    for k in &u.static_init {
        statics.insert(k.clone());
    }
    let mut fluents = AtomTable::default();
    for k in &u.init_fluents {
        fluents.insert(k.clone());
    }
    let plans: Vec<JoinPlan> = actions.iter().map(|a| plan_join(a, u)).collect();
    let mut per_action: Vec<Instances> = actions.iter().map(|a| Instances::new(a.params.len())).collect();
    let mut instances: Vec<(u32, u32)> = Vec::new();
    // A conditional effect may become reachable rounds after its action instance was first
    // found, so those actions' instances are revisited every round.
    let conditional: Vec<bool> = actions.iter().map(|a| has_when(&a.effect)).collect();
    loop {
        let mut changed = false;
        for (ai, a) in actions.iter().enumerate() {
            let what = || format!("action `{}`", a.name);
            let mut found = Instances::new(a.params.len());
            {
                let join = Join {
                    plan: &plans[ai],
                    statics: &statics,
                    fluents: &fluents,
                    u,
                    params: &a.params,
                    budget,
                };
                let known = &per_action[ai];
                let mut binding = vec![u32::MAX; a.num_vars];
                let within = join.run(0, &mut binding, &mut |params| {
                    if !known.contains(params) {
                        found.insert(params);
                    }
                    instances.len() + found.len() <= max_instances
                });
                budget.check(what, "relaxed reachability")?;
                if !within {
                    let bound = a.params.iter().fold(1u128, |n, objs| n.saturating_mul(objs.len() as u128));
                    return Err(GroundError::TooManyInstances {
                        action: a.name.clone(),
                        limit: max_instances,
                        bound: bound.to_string(),
                    });
                }
            }
            let old = per_action[ai].len();
            for i in 0..found.len() {
                if !budget.tick() {
                    break;
                }
                if per_action[ai].insert(found.get(i)) {
                    instances.push((ai as u32, per_action[ai].len() as u32 - 1));
                }
            }
            let from = if conditional[ai] { 0 } else { old };
            let has = |k: &[u32]| statics.contains(k) || fluents.contains(k);
            let mut adds = Vec::new();
            for i in from..per_action[ai].len() {
                if !budget.tick() {
                    break;
                }
                let mut binding = vec![u32::MAX; a.num_vars];
                binding[..a.params.len()].copy_from_slice(per_action[ai].get(i));
                budget.begin_formula();
                reachable_adds(&a.effect, &mut binding, &has, &mut adds, budget);
                if !budget.ok() {
                    break;
                }
            }
            budget.check(what, "relaxed reachability")?;
            for k in adds {
                if !budget.tick() {
                    break;
                }
                if !u.is_static[k[0] as usize] && fluents.insert(k) {
                    changed = true;
                }
            }
            budget.check(what, "relaxed reachability")?;
        }
        if !changed {
            break;
        }
    }
    Ok(Reachable { fluents: fluents.into_keys(), order: instances, per_action })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`core`]'s atoms and (in)equalities, collected and then checked as reachability did
    /// before [`core_holds`].
    fn collected_core_holds(c: &LCond, binding: &[ObjId], has: &dyn Fn(&[u32]) -> bool) -> bool {
        let (mut atoms, mut eqs) = (Vec::new(), Vec::new());
        core(c, &mut atoms, &mut eqs);
        atoms.iter().all(|a| has(&key(a, binding)))
            && eqs.iter().all(|&(a, b, eq)| (value(a, binding) == value(b, binding)) == eq)
    }

    #[test]
    fn a_core_holds_checked_in_place_as_when_collected() {
        let atom = |pred, args: Vec<LTerm>| LCond::Atom(LAtom { pred, args });
        let (x, y) = (LTerm::Var(0), LTerm::Var(1));
        let condition = LCond::And(vec![
            atom(1, vec![x, LTerm::Obj(7)]),
            LCond::Not(Box::new(LCond::Eq(x, y))),
            LCond::Or(vec![atom(2, vec![y]), LCond::Bool(false)]),
            LCond::And(vec![atom(3, vec![y, x]), LCond::Eq(y, LTerm::Obj(4))]),
            LCond::Not(Box::new(atom(5, vec![x]))),
        ]);
        // Atoms that can be true: (1 o 7) for every o, (3 4 o) for o = 1, 2.
        let has = |k: &[u32]| matches!(k, [1, _, 7] | [3, 4, 1] | [3, 4, 2]);
        let mut seen = [0; 2];
        for bx in 0..6 {
            for by in 0..6 {
                let binding = [bx, by];
                let holds = core_holds(&condition, &binding, &has);
                assert_eq!(holds, collected_core_holds(&condition, &binding, &has), "binding {binding:?}");
                seen[usize::from(holds)] += 1;
            }
        }
        assert!(seen[0] > 0 && seen[1] > 0, "both outcomes met: {seen:?}");
    }
}
