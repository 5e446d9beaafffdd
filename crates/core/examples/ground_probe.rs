//! Times grounding the worlds (`World::grounded`: the PDDL problem of a world, relaxed
//! reachability, instantiation, the relaxed task and the successor generator) and prints a
//! digest of every grounded task: the measurement behind changes that must make grounding
//! faster without changing the task it makes (the digest must not move).
//!
//! `cargo run --release -p courtesy-core --example ground_probe -- 0 20`
//! (first seed, number of seeds; each seed's restaurant and home)

use courtesy_core::{World, WorldKind};
use std::hash::{Hash, Hasher};
use std::time::Instant;

fn main() {
    let arg =
        |i: usize, default: u64| std::env::args().nth(i).map_or(default, |s| s.parse().expect("number"));
    let (first, count) = (arg(1, 0), arg(2, 20));
    for kind in [WorldKind::Restaurant, WorldKind::Home] {
        let mut digest = std::collections::hash_map::DefaultHasher::new();
        let (mut seconds, mut operators) = (0f64, 0usize);
        for seed in first..first + count {
            let world = World::generate(kind, seed);
            let clock = Instant::now();
            let g = world.grounded().expect("grounds");
            seconds += clock.elapsed().as_secs_f64();
            let task = g.task();
            operators += task.operators.len();
            task.facts.hash(&mut digest);
            format!("{:?} {:?} {:?}", task.operators, task.init, task.goal).hash(&mut digest);
        }
        println!(
            "{}: {count} worlds, grounding {:.2} ms per world, {} operators per world; digest {:016x}",
            kind.name(),
            seconds * 1e3 / count as f64,
            operators / count as usize,
            digest.finish()
        );
    }
}
