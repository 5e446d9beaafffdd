use super::*;
use crate::playground::examples::EXAMPLES;
use std::cell::RefCell;

macro_rules! fixture {
    ($path:literal) => {
        include_str!(concat!("../../../tests/", $path))
    };
}

fn gripper() -> TaskText {
    TaskText {
        domain: fixture!("ipc/gripper/domain.pddl").into(),
        problem: fixture!("ipc/gripper/prob01.pddl").into(),
    }
}

/// Runs `request`, returning every response in order.
fn answers(request: PlayRequest) -> Vec<PlayResponse> {
    let seen: Rc<RefCell<Vec<PlayResponse>>> = Rc::default();
    let sink = seen.clone();
    handle(request, Rc::new(move |r| sink.borrow_mut().push(r)));
    let out = seen.borrow().clone();
    out
}

fn plan_of(task: TaskText, algorithm: Algorithm, heuristic: HeuristicKind) -> Planned {
    match answers(PlayRequest::Plan { task, algorithm, heuristic }).pop() {
        Some(PlayResponse::Planned(p)) => p,
        other => panic!("no plan: {other:?}"),
    }
}

#[test]
fn the_plan_is_the_clis_byte_for_byte() {
    // The golden file is what `courtesy plan --out` writes for this task with its defaults.
    let p = plan_of(gripper(), Algorithm::Astar, HeuristicKind::FF);
    assert_eq!(p.ipc, fixture!("fixtures/golden/gripper-prob01.plan"));
    assert_eq!(p.cost, 11);
    assert_eq!(p.steps.len(), 11);
    assert_eq!(p.steps.iter().map(|s| s.cost).sum::<u64>(), p.cost);
}

#[test]
fn each_step_says_what_it_adds_and_deletes() {
    let p = plan_of(gripper(), Algorithm::Astar, HeuristicKind::FF);
    let first = &p.steps[0];
    assert_eq!(first.action, "(pick ball4 rooma left)");
    assert_eq!(first.adds, ["(carry ball4 left)"]);
    let mut deletes = first.deletes.clone();
    deletes.sort();
    assert_eq!(deletes, ["(at ball4 rooma)", "(free left)"]);
    // Replaying the deltas from the initial state reaches the goal, and marks the last adds.
    let end = state_after(&p.init, &p.steps, p.steps.len());
    for ball in 1..=4 {
        assert!(end.iter().any(|(f, _)| f == &format!("(at ball{ball} roomb)")), "{end:?}");
    }
    assert!(end.contains(&("(at ball1 roomb)".to_string(), true)));
    assert!(end.iter().all(|(f, _)| !f.starts_with("(carry")));
    let start: Vec<String> = state_after(&p.init, &p.steps, 0)
        .into_iter()
        .map(|(f, new)| {
            assert!(!new);
            f
        })
        .collect();
    let mut init = p.init.clone();
    init.sort();
    assert_eq!(start, init);
}

#[test]
fn every_shipped_example_is_solved() {
    for e in EXAMPLES {
        let p = plan_of(e.task(), Algorithm::LazyGbfs, HeuristicKind::FF);
        assert!(!p.steps.is_empty(), "{}", e.name);
        // The page's own plan validates against the lifted task.
        let plan = p.ipc.clone();
        assert_eq!(
            check(&e.task(), &plan),
            PlayResponse::Valid { cost: p.cost, steps: p.steps.len() },
            "{}",
            e.name
        );
    }
}

#[test]
fn progress_comes_first_then_the_answer() {
    let all = answers(PlayRequest::Plan {
        task: gripper(),
        algorithm: Algorithm::Astar,
        heuristic: HeuristicKind::Blind,
    });
    assert!(matches!(all[0], PlayResponse::Progress { stage: Stage::Grounding, .. }), "{:?}", all[0]);
    assert!(matches!(all[1], PlayResponse::Progress { stage: Stage::Searching, .. }), "{:?}", all[1]);
    assert!(matches!(all.last(), Some(PlayResponse::Planned(_))));
    assert!(all[..all.len() - 1].iter().all(|r| matches!(r, PlayResponse::Progress { .. })));
}

#[test]
fn a_malformed_domain_is_located_where_the_cli_locates_it() {
    // The fixture's first line says where the CLI's error is: `Arity 6:60`.
    let task =
        TaskText { domain: fixture!("fixtures/broken/wrong-arity.pddl").into(), problem: String::new() };
    let all = answers(PlayRequest::Plan {
        task: task.clone(),
        algorithm: Algorithm::Astar,
        heuristic: HeuristicKind::FF,
    });
    let [PlayResponse::Located(e)] = &all[..] else { panic!("{all:?}") };
    assert_eq!((e.which, e.line, e.column), (Which::Domain, 6, 60));
    assert_eq!(e.said(), "domain.pddl:6:60: `at` takes 2 argument(s), 1 given");
    let span = span_of(&task.domain, e.line, e.column, e.width);
    assert_eq!(&task.domain[span], "(at ?i)");
}

#[test]
fn a_malformed_problem_is_located_in_the_problem() {
    let task = TaskText {
        domain: fixture!("ipc/gripper/domain.pddl").into(),
        problem: fixture!("ipc/gripper/prob01.pddl").replace("(at-robby rooma)", "(at-robby nowhere)"),
    };
    let PlayResponse::Located(e) = check(&task, "") else { panic!() };
    assert_eq!(e.which, Which::Problem);
    assert!(e.message.contains("nowhere"), "{}", e.message);
    assert_eq!(&task.problem[span_of(&task.problem, e.line, e.column, e.width)], "nowhere");
}

#[test]
fn a_plan_is_checked_with_the_reason_of_its_first_failing_step() {
    let golden = fixture!("fixtures/golden/gripper-prob01.plan");
    assert_eq!(check(&gripper(), golden), PlayResponse::Valid { cost: 11, steps: 11 });
    // Moving before picking anything up: the third step drops a ball the gripper does not hold.
    let swapped = "; a comment\n(pick ball4 rooma left)\n(move rooma roomb)\n(drop ball3 roomb right)\n";
    let PlayResponse::Invalid { step, line, reason } = check(&gripper(), swapped) else { panic!() };
    assert_eq!((step, line), (Some(3), Some(4)));
    assert!(
        reason.contains("precondition not satisfied") && reason.contains("carry ball3 right"),
        "{reason}"
    );
    let PlayResponse::Invalid { step: None, reason, .. } = check(&gripper(), "(pick ball4 rooma left)")
    else {
        panic!()
    };
    assert!(reason.contains("goal does not hold"), "{reason}");
    let plan = "(pick ball4 rooma left)\n  pick ball3\n";
    let PlayResponse::Located(e) = check(&gripper(), plan) else { panic!() };
    assert_eq!((e.which, e.line, e.column, e.width), (Which::Plan, 2, 3, 10));
    assert_eq!(&plan[span_of(plan, e.line, e.column, e.width)], "pick ball3");
}

#[test]
fn an_unsolvable_task_says_so() {
    let task = TaskText {
        domain: fixture!("ipc/gripper/domain.pddl").into(),
        problem: fixture!("ipc/gripper/prob01.pddl").replace("(free left)", "").replace("(free right)", ""),
    };
    let all = answers(PlayRequest::Plan { task, algorithm: Algorithm::Astar, heuristic: HeuristicKind::FF });
    let Some(PlayResponse::NoPlan { reason, .. }) = all.last() else { panic!("{all:?}") };
    assert!(reason.contains("no plan"), "{reason}");
}

#[test]
fn spans_are_clamped_to_their_line_and_the_text() {
    let text = "ab\ncdé f\n";
    assert_eq!(&text[span_of(text, 2, 3, 1)], "é");
    assert_eq!(&text[span_of(text, 2, 2, 40)], "dé f");
    assert_eq!(span_of(text, 9, 1, 3), text.len()..text.len());
    assert_eq!(&text[span_of(text, 1, 9, 2)], "");
}
