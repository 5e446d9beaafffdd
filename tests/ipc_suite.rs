//! The planner's correctness suite: 56 IPC instances (`ipc/`) with Fast Downward's optimal costs.
//!
//! - A* with h_max (admissible) must return exactly the optimal cost wherever it finishes within
//!   its limits, and must finish on most instances.
//! - Every plan of every search and heuristic must validate on the lifted task, at the cost the
//!   planner claims, and never cost less than the optimum.

use courtesy_planner::plan::{parse_plan, write_plan};
use courtesy_planner::validate::validate;
use courtesy_planner::{Algorithm, Grounded, HeuristicKind, Outcome, SearchOptions};
use courtesy_scenarios::{ipc_instances, load, IpcInstance};
use std::time::Duration;

fn grounded(inst: &IpcInstance) -> Grounded {
    let (d, p) = load(&inst.domain_file, &inst.problem_file);
    Grounded::new(d, p).unwrap_or_else(|e| panic!("{}/{}: {e}", inst.domain, inst.problem))
}

/// Validates a plan on the lifted task; returns the validator's cost.
fn check_plan(g: &Grounded, names: &[&str], claimed: u64, what: &str) {
    let text = write_plan(names, claimed, true);
    let steps = parse_plan(what, &text).unwrap();
    match validate(g.domain(), g.problem(), &steps) {
        Ok(cost) => assert_eq!(cost, claimed, "{what}: the validator's cost differs from the planner's"),
        Err(e) => panic!("{what}: invalid plan: {e}\n{text}"),
    }
}

#[test]
fn astar_hmax_finds_the_optimal_cost() {
    let options = SearchOptions {
        algorithm: Algorithm::Astar,
        heuristic: HeuristicKind::Max,
        max_expansions: 150_000,
        time_limit: Some(Duration::from_secs(20)),
        ..SearchOptions::default()
    };
    let (mut solved, mut unfinished) = (Vec::new(), Vec::new());
    for inst in ipc_instances() {
        let g = grounded(&inst);
        let what = format!("{}/{} astar(hmax)", inst.domain, inst.problem);
        match g.search(g.init(), g.goal(), &options).outcome {
            Outcome::Solved(plan) => {
                assert_eq!(plan.cost, inst.optimal_cost, "{what}: not optimal");
                check_plan(&g, &plan.names(g.task()), plan.cost, &what);
                solved.push(what);
            }
            Outcome::Unsolvable => {
                panic!("{what}: claims unsolvable, but the optimum is {}", inst.optimal_cost)
            }
            Outcome::LimitReached(_) => unfinished.push(what),
        }
    }
    // 38 of 56 finish within these limits (measured); h_max is weak, Fast Downward used LM-cut.
    assert!(solved.len() >= 38, "only {} of 56 solved optimally; unfinished: {unfinished:#?}", solved.len());
}

#[test]
fn every_search_and_heuristic_returns_valid_plans() {
    let algorithms = [Algorithm::Astar, Algorithm::Gbfs, Algorithm::LazyGbfs];
    let heuristics = [HeuristicKind::FF, HeuristicKind::Add, HeuristicKind::Max, HeuristicKind::Blind];
    let mut solved = 0;
    let mut runs = 0;
    for inst in ipc_instances() {
        let g = grounded(&inst);
        for algorithm in algorithms {
            for heuristic in heuristics {
                let options = SearchOptions {
                    algorithm,
                    heuristic,
                    max_expansions: 20_000,
                    time_limit: Some(Duration::from_secs(10)),
                    ..SearchOptions::default()
                };
                let what = format!("{}/{} {algorithm:?}({heuristic:?})", inst.domain, inst.problem);
                runs += 1;
                match g.search(g.init(), g.goal(), &options).outcome {
                    Outcome::Solved(plan) => {
                        assert!(
                            plan.cost >= inst.optimal_cost,
                            "{what}: cost {} below the optimum",
                            plan.cost
                        );
                        check_plan(&g, &plan.names(g.task()), plan.cost, &what);
                        solved += 1;
                    }
                    Outcome::Unsolvable => panic!("{what}: claims unsolvable"),
                    Outcome::LimitReached(_) => {}
                }
            }
        }
    }
    // The informed greedy searches solve nearly everything; blind search solves the small ones.
    assert!(solved * 10 >= runs * 6, "only {solved} of {runs} runs solved");
}

#[test]
fn one_grounded_task_serves_many_initial_states_and_goals() {
    // Gripper: ground once, then move every ball back from every state along the first plan.
    let inst = ipc_instances().into_iter().find(|i| i.domain == "gripper" && i.problem == "prob02").unwrap();
    let g = grounded(&inst);
    let options = SearchOptions { heuristic: HeuristicKind::Max, ..SearchOptions::default() };
    let Outcome::Solved(plan) = g.search(g.init(), g.goal(), &options).outcome else { panic!() };
    let back = g.parse_goal("back", "(forall (?b) (imply (ball ?b) (at ?b rooma)))").unwrap();
    let mut state = g.init().clone();
    for &op in &plan.ops {
        state = g.task().operators[op as usize].apply(&state);
        let r = g.search(&state, &back, &options);
        let Outcome::Solved(p) = r.outcome else { panic!("{:?}", r.outcome) };
        assert!(back.holds(&p.end_state(g.task(), &state)));
    }
    // An existential goal: some ball in room b.
    let some = g.parse_goal("some", "(exists (?b) (and (ball ?b) (at ?b roomb)))").unwrap();
    let Outcome::Solved(p) = g.search(g.init(), &some, &options).outcome else { panic!() };
    assert_eq!(p.cost, 3, "pick, move, drop");
    // A goal naming an unknown object is a located error, not a panic.
    let e = g.parse_goal("bad", "(at ball99 roomb)").unwrap_err();
    assert!(e.to_string().contains("ball99"), "{e}");
}
