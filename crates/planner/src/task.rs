//! The grounded task: facts, operators and goals as dense indexes, the form search works on.

use crate::state::State;

/// Index of a grounded fact.
pub type FactId = u32;
/// Index of a grounded operator.
pub type OpId = u32;
/// Plan cost: a non-negative integer, as PDDL action costs are.
pub type Cost = u64;

/// A conjunction of literals.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub struct Conjunction {
    /// Facts that must hold.
    pub pos: Vec<FactId>,
    /// Facts that must not hold.
    pub neg: Vec<FactId>,
}

impl Conjunction {
    /// Whether every literal holds in `s`.
    #[inline]
    pub fn holds(&self, s: &State) -> bool {
        self.pos.iter().all(|&f| s.has(f)) && !self.neg.iter().any(|&f| s.has(f))
    }
}

/// Literals as one index space over a task of `num_facts` facts, sorted and without repeats:
/// fact `f` is `f`, "not f" is `num_facts + f`. The delete relaxation's complement facts and h²'s
/// literal pairs both count this way.
pub(crate) fn literal_ids(num_facts: usize, pos: &[FactId], neg: &[FactId]) -> Vec<FactId> {
    let n = num_facts as FactId;
    let mut v: Vec<FactId> = pos.iter().copied().chain(neg.iter().map(|&f| n + f)).collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// A goal in disjunctive normal form: reached when any alternative holds. Existential goals
/// ("some mug holds milk") become one alternative per witness.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Goal {
    /// The alternatives; none means the goal is unsatisfiable.
    pub alternatives: Vec<Conjunction>,
}

impl Goal {
    /// The goal that holds when all of `pos` hold.
    pub fn all_of(pos: Vec<FactId>) -> Goal {
        Goal { alternatives: vec![Conjunction { pos, neg: Vec::new() }] }
    }

    /// Whether `s` satisfies the goal.
    pub fn holds(&self, s: &State) -> bool {
        self.alternatives.iter().any(|c| c.holds(s))
    }

    /// This goal with every alternative also asking `extra`: the proxy goals of focused
    /// sampling. Alternatives that `extra` contradicts are dropped, so the result may be
    /// unsatisfiable (no alternatives).
    pub fn and(&self, extra: &Conjunction) -> Goal {
        let alternatives = self
            .alternatives
            .iter()
            .filter_map(|c| {
                let mut pos = c.pos.clone();
                let mut neg = c.neg.clone();
                pos.extend(extra.pos.iter().filter(|f| !pos.contains(f)).copied().collect::<Vec<_>>());
                neg.extend(extra.neg.iter().filter(|f| !neg.contains(f)).copied().collect::<Vec<_>>());
                let contradicts = pos.iter().any(|f| neg.contains(f));
                (!contradicts).then_some(Conjunction { pos, neg })
            })
            .collect();
        Goal { alternatives }
    }
}

/// An effect that fires only when its condition holds in the state the operator is applied in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConditionalEffect {
    /// The condition.
    pub condition: Conjunction,
    /// Facts made true.
    pub add: Vec<FactId>,
    /// Facts made false.
    pub del: Vec<FactId>,
}

/// A grounded action.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Operator {
    /// `(name arg ...)`, as plans print it.
    pub name: String,
    /// The precondition.
    pub pre: Conjunction,
    /// Unconditional adds.
    pub add: Vec<FactId>,
    /// Unconditional deletes (a fact both added and deleted stays true, as in PDDL).
    pub del: Vec<FactId>,
    /// Conditional effects.
    pub conditional: Vec<ConditionalEffect>,
    /// Its cost.
    pub cost: Cost,
}

impl Operator {
    /// Whether the operator can be applied in `s`.
    #[inline]
    pub fn applicable(&self, s: &State) -> bool {
        self.pre.holds(s)
    }

    /// The successor of `s` (which must satisfy the precondition). Conditions are read in `s`;
    /// deletes happen before adds.
    pub fn apply(&self, s: &State) -> State {
        let mut next = s.clone();
        for &f in &self.del {
            next.remove(f);
        }
        let fired: Vec<&ConditionalEffect> =
            self.conditional.iter().filter(|c| c.condition.holds(s)).collect();
        for c in &fired {
            for &f in &c.del {
                next.remove(f);
            }
        }
        for &f in &self.add {
            next.insert(f);
        }
        for c in &fired {
            for &f in &c.add {
                next.insert(f);
            }
        }
        next
    }
}

/// A grounded planning task.
#[derive(Debug, Clone)]
pub struct Task {
    /// Fact names, `(pred arg ...)`, indexed by [`FactId`].
    pub facts: Vec<String>,
    /// Operators, indexed by [`OpId`].
    pub operators: Vec<Operator>,
    /// The problem's initial state.
    pub init: State,
    /// The problem's goal.
    pub goal: Goal,
    /// Whether the problem has a `total-cost` metric (otherwise every action costs 1).
    pub has_costs: bool,
}

impl Task {
    /// The number of facts.
    pub fn num_facts(&self) -> usize {
        self.facts.len()
    }

    /// The facts true in `s`, by name.
    pub fn describe(&self, s: &State) -> Vec<&str> {
        s.facts().map(|f| self.facts[f as usize].as_str()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn and_adds_literals_and_drops_contradicted_alternatives() {
        let goal = Goal {
            alternatives: vec![
                Conjunction { pos: vec![0], neg: vec![] },
                Conjunction { pos: vec![1], neg: vec![] },
            ],
        };
        let proxy = goal.and(&Conjunction { pos: vec![2], neg: vec![1] });
        assert_eq!(proxy.alternatives, vec![Conjunction { pos: vec![0, 2], neg: vec![1] }]);
        let mut s = State::empty(3);
        s.insert(0);
        assert!(!proxy.holds(&s));
        s.insert(2);
        assert!(proxy.holds(&s));
        s.insert(1);
        assert!(!proxy.holds(&s));
    }
}
