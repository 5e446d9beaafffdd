//! A whole persistent sequence gives the same tasks, plans and costs natively and in the
//! browser, under the myopic and the courteous policy (its candidates and their scores too):
//! the golden files were written from the native CLI (`courtesy simulate --json`), and
//! these tests run under `cargo test` and, in headless Chromium, under `wasm-pack test`.

use courtesy_core::{
    simulate, Anticipatory, Myopic, Objective, OracleEstimator, SamplingOptions, World, WorldKind,
};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// One line per step: step, robot, task, cost, help calls, plan (as the golden files write it).
fn canonical(kind: WorldKind, seed: u64) -> String {
    let world = World::generate(kind, seed);
    let r = simulate(&world, &world.robot_ids(), 3, &mut Myopic, seed).unwrap();
    r.steps
        .iter()
        .map(|s| {
            format!(
                "{} {} {} {:.1} {} {}\n",
                s.step,
                s.robot,
                s.task.replace(' ', "_"),
                s.cost,
                s.help_calls,
                s.plan.join(";")
            )
        })
        .collect()
}

#[wasm_bindgen_test(unsupported = test)]
fn restaurant_sequence() {
    assert_eq!(
        canonical(WorldKind::Restaurant, 1),
        include_str!("../../../tests/fixtures/golden/simulate-restaurant-1.txt")
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn home_sequence() {
    assert_eq!(
        canonical(WorldKind::Home, 2),
        include_str!("../../../tests/fixtures/golden/simulate-home-2.txt")
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn courteous_restaurant_sequence() {
    let world = World::generate(WorldKind::Restaurant, 1);
    let robots = ["cook".to_string(), "server".to_string()];
    let oracle = Box::new(OracleEstimator::new(&world).unwrap());
    let mut courteous = Anticipatory::new(Objective::Courteous, oracle, SamplingOptions::default());
    let r = simulate(&world, &robots, 2, &mut courteous, 1).unwrap();
    let mut out = String::new();
    for s in &r.steps {
        let plan = s.plan.join(";");
        out += &format!(
            "{} {} {} {:.1} {} {plan}\n",
            s.step,
            s.robot,
            s.task.replace(' ', "_"),
            s.cost,
            s.help_calls
        );
        for c in &s.candidates {
            let goal = if c.augmentation.is_empty() { "base".to_string() } else { c.augmentation.join(";") };
            let v: Vec<String> = c.anticipatory.iter().map(|(r, v)| format!("{r}={v:.1}")).collect();
            out += &format!("  {} {goal} {:.1} {}\n", if c.chosen { "*" } else { "-" }, c.total, v.join(" "));
        }
    }
    assert_eq!(out, include_str!("../../../tests/fixtures/golden/courteous-restaurant-1.txt"));
}
