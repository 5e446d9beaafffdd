//! Grounding: from the lifted PDDL task to the dense [`Task`] that search works on.
//!
//! 1. Resolve names to indexes ([`lifted`]).
//! 2. Find the reachable atoms and action instances by relaxed reachability ([`reach`]).
//! 3. Instantiate each reachable instance: precondition and effect conditions are simplified
//!    against the static facts and brought to DNF ([`formula`]); one operator per alternative,
//!    as Fast Downward's translator does. Quantifiers and disjunctions are compiled away here.

pub mod budget;
pub(crate) mod formula;
pub(crate) mod lifted;
pub(crate) mod reach;

pub use budget::{GroundLimits, DEFAULT_MAX_INSTANCES};

use crate::task::{ConditionalEffect, Conjunction, Cost, FactId, Goal, Operator, Task};
use budget::Budget;
use courtesy_pddl as pddl;
use formula::{dnf, ground, Facts, GFormula};
use lifted::*;
use rustc_hash::FxHashMap;

/// Why grounding failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GroundError {
    /// More reachable action instances than the bound (see [`DEFAULT_MAX_INSTANCES`]).
    #[error("action `{action}`: grounding stopped at {limit} reachable action instances (its parameters allow {bound}); raise the bound or give the action fewer or more tightly typed parameters")]
    TooManyInstances {
        /// The action schema whose instances went past the bound.
        action: String,
        /// The bound.
        limit: usize,
        /// How many instances its parameters' types allow (the product of their sizes).
        bound: String,
    },
    /// Grounding spent more work than the bound allows (see [`budget::WORK_PER_INSTANCE`]):
    /// parameters or quantified variables that multiply out far beyond what the precondition
    /// lets through.
    #[error("{action}: grounding stopped after {work} steps (bindings of parameters and of quantified variables), nearly all of them rejected; raise the bound or constrain the parameters and quantifiers by type")]
    TooMuchWork {
        /// What was being grounded, e.g. ``action `move` ``.
        action: String,
        /// The bound on steps.
        work: u64,
    },
    /// A formula with too many literals once its quantifiers are expanded (see
    /// [`budget::MAX_FORMULA_LITERALS`]).
    #[error("{what}: more than {limit} literals once its quantifiers are expanded; quantify over fewer or more tightly typed variables")]
    FormulaTooLarge {
        /// What was being grounded, e.g. ``action `move` ``.
        what: String,
        /// The bound.
        limit: u64,
    },
    /// The deadline passed while grounding.
    #[error("time limit reached while grounding ({stage})")]
    TimeLimit {
        /// `relaxed reachability` or `instantiation`.
        stage: &'static str,
    },
    /// A formula whose DNF is too large (see [`formula::MAX_DNF`]).
    #[error("{what}: the condition has more than {limit} alternatives in disjunctive normal form ({found}); simplify it")]
    TooComplex {
        /// The action or goal concerned.
        what: String,
        /// The limit.
        limit: usize,
        /// How many alternatives were being built.
        found: usize,
    },
    /// `(increase (total-cost) (f a b))` where the problem gives no value for `(f a b)`.
    #[error("action `{action}`: the problem's :init gives no value for `{term}`")]
    MissingFunctionValue {
        /// The ground action, e.g. `(drive t1 a b)`.
        action: String,
        /// The function term, e.g. `(road-length a b)`.
        term: String,
    },
    /// A predicate asked to be kept fluent that the domain does not declare.
    #[error("no predicate `{name}` in the domain")]
    UnknownPredicate {
        /// The name given.
        name: String,
    },
    /// A cost increase under `when` or `forall`, which Fast Downward rejects too.
    #[error("action `{action}`: `(increase (total-cost) ...)` under `when` or `forall` is not supported")]
    ConditionalCost {
        /// The action schema.
        action: String,
    },
}

/// What grounding produced, and the index from atoms to facts needed to ground later goals.
pub(crate) struct Grounding {
    pub task: Task,
    pub universe: Universe,
    pub fact_of: FxHashMap<AtomKey, FactId>,
}

struct EffectLiteral {
    condition: GFormula,
    fact: FactId,
    add: bool,
}

fn op_name(u: &Universe, action: &str, params: &[ObjId]) -> String {
    let mut s = String::with_capacity(
        2 + action.len() + params.iter().map(|&o| 1 + u.objects[o as usize].len()).sum::<usize>(),
    );
    s.push('(');
    s.push_str(action);
    for &o in params {
        s.push(' ');
        s.push_str(&u.objects[o as usize]);
    }
    s.push(')');
    s
}

struct EffectGrounder<'a> {
    facts: &'a Facts<'a>,
    out: Vec<EffectLiteral>,
    cost: Cost,
    error: Option<GroundError>,
    action: &'a str,
    name: &'a str,
    budget: &'a Budget,
}

impl EffectGrounder<'_> {
    fn walk(&mut self, e: &LEffect, binding: &mut Vec<ObjId>, cond: &GFormula, nested: bool) {
        match e {
            LEffect::And(es) => es.iter().for_each(|e| self.walk(e, binding, cond, nested)),
            LEffect::Add(_) | LEffect::Del(_) if !self.budget.literal() => {}
            LEffect::Add(a) | LEffect::Del(a) => {
                let add = matches!(e, LEffect::Add(_));
                // Deleting an atom that is never true does nothing; an unreached add sits behind
                // a condition that is never true.
                if let Some(fact) = with_key(a, binding, |k| self.facts.lookup_key(k)) {
                    self.out.push(EffectLiteral { condition: cond.clone(), fact, add });
                }
            }
            LEffect::When(c, e) => {
                let c = ground(c, binding, true, self.facts, self.budget);
                let both = match (cond, c) {
                    (GFormula::Const(true), c) => c,
                    (a, c) => GFormula::And(vec![a.clone(), c]),
                };
                if both != GFormula::Const(false) {
                    self.walk(e, binding, &both, true);
                }
            }
            LEffect::Forall(vars, e) => {
                let budget = self.budget;
                budget.forall(vars, binding, &mut |b| self.walk(e, b, cond, true));
            }
            LEffect::Cost(c) => {
                if nested {
                    self.error
                        .get_or_insert(GroundError::ConditionalCost { action: self.action.to_string() });
                    return;
                }
                match c {
                    LCost::Const(n) => self.cost += n,
                    LCost::Function(f, args) => {
                        let args: Vec<ObjId> = args.iter().map(|&t| value(t, binding)).collect();
                        match self.facts.u.function_values.get(&(f.clone(), args.clone())) {
                            Some(v) => self.cost += v,
                            None => {
                                let term = op_name(self.facts.u, f, &args);
                                self.error.get_or_insert(GroundError::MissingFunctionValue {
                                    action: self.name.to_string(),
                                    term,
                                });
                            }
                        }
                    }
                }
            }
        }
    }
}

impl Facts<'_> {
    fn lookup_key(&self, k: &[u32]) -> Option<FactId> {
        self.fact_of.get(k).copied()
    }
}

/// `c` given that `pre` holds: `None` if it cannot hold, else the literals `pre` leaves open.
fn residual(c: &Conjunction, pre: &Conjunction) -> Option<Conjunction> {
    if c.pos.iter().any(|f| pre.neg.contains(f)) || c.neg.iter().any(|f| pre.pos.contains(f)) {
        return None;
    }
    Some(Conjunction {
        pos: c.pos.iter().copied().filter(|f| !pre.pos.contains(f)).collect(),
        neg: c.neg.iter().copied().filter(|f| !pre.neg.contains(f)).collect(),
    })
}

fn build_operators(
    name: &str,
    pre_alternatives: Vec<Conjunction>,
    effects: &[EffectLiteral],
    cost: Cost,
) -> Result<Vec<Operator>, GroundError> {
    // Effects grouped by condition, each condition in DNF once.
    let mut groups: Vec<(&GFormula, Vec<Conjunction>, Vec<&EffectLiteral>)> = Vec::new();
    for e in effects {
        match groups.iter_mut().find(|g| g.0 == &e.condition) {
            Some(g) => g.2.push(e),
            None => {
                let d = dnf(&e.condition).map_err(|found| GroundError::TooComplex {
                    what: format!("effect condition of `{name}`"),
                    limit: formula::MAX_DNF,
                    found,
                })?;
                groups.push((&e.condition, d, vec![e]));
            }
        }
    }
    let mut ops = Vec::new();
    for pre in pre_alternatives {
        let (mut add, mut del, mut conditional) = (Vec::new(), Vec::new(), Vec::new());
        for (_, alternatives, lits) in &groups {
            for alt in alternatives {
                let Some(cond) = residual(alt, &pre) else { continue };
                let adds: Vec<FactId> = lits.iter().filter(|l| l.add).map(|l| l.fact).collect();
                let dels: Vec<FactId> = lits.iter().filter(|l| !l.add).map(|l| l.fact).collect();
                if cond.pos.is_empty() && cond.neg.is_empty() {
                    add.extend(adds);
                    del.extend(dels);
                } else {
                    conditional.push(ConditionalEffect { condition: cond, add: adds, del: dels });
                }
            }
        }
        add.sort_unstable();
        add.dedup();
        del.sort_unstable();
        del.dedup();
        // PDDL applies deletes before adds, so a fact both added and deleted stays true; one
        // deleted that the precondition requires false is already false.
        del.retain(|f| add.binary_search(f).is_err() && !pre.neg.contains(f));
        // Adding a fact the precondition already requires (and nothing deletes) changes nothing.
        let conditional_dels: Vec<FactId> =
            conditional.iter().flat_map(|c: &ConditionalEffect| c.del.clone()).collect();
        add.retain(|f| !pre.pos.contains(f) || conditional_dels.contains(f));
        if add.is_empty() && del.is_empty() && conditional.is_empty() {
            continue;
        }
        ops.push(Operator { name: name.to_string(), pre, add, del, conditional, cost });
    }
    Ok(ops)
}

/// Grounds a checked domain and problem.
pub(crate) fn ground_task(
    domain: &pddl::Domain,
    problem: &pddl::Problem,
    fluent: &[&str],
    limits: GroundLimits,
) -> Result<Grounding, GroundError> {
    if let Some(f) = fluent.iter().find(|f| domain.predicate(f).is_none()) {
        return Err(GroundError::UnknownPredicate { name: f.to_string() });
    }
    let universe = Universe::new(domain, problem, fluent);
    let actions: Vec<LAction> = domain.actions.iter().map(|a| universe.action(a)).collect();
    let budget = Budget::new(limits);
    let reachable = reach::reach(&universe, &actions, &budget)?;
    let mut fact_of: FxHashMap<AtomKey, FactId> = FxHashMap::default();
    let mut facts_names = Vec::with_capacity(reachable.fluents.len());
    for (i, k) in reachable.fluents.iter().enumerate() {
        if !budget.tick() {
            return Err(GroundError::TimeLimit { stage: "instantiation" });
        }
        fact_of.insert(k.clone(), i as FactId);
        facts_names.push(universe.atom_name(k));
    }
    let has_costs = problem.metric == pddl::Metric::MinimizeTotalCost;
    let oracle = Facts { u: &universe, fact_of: &fact_of };
    let mut operators = Vec::new();
    for (ai, params) in reachable.instances() {
        let a = &actions[ai];
        let what = || format!("action `{}`", a.name);
        if !budget.step() {
            budget.check(what, "instantiation")?;
        }
        let name = op_name(&universe, &a.name, params);
        let mut binding = vec![u32::MAX; a.num_vars];
        binding[..params.len()].copy_from_slice(params);
        budget.begin_formula();
        let pre = ground(&a.pre, &mut binding, true, &oracle, &budget);
        budget.check(what, "instantiation")?;
        let pre = dnf(&pre).map_err(|found| GroundError::TooComplex {
            what: format!("precondition of `{name}`"),
            limit: formula::MAX_DNF,
            found,
        })?;
        if pre.is_empty() {
            continue;
        }
        let mut eg = EffectGrounder {
            facts: &oracle,
            out: Vec::new(),
            cost: 0,
            error: None,
            action: &a.name,
            name: &name,
            budget: &budget,
        };
        budget.begin_formula();
        eg.walk(&a.effect, &mut binding, &GFormula::Const(true), false);
        budget.check(what, "instantiation")?;
        if let Some(e) = eg.error {
            return Err(e);
        }
        let cost = if has_costs { eg.cost } else { 1 };
        operators.extend(build_operators(&name, pre, &eg.out, cost)?);
    }
    let mut init = crate::state::State::empty(facts_names.len());
    for k in &universe.init_fluents {
        init.insert(fact_of[k]);
    }
    let goal = ground_goal_within(&universe, &fact_of, &problem.goal, &budget)?;
    let task = Task { facts: facts_names, operators, init, goal, has_costs };
    Ok(Grounding { task, universe, fact_of })
}

/// Grounds a goal formula over the task's objects, within the default budget.
pub(crate) fn ground_goal(
    universe: &Universe,
    fact_of: &FxHashMap<AtomKey, FactId>,
    goal: &pddl::Condition,
) -> Result<Goal, GroundError> {
    ground_goal_within(universe, fact_of, goal, &Budget::new(GroundLimits::default()))
}

fn ground_goal_within(
    universe: &Universe,
    fact_of: &FxHashMap<AtomKey, FactId>,
    goal: &pddl::Condition,
    budget: &Budget,
) -> Result<Goal, GroundError> {
    let (c, num_vars) = universe.condition(goal);
    let oracle = Facts { u: universe, fact_of };
    budget.begin_formula();
    let g = ground(&c, &mut vec![u32::MAX; num_vars], true, &oracle, budget);
    budget.check(|| "the goal".to_string(), "instantiation")?;
    let alternatives = dnf(&g).map_err(|found| GroundError::TooComplex {
        what: "goal".into(),
        limit: formula::MAX_DNF,
        found,
    })?;
    Ok(Goal { alternatives })
}
