//! `courtesy plan`: solve one PDDL task and print the plan.

use crate::load::{exit, load, Failure};
use courtesy_planner::{plan::write_plan, GroundError, Grounded, Limit, Outcome, SearchOptions};
use serde_json::json;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Arguments of `plan`.
#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    /// The domain file.
    #[arg(long)]
    pub domain: PathBuf,
    /// The problem file.
    #[arg(long)]
    pub problem: PathBuf,
    #[command(flatten)]
    pub search: crate::SearchArgs,
    /// Also write the plan, in IPC format, to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the plan.
    #[arg(long)]
    pub json: bool,
    /// Also write the run's figures for Downward Lab's parsers to this file: coverage, cost,
    /// plan_length, expansions, generated, evaluations, search_time, total_time (seconds) and
    /// error (`success`, `search-unsolvable`, `search-out-of-time`, ...).
    #[arg(long)]
    pub properties: Option<PathBuf>,
}

/// Runs `plan`; returns what to print and the exit code.
pub fn run(args: &PlanArgs) -> Result<(String, i32), Failure> {
    if let Some(path) = &args.properties {
        crate::load::check_output("--properties", path)?;
    }
    let clock = Instant::now();
    let (out, code, report) = solve(args)?;
    if let Some(path) = &args.properties {
        crate::properties::write(path, &properties(&report, clock.elapsed().as_secs_f64()))?;
    }
    Ok((out, code))
}

/// Lab's attributes of `plan`'s JSON report.
fn properties(report: &serde_json::Value, total_time: f64) -> serde_json::Value {
    let error = match (report["outcome"].as_str(), report["limit"].as_str()) {
        (Some("solved"), _) => "success".to_string(),
        (Some("unsolvable"), _) => "search-unsolvable".to_string(),
        (_, Some(limit)) => format!("search-out-of-{limit}"),
        _ => "unexplained".to_string(),
    };
    let seconds = |ms: &serde_json::Value| ms.as_f64().map(|ms| ms / 1e3);
    let mut p = json!({
        "command": "plan", "coverage": i32::from(report["solved"] == json!(true)), "error": error,
        "expansions": report["expanded"], "generated": report["generated"], "evaluations": report["evaluated"],
        "facts": report["facts"], "operators": report["operators"],
        "parse_time": seconds(&report["parse_ms"]), "translator_time": seconds(&report["ground_ms"]),
        "search_time": seconds(&report["search_ms"]), "total_time": total_time,
    });
    if let Some(cost) = report.get("cost") {
        p["cost"] = cost.clone();
        p["plan_length"] = json!(report["plan"].as_array().map_or(0, |a| a.len()));
    }
    p
}

/// Solves the task: what to print, the exit code and the JSON report.
fn solve(args: &PlanArgs) -> Result<(String, i32, serde_json::Value), Failure> {
    // The time limit covers reading, grounding and search together.
    let deadline = Instant::now() + Duration::from_secs_f64(args.search.time_limit);
    let loaded = load(&args.domain, &args.problem)?;
    let start = Instant::now();
    let grounded =
        Grounded::with_limits(loaded.domain, loaded.problem, args.search.ground_limits(Some(deadline)));
    let ground_ms = start.elapsed().as_secs_f64() * 1e3;
    let grounded = match grounded {
        Ok(g) => g,
        Err(GroundError::TimeLimit { stage }) => {
            return Ok(out_of_time_grounding(args.json, loaded.parse_ms, ground_ms, stage));
        }
        Err(e) => return Err(Failure::input(e.to_string())),
    };
    let options = SearchOptions {
        time_limit: Some(deadline.saturating_duration_since(Instant::now())),
        ..args.search.options()
    };
    let result = grounded.search(grounded.init(), grounded.goal(), &options);
    let task = grounded.task();
    let s = result.stats;
    let mut report = json!({
        "parse_ms": loaded.parse_ms, "ground_ms": ground_ms, "search_ms": s.search_ms,
        "expanded": s.expanded, "generated": s.generated, "evaluated": s.evaluated,
        "facts": task.num_facts(), "operators": task.operators.len(),
    });
    let (code, human) = match &result.outcome {
        Outcome::Solved(plan) => {
            let names = plan.names(task);
            let text = write_plan(&names, plan.cost, task.has_costs);
            if let Some(out) = &args.out {
                std::fs::write(out, &text)
                    .map_err(|e| Failure::input(format!("cannot write `{}`: {e}", out.display())))?;
            }
            report["solved"] = json!(true);
            report["outcome"] = json!("solved");
            report["cost"] = json!(plan.cost);
            report["plan"] = json!(names);
            (exit::OK, text)
        }
        Outcome::Unsolvable => {
            report["solved"] = json!(false);
            report["outcome"] = json!("unsolvable");
            report["error"] = json!({"message": "the task has no plan (search space exhausted)"});
            (
                exit::UNSOLVABLE,
                "; no plan: the search space is exhausted, the task is unsolvable\n".to_string(),
            )
        }
        Outcome::LimitReached(limit) => {
            report["solved"] = json!(false);
            report["outcome"] = json!("limit-reached");
            report["limit"] = json!(limit);
            report["error"] = json!({"message": format!("{limit} reached before a plan was found")});
            (exit::LIMIT, format!("; no plan: {limit} reached after {} expansions\n", s.expanded))
        }
    };
    if args.json {
        return Ok((serde_json::to_string_pretty(&report).expect("json") + "\n", code, report));
    }
    let summary = format!(
        "; {} facts, {} operators; parse {:.1} ms, ground {:.1} ms, search {:.1} ms; {} expanded, {} generated\n",
        task.num_facts(),
        task.operators.len(),
        loaded.parse_ms,
        ground_ms,
        s.search_ms,
        s.expanded,
        s.generated
    );
    Ok((human + &summary, code, report))
}

/// What `plan` prints when the time limit passes before grounding finishes.
fn out_of_time_grounding(
    json: bool,
    parse_ms: f64,
    ground_ms: f64,
    stage: &str,
) -> (String, i32, serde_json::Value) {
    let message = format!("{} reached while grounding ({stage})", Limit::Time);
    let report = json!({
        "parse_ms": parse_ms, "ground_ms": ground_ms, "solved": false,
        "outcome": "limit-reached", "limit": Limit::Time, "error": {"message": message},
    });
    if json {
        return (serde_json::to_string_pretty(&report).expect("json") + "\n", exit::LIMIT, report);
    }
    (
        format!("; no plan: {message}\n; parse {parse_ms:.1} ms, ground {ground_ms:.1} ms\n"),
        exit::LIMIT,
        report,
    )
}
