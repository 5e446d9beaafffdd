//! Times focused sampling alone over the steps of myopic three-robot sequences, on one thread,
//! and prints a digest of every candidate plan: the measurement behind changes that must make
//! sampling faster without changing a candidate (the digest must not move).
//!
//! `cargo run --release -p courtesy-core --example sampling_probe -- 20000 2`
//! (first seed, number of sequences; the robots are all three of the restaurant's)

mod common;

use courtesy_core::{focused_sampling, SamplingOptions};
use std::hash::{Hash, Hasher};
use std::time::Instant;

fn main() {
    let mut digest = std::collections::hash_map::DefaultHasher::new();
    let (mut steps, mut evaluations, mut seconds) = (0u64, 0u64, 0f64);
    common::for_each_myopic_step(common::seeds(), |world, g, s, goal, base| {
        let clock = Instant::now();
        let (candidates, report) = focused_sampling(world, g, s, goal, base, &SamplingOptions::default());
        seconds += clock.elapsed().as_secs_f64();
        steps += 1;
        evaluations += report.evaluated;
        for c in &candidates {
            c.plan.ops.hash(&mut digest);
        }
    });
    println!(
        "{steps} steps: sampling {:.1} ms per step, {} evaluations per step, {:.2} us per evaluation; digest {:016x}",
        seconds * 1e3 / steps as f64,
        evaluations / steps,
        seconds * 1e6 / evaluations as f64,
        digest.finish()
    );
}
