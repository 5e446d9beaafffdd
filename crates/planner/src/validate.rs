//! Plan validation on the lifted task, with PDDL's semantics and none of the grounder's code, so
//! that it can check the grounder: apply each step to the state, report the first that fails
//! and why, then check the goal.

use crate::plan::PlanStep;
use courtesy_pddl::{Atom, Condition, CostExpr, Domain, Effect, Metric, Problem, Term};
use std::cell::Cell;
use std::collections::{HashMap, HashSet};

/// Work the validator spends on one step (or the goal) before it gives up: a unit is one
/// assignment of quantified variables or one argument of an atom it builds. Enough for nested
/// quantifiers over hundreds of objects; a plan of any length, since each step starts afresh.
pub const MAX_WORK: u64 = 10_000_000;

/// Why a plan is not valid. Steps are numbered from 1.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ValidationError {
    /// No action has this name.
    #[error("step {step} `{text}` (line {line}): unknown action `{action}`")]
    UnknownAction {
        /// Step number.
        step: usize,
        /// The step as written.
        text: String,
        /// Line in the plan file.
        line: usize,
        /// The name.
        action: String,
    },
    /// The wrong number of arguments.
    #[error("step {step} `{text}` (line {line}): `{action}` takes {expected} argument(s), {given} given")]
    Arity {
        /// Step number.
        step: usize,
        /// The step as written.
        text: String,
        /// Line in the plan file.
        line: usize,
        /// The action.
        action: String,
        /// Its parameter count.
        expected: usize,
        /// Arguments given.
        given: usize,
    },
    /// An argument that is no object of the problem, or not of the parameter's type.
    #[error("step {step} `{text}` (line {line}): {reason}")]
    BadArgument {
        /// Step number.
        step: usize,
        /// The step as written.
        text: String,
        /// Line in the plan file.
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The precondition is false in the state the step is applied in.
    #[error("step {step} `{text}` (line {line}): precondition not satisfied: {why}")]
    Precondition {
        /// Step number.
        step: usize,
        /// The step as written.
        text: String,
        /// Line in the plan file.
        line: usize,
        /// The first part of the precondition found false.
        why: String,
    },
    /// A cost term with no value in the problem.
    #[error("step {step} `{text}` (line {line}): no value for `{term}` in the problem's :init")]
    MissingCost {
        /// Step number.
        step: usize,
        /// The step as written.
        text: String,
        /// Line in the plan file.
        line: usize,
        /// The term.
        term: String,
    },
    /// The plan's total cost does not fit in a cost.
    #[error("step {step} `{text}` (line {line}): the plan's total cost overflows")]
    CostOverflow {
        /// Step number.
        step: usize,
        /// The step as written.
        text: String,
        /// Line in the plan file.
        line: usize,
    },
    /// Checking a step (or the goal, `step` 0) took more than [`MAX_WORK`]: quantifiers over
    /// many variables of many objects.
    #[error("{}: checking it took more than {limit} steps (assignments of quantified variables and atoms built); the validator gave up", if *step == 0 { "the goal".to_string() } else { format!("step {step}") })]
    TooMuchWork {
        /// Step number, 0 for the goal.
        step: usize,
        /// The bound.
        limit: u64,
    },
    /// The plan ran but the goal does not hold at its end.
    #[error("after all {steps} step(s) the goal does not hold: {why}")]
    Goal {
        /// Plan length.
        steps: usize,
        /// The first part of the goal found false.
        why: String,
    },
}

impl ValidationError {
    /// The failing step (from 1), or `None` when the plan ran but missed the goal.
    pub fn step(&self) -> Option<usize> {
        match self {
            ValidationError::Goal { .. } => None,
            ValidationError::UnknownAction { step, .. }
            | ValidationError::Arity { step, .. }
            | ValidationError::BadArgument { step, .. }
            | ValidationError::Precondition { step, .. }
            | ValidationError::MissingCost { step, .. }
            | ValidationError::CostOverflow { step, .. } => Some(*step),
            ValidationError::TooMuchWork { step, .. } => (*step > 0).then_some(*step),
        }
    }
}

type GroundAtom = (String, Vec<String>);

struct World<'a> {
    domain: &'a Domain,
    objects: HashMap<&'a str, &'a [String]>,
    state: HashSet<GroundAtom>,
    /// Work spent on the current step; past [`MAX_WORK`] every search for an assignment stops.
    work: Cell<u64>,
}

type Env = Vec<(String, String)>;

fn resolve(t: &Term, env: &Env) -> String {
    match t {
        Term::Object(o) => o.clone(),
        Term::Var(v) => env.iter().rev().find(|(n, _)| n == v).map(|(_, o)| o.clone()).unwrap_or_default(),
    }
}

fn ground(a: &Atom, env: &Env) -> GroundAtom {
    (a.predicate.clone(), a.args.iter().map(|t| resolve(t, env)).collect())
}

fn show(a: &GroundAtom) -> String {
    let mut s = format!("({}", a.0);
    for x in &a.1 {
        s.push(' ');
        s.push_str(x);
    }
    s + ")"
}

impl World<'_> {
    fn objects_of(&self, types: &[String]) -> Vec<String> {
        let mut v: Vec<String> = self
            .objects
            .iter()
            .filter(|(_, t)| self.domain.fits(t, types))
            .map(|(o, _)| o.to_string())
            .collect();
        v.sort();
        v
    }

    /// `a` under `env`, counted as work: a quantified effect may make millions of atoms.
    fn atom(&self, a: &Atom, env: &Env) -> GroundAtom {
        self.spend(1 + a.args.len() as u64);
        ground(a, env)
    }

    fn spend(&self, units: u64) {
        self.work.set(self.work.get() + units);
    }

    fn exhausted(&self) -> bool {
        self.work.get() > MAX_WORK
    }

    /// The first assignment of `vars` (extending `env`) for which `wanted` holds, tried in
    /// order without listing them all; `None` if there is none or the work bound is reached.
    fn find(
        &self,
        vars: &[courtesy_pddl::TypedVar],
        env: &mut Env,
        wanted: &mut dyn FnMut(&Self, &Env) -> bool,
    ) -> Option<Env> {
        let Some((v, rest)) = vars.split_first() else {
            self.spend(1);
            return (!self.exhausted() && wanted(self, env)).then(|| env.clone());
        };
        for o in self.objects_of(&v.types) {
            if self.exhausted() {
                return None;
            }
            env.push((v.name.clone(), o));
            let found = self.find(rest, env, wanted);
            env.pop();
            if found.is_some() {
                return found;
            }
        }
        None
    }

    fn holds(&self, c: &Condition, env: &Env) -> bool {
        match c {
            Condition::Bool(b) => *b,
            Condition::Atom(a) => self.state.contains(&self.atom(a, env)),
            Condition::Equal(a, b, _) => resolve(a, env) == resolve(b, env),
            Condition::Not(c) => !self.holds(c, env),
            Condition::And(cs) => cs.iter().all(|c| self.holds(c, env)),
            Condition::Or(cs) => cs.iter().any(|c| self.holds(c, env)),
            Condition::Imply(a, b) => !self.holds(a, env) || self.holds(b, env),
            Condition::Exists(vs, c) => self.find(vs, &mut env.clone(), &mut |w, e| w.holds(c, e)).is_some(),
            Condition::Forall(vs, c) => self.find(vs, &mut env.clone(), &mut |w, e| !w.holds(c, e)).is_none(),
        }
    }

    /// Why `c` (which does not hold) does not hold, naming the first false part.
    fn why_not(&self, c: &Condition, env: &Env) -> String {
        match c {
            Condition::Bool(_) => "`(or)` never holds".into(),
            Condition::Atom(a) => format!("`{}` is false", show(&ground(a, env))),
            Condition::Equal(a, b, _) => {
                format!("`{}` and `{}` are different objects", resolve(a, env), resolve(b, env))
            }
            Condition::Not(inner) => match inner.as_ref() {
                Condition::Atom(a) => format!("`{}` is true", show(&ground(a, env))),
                Condition::Equal(a, _, _) => format!("`{}` equals itself", resolve(a, env)),
                _ => "a negated condition holds".into(),
            },
            Condition::And(cs) => {
                cs.iter().find(|c| !self.holds(c, env)).map(|c| self.why_not(c, env)).unwrap_or_default()
            }
            Condition::Or(cs) => {
                let first = cs.first().map(|c| self.why_not(c, env)).unwrap_or_default();
                format!("none of the {} alternatives of an `or` holds (the first: {first})", cs.len())
            }
            Condition::Imply(_, b) => format!("an `imply` whose condition holds: {}", self.why_not(b, env)),
            Condition::Exists(vs, _) => {
                let names: Vec<&str> = vs.iter().map(|v| v.name.as_str()).collect();
                format!("no choice of {} satisfies an `exists`", names.join(" "))
            }
            Condition::Forall(vs, c) => {
                let failing = self.find(vs, &mut env.clone(), &mut |w, e| !w.holds(c, e)).unwrap_or_default();
                let bound: Vec<String> =
                    failing.iter().skip(env.len()).map(|(v, o)| format!("{v} = {o}")).collect();
                format!("`forall` fails for {}: {}", bound.join(", "), self.why_not(c, &failing))
            }
        }
    }

    /// Collects the effect's adds and deletes, and its cost terms, in the current state.
    fn effects(
        &self,
        e: &Effect,
        env: &Env,
        adds: &mut Vec<GroundAtom>,
        dels: &mut Vec<GroundAtom>,
        costs: &mut Vec<(CostExpr, Env)>,
    ) {
        match e {
            Effect::And(es) => es.iter().for_each(|e| self.effects(e, env, adds, dels, costs)),
            _ if self.exhausted() => {}
            Effect::Add(a) => adds.push(self.atom(a, env)),
            Effect::Delete(a) => dels.push(self.atom(a, env)),
            Effect::Forall(vs, e) => {
                self.find(vs, &mut env.clone(), &mut |w, env| {
                    w.effects(e, env, adds, dels, costs);
                    false
                });
            }
            Effect::When(c, e) => {
                if self.holds(c, env) {
                    self.effects(e, env, adds, dels, costs);
                }
            }
            Effect::IncreaseCost(c) => costs.push((c.clone(), env.clone())),
        }
    }
}

/// Checks `plan` against `domain` and `problem`; on success, its cost under the problem's metric.
pub fn validate(domain: &Domain, problem: &Problem, plan: &[PlanStep]) -> Result<u64, ValidationError> {
    let (cost, world) = execute(domain, problem, plan)?;
    world.work.set(0);
    let holds = world.holds(&problem.goal, &Vec::new());
    if world.exhausted() {
        return Err(ValidationError::TooMuchWork { step: 0, limit: MAX_WORK });
    }
    if !holds {
        return Err(ValidationError::Goal {
            steps: plan.len(),
            why: world.why_not(&problem.goal, &Vec::new()),
        });
    }
    Ok(cost)
}

/// Applies `plan` from the initial state without checking the goal: its cost and the true atoms
/// of the state it ends in, as sorted `(pred arg ...)` strings.
pub fn simulate(
    domain: &Domain,
    problem: &Problem,
    plan: &[PlanStep],
) -> Result<(u64, Vec<String>), ValidationError> {
    let (cost, world) = execute(domain, problem, plan)?;
    let mut atoms: Vec<String> = world.state.iter().map(show).collect();
    atoms.sort();
    Ok((cost, atoms))
}

fn execute<'a>(
    domain: &'a Domain,
    problem: &'a Problem,
    plan: &[PlanStep],
) -> Result<(u64, World<'a>), ValidationError> {
    let objects = problem.all_objects(domain).map(|o| (o.name.as_str(), o.types.as_slice())).collect();
    let state = problem.init.iter().map(|a| ground(a, &Vec::new())).collect();
    let mut world = World { domain, objects, state, work: Cell::new(0) };
    let values: HashMap<(String, Vec<String>), u64> =
        problem.function_values.iter().map(|f| ((f.function.clone(), f.args.clone()), f.value)).collect();
    let mut total = 0u64;
    for (i, step) in plan.iter().enumerate() {
        let (n, text, line) = (i + 1, step.to_string(), step.line);
        world.work.set(0);
        let Some(action) = domain.action(&step.action) else {
            return Err(ValidationError::UnknownAction { step: n, text, line, action: step.action.clone() });
        };
        if action.params.len() != step.args.len() {
            return Err(ValidationError::Arity {
                step: n,
                text,
                line,
                action: action.name.clone(),
                expected: action.params.len(),
                given: step.args.len(),
            });
        }
        let mut env = Env::new();
        for (p, a) in action.params.iter().zip(&step.args) {
            let reason = match world.objects.get(a.as_str()) {
                None => Some(format!("`{a}` is not an object of the problem")),
                Some(t) if !domain.fits(t, &p.types) => Some(format!(
                    "`{a}` is of type `{}`, but {} must be `{}`",
                    t.join("|"),
                    p.name,
                    p.types.join("|")
                )),
                Some(_) => None,
            };
            if let Some(reason) = reason {
                return Err(ValidationError::BadArgument { step: n, text, line, reason });
            }
            env.push((p.name.clone(), a.clone()));
        }
        let too_much = || ValidationError::TooMuchWork { step: n, limit: MAX_WORK };
        if !world.holds(&action.precondition, &env) {
            let why = world.why_not(&action.precondition, &env);
            if world.exhausted() {
                return Err(too_much());
            }
            return Err(ValidationError::Precondition { step: n, text, line, why });
        }
        let (mut adds, mut dels, mut costs) = (Vec::new(), Vec::new(), Vec::new());
        world.effects(&action.effect, &env, &mut adds, &mut dels, &mut costs);
        if world.exhausted() {
            return Err(too_much());
        }
        if problem.metric == Metric::None {
            total += 1;
        } else {
            for (c, env) in costs {
                let cost = match c {
                    CostExpr::Const(k) => k,
                    CostExpr::Function(f, args, _) => {
                        let args: Vec<String> = args.iter().map(|t| resolve(t, &env)).collect();
                        match values.get(&(f.clone(), args.clone())) {
                            Some(v) => *v,
                            None => {
                                let term = show(&(f, args));
                                return Err(ValidationError::MissingCost { step: n, text, line, term });
                            }
                        }
                    }
                };
                total = match total.checked_add(cost) {
                    Some(t) => t,
                    None => return Err(ValidationError::CostOverflow { step: n, text, line }),
                };
            }
        }
        for d in dels {
            world.state.remove(&d);
        }
        world.state.extend(adds);
    }
    Ok((total, world))
}
