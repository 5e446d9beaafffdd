//! h² reachability from a state: the pairs of literals (a fact, or its complement) that some
//! plan from the state might make true together, so that a goal none of whose alternatives is
//! pairwise reachable is proven to have no plan.
//!
//! The delete relaxation misses dead ends that hinge on one fact destroying another. In the
//! restaurant without a cleaner, a clean pan left on a dining table can still be filled there,
//! but taking it off the table makes it dirty and empties it, and nobody can wash it: no plan
//! cooks in it, yet the relaxation reaches "full pan on the stove", so every search of the
//! portfolio runs to its caps (30 s for the larger budget) before giving up. Pairs see it:
//! "held and clean" is never reached, nor "full and on the stove".
//!
//! The computation is Haslum and Geffner's h² as a reachability fixpoint, over
//! approximated for conditional effects (which the worlds' pick and wash have): an operator is
//! applicable once its precondition is pairwise reachable; it makes reachable every pair of two
//! literals it may make true (a conditional effect counts once its condition is pairwise
//! reachable with the precondition), and every pair of such a literal with one that may have
//! held with the precondition (and the effect's condition) and that the operator does not
//! surely make false. Every pair true in a state that a plan reaches is then marked, so an
//! unmarked pair is a proof. It costs a few milliseconds on the worlds' tasks, against the
//! searches it replaces.

use crate::state::State;
use crate::task::{literal_ids, Conjunction, FactId, Goal, Operator, Task};

/// Literals (twice the facts) beyond which the fixpoint is not attempted (nothing is then
/// proven): its table of pairs grows with their square (8 MB at this bound).
pub const MAX_LITERALS: usize = 8192;

/// An operator in literals: fact `f` is literal `f`, its complement literal `n + f`.
#[derive(Debug, Clone)]
struct LiteralOperator {
    pre: Vec<u32>,
    /// Literals made true unconditionally.
    effect: Vec<u32>,
    /// Literals surely false afterwards, whatever the conditional effects do.
    falsified: Vec<u32>,
    /// Conditional effects that make something true.
    conditional: Vec<LiteralEffect>,
}

/// A conditional effect in literals.
#[derive(Debug, Clone)]
struct LiteralEffect {
    condition: Vec<u32>,
    /// The condition and the operator's precondition together: what must be pairwise
    /// reachable for the effect to fire.
    with_pre: Vec<u32>,
    /// Literals made true.
    effect: Vec<u32>,
}

/// The literal pairs reachable from a state (see the module's documentation).
#[derive(Debug, Clone)]
pub struct PairReachability {
    facts: usize,
    /// Words per row; row `a` has bit `b` when literals `a` and `b` may hold together (bit `a`:
    /// when `a` may hold).
    words: usize,
    rows: Vec<u64>,
}

impl PairReachability {
    /// The pairs reachable from `state` in `task`; `None` for a task of more than
    /// [`MAX_LITERALS`] literals.
    pub fn from_state(task: &Task, state: &State) -> Option<PairReachability> {
        Self::from_state_with(task, state, &vec![true; task.operators.len()])
    }

    /// The pairs reachable from `state` by the operators of `task` for which `keep` is true: a
    /// goal unreached then has no plan that uses only those (one that avoids some kind of
    /// action, say). `None` as for [`from_state`](Self::from_state).
    pub fn from_state_with(task: &Task, state: &State, keep: &[bool]) -> Option<PairReachability> {
        let facts = task.num_facts();
        if 2 * facts > MAX_LITERALS {
            return None;
        }
        let words = (2 * facts).div_ceil(64);
        let mut r = PairReachability { facts, words, rows: vec![0; 2 * facts * words] };
        let holding: Vec<u32> =
            (0..facts as u32).map(|f| if state.has(f) { f } else { r.complement(f) }).collect();
        let mut mask = vec![0u64; words];
        for &l in &holding {
            mask[l as usize / 64] |= 1 << (l % 64);
        }
        for &l in &holding {
            r.row_mut(l).copy_from_slice(&mask);
        }
        let kept = task.operators.iter().zip(keep).filter(|(_, &k)| k);
        let operators: Vec<LiteralOperator> = kept.map(|(o, _)| r.literal_operator(o)).collect();
        while r.apply_all(&operators) {}
        Some(r)
    }

    /// Whether literals `a` and `b` may hold together (`a == b`: whether `a` may hold).
    pub fn pair(&self, a: u32, b: u32) -> bool {
        self.row(a)[b as usize / 64] >> (b % 64) & 1 == 1
    }

    /// Whether every pair of `c`'s literals is reachable.
    pub fn reaches_conjunction(&self, c: &Conjunction) -> bool {
        self.pairwise(&self.literals(&c.pos, &c.neg))
    }

    /// Whether some alternative of `goal` is pairwise reachable; `false` proves it has no plan.
    pub fn reaches(&self, goal: &Goal) -> bool {
        goal.alternatives.iter().any(|c| self.reaches_conjunction(c))
    }

    /// The literal of fact `f` being false.
    fn complement(&self, l: u32) -> u32 {
        let n = self.facts as u32;
        if l < n {
            l + n
        } else {
            l - n
        }
    }

    fn literals(&self, pos: &[FactId], neg: &[FactId]) -> Vec<u32> {
        literal_ids(self.facts, pos, neg)
    }

    fn literal_operator(&self, o: &Operator) -> LiteralOperator {
        let n = self.facts as u32;
        let conditional_adds: Vec<FactId> =
            o.conditional.iter().flat_map(|c| c.add.iter().copied()).collect();
        // A fact both added and deleted stays true.
        let deleted =
            |del: &[FactId]| -> Vec<FactId> { del.iter().copied().filter(|f| !o.add.contains(f)).collect() };
        let effect = self.literals(&o.add, &deleted(&o.del));
        let mut falsified: Vec<u32> = o.add.iter().map(|&f| n + f).collect();
        falsified.extend(deleted(&o.del).into_iter().filter(|f| !conditional_adds.contains(f)));
        let pre = self.literals(&o.pre.pos, &o.pre.neg);
        let conditional = o
            .conditional
            .iter()
            .map(|c| {
                let condition = self.literals(&c.condition.pos, &c.condition.neg);
                let mut with_pre: Vec<u32> = pre.iter().chain(&condition).copied().collect();
                with_pre.sort_unstable();
                with_pre.dedup();
                LiteralEffect { condition, with_pre, effect: self.literals(&c.add, &deleted(&c.del)) }
            })
            .filter(|c| !c.effect.is_empty())
            .collect();
        LiteralOperator { pre, effect, falsified, conditional }
    }

    fn row(&self, l: u32) -> &[u64] {
        &self.rows[l as usize * self.words..(l as usize + 1) * self.words]
    }

    fn row_mut(&mut self, l: u32) -> &mut [u64] {
        &mut self.rows[l as usize * self.words..(l as usize + 1) * self.words]
    }

    fn set(&mut self, a: u32, b: u32) {
        let w = self.words;
        self.rows[a as usize * w + b as usize / 64] |= 1 << (b % 64);
        self.rows[b as usize * w + a as usize / 64] |= 1 << (a % 64);
    }

    /// Whether every pair of `lits` is reachable.
    fn pairwise(&self, lits: &[u32]) -> bool {
        lits.iter().enumerate().all(|(i, &a)| lits[i..].iter().all(|&b| self.pair(a, b)))
    }

    /// The literals that may hold together with all of `lits` (the reachable ones if empty).
    fn compatible(&self, lits: &[u32], into: &mut [u64]) {
        if lits.is_empty() {
            into.fill(0);
            for l in 0..2 * self.facts as u32 {
                if self.pair(l, l) {
                    into[l as usize / 64] |= 1 << (l % 64);
                }
            }
            return;
        }
        into.copy_from_slice(self.row(lits[0]));
        for &l in &lits[1..] {
            for (x, y) in into.iter_mut().zip(self.row(l)) {
                *x &= y;
            }
        }
    }

    /// One pass over the operators; whether any pair became reachable.
    fn apply_all(&mut self, operators: &[LiteralOperator]) -> bool {
        let mut firing = Firing::new(self.words);
        let mut changed = false;
        for o in operators {
            if firing.read(self, o) {
                changed |= self.write(o, &mut firing);
            }
        }
        changed
    }

    /// The pairs of the states reachable from those of `self` with at most one more application
    /// of the operators `counted` allows (any one of them) and any number of those `free`
    /// allows: from the pairs reachable with at most k applications, those with at most k + 1.
    /// `self` must already be closed under `free`, as what [`from_state_with`](Self::from_state_with)
    /// returns with the same `free` is. A goal unreached by the k-th table has no plan that applies
    /// the counted operators k times or fewer: the way to prove a plan needs more than k help calls,
    /// whichever help actions it makes.
    pub fn with_one_more(&self, task: &Task, counted: &[bool], free: &[bool]) -> PairReachability {
        let literal_operators = |keep: &[bool]| -> Vec<LiteralOperator> {
            let kept = task.operators.iter().zip(keep).filter(|(_, &k)| k);
            kept.map(|(o, _)| self.literal_operator(o)).collect()
        };
        let mut next = self.clone();
        let mut firing = Firing::new(self.words);
        // Each counted operator fires once from the pairs before (read from `self`, never from
        // what another counted operator has just made), so no state gets two applications.
        for o in &literal_operators(counted) {
            if firing.read(self, o) {
                next.write(o, &mut firing);
            }
        }
        let free = literal_operators(free);
        while next.apply_all(&free) {}
        next
    }

    /// Makes true what `o` may make true where `firing` (read for `o`) says it may fire; whether
    /// any pair was new.
    fn write(&mut self, o: &LiteralOperator, firing: &mut Firing) -> bool {
        let mut changed = self.make_true(&o.effect, &firing.kept);
        firing.made.clear();
        firing.made.extend_from_slice(&o.effect);
        for (i, c) in o.conditional.iter().enumerate() {
            if let Some(with_condition) = firing.condition(i) {
                changed |= self.make_true(&c.effect, with_condition);
                firing.made.extend_from_slice(&c.effect);
            }
        }
        // Two literals the operator may make true together.
        for (i, &a) in firing.made.iter().enumerate() {
            for &b in &firing.made[i + 1..] {
                if b != self.complement(a) && !self.pair(a, b) {
                    self.set(a, b);
                    changed = true;
                }
            }
        }
        changed
    }

    /// Marks each of `effect` reachable, together with every literal of `kept`; whether any
    /// pair was new.
    fn make_true(&mut self, effect: &[u32], kept: &[u64]) -> bool {
        let mut changed = false;
        for &e in effect {
            if !self.pair(e, e) {
                self.set(e, e);
                changed = true;
            }
            let not_e = self.complement(e);
            for (w, &k) in kept.iter().enumerate() {
                let mut new = k & !self.row(e)[w];
                if w == not_e as usize / 64 {
                    new &= !(1 << (not_e % 64));
                }
                while new != 0 {
                    let b = (w * 64) as u32 + new.trailing_zeros();
                    new &= new - 1;
                    self.set(e, b);
                    changed = true;
                }
            }
        }
        changed
    }
}

/// What one operator may do from a table of pairs: read from one table and written into
/// another (or the same), so that a single application can be made from the pairs before it.
struct Firing {
    words: usize,
    /// What may still hold afterwards: held with the precondition, not surely made false.
    kept: Vec<u64>,
    /// Per conditional effect, whether it may fire, and what may hold with its condition too.
    fires: Vec<bool>,
    with_condition: Vec<u64>,
    made: Vec<u32>,
}

impl Firing {
    fn new(words: usize) -> Firing {
        Firing {
            words,
            kept: vec![0; words],
            fires: Vec::new(),
            with_condition: Vec::new(),
            made: Vec::new(),
        }
    }

    /// Whether `o` may fire in `from`'s pairs, and if so what it keeps and where its
    /// conditional effects may fire.
    fn read(&mut self, from: &PairReachability, o: &LiteralOperator) -> bool {
        if !from.pairwise(&o.pre) {
            return false;
        }
        from.compatible(&o.pre, &mut self.kept);
        for &l in &o.falsified {
            self.kept[l as usize / 64] &= !(1 << (l % 64));
        }
        let w = self.words;
        self.fires.clear();
        self.with_condition.resize(w * o.conditional.len(), 0);
        for (i, c) in o.conditional.iter().enumerate() {
            let fires = from.pairwise(&c.with_pre);
            self.fires.push(fires);
            if fires {
                let into = &mut self.with_condition[i * w..(i + 1) * w];
                from.compatible(&c.condition, into);
                into.iter_mut().zip(&self.kept).for_each(|(x, y)| *x &= y);
            }
        }
        true
    }

    fn condition(&self, i: usize) -> Option<&[u64]> {
        self.fires[i].then(|| &self.with_condition[i * self.words..(i + 1) * self.words])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn op(pre: &[FactId], add: &[FactId], del: &[FactId]) -> Operator {
        Operator {
            name: "(op)".into(),
            pre: Conjunction { pos: pre.to_vec(), neg: Vec::new() },
            add: add.to_vec(),
            del: del.to_vec(),
            conditional: Vec::new(),
            cost: 1,
        }
    }

    /// Facts 0 "clean", 1 "held", 2 "full". Picking up (needs nothing) makes the item dirty;
    /// filling needs it clean and not held. No plan has it held and full, though each alone is
    /// reachable, and the relaxation reaches both.
    #[test]
    fn a_pair_that_one_fact_destroys_is_not_reached() {
        let task = Task {
            facts: vec!["(clean)".into(), "(held)".into(), "(full)".into()],
            operators: vec![
                op(&[], &[1], &[0, 2]),
                Operator { pre: Conjunction { pos: vec![0], neg: vec![1] }, ..op(&[], &[2], &[]) },
            ],
            init: State::empty(3),
            goal: Goal::all_of(vec![1, 2]),
            has_costs: false,
        };
        let mut s = State::empty(3);
        s.insert(0);
        let r = PairReachability::from_state(&task, &s).unwrap();
        assert!(r.pair(1, 1) && r.pair(2, 2) && r.pair(0, 2));
        assert!(!r.pair(1, 2), "held and full");
        assert!(!r.reaches(&Goal::all_of(vec![1, 2])));
        assert!(r.reaches(&Goal::all_of(vec![0, 2])));
        // From a state where it is already both, the pair holds.
        s.insert(1);
        s.insert(2);
        assert!(PairReachability::from_state(&task, &s).unwrap().reaches(&Goal::all_of(vec![1, 2])));
    }

    /// Facts 0 "dirty", 1 "clean". Only washing (operator 1) makes the item clean: without it
    /// "clean" is out of reach, with it reached; leaving out the pick-up changes nothing.
    #[test]
    fn a_goal_only_a_left_out_operator_reaches_is_not_reached() {
        let task = Task {
            facts: vec!["(dirty)".into(), "(clean)".into()],
            operators: vec![op(&[], &[0], &[1]), op(&[0], &[1], &[0])],
            init: State::empty(2),
            goal: Goal::all_of(vec![1]),
            has_costs: false,
        };
        let mut s = State::empty(2);
        s.insert(0);
        let clean = Goal::all_of(vec![1]);
        let with = |keep: &[bool]| PairReachability::from_state_with(&task, &s, keep).unwrap();
        assert!(!with(&[true, false]).reaches(&clean));
        assert!(with(&[false, true]).reaches(&clean));
        assert!(with(&[true, true]).reaches(&clean));
        assert!(PairReachability::from_state(&task, &s).unwrap().reaches(&clean));
    }

    /// Facts 0 "clean", 1 "first done", 2 "second done". Washing (operator 0, the counted one)
    /// makes the item clean; each use needs it clean and dirties it, and the second needs the
    /// first. Two washes are needed: the pairs of one wash do not have "clean and first done".
    #[test]
    fn an_operator_needed_twice_is_counted_twice() {
        let task = Task {
            facts: vec!["(clean)".into(), "(first)".into(), "(second)".into()],
            operators: vec![op(&[], &[0], &[]), op(&[0], &[1], &[0]), op(&[0, 1], &[2], &[0])],
            init: State::empty(3),
            goal: Goal::all_of(vec![2]),
            has_costs: false,
        };
        let (counted, free) = ([true, false, false], [false, true, true]);
        let second = Goal::all_of(vec![2]);
        let none = PairReachability::from_state_with(&task, &State::empty(3), &free).unwrap();
        let once = none.with_one_more(&task, &counted, &free);
        let twice = once.with_one_more(&task, &counted, &free);
        assert!(!none.pair(0, 0) && !none.reaches(&second));
        assert!(once.pair(1, 1) && !once.pair(0, 1) && !once.reaches(&second));
        assert!(twice.pair(0, 1) && twice.reaches(&second));
        // The tables only grow: what fewer calls reach, more calls reach too.
        assert!(once.rows.iter().zip(&twice.rows).all(|(a, b)| a & !b == 0));
    }

    /// Facts 0 "x", 1 "y". Two counted operators, the second needing what the first makes: one
    /// more call must not apply both, so "y" takes two.
    #[test]
    fn one_more_call_is_one_counted_operator_not_a_chain_of_them() {
        let task = Task {
            facts: vec!["(x)".into(), "(y)".into()],
            operators: vec![op(&[], &[0], &[]), op(&[0], &[1], &[])],
            init: State::empty(2),
            goal: Goal::all_of(vec![1]),
            has_costs: false,
        };
        let (counted, free) = ([true, true], [false, false]);
        let none = PairReachability::from_state_with(&task, &State::empty(2), &free).unwrap();
        let once = none.with_one_more(&task, &counted, &free);
        assert!(once.pair(0, 0) && !once.pair(1, 1), "y after one call");
        assert!(once.with_one_more(&task, &counted, &free).pair(1, 1));
    }
}
