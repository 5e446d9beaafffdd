//! `courtesy simulate`: run one persistent task sequence and print what each task cost.

use crate::load::Failure;
use courtesy_core::run::statistics::median;
use courtesy_core::{
    simulate, EstimatorKind, Policy, PolicyKind, SamplingOptions, Scenario, Session, World, WorldKind,
};
use std::fmt::Write;

/// Arguments of `simulate`.
#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// `restaurant` or `home`.
    #[arg(long, required_unless_present = "scenario")]
    pub world: Option<WorldKind>,
    /// Replay a scenario from the web app (the text after `#` in its URL, e.g.
    /// `w=restaurant&s=3&r=cook.server&e=mvo:pan1:sink&t=cook:make-oats`): its edited world,
    /// robots and tasks, planned by myopic, selfish and courteous side by side as in the app.
    #[arg(long, conflicts_with_all = ["world", "robots", "sequences", "seed"])]
    pub scenario: Option<String>,
    /// Robots present, comma-separated (e.g. `cook,server,cleaner`); all by default.
    #[arg(long, value_delimiter = ',')]
    pub robots: Vec<String>,
    /// Tasks per robot; the sequence has this many times the number of robots.
    #[arg(long, default_value_t = 10)]
    pub tasks_per_robot: usize,
    /// Seed of the world and of the sequence.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The policy: `myopic`, `selfish` or `courteous`.
    #[arg(long, default_value = "myopic")]
    pub policy: PolicyKind,
    /// Anticipatory cost estimator of the selfish and courteous policies: `oracle` (exact; the
    /// default) or `learned` (the shipped GNNs). With `--scenario`, the scenario's own (`learned`
    /// unless it says `est=oracle`) unless this is given.
    #[arg(long)]
    pub estimator: Option<EstimatorKind>,
    /// With an anticipatory policy, print after each step the candidate plans it weighed: the
    /// goal augmentation, plan cost, each robot's anticipatory cost, the total, the choice.
    #[arg(long)]
    pub explain: bool,
    /// Run this many sequences, in worlds and with sequences seeded `seed`, `seed + 1`, ...,
    /// and print a summary (mean cost, planner time per task, wall time) instead of the steps.
    #[arg(long, default_value_t = 1)]
    pub sequences: u64,
    /// Print JSON: `{"total_cost", "steps": [{"robot", "task", "cost", "help_calls", "plan"}]}`
    /// (with --sequences > 1: the summary and every sequence's result).
    #[arg(long)]
    pub json: bool,
    /// Also write the run's figures for Downward Lab's parsers to this file: coverage (1 when
    /// every task was planned), tasks, failed_tasks, total_cost, help_calls, planner_time and
    /// total_time (seconds), summed over the sequences, and error (`success`).
    #[arg(long, conflicts_with = "scenario")]
    pub properties: Option<std::path::PathBuf>,
    /// Threads that plan one step's proxies and the oracle's task plans at once (default: one
    /// per core). The plans and costs are the same for any count.
    #[arg(long, value_parser = crate::step_threads::parse)]
    pub step_threads: Option<usize>,
}

/// The sampling of `simulate`'s anticipatory policies: the default, on `--step-threads`.
fn sampling(args: &SimulateArgs) -> SamplingOptions {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let workers = crate::step_threads::step_workers(args.step_threads.unwrap_or(cores));
    SamplingOptions { workers, ..SamplingOptions::default() }
}

/// Lab's attributes of the sequences `results`, run in `total_time` seconds.
fn properties(
    args: &SimulateArgs,
    results: &[courtesy_core::SequenceResult],
    total_time: f64,
) -> serde_json::Value {
    let steps = || results.iter().flat_map(|r| &r.steps);
    let failed = steps().filter(|s| s.failed).count();
    let total_cost: f64 = results.iter().map(|r| r.total_cost).sum();
    serde_json::json!({
        "command": "simulate", "world": args.world.map(|w| w.name()), "seed": args.seed,
        "policy": args.policy, "estimator": args.estimator.unwrap_or(EstimatorKind::Oracle),
        "sequences": results.len(), "coverage": i32::from(failed == 0), "error": "success",
        "tasks": steps().count(), "failed_tasks": failed, "total_cost": total_cost,
        "mean_total_cost": total_cost / results.len().max(1) as f64,
        "help_calls": results.iter().map(|r| r.help_calls).sum::<usize>(),
        "planner_time": steps().map(|s| s.planner_ms).sum::<f64>() / 1e3, "total_time": total_time,
    })
}

/// Runs `simulate`.
pub fn run(args: &SimulateArgs) -> Result<(String, i32), Failure> {
    if let Some(text) = &args.scenario {
        return replay(args, text);
    }
    if args.tasks_per_robot == 0 || args.sequences == 0 {
        return Err(Failure::input("--tasks-per-robot and --sequences must be at least 1".into()));
    }
    let kind = args.world.expect("clap requires --world without --scenario");
    let world = World::generate(kind, args.seed);
    let robots = if args.robots.is_empty() { world.robot_ids() } else { args.robots.clone() };
    crate::bench_cmd::check_robots(&world, &robots)?;
    if let Some(path) = &args.properties {
        crate::load::check_output("--properties", path)?;
    }
    if args.sequences > 1 {
        return summary(args, kind, &robots);
    }
    let clock = std::time::Instant::now();
    let mut policy = policy_for(args, &world)?;
    let result = simulate(&world, &robots, args.tasks_per_robot, policy.as_mut(), args.seed)
        .map_err(|e| Failure::input(e.to_string()))?;
    if let Some(path) = &args.properties {
        let value = properties(args, std::slice::from_ref(&result), clock.elapsed().as_secs_f64());
        crate::properties::write(path, &value)?;
    }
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
        if args.explain && !s.candidates.is_empty() {
            for c in &s.candidates {
                let future: Vec<String> = c.anticipatory.iter().map(|(r, v)| format!("{r} {v:.1}")).collect();
                let goal = if c.augmentation.is_empty() {
                    "(base plan)".to_string()
                } else {
                    c.augmentation.join(" ")
                };
                let _ = writeln!(
                    out,
                    "        {} {goal:<32} cost {:>6.1} + V_ap [{}] = {:.1}",
                    if c.chosen { "*" } else { " " },
                    c.cost,
                    future.join(", "),
                    c.total
                );
            }
        }
    }
    let _ = writeln!(out, "total cost {:.1} s, {} help calls", result.total_cost, result.help_calls);
    Ok((out, 0))
}

/// `--scenario`: every policy through the scenario's tasks, as the web app steps them.
fn replay(args: &SimulateArgs, text: &str) -> Result<(String, i32), Failure> {
    let mut scenario = Scenario::decode(text).map_err(|e| Failure::input(e.to_string()))?;
    if let Some(e) = args.estimator {
        scenario.estimator = e;
    }
    let (_, steps) = Session::replay(&scenario, &PolicyKind::ALL, sampling(args))
        .map_err(|e| Failure::input(e.to_string()))?;
    // Summed from 0.0: Rust's float sum of nothing is -0.0, which would print as `-0.0`.
    let totals: Vec<f64> =
        (0..PolicyKind::ALL.len()).map(|p| steps.iter().fold(0.0, |t, s| t + s[p].record.cost)).collect();
    if args.json {
        let v = serde_json::json!({
            "scenario": scenario.encode(), "policies": PolicyKind::ALL, "totals": totals,
            "steps": steps.iter().map(|s| s.iter().map(|v| &v.record).collect::<Vec<_>>()).collect::<Vec<_>>(),
            "interludes": steps.iter().flatten().filter_map(|v| v.interlude.as_ref().map(|i| &i.record)).collect::<Vec<_>>(),
        });
        return Ok((serde_json::to_string_pretty(&v).expect("json") + "\n", 0));
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} world, seed {}, {} edits, robots {}{}",
        scenario.kind.name(),
        scenario.seed,
        scenario.edits.len(),
        scenario.robots.join(","),
        scenario
            .free
            .as_ref()
            .map_or(String::new(), |f| format!(" ({f} free, readying the courteous world)"))
    );
    let _ = write!(out, "{:>4}  {:<8} {:<24}", "step", "robot", "task");
    for p in PolicyKind::ALL {
        let _ = write!(out, " {:>10} {:>4}", format!("{p} (s)"), "help");
    }
    out.push('\n');
    for (i, (task, views)) in scenario.tasks.iter().zip(&steps).enumerate() {
        let _ = write!(out, "{:>4}  {:<8} {:<24}", i + 1, task.robot, task.to_string());
        for v in views {
            let cost = if v.record.failed { "NO PLAN".to_string() } else { format!("{:.1}", v.record.cost) };
            let _ = write!(out, " {cost:>10} {:>4}", v.record.help_calls);
        }
        out.push('\n');
        for i in views.iter().filter_map(|v| v.interlude.as_ref().map(|i| &i.record)) {
            // Not a task: its cost is the free robot's, outside the totals (as in `bench --proactive`).
            let _ = writeln!(
                out,
                "      then {} (free, courteous world only, {:.1} s): {}",
                i.robot,
                i.cost,
                i.plan.join(" ")
            );
        }
    }
    let _ = write!(out, "{:>4}  {:<33}", "", "total");
    for t in &totals {
        let _ = write!(out, " {t:>10.1} {:>4}", "");
    }
    out.push('\n');
    Ok((out, 0))
}

/// The policy `--policy` names in `world`, an anticipatory one estimating with `--estimator`
/// (the oracle unless given) of its own world.
fn policy_for(args: &SimulateArgs, world: &World) -> Result<Box<dyn Policy>, Failure> {
    let estimator = args.estimator.unwrap_or(EstimatorKind::Oracle);
    args.policy.build(|| estimator.build(world), &sampling(args)).map_err(|e| Failure::input(e.to_string()))
}

fn summary(args: &SimulateArgs, kind: WorldKind, robots: &[String]) -> Result<(String, i32), Failure> {
    let clock = std::time::Instant::now();
    let mut results = Vec::new();
    let end = args.seed.checked_add(args.sequences).ok_or_else(|| {
        Failure::input(format!("--seed {} plus {} sequences overflows", args.seed, args.sequences))
    })?;
    for seed in args.seed..end {
        let world = World::generate(kind, seed);
        let mut policy = policy_for(args, &world)?;
        let r = simulate(&world, robots, args.tasks_per_robot, policy.as_mut(), seed)
            .map_err(|e| Failure::input(e.to_string()))?;
        eprint!("\rsequence {}/{}", results.len() + 1, args.sequences);
        results.push(r);
    }
    eprintln!();
    let wall = clock.elapsed().as_secs_f64();
    if let Some(path) = &args.properties {
        crate::properties::write(path, &properties(args, &results, wall))?;
    }
    let n = results.len() as f64;
    let tasks: usize = results.iter().map(|r| r.steps.len()).sum();
    let planner_ms: f64 = results.iter().flat_map(|r| &r.steps).map(|s| s.planner_ms).sum();
    let median = median(results.iter().flat_map(|r| &r.steps).map(|s| s.planner_ms).collect());
    let mean_cost = results.iter().map(|r| r.total_cost).sum::<f64>() / n;
    let help = results.iter().map(|r| r.help_calls).sum::<usize>() as f64 / n;
    let failed = results.iter().flat_map(|r| &r.steps).filter(|s| s.failed).count();
    if args.json {
        let v = serde_json::json!({
            "world": kind.name(), "robots": robots, "policy": args.policy, "sequences": results.len(),
            "tasks_per_robot": args.tasks_per_robot, "mean_total_cost": mean_cost, "mean_help_calls": help,
            "failed_tasks": failed, "mean_planner_ms_per_task": planner_ms / tasks as f64,
            "median_planner_ms_per_task": median, "wall_s": wall, "results": results,
        });
        return Ok((serde_json::to_string_pretty(&v).expect("json") + "\n", 0));
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} sequences of {} tasks in the {} world, robots {}, policy {}",
        results.len(),
        tasks / results.len(),
        kind.name(),
        robots.join(","),
        args.policy
    );
    let _ =
        writeln!(out, "mean total cost {mean_cost:.1} s, mean help calls {help:.2}, failed tasks {failed}");
    let _ = writeln!(
        out,
        "planner time per task: mean {:.2} ms, median {median:.2} ms; wall time {wall:.1} s",
        planner_ms / tasks as f64
    );
    Ok((out, 0))
}
