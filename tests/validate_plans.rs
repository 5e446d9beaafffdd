//! Plan validation on fixture plans for the kitchen domain: the valid plan's cost, and for each
//! broken plan the first failing step and the reason.

use courtesy_planner::plan::parse_plan;
use courtesy_planner::validate::{validate, ValidationError};
use courtesy_scenarios::{load, read, root};

fn check(plan: &str) -> Result<u64, ValidationError> {
    let dir = root().join("fixtures");
    let (d, p) = load(&dir.join("ok/domain.pddl"), &dir.join("ok/problem.pddl"));
    let src = read(&dir.join("plans").join(plan));
    validate(&d, &p, &parse_plan(&src.name, &src.text).unwrap())
}

#[test]
fn a_valid_plan_is_accepted_at_its_cost() {
    assert_eq!(check("valid.plan"), Ok(9));
}

#[test]
fn a_false_precondition_names_the_step_and_the_false_atom() {
    let e = check("precondition.plan").unwrap_err();
    assert!(matches!(e, ValidationError::Precondition { step: 3, line: 3, .. }), "{e:?}");
    assert!(e.to_string().contains("`(robot-at sink)` is false"), "{e}");
}

#[test]
fn an_unreached_goal_names_the_unmet_part() {
    let e = check("goal.plan").unwrap_err();
    assert!(matches!(e, ValidationError::Goal { steps: 3, .. }), "{e:?}");
    assert!(e.to_string().contains("`(dirty mug1)` is true"), "{e}");
}

#[test]
fn unknown_actions_and_ill_typed_arguments_are_refused() {
    let e = check("unknown-action.plan").unwrap_err();
    assert!(matches!(e, ValidationError::UnknownAction { step: 2, .. }), "{e:?}");
    let e = check("type.plan").unwrap_err();
    assert!(e.to_string().contains("`counter` is of type `place`"), "{e}");
}

#[test]
fn a_malformed_plan_line_is_located() {
    let src = read(&root().join("fixtures/plans/syntax.plan"));
    let e = parse_plan(&src.name, &src.text).unwrap_err();
    assert_eq!(e.line, 2);
}
