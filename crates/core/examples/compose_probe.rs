//! Compares, for every proxy candidate of focused sampling along myopic three-robot sequences,
//! its plan from the start with the composed plan that screened sampling gives it (the base
//! plan, then a suffix from where the base plan ends): how often and by how much composing
//! costs more. The measurement behind `SamplingOptions::screen` being off by default.
//!
//! `cargo run --release -p courtesy-core --example compose_probe -- 20000 2`
//! (first seed, number of sequences)

mod common;

use courtesy_core::planning::{plan_with, proxy_search_portfolio};
use courtesy_core::{focused_sampling, SamplingOptions};

fn main() {
    let (mut cheaper, mut dearer, mut same, mut no_suffix, mut extra) = (0, 0, 0, 0, 0i64);
    common::for_each_myopic_step(common::seeds(), |world, g, s, goal, base| {
        let base_end = base.end_state(g.task(), s);
        let (candidates, _) = focused_sampling(world, g, s, goal, base, &SamplingOptions::default());
        for c in &candidates[1..] {
            let text = format!("(and {})", c.augmentation.join(" "));
            let augmentation = g.parse_goal("proxy", &text).expect("a proxy's literals parse");
            let proxy_goal = goal.and(&augmentation.alternatives[0]);
            match plan_with(g, &base_end, &proxy_goal, &proxy_search_portfolio()[..1]) {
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
    });
    let compared = cheaper + dearer + same;
    println!(
        "{compared} proxy candidates compared: composed plan cheaper {cheaper}, dearer {dearer}, as cheap {same}; \
         no suffix found for {no_suffix}; composed minus from-the-start {:.1} s on average",
        extra as f64 / compared.max(1) as f64 / 10.0
    );
}
