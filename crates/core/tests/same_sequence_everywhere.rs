//! A whole persistent sequence gives the same tasks, plans and costs natively and in the
//! browser: the golden files were written by the native CLI (`courtesy simulate --json`), and
//! these tests run under `cargo test` and, in headless Chromium, under `wasm-pack test`.

use courtesy_core::{simulate, Myopic, World, WorldKind};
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
