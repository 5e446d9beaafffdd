//! Property test on random small tasks (typed, with negative preconditions, conditional effects,
//! action costs, disjunctive and existential goals): every plan of every search validates on the
//! lifted task, A* with h_max and with blind search both find the optimum, and that optimum
//! equals the one found by a uniform-cost search that uses only the lifted validator's semantics
//! (no grounder, no heuristic). Unsolvable verdicts are checked the same way.

use courtesy_pddl::{parse_domain, parse_problem, Source};
use courtesy_planner::plan::{steps_of, PlanStep};
use courtesy_planner::validate::{simulate, validate};
use courtesy_planner::{Algorithm, Grounded, HeuristicKind, Outcome, SearchOptions};
use proptest::prelude::*;
use std::collections::{BTreeMap, BinaryHeap};

const OBJECTS: [&str; 2] = ["a", "b"];

#[derive(Debug, Clone)]
enum Lit {
    P(usize, bool),
    Q(usize, usize, bool), // predicate, argument (0 = ?x, 1 = a, 2 = b), positive
}

impl Lit {
    fn atom(&self, ground: bool) -> String {
        match self {
            Lit::P(i, _) => format!("(p{i})"),
            Lit::Q(i, arg, _) => {
                let a = match (arg, ground) {
                    (0, false) => "?x",
                    (0, true) | (1, _) => "a",
                    _ => "b",
                };
                format!("(q{i} {a})")
            }
        }
    }
    fn positive(&self) -> bool {
        matches!(self, Lit::P(_, true) | Lit::Q(_, _, true))
    }
    fn render(&self, ground: bool) -> String {
        if self.positive() {
            self.atom(ground)
        } else {
            format!("(not {})", self.atom(ground))
        }
    }
}

#[derive(Debug, Clone)]
struct ActionSpec {
    pre: Vec<Lit>,
    add: Vec<Lit>,
    del: Vec<Lit>,
    when: Option<(Lit, Lit)>,
    cost: u64,
}

#[derive(Debug, Clone)]
struct TaskSpec {
    actions: Vec<ActionSpec>,
    init: Vec<Lit>,
    goal: Vec<Lit>,
    goal_shape: u8,
}

fn lit() -> impl Strategy<Value = Lit> {
    prop_oneof![
        (0..3usize, any::<bool>()).prop_map(|(i, p)| Lit::P(i, p)),
        (0..2usize, 0..3usize, any::<bool>()).prop_map(|(i, a, p)| Lit::Q(i, a, p)),
    ]
}

fn positive_lit() -> impl Strategy<Value = Lit> {
    lit().prop_map(|l| match l {
        Lit::P(i, _) => Lit::P(i, true),
        Lit::Q(i, a, _) => Lit::Q(i, a, true),
    })
}

fn action() -> impl Strategy<Value = ActionSpec> {
    (
        prop::collection::vec(lit(), 0..3),
        prop::collection::vec(positive_lit(), 0..3),
        prop::collection::vec(positive_lit(), 0..2),
        prop::option::of((lit(), positive_lit())),
        0..4u64,
    )
        .prop_map(|(pre, add, del, when, cost)| ActionSpec { pre, add, del, when, cost })
}

fn task() -> impl Strategy<Value = TaskSpec> {
    (
        prop::collection::vec(action(), 1..6),
        prop::collection::vec(positive_lit(), 0..4),
        prop::collection::vec(lit(), 1..4),
        0..3u8,
    )
        .prop_map(|(actions, init, goal, goal_shape)| TaskSpec { actions, init, goal, goal_shape })
}

fn render(t: &TaskSpec) -> (String, String) {
    let mut d = String::from(
        "(define (domain random)\n (:requirements :typing :negative-preconditions :conditional-effects :action-costs :existential-preconditions)\n \
         (:types obj)\n (:predicates (p0) (p1) (p2) (q0 ?o - obj) (q1 ?o - obj))\n (:functions (total-cost) - number)\n (:constants a b - obj)\n",
    );
    for (i, a) in t.actions.iter().enumerate() {
        let pre: Vec<String> = a.pre.iter().map(|l| l.render(false)).collect();
        let mut eff: Vec<String> = a.add.iter().map(|l| l.atom(false)).collect();
        eff.extend(a.del.iter().map(|l| format!("(not {})", l.atom(false))));
        if let Some((c, e)) = &a.when {
            eff.push(format!("(when {} {})", c.render(false), e.atom(false)));
        }
        eff.push(format!("(increase (total-cost) {})", a.cost));
        d += &format!(
            " (:action act{i} :parameters (?x - obj)\n  :precondition (and {})\n  :effect (and {}))\n",
            pre.join(" "),
            eff.join(" ")
        );
    }
    d += ")\n";
    let init: Vec<String> = t.init.iter().map(|l| l.atom(true)).collect();
    let goal_lits: Vec<String> = t.goal.iter().map(|l| l.render(true)).collect();
    let goal = match t.goal_shape {
        0 => format!("(and {})", goal_lits.join(" ")),
        1 => format!("(or {})", goal_lits.join(" ")),
        _ => format!("(exists (?y - obj) (and (q0 ?y) {}))", goal_lits.join(" ")),
    };
    let p = format!(
        "(define (problem r) (:domain random)\n (:init {} (= (total-cost) 0))\n (:goal {goal})\n (:metric minimize (total-cost)))\n",
        init.join(" ")
    );
    (d, p)
}

/// Uniform-cost search over plans, using only the validator's lifted semantics.
fn lifted_optimum(d: &courtesy_pddl::Domain, p: &courtesy_pddl::Problem) -> Option<u64> {
    let step = |i: usize, o: &str| PlanStep { action: format!("act{i}"), args: vec![o.to_string()], line: 0 };
    let mut best: BTreeMap<Vec<String>, u64> = BTreeMap::new();
    let mut heap = BinaryHeap::new();
    heap.push(std::cmp::Reverse((0u64, Vec::<(usize, &str)>::new())));
    while let Some(std::cmp::Reverse((g, plan))) = heap.pop() {
        let steps: Vec<PlanStep> = plan.iter().map(|&(i, o)| step(i, o)).collect();
        let (_, state) = simulate(d, p, &steps).expect("only applicable steps are queued");
        if best.get(&state).is_some_and(|&b| b < g) {
            continue;
        }
        if validate(d, p, &steps).is_ok() {
            return Some(g);
        }
        for i in 0..d.actions.len() {
            for o in OBJECTS {
                let mut next = steps.clone();
                next.push(step(i, o));
                if let Ok((cost, s)) = simulate(d, p, &next) {
                    if best.get(&s).is_none_or(|&b| cost < b) {
                        best.insert(s, cost);
                        let mut np = plan.clone();
                        np.push((i, o));
                        heap.push(std::cmp::Reverse((cost, np)));
                    }
                }
            }
        }
    }
    None
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn plans_validate_and_astar_hmax_is_optimal(spec in task()) {
        let (dt, pt) = render(&spec);
        let d = parse_domain(&Source::new("random-domain", dt.clone())).unwrap();
        let p = parse_problem(&Source::new("random-problem", pt.clone()), &d).unwrap();
        let truth = lifted_optimum(&d, &p);
        let g = Grounded::new(d.clone(), p.clone()).unwrap();
        for algorithm in [Algorithm::Astar, Algorithm::Gbfs, Algorithm::LazyGbfs] {
            for heuristic in [HeuristicKind::Max, HeuristicKind::Blind, HeuristicKind::Add, HeuristicKind::FF] {
                let options = SearchOptions { algorithm, heuristic, ..SearchOptions::default() };
                let outcome = g.search(g.init(), g.goal(), &options).outcome;
                let what = format!("{algorithm:?}({heuristic:?})\n{dt}\n{pt}");
                match (outcome, truth) {
                    (Outcome::Solved(plan), Some(opt)) => {
                        let steps = steps_of(&plan.names(g.task())).unwrap();
                        prop_assert_eq!(validate(&d, &p, &steps), Ok(plan.cost), "{}", what);
                        prop_assert!(plan.cost >= opt, "{}", what);
                        if algorithm == Algorithm::Astar && matches!(heuristic, HeuristicKind::Max | HeuristicKind::Blind) {
                            prop_assert_eq!(plan.cost, opt, "{}", what);
                        }
                    }
                    (Outcome::Unsolvable, None) => {}
                    (other, truth) => prop_assert!(false, "{:?} but the lifted optimum is {:?}\n{}", other, truth, what),
                }
            }
        }
    }
}
