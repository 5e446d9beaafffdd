//! `courtesy bench`: the paper's experiments. Myopic, selfish and courteous planning on the
//! same worlds and task sequences (Table II, the home experiment), and the proactive helper.
//!
//! Each sequence is one JSON line in `--out`, written as soon as it finishes, so an interrupted
//! run resumes where it stopped; the table, JSON, CSV and plots are made from those lines.

use crate::load::Failure;
use crate::plot::{line_chart, Series};
use courtesy_core::{
    draw_sequence, estimator_named, run_sequence_with, Anticipatory, Estimator, Interlude, Myopic, Objective,
    Policy, Proactive, ProactiveOptions, SamplingOptions, SequenceResult, Shared, World, WorldKind,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::{BufRead, IsTerminal, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Arguments of `bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// `restaurant` or `home`.
    #[arg(long, default_value = "restaurant")]
    pub world: String,
    /// Robots present, comma-separated; all of the world's by default.
    #[arg(long, value_delimiter = ',')]
    pub robots: Vec<String>,
    /// Run every robot subset of the restaurant, as the paper's Table II.
    #[arg(long, conflicts_with_all = ["robots", "proactive"])]
    pub table2: bool,
    /// Cook and Server plan courteously while a free Cleaner readies the restaurant between
    /// tasks (after every two tasks, a 100 s budget, simulated annealing); compared with the
    /// same sequences without the Cleaner and with an idle Cleaner.
    #[arg(long, conflicts_with = "robots")]
    pub proactive: bool,
    /// Sequences per robot subset (default: 200 in the restaurant, 100 in the home).
    #[arg(long)]
    pub sequences: Option<usize>,
    /// Tasks per robot in each sequence.
    #[arg(long, default_value_t = 10)]
    pub tasks_per_robot: usize,
    /// Sequence i uses the world and the task sequence of seed `seed + i`.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Anticipatory cost estimator: `oracle` (exact; plans every task of each robot's
    /// responsibilities) or `learned` (each robot's shipped GNN, `models/<world>/<robot>.onnx`).
    #[arg(long, default_value = "oracle")]
    pub estimator: String,
    /// Most proxy tasks per step in focused sampling.
    #[arg(long, default_value_t = SamplingOptions::default().max_proxies)]
    pub max_proxies: usize,
    /// Placements focused sampling proposes per object: the fixtures nearest to where the base
    /// plan leaves it.
    #[arg(long, default_value_t = SamplingOptions::default().placements_per_object)]
    pub placements_per_object: usize,
    /// Annealing iterations of the proactive helper per interlude.
    #[arg(long, default_value_t = ProactiveOptions::default().iterations)]
    pub anneal_iterations: usize,
    /// Directory for per-sequence results (resumed if present), plots, CSV and JSON.
    #[arg(long, default_value = "bench-out")]
    pub out: PathBuf,
    /// Discard results already in `--out` for these settings and start again.
    #[arg(long)]
    pub fresh: bool,
    /// Also write the summary JSON here (always written to `<out>/<world>.json`).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also write the summary CSV here (always written to `<out>/<world>.csv`).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// The paper's Table II, as `../shared/paper/results.csv` reports it.
const PAPER_RESULTS: &str = include_str!("../data/paper-results.csv");

/// One row of the experiment: who is present, who gets tasks, which policies run.
#[derive(Debug, Clone)]
struct Config {
    name: String,
    present: Vec<String>,
    tasked: Vec<String>,
    runs: Vec<Run>,
}

/// One way of running a sequence.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Run {
    Myopic,
    Selfish,
    Courteous,
    /// Courteous, with the helper present but never acting.
    CourteousIdleHelper,
    /// Courteous, with the helper readying the world between tasks.
    CourteousProactive,
}

impl Run {
    fn name(self) -> &'static str {
        match self {
            Run::Myopic => "myopic",
            Run::Selfish => "selfish",
            Run::Courteous => "courteous",
            Run::CourteousIdleHelper => "courteous_idle_helper",
            Run::CourteousProactive => "courteous_proactive",
        }
    }

    fn colour(self) -> &'static str {
        match self {
            Run::Myopic => "#d62728",
            Run::Selfish => "#ff7f0e",
            Run::Courteous => "#1f77b4",
            Run::CourteousIdleHelper => "#7f7f7f",
            Run::CourteousProactive => "#2ca02c",
        }
    }
}

/// What one policy did in one sequence (a line of the results file holds one per policy).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct RunRecord {
    total_cost: f64,
    help_calls: usize,
    failed: usize,
    step_costs: Vec<f64>,
    step_ms: Vec<f64>,
    /// Cost of the helper's interludes (not in `total_cost`).
    helper_cost: f64,
}

/// One line of the results file.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct SequenceRecord {
    seed: u64,
    runs: BTreeMap<String, RunRecord>,
}

/// The first line of a results file: the settings its sequences were run with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Header {
    world: String,
    config: String,
    present: Vec<String>,
    tasked: Vec<String>,
    runs: Vec<String>,
    tasks_per_robot: usize,
    seed: u64,
    estimator: String,
    max_proxies: usize,
    /// Absent from results files written before the option existed, which used 4.
    #[serde(default = "default_placements")]
    placements_per_object: usize,
    anneal_iterations: usize,
}

fn default_placements() -> usize {
    4
}

/// Runs `bench`.
pub fn run(args: &BenchArgs) -> Result<(String, i32), Failure> {
    let kind: WorldKind =
        args.world.parse().map_err(|e: courtesy_core::CoreError| Failure::input(e.to_string()))?;
    if !courtesy_core::session::ESTIMATORS.contains(&args.estimator.as_str()) {
        return Err(Failure::input(format!(
            "--estimator {}: unknown estimator; expected `oracle` or `learned`",
            args.estimator
        )));
    }
    if args.tasks_per_robot == 0 || args.sequences == Some(0) || args.max_proxies == 0 {
        return Err(Failure::input(
            "--tasks-per-robot, --sequences and --max-proxies must be at least 1".into(),
        ));
    }
    if (args.table2 || args.proactive) && kind != WorldKind::Restaurant {
        return Err(Failure::input(
            "--table2 and --proactive are restaurant experiments: use --world restaurant".into(),
        ));
    }
    let sample = World::generate(kind, args.seed);
    let configs = configs(args, &sample)?;
    let sequences = args.sequences.unwrap_or(match kind {
        WorldKind::Restaurant => 200,
        WorldKind::Home => 100,
    });
    seed_end(args.seed, sequences)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| Failure::input(format!("cannot create `{}`: {e}", args.out.display())))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| Failure::input(format!("cannot start worker threads: {e}")))?;
    let clock = Instant::now();
    let mut summaries = Vec::new();
    for config in &configs {
        let records = pool.install(|| run_config(args, kind, config, sequences))?;
        let summary = summarise(config, &records);
        write_plot(args, kind, config, &records)?;
        summaries.push(summary);
    }
    let wall_s = clock.elapsed().as_secs_f64();
    let report = Report {
        world: kind.name().to_string(),
        seed: args.seed,
        estimator: args.estimator.clone(),
        configs: summaries,
        wall_s,
    };
    write_outputs(args, kind, &report)?;
    Ok((table(&report, args), 0))
}

fn configs(args: &BenchArgs, world: &World) -> Result<Vec<Config>, Failure> {
    let three = vec![Run::Myopic, Run::Selfish, Run::Courteous];
    let named = |robots: &[&str]| -> Vec<String> { robots.iter().map(|r| r.to_string()).collect() };
    if args.table2 {
        let rows: [&[&str]; 7] = [
            &["cook"],
            &["cleaner"],
            &["server"],
            &["cook", "cleaner"],
            &["cleaner", "server"],
            &["cook", "server"],
            &["cook", "cleaner", "server"],
        ];
        return Ok(rows
            .iter()
            .map(|r| Config { name: r.join("+"), present: named(r), tasked: named(r), runs: three.clone() })
            .collect());
    }
    if args.proactive {
        return Ok(vec![Config {
            name: "cook+server+free-cleaner".into(),
            present: named(&["cook", "server", "cleaner"]),
            tasked: named(&["cook", "server"]),
            runs: vec![Run::Courteous, Run::CourteousIdleHelper, Run::CourteousProactive],
        }]);
    }
    let robots = if args.robots.is_empty() { world.robot_ids() } else { args.robots.clone() };
    check_robots(world, &robots)?;
    Ok(vec![Config { name: robots.join("+"), present: robots.clone(), tasked: robots, runs: three }])
}

/// Every robot exists and none is named twice (a robot twice would draw twice the tasks and
/// count its anticipatory cost twice).
pub fn check_robots(world: &World, robots: &[String]) -> Result<(), Failure> {
    for (i, r) in robots.iter().enumerate() {
        world.robot(r).map_err(|e| Failure::input(e.to_string()))?;
        if robots[..i].contains(r) {
            return Err(Failure::input(format!("robot `{r}` is named twice in --robots")));
        }
    }
    Ok(())
}

fn header(args: &BenchArgs, kind: WorldKind, config: &Config) -> Header {
    Header {
        world: kind.name().into(),
        config: config.name.clone(),
        present: config.present.clone(),
        tasked: config.tasked.clone(),
        runs: config.runs.iter().map(|r| r.name().to_string()).collect(),
        tasks_per_robot: args.tasks_per_robot,
        seed: args.seed,
        estimator: args.estimator.clone(),
        max_proxies: args.max_proxies,
        placements_per_object: args.placements_per_object,
        anneal_iterations: if config.runs.contains(&Run::CourteousProactive) {
            args.anneal_iterations
        } else {
            0
        },
    }
}

fn results_path(args: &BenchArgs, kind: WorldKind, config: &Config) -> PathBuf {
    args.out.join(format!("{}-{}.jsonl", kind.name(), config.name))
}

/// The records already on disk for these settings.
fn resume(path: &Path, header: &Header, fresh: bool) -> Result<Vec<SequenceRecord>, Failure> {
    if fresh || !path.exists() {
        return Ok(Vec::new());
    }
    let file = std::fs::File::open(path)
        .map_err(|e| Failure::input(format!("cannot read `{}`: {e}", path.display())))?;
    let mut lines = std::io::BufReader::new(file).lines();
    let first = match lines.next() {
        Some(line) => line.map_err(|e| Failure::input(format!("cannot read `{}`: {e}", path.display())))?,
        None => return Ok(Vec::new()),
    };
    let found: Header = serde_json::from_str(&first).map_err(|e| {
        Failure::input(format!(
            "`{}` line 1 is not a results header ({e}); delete it or pass --fresh",
            path.display()
        ))
    })?;
    if &found != header {
        return Err(Failure::input(format!(
            "`{}` holds results for other settings ({}); pass --fresh to discard them or --out to use another directory",
            path.display(),
            serde_json::to_string(&found).expect("json")
        )));
    }
    let mut records = Vec::new();
    for (i, line) in lines.enumerate() {
        let line = line.map_err(|e| Failure::input(format!("cannot read `{}`: {e}", path.display())))?;
        // A line cut short by an interrupted run, or missing a policy, is simply run again.
        match serde_json::from_str::<SequenceRecord>(&line) {
            Ok(r) if header.runs.iter().all(|name| r.runs.contains_key(name)) => records.push(r),
            _ if line.trim().is_empty() => {}
            _ => eprintln!("{}: line {} is incomplete; that sequence runs again", path.display(), i + 2),
        }
    }
    Ok(records)
}

fn run_config(
    args: &BenchArgs,
    kind: WorldKind,
    config: &Config,
    sequences: usize,
) -> Result<Vec<SequenceRecord>, Failure> {
    let path = results_path(args, kind, config);
    let header = header(args, kind, config);
    let mut done = resume(&path, &header, args.fresh)?;
    done.sort_by_key(|r| r.seed);
    done.dedup_by_key(|r| r.seed);
    let write_err = |e: std::io::Error| Failure::input(format!("cannot write `{}`: {e}", path.display()));
    // Rewrite the file without its incomplete lines, atomically: every finished sequence is
    // kept, including those outside this run's range (a later, longer run reuses them).
    let temporary = path.with_extension("jsonl.tmp");
    {
        let mut out = std::fs::File::create(&temporary).map_err(write_err)?;
        writeln!(out, "{}", serde_json::to_string(&header).expect("json")).map_err(write_err)?;
        for r in &done {
            writeln!(out, "{}", serde_json::to_string(r).expect("json")).map_err(write_err)?;
        }
        out.sync_all().map_err(write_err)?;
    }
    std::fs::rename(&temporary, &path).map_err(write_err)?;
    let file = std::fs::OpenOptions::new().append(true).open(&path).map_err(write_err)?;
    let end = seed_end(args.seed, sequences)?;
    done.retain(|r| (args.seed..end).contains(&r.seed));
    let todo: Vec<u64> =
        (args.seed..end).filter(|s| done.binary_search_by_key(s, |r| r.seed).is_err()).collect();
    let file = Mutex::new(file);
    let progress = Progress::new(&config.name, sequences, done.len());
    let fresh: Vec<Result<SequenceRecord, Failure>> = todo
        .par_iter()
        .map(|&seed| {
            let record = run_one(args, kind, config, seed)?;
            let line = serde_json::to_string(&record).expect("json");
            let mut f = file.lock().expect("results file lock");
            writeln!(f, "{line}").and_then(|_| f.flush()).map_err(write_err)?;
            drop(f);
            progress.tick();
            Ok(record)
        })
        .collect();
    progress.finish();
    for r in fresh {
        done.push(r?);
    }
    done.sort_by_key(|r| r.seed);
    Ok(done)
}

/// The first seed after `sequences` sequences from `seed`.
fn seed_end(seed: u64, sequences: usize) -> Result<u64, Failure> {
    seed.checked_add(sequences as u64)
        .ok_or_else(|| Failure::input(format!("--seed {seed} plus {sequences} sequences overflows")))
}

fn run_one(args: &BenchArgs, kind: WorldKind, config: &Config, seed: u64) -> Result<SequenceRecord, Failure> {
    let core = |e: courtesy_core::CoreError| Failure::input(format!("sequence {seed}: {e}"));
    let world = World::generate(kind, seed);
    let tasks = draw_sequence(&world, &config.tasked, args.tasks_per_robot, seed).map_err(core)?;
    let sampling = SamplingOptions {
        max_proxies: args.max_proxies,
        placements_per_object: args.placements_per_object,
        ..SamplingOptions::default()
    };
    // One estimator per sequence, shared by every policy: the oracle's cache is exact, so
    // sharing only saves time.
    let shared = Shared::new(estimator_named(&args.estimator, &world).map_err(core)?);
    let oracle = || -> Result<Box<dyn Estimator>, Failure> { Ok(Box::new(shared.clone())) };
    let mut runs = BTreeMap::new();
    for &run in &config.runs {
        let mut policy: Box<dyn Policy> = match run {
            Run::Myopic => Box::new(Myopic),
            Run::Selfish => Box::new(Anticipatory::new(Objective::Selfish, oracle()?, sampling.clone())),
            _ => Box::new(Anticipatory::new(Objective::Courteous, oracle()?, sampling.clone())),
        };
        let helper_absent: Vec<String> = config.tasked.clone();
        let present = if run == Run::Courteous { &helper_absent } else { &config.present };
        let mut helper = match run {
            Run::CourteousProactive => {
                let robot =
                    config.present.iter().find(|r| !config.tasked.contains(r)).expect("a free helper");
                let options =
                    ProactiveOptions { iterations: args.anneal_iterations, ..ProactiveOptions::default() };
                Some(Proactive::new(&world, robot, &config.tasked, oracle()?, options, seed).map_err(core)?)
            }
            _ => None,
        };
        let interlude = helper.as_mut().map(|h| h as &mut dyn Interlude);
        let result =
            run_sequence_with(&world, present, &tasks, policy.as_mut(), seed, interlude).map_err(core)?;
        runs.insert(run.name().to_string(), record_of(&result));
    }
    Ok(SequenceRecord { seed, runs })
}

fn record_of(r: &SequenceResult) -> RunRecord {
    RunRecord {
        total_cost: r.total_cost,
        help_calls: r.help_calls,
        failed: r.steps.iter().filter(|s| s.failed).count(),
        step_costs: r.steps.iter().map(|s| s.cost).collect(),
        step_ms: r.steps.iter().map(|s| s.planner_ms).collect(),
        helper_cost: r.interludes.iter().map(|s| s.cost).sum(),
    }
}

/// Progress on stderr: a rewritten line on a terminal, a line per 5% otherwise.
struct Progress<'a> {
    name: &'a str,
    total: usize,
    already: usize,
    done: AtomicUsize,
    start: Instant,
    terminal: bool,
}

impl<'a> Progress<'a> {
    fn new(name: &'a str, total: usize, already: usize) -> Progress<'a> {
        let p = Progress {
            name,
            total,
            already,
            done: AtomicUsize::new(0),
            start: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
        };
        if already > 0 {
            eprintln!("[{name}] resuming: {already}/{total} sequences already done");
        }
        p
    }

    fn tick(&self) {
        let fresh = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        let done = self.already + fresh;
        let elapsed = self.start.elapsed().as_secs_f64();
        let left = elapsed / fresh as f64 * (self.total - done) as f64;
        let line = format!(
            "[{}] {done}/{} sequences, {} elapsed, about {} left",
            self.name,
            self.total,
            duration(elapsed),
            duration(left)
        );
        let every = (self.total / 20).max(1);
        if self.terminal {
            eprint!("\r{line}   ");
        } else if done % every == 0 || done == self.total {
            eprintln!("{line}");
        }
    }

    fn finish(&self) {
        if self.terminal && self.done.load(Ordering::SeqCst) > 0 {
            eprintln!();
        }
    }
}

fn duration(s: f64) -> String {
    let s = s.round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, s % 3600 / 60)
    } else {
        format!("{}m{:02}s", s / 60, s % 60)
    }
}

/// Mean, 95% confidence half-width (normal approximation) of `xs`.
fn mean_ci(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    if xs.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mean = xs.iter().sum::<f64>() / n;
    if xs.len() < 2 {
        return (mean, f64::NAN);
    }
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (var / n).sqrt())
}

fn median(mut xs: Vec<f64>) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// One policy's figures over a config's sequences.
#[derive(Debug, Clone, Serialize)]
struct PolicySummary {
    mean_total_cost: f64,
    ci95: f64,
    mean_help_calls: f64,
    failed_tasks: usize,
    mean_step_ms: f64,
    median_step_ms: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    mean_helper_cost: Option<f64>,
}

/// One config's figures.
#[derive(Debug, Clone, Serialize)]
struct ConfigSummary {
    robots: Vec<String>,
    tasked: Vec<String>,
    sequences: usize,
    tasks_per_sequence: usize,
    policies: BTreeMap<String, PolicySummary>,
    /// Percent lower total cost of the courteous policy than the one named.
    improvement_pct: BTreeMap<String, f64>,
    /// The paper's figures for the same robots, if it reports them.
    #[serde(skip_serializing_if = "Option::is_none")]
    paper: Option<BTreeMap<String, String>>,
    #[serde(skip)]
    name: String,
    #[serde(skip)]
    runs: Vec<Run>,
}

/// The whole run.
#[derive(Debug, Clone, Serialize)]
struct Report {
    world: String,
    seed: u64,
    estimator: String,
    configs: Vec<ConfigSummary>,
    wall_s: f64,
}

fn summarise(config: &Config, records: &[SequenceRecord]) -> ConfigSummary {
    let mut policies = BTreeMap::new();
    for &run in &config.runs {
        let rs: Vec<&RunRecord> = records.iter().filter_map(|r| r.runs.get(run.name())).collect();
        let totals: Vec<f64> = rs.iter().map(|r| r.total_cost).collect();
        let (mean, ci) = mean_ci(&totals);
        let ms: Vec<f64> = rs.iter().flat_map(|r| r.step_ms.iter().copied()).collect();
        policies.insert(
            run.name().to_string(),
            PolicySummary {
                mean_total_cost: mean,
                ci95: ci,
                mean_help_calls: rs.iter().map(|r| r.help_calls as f64).sum::<f64>() / rs.len().max(1) as f64,
                failed_tasks: rs.iter().map(|r| r.failed).sum(),
                mean_step_ms: ms.iter().sum::<f64>() / ms.len().max(1) as f64,
                median_step_ms: median(ms),
                mean_helper_cost: (run == Run::CourteousProactive)
                    .then(|| rs.iter().map(|r| r.helper_cost).sum::<f64>() / rs.len().max(1) as f64),
            },
        );
    }
    let mut improvement_pct = BTreeMap::new();
    let best =
        if config.runs.contains(&Run::CourteousProactive) { "courteous_proactive" } else { "courteous" };
    if let Some(c) = policies.get(best).map(|p| p.mean_total_cost) {
        for (name, p) in &policies {
            if name != best {
                improvement_pct
                    .insert(format!("{best}_vs_{name}"), (p.mean_total_cost - c) / p.mean_total_cost * 100.0);
            }
        }
    }
    ConfigSummary {
        robots: config.present.clone(),
        tasked: config.tasked.clone(),
        sequences: records.len(),
        tasks_per_sequence: records
            .first()
            .and_then(|r| r.runs.values().next())
            .map_or(0, |r| r.step_costs.len()),
        policies,
        improvement_pct,
        paper: None,
        name: config.name.clone(),
        runs: config.runs.clone(),
    }
}

/// The paper's row for these robots in this world, as column -> value.
fn paper_row(world: &str, robots: &[String], proactive: bool) -> Option<BTreeMap<String, String>> {
    let mut lines = PAPER_RESULTS.lines();
    let head: Vec<&str> = lines.next()?.split(',').collect();
    let mut want: Vec<&str> = robots.iter().map(String::as_str).collect();
    want.sort_unstable();
    let world_key = if proactive { "restaurant-proactive".to_string() } else { world.to_string() };
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let Some(robots) = cells.get(1) else { continue };
        let mut have: Vec<&str> = robots.split('+').map(|r| r.split(' ').next().unwrap_or(r)).collect();
        have.sort_unstable();
        let same = if proactive { cells[0] == world_key } else { cells[0] == world_key && have == want };
        if same {
            return Some(head.iter().zip(&cells).map(|(h, c)| (h.to_string(), c.to_string())).collect());
        }
    }
    None
}

fn write_plot(
    args: &BenchArgs,
    kind: WorldKind,
    config: &Config,
    records: &[SequenceRecord],
) -> Result<(), Failure> {
    let series: Vec<Series<'_>> = config
        .runs
        .iter()
        .map(|&run| {
            let rows: Vec<&Vec<f64>> =
                records.iter().filter_map(|r| r.runs.get(run.name())).map(|r| &r.step_costs).collect();
            let n = rows.iter().map(|r| r.len()).max().unwrap_or(0);
            let values = (0..n)
                .map(|i| {
                    let xs: Vec<f64> = rows.iter().filter_map(|r| r.get(i).copied()).collect();
                    xs.iter().sum::<f64>() / xs.len().max(1) as f64
                })
                .collect();
            Series { label: run.name(), colour: run.colour(), values }
        })
        .collect();
    let title =
        format!("{} {}: mean cost per task over {} sequences", kind.name(), config.name, records.len());
    let svg = line_chart(&title, "mean task cost [s]", &series);
    let path = args.out.join(format!("{}-{}.svg", kind.name(), config.name));
    std::fs::write(&path, svg).map_err(|e| Failure::input(format!("cannot write `{}`: {e}", path.display())))
}

fn write_outputs(args: &BenchArgs, kind: WorldKind, report: &Report) -> Result<(), Failure> {
    let mut report = report.clone();
    for c in &mut report.configs {
        c.paper = paper_row(kind.name(), &c.tasked, args.proactive);
    }
    let json = serde_json::to_string_pretty(&report).expect("json") + "\n";
    let stem = if args.table2 {
        "table2".to_string()
    } else if args.proactive {
        "proactive".into()
    } else {
        kind.name().to_string()
    };
    let mut csv = String::from("world,robots,policy,sequences,mean_total_cost,ci95,mean_help_calls,failed_tasks,mean_step_ms,median_step_ms\n");
    for c in &report.configs {
        for (name, p) in &c.policies {
            let _ = writeln!(
                csv,
                "{},{},{name},{},{:.2},{:.2},{:.3},{},{:.2},{:.2}",
                report.world,
                c.name,
                c.sequences,
                p.mean_total_cost,
                p.ci95,
                p.mean_help_calls,
                p.failed_tasks,
                p.mean_step_ms,
                p.median_step_ms
            );
        }
    }
    let mut targets = vec![
        (args.out.join(format!("{stem}.json")), json.clone()),
        (args.out.join(format!("{stem}.csv")), csv.clone()),
    ];
    if let Some(p) = &args.json {
        targets.push((p.clone(), json));
    }
    if let Some(p) = &args.csv {
        targets.push((p.clone(), csv));
    }
    for (path, text) in targets {
        std::fs::write(&path, text)
            .map_err(|e| Failure::input(format!("cannot write `{}`: {e}", path.display())))?;
    }
    Ok(())
}

/// The table in the paper's layout, with our 95% intervals and help calls, the paper beside.
fn table(report: &Report, args: &BenchArgs) -> String {
    let mut out = String::new();
    let n = report.configs.first().map_or(0, |c| c.sequences);
    let _ = writeln!(
        out,
        "{} world, {} estimator, {n} sequences per row, seeds {}..{}: mean total cost [s] ± 95% CI (mean help calls)",
        report.world,
        report.estimator,
        report.seed,
        report.seed.saturating_add(n as u64)
    );
    for c in &report.configs {
        let paper = paper_row(&report.world, &c.tasked, args.proactive);
        let _ = writeln!(out, "\n{} ({} tasks per sequence)", c.name, c.tasks_per_sequence);
        for run in &c.runs {
            let p = &c.policies[run.name()];
            let paper_value = paper.as_ref().and_then(|row| {
                let key = if args.proactive { "courteous" } else { run.name() };
                row.get(key).filter(|v| !v.is_empty() && (!args.proactive || *run == Run::CourteousProactive))
            });
            let helper = p.mean_helper_cost.map(|h| format!(", helper spent {h:.1} s")).unwrap_or_default();
            let _ = writeln!(
                out,
                "  {:<22} {:>8.1} ± {:>6.1}  ({:.2} help){}{}",
                run.name(),
                p.mean_total_cost,
                p.ci95,
                p.mean_help_calls,
                helper,
                paper_value.map(|v| format!("   paper: {v}")).unwrap_or_default()
            );
        }
        for (k, v) in &c.improvement_pct {
            // The paper's proactive figure (976 -> 670) is against courteous Cook + Server alone.
            let key = match (args.proactive, k.as_str()) {
                (true, "courteous_proactive_vs_courteous") => Some("improvement_vs_myopic_pct"),
                (true, _) => None,
                (false, k) if k.ends_with("_vs_myopic") => Some("improvement_vs_myopic_pct"),
                (false, _) => Some("improvement_vs_selfish_pct"),
            };
            let paper_pct = paper
                .as_ref()
                .zip(key)
                .and_then(|(row, key)| row.get(key).filter(|v| !v.is_empty()).cloned());
            let _ = writeln!(
                out,
                "  {k:<36} {v:>6.2}%{}",
                paper_pct.map(|p| format!("   paper: {p}%")).unwrap_or_default()
            );
        }
        let ms: Vec<String> = c
            .runs
            .iter()
            .map(|r| {
                format!(
                    "{} {:.0}/{:.1}",
                    r.name(),
                    c.policies[r.name()].mean_step_ms,
                    c.policies[r.name()].median_step_ms
                )
            })
            .collect();
        let _ = writeln!(out, "  step time ms (mean/median): {}", ms.join(", "));
    }
    let _ = writeln!(out, "\nwall time {} ; results in {}", duration(report.wall_s), args.out.display());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn confidence_interval_of_known_data() {
        let (m, ci) = mean_ci(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        // sample sd = 1.290994, / sqrt(4) = 0.645497, * 1.96
        assert!((ci - 1.265174).abs() < 1e-5, "{ci}");
        assert!(mean_ci(&[5.0]).1.is_nan());
    }

    #[test]
    fn paper_rows_are_found_by_robot_set() {
        let row =
            paper_row("restaurant", &["server".into(), "cook".into(), "cleaner".into()], false).unwrap();
        assert_eq!(row["myopic"], "873");
        assert_eq!(row["courteous"], "721");
        let row = paper_row("restaurant", &["cleaner".into(), "cook".into()], false).unwrap();
        assert_eq!(row["selfish"], "901");
        assert!(paper_row("restaurant", &["nobody".into()], false).is_none());
        assert_eq!(paper_row("restaurant", &[], true).unwrap()["improvement_vs_myopic_pct"], "31.4");
        assert_eq!(
            paper_row("home", &["kitchen".into(), "living".into()], false).unwrap()
                ["improvement_vs_selfish_pct"],
            "4.03"
        );
    }
}
