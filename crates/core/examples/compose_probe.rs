//! Compares, for every proxy candidate of focused sampling along myopic three-robot sequences,
//! its plan from the start with the composed plan that screened sampling gives it (the base
//! plan, then a suffix from where the base plan ends): how often and by how much composing
//! costs more. The measurement behind `SamplingOptions::screen` being off by default.
//!
//! `cargo run --release -p courtesy-core --example compose_probe -- 20000 2`
//! (first seed, number of sequences)

use courtesy_core::planning::{plan_task, plan_with, proxy_search_portfolio};
use courtesy_core::{draw_sequence, focused_sampling, SamplingOptions, World, WorldKind};

fn main() {
    let arg =
        |i: usize, default: u64| std::env::args().nth(i).map_or(default, |s| s.parse().expect("number"));
    let (first, count) = (arg(1, 20000), arg(2, 2));
    let robots: Vec<String> = ["cook", "server", "cleaner"].map(String::from).to_vec();
    let (mut cheaper, mut dearer, mut same, mut no_suffix, mut extra) = (0, 0, 0, 0, 0i64);
    for seed in first..first + count {
        let world = World::generate(WorldKind::Restaurant, seed);
        let g = world.grounded().expect("grounds");
        let tasks = draw_sequence(&world, &robots, 10, seed).expect("sequence");
        let mut state = world.initial_state(&robots).expect("state");
        for t in &tasks {
            let s = world.with_acting(&state, &t.robot).expect("robot");
            let goal = world.goal(t).expect("goal");
            let Ok(base) = plan_task(&g, &s, &goal) else { continue };
            let base_end = base.end_state(g.task(), &s);
            let (candidates, _) = focused_sampling(&world, &g, &s, &goal, &base, &SamplingOptions::default());
            for c in &candidates[1..] {
                let text = format!("(and {})", c.augmentation.join(" "));
                let augmentation = g.parse_goal("proxy", &text).expect("a proxy's literals parse");
                let proxy_goal = goal.and(&augmentation.alternatives[0]);
                match plan_with(&g, &base_end, &proxy_goal, &proxy_search_portfolio()[..1]) {
                    Ok(suffix) => {
                        let composed = base.cost + suffix.cost;
                        extra += composed as i64 - c.plan.cost as i64;
                        match composed.cmp(&c.plan.cost) {
                            std::cmp::Ordering::Less => cheaper += 1,
                            std::cmp::Ordering::Greater => dearer += 1,
                            std::cmp::Ordering::Equal => same += 1,
                        }
                    }
                    Err(_) => no_suffix += 1,
                }
            }
            state = base_end;
        }
    }
    let compared = cheaper + dearer + same;
    println!(
        "{compared} proxy candidates compared: composed plan cheaper {cheaper}, dearer {dearer}, as cheap {same}; \
         no suffix found for {no_suffix}; composed minus from-the-start {:.1} s on average",
        extra as f64 / compared.max(1) as f64 / 10.0
    );
}
