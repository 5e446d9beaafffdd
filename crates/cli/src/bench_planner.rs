//! `courtesy bench-planner`: parse, ground and search every instance of a suite, time each
//! phase, repeat the search on the one grounded task, and set the figures beside the reference
//! planners' in the suite's `results.csv` (Fast Downward's `astar(ff())` by default).

use crate::load::{load, Failure};
use courtesy_core::run::statistics::median;
use courtesy_planner::{plan::steps_of, validate::validate, Grounded, Outcome};
use serde_json::json;
use std::collections::HashMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `bench-planner`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// A folder with `instances.csv` (domain,problem,domain_file,problem_file,...), the PDDL files
    /// in one sub-folder per domain, and optionally `results.csv` with reference figures.
    #[arg(long)]
    pub suite: PathBuf,
    #[command(flatten)]
    pub search: crate::SearchArgs,
    /// Searches repeated on each grounded task (the median is reported).
    #[arg(long, default_value_t = 5)]
    pub repeat: usize,
    /// Only instances whose domain or problem name contains this.
    #[arg(long)]
    pub filter: Option<String>,
    /// Write the results as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write the results as a Markdown table to this file.
    #[arg(long)]
    pub markdown: Option<PathBuf>,
}

fn read_csv(path: &Path) -> Result<Vec<HashMap<String, String>>, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("cannot read `{}`: {e}", path.display())))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    Ok(lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| header.iter().map(|h| h.to_string()).zip(l.split(',').map(str::to_string)).collect())
        .collect())
}

fn geomean(v: &[f64]) -> f64 {
    let v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite() && *x > 0.0).collect();
    (v.iter().map(|x| x.ln()).sum::<f64>() / v.len() as f64).exp()
}

struct Row {
    domain: String,
    problem: String,
    outcome: String,
    cost: Option<u64>,
    valid: bool,
    expanded: u64,
    parse_ms: f64,
    ground_ms: f64,
    search_ms: f64,
    repeat_ms: f64,
    reference: Option<HashMap<String, String>>,
}

impl Row {
    fn total_ms(&self) -> f64 {
        self.parse_ms + self.ground_ms + self.search_ms
    }
    fn expansions_per_s(&self) -> f64 {
        self.expanded as f64 / (self.repeat_ms / 1e3)
    }
    fn reference(&self, key: &str) -> Option<f64> {
        self.reference.as_ref()?.get(key)?.parse().ok()
    }
    fn fd_expansions_per_s(&self) -> Option<f64> {
        let (e, s) = (self.reference("fd_astar_ff_expansions")?, self.reference("fd_astar_ff_search_s")?);
        (s >= 0.005).then(|| e / s)
    }
    fn wall_ratio(&self) -> Option<f64> {
        Some(self.reference("fd_astar_ff_wall_s")? * 1e3 / self.total_ms())
    }
}

fn bench_one(args: &BenchArgs, dir: &Path, inst: &HashMap<String, String>) -> Result<Row, Failure> {
    let field = |k: &str| inst.get(k).cloned().unwrap_or_default();
    let (domain, problem) = (field("domain"), field("problem"));
    let loaded =
        load(&dir.join(&domain).join(field("domain_file")), &dir.join(&domain).join(field("problem_file")))?;
    let (d, p) = (loaded.domain.clone(), loaded.problem.clone());
    let start = Instant::now();
    // Not bounded by the time limit: grounding is timed here, not cut short.
    let grounded = Grounded::with_limits(loaded.domain, loaded.problem, args.search.ground_limits(None))
        .map_err(|e| Failure::input(e.to_string()))?;
    let ground_ms = start.elapsed().as_secs_f64() * 1e3;
    let options = args.search.options();
    let first = grounded.search(grounded.init(), grounded.goal(), &options);
    // Each repeat prunes anew, as the first search did, so that it times the same work.
    let repeats: Vec<f64> = (0..args.repeat)
        .map(|_| {
            grounded.pruning().clear();
            grounded.search(grounded.init(), grounded.goal(), &options).stats.search_ms
        })
        .collect();
    let (outcome, cost, valid) = match &first.outcome {
        Outcome::Solved(plan) => {
            let steps = steps_of(&plan.names(grounded.task())).expect("operator names parse as plan steps");
            let valid = validate(&d, &p, &steps) == Ok(plan.cost);
            ("solved".to_string(), Some(plan.cost), valid)
        }
        Outcome::Unsolvable => ("unsolvable".into(), None, false),
        Outcome::LimitReached(l) => (l.to_string(), None, false),
    };
    Ok(Row {
        domain,
        problem,
        outcome,
        cost,
        valid,
        expanded: first.stats.expanded,
        parse_ms: loaded.parse_ms,
        ground_ms,
        search_ms: first.stats.search_ms,
        repeat_ms: if repeats.is_empty() { first.stats.search_ms } else { median(repeats) },
        reference: None,
    })
}

fn fmt_opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("–".into(), |v| format!("{v:.digits$}"))
}

fn table(rows: &[Row]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| domain | problem | cost | FD cost | expanded | parse ms | ground ms | search ms | repeat search ms | total ms | FD wall ms | FD wall / ours | exp/s ours | exp/s FD |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in rows {
        let cost = match (r.cost, r.valid) {
            (Some(c), true) => c.to_string(),
            (Some(c), false) => format!("{c} (INVALID)"),
            (None, _) => r.outcome.clone(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} | {:.0} | {} |",
            r.domain,
            r.problem,
            cost,
            fmt_opt(r.reference("fd_astar_ff_cost"), 0),
            r.expanded,
            r.parse_ms,
            r.ground_ms,
            r.search_ms,
            r.repeat_ms,
            r.total_ms(),
            fmt_opt(r.reference("fd_astar_ff_wall_s").map(|x| x * 1e3), 0),
            fmt_opt(r.wall_ratio(), 1),
            r.expansions_per_s(),
            fmt_opt(r.fd_expansions_per_s(), 0),
        );
    }
    s
}

fn summary(rows: &[Row]) -> String {
    let wall: Vec<f64> = rows.iter().filter_map(Row::wall_ratio).collect();
    let repeat: Vec<f64> = rows.iter().map(|r| r.total_ms() / r.repeat_ms.max(1e-6)).collect();
    let exp: Vec<f64> =
        rows.iter().filter_map(|r| Some(r.expansions_per_s() / r.fd_expansions_per_s()?)).collect();
    let solved = rows.iter().filter(|r| r.cost.is_some()).count();
    let invalid = rows.iter().filter(|r| r.cost.is_some() && !r.valid).count();
    let mut out = format!("{solved}/{} solved, {invalid} invalid plans\n", rows.len());
    // Without reference figures (a suite with no results.csv) there is nothing to compare.
    if wall.is_empty() {
        out.push_str("Fast Downward wall time / ours: no reference figures in the suite's results.csv\n");
    } else {
        out.push_str(&format!(
            "Fast Downward wall time / ours (parse+ground+search): geometric mean {:.1}x, median {:.1}x, min {:.1}x over {} instances\n",
            geomean(&wall),
            median(wall.clone()),
            wall.iter().copied().fold(f64::INFINITY, f64::min),
            wall.len(),
        ));
    }
    out.push_str(&format!(
        "one call / a repeated search on the grounded task: geometric mean {:.1}x\n",
        geomean(&repeat)
    ));
    if !exp.is_empty() {
        out.push_str(&format!(
            "expansions per second, ours / Fast Downward's (instances where FD searched >= 5 ms): geometric mean {:.2}x, median {:.2}x over {} instances\n",
            geomean(&exp),
            median(exp.clone()),
            exp.len(),
        ));
    }
    out
}

/// Runs `bench-planner`.
pub fn run(args: &BenchArgs) -> Result<(String, i32), Failure> {
    let instances = read_csv(&args.suite.join("instances.csv"))?;
    // The reference figures are optional; a file that is there but does not read is an error.
    let results = args.suite.join("results.csv");
    let reference = if results.exists() { read_csv(&results)? } else { Vec::new() };
    if reference.first().is_some_and(|r| !r.contains_key("domain") || !r.contains_key("problem")) {
        return Err(Failure::input(format!(
            "`{}` is not a results table: its first line must name the columns, domain and problem among them",
            results.display()
        )));
    }
    let mut rows = Vec::new();
    for inst in &instances {
        let name =
            format!("{}/{}", inst.get("domain").map_or("", |s| s), inst.get("problem").map_or("", |s| s));
        if args.filter.as_ref().is_some_and(|f| !name.contains(f.as_str())) {
            continue;
        }
        eprint!("{name} ... ");
        let mut row = match bench_one(args, &args.suite, inst) {
            Ok(row) => row,
            Err(f) => {
                eprintln!("{}", f.message);
                Row {
                    domain: inst.get("domain").cloned().unwrap_or_default(),
                    problem: inst.get("problem").cloned().unwrap_or_default(),
                    outcome: "error".into(),
                    cost: None,
                    valid: false,
                    expanded: 0,
                    parse_ms: 0.0,
                    ground_ms: 0.0,
                    search_ms: 0.0,
                    repeat_ms: 0.0,
                    reference: None,
                }
            }
        };
        row.reference = reference
            .iter()
            .find(|r| r.get("domain") == inst.get("domain") && r.get("problem") == inst.get("problem"))
            .cloned();
        eprintln!("{} in {:.1} ms", row.outcome, row.total_ms());
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(Failure::input(match &args.filter {
            Some(f) => format!("no instance of `{}` matches --filter {f}", args.suite.display()),
            None => format!("`{}` lists no instances", args.suite.join("instances.csv").display()),
        }));
    }
    let failed: Vec<String> =
        rows.iter().filter(|r| r.outcome == "error").map(|r| format!("{}/{}", r.domain, r.problem)).collect();
    let table = table(&rows);
    let summary = summary(&rows);
    if let Some(path) = &args.markdown {
        let text = format!("{table}\n{}", summary.lines().map(|l| format!("- {l}\n")).collect::<String>());
        std::fs::write(path, text)
            .map_err(|e| Failure::input(format!("cannot write `{}`: {e}", path.display())))?;
    }
    if let Some(path) = &args.json {
        let items: Vec<_> = rows
            .iter()
            .map(|r| {
                json!({"domain": r.domain, "problem": r.problem, "outcome": r.outcome, "cost": r.cost, "valid": r.valid,
                "expanded": r.expanded, "parse_ms": r.parse_ms, "ground_ms": r.ground_ms, "search_ms": r.search_ms,
                "repeat_search_ms": r.repeat_ms, "total_ms": r.total_ms(), "fd_wall_ratio": r.wall_ratio(),
                "expansions_per_s": r.expansions_per_s(), "fd_expansions_per_s": r.fd_expansions_per_s()})
            })
            .collect();
        let text = serde_json::to_string_pretty(&json!({"instances": items})).expect("json");
        std::fs::write(path, text)
            .map_err(|e| Failure::input(format!("cannot write `{}`: {e}", path.display())))?;
    }
    if !failed.is_empty() {
        // The figures above leave those instances out; the run as a whole did not succeed.
        return Ok((
            format!("{table}\n{summary}could not run: {}\n", failed.join(", ")),
            crate::load::exit::INPUT,
        ));
    }
    Ok((format!("{table}\n{summary}"), 0))
}
