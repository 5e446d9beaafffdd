//! `courtesy simulate`: run one persistent task sequence and print what each task cost.

use crate::load::Failure;
use courtesy_core::{simulate, Myopic, World, WorldKind};
use std::fmt::Write;

/// Arguments of `simulate`.
#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// `restaurant` or `home`.
    #[arg(long)]
    pub world: String,
    /// Robots present, comma-separated (e.g. `cook,server,cleaner`); all by default.
    #[arg(long, value_delimiter = ',')]
    pub robots: Vec<String>,
    /// Tasks per robot; the sequence has this many times the number of robots.
    #[arg(long, default_value_t = 10)]
    pub tasks_per_robot: usize,
    /// Seed of the world and of the sequence.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The policy (only `myopic` for now).
    #[arg(long, default_value = "myopic")]
    pub policy: String,
    /// Print JSON: `{"total_cost", "steps": [{"robot", "task", "cost", "help_calls", "plan"}]}`.
    #[arg(long)]
    pub json: bool,
}

/// Runs `simulate`.
pub fn run(args: &SimulateArgs) -> Result<(String, i32), Failure> {
    let kind: WorldKind =
        args.world.parse().map_err(|e: courtesy_core::CoreError| Failure::input(e.to_string()))?;
    let world = World::generate(kind, args.seed);
    let robots = if args.robots.is_empty() { world.robot_ids() } else { args.robots.clone() };
    for r in &robots {
        world.robot(r).map_err(|e| Failure::input(e.to_string()))?;
    }
    let mut policy = match args.policy.as_str() {
        "myopic" => Myopic,
        other => return Err(Failure::input(format!("unknown policy `{other}`: expected `myopic`"))),
    };
    let result = simulate(&world, &robots, args.tasks_per_robot, &mut policy, args.seed)
        .map_err(|e| Failure::input(e.to_string()))?;
    if args.json {
        return Ok((serde_json::to_string_pretty(&result).expect("json") + "\n", 0));
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} world, seed {}, robots {}, policy {}",
        result.world,
        result.seed,
        robots.join(","),
        result.policy
    );
    let _ = writeln!(
        out,
        "{:>4}  {:<8} {:<24} {:>9} {:>5} {:>7}  plan",
        "step", "robot", "task", "cost (s)", "help", "ms"
    );
    for s in &result.steps {
        let plan = if s.failed { "NO PLAN FOUND".to_string() } else { format!("{} actions", s.plan.len()) };
        let _ = writeln!(
            out,
            "{:>4}  {:<8} {:<24} {:>9.1} {:>5} {:>7.1}  {plan}",
            s.step, s.robot, s.task, s.cost, s.help_calls, s.planner_ms
        );
    }
    let _ = writeln!(out, "total cost {:.1} s, {} help calls", result.total_cost, result.help_calls);
    Ok((out, 0))
}
