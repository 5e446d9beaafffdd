//! Compares search portfolios on every task of every robot from the initial states of 16
//! worlds: total time, summed plan cost, tasks solved. The measurement behind
//! `policy::task_search_portfolio`.
//!
//! `cargo run --release -p courtesy-core --example portfolio_probe -- restaurant`

use courtesy_core::{World, WorldKind};
use courtesy_planner::{Algorithm, Outcome, SearchOptions};
use std::time::{Duration, Instant};

fn stage(algorithm: Algorithm, weight: u32, unit_cost_heuristic: bool, max_expansions: u64) -> SearchOptions {
    SearchOptions {
        algorithm,
        weight,
        unit_cost_heuristic,
        max_expansions,
        time_limit: Some(Duration::from_secs(10)),
        ..SearchOptions::default()
    }
}

fn main() {
    let kind: WorldKind =
        std::env::args().nth(1).as_deref().unwrap_or("restaurant").parse().expect("world kind");
    let portfolios: Vec<(&str, Vec<SearchOptions>)> = vec![
        (
            "A* w2 2000, GBFS unit 20k, lazy 50k (before)",
            vec![
                stage(Algorithm::Astar, 2, false, 2000),
                stage(Algorithm::Gbfs, 1, true, 20_000),
                stage(Algorithm::LazyGbfs, 1, true, 50_000),
            ],
        ),
        ("task_search_portfolio (now)", courtesy_core::planning::task_search_portfolio().to_vec()),
        (
            "A* w5 300, GBFS 1000, GBFS unit 1000, lazy 10k",
            vec![
                stage(Algorithm::Astar, 5, false, 300),
                stage(Algorithm::Gbfs, 1, false, 1000),
                stage(Algorithm::Gbfs, 1, true, 1000),
                stage(Algorithm::LazyGbfs, 1, true, 10_000),
            ],
        ),
    ];
    let mut totals = vec![(0.0f64, 0u64, 0usize); portfolios.len()];
    for seed in 0..16 {
        let world = World::generate(kind, seed);
        let g = world.grounded().expect("grounds");
        let s0 = world.initial_state(&world.robot_ids()).expect("state");
        for r in &world.responsibilities {
            let s = world.with_acting(&s0, &r.robot).expect("robot");
            for (task, _) in &r.tasks {
                let goal = world.goal(task).expect("goal");
                for (i, (_, portfolio)) in portfolios.iter().enumerate() {
                    let clock = Instant::now();
                    for options in portfolio {
                        match g.search(&s, &goal, options).outcome {
                            Outcome::Solved(p) => {
                                totals[i].1 += p.cost;
                                totals[i].2 += 1;
                                break;
                            }
                            Outcome::Unsolvable => break,
                            Outcome::LimitReached(_) => {}
                        }
                    }
                    totals[i].0 += clock.elapsed().as_secs_f64() * 1e3;
                }
            }
        }
    }
    for ((name, _), (ms, cost, solved)) in portfolios.iter().zip(totals) {
        println!("{name}: {ms:.0} ms, summed cost {cost}, {solved} tasks solved");
    }
}
