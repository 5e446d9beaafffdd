//! `courtesy bench`: the paper's experiments (`courtesy_core::run::experiment`) on the command
//! line: which rows, how many sequences, where the results go, and the table, JSON, CSV and
//! plots made from them. Each sequence is one JSON line in `--out`, written as soon as it
//! finishes ([`crate::results_file`]), so an interrupted run resumes where it stopped.

use crate::load::Failure;
use crate::paper::paper_row;
use crate::plot::{line_chart, Series};
use crate::progress::{duration, Progress};
use crate::results_file::{Header, ResultsFile};
use crate::shard::Shard;
use courtesy_core::focused_sampling::{ImaginedScreen, ProxyExpansions};
use courtesy_core::run::experiment::ProxyProfile;
use courtesy_core::run::experiment::{
    run_setting_sequence, summarise, Arm, ExperimentOptions, SequenceRecord, Setting, SettingSummary,
};
use courtesy_core::run::experiment::{ArmSummary, PhaseProfile};
use courtesy_core::run::statistics::Spread;
use courtesy_core::{EstimatorKind, ProactiveOptions, SamplingOptions, World, WorldKind};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// `restaurant` or `home`.
    #[arg(long, default_value = "restaurant")]
    pub world: WorldKind,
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
    pub estimator: EstimatorKind,
    /// Most proxy tasks per step in focused sampling.
    #[arg(long, default_value_t = SamplingOptions::default().max_proxies)]
    pub max_proxies: usize,
    /// Placements focused sampling proposes per object: the fixtures nearest to where the base
    /// plan leaves it (in the home, besides every fixture a robot's goal names for it).
    #[arg(long, default_value_t = SamplingOptions::default().placements_per_object)]
    pub placements_per_object: usize,
    /// The expansion caps `A,G` of the searches that plan each proxy: weighted A*, then (if A*
    /// stopped at its cap) eager greedy search. Lower caps drop the proxies that need long
    /// searches, which is where most of a step's time goes (docs/results/README.md).
    #[arg(long, default_value_t = ProxyExpansions::default())]
    pub proxy_expansions: ProxyExpansions,
    /// With `--estimator learned`: screen focused sampling's proposals with the estimator, and
    /// plan from the start only those whose future could beat the best candidate (faster,
    /// and on held-out sequences less courteous; docs/results/README.md).
    #[arg(long)]
    pub screen: bool,
    /// Focused sampling at the paper's breadth, screened on imagined states: up to `--pool`
    /// proposals, each applied to the base plan's end by direct edits and scored in one
    /// estimator batch; the best `--plan-best` whose future beats the base plan's are planned
    /// (replaces `--max-proxies`, `--placements-per-object`, `--screen`). With the oracle the
    /// learned models screen, and the oracle judges what was planned.
    #[arg(long)]
    pub imagine: bool,
    /// With `--imagine`: most proposals imagined per step.
    #[arg(long, default_value_t = ImaginedScreen::default().pool, requires = "imagine")]
    pub pool: usize,
    /// With `--imagine`: most proposals planned per step.
    #[arg(long, default_value_t = ImaginedScreen::default().plan_best, requires = "imagine")]
    pub plan_best: usize,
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
    /// Worker threads (default: one per core), each running whole sequences.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Threads that plan one step's proxies and the oracle's task plans at once, besides
    /// `--threads` (default 1: the sequences already keep every core busy). The results are
    /// the same for any count; a step's wall time is what changes (with `--threads 1`).
    #[arg(long, default_value_t = 1, value_parser = crate::step_threads::parse)]
    pub step_threads: usize,
    /// Run only shard K of N of the sequences (K from 1): those whose seed minus `--seed` is
    /// K-1 modulo N, into `<out>/<world>-<row>.shard-K-of-N.jsonl` (resumed like an unsharded
    /// run). Join the shards with `--merge`.
    #[arg(long, conflicts_with = "merge")]
    pub shard: Option<Shard>,
    /// Run nothing: join the shard files of these settings found in these folders into the
    /// report, CSV, JSON, plots and results file an unsharded run writes to `--out`. A shard
    /// of other settings, a missing, doubled or unfinished shard, or overlapping shards are
    /// refused, by file and field.
    #[arg(long, num_args = 1.., value_name = "DIR", conflicts_with = "fresh")]
    pub merge: Vec<PathBuf>,
    /// Also write the run's figures as a flat JSON object for Downward Lab's parsers
    /// (docs/cli.md, experiments/README.md): coverage, error, and per row and policy the
    /// sequences' summed and mean costs, help calls and failed tasks.
    #[arg(long)]
    pub properties: Option<PathBuf>,
}

/// An arm's colour in the plots.
fn colour(arm: Arm) -> &'static str {
    match arm {
        Arm::Myopic => "#d62728",
        Arm::Selfish => "#ff7f0e",
        Arm::Courteous => "#1f77b4",
        Arm::CourteousIdleHelper => "#7f7f7f",
        Arm::CourteousProactive => "#2ca02c",
    }
}

/// One row of the report: our figures and, where it reports them, the paper's.
#[derive(Debug, Clone, Serialize)]
struct Row {
    #[serde(flatten)]
    summary: SettingSummary,
    /// The paper's figures for the same robots, if it reports them.
    #[serde(skip_serializing_if = "Option::is_none")]
    paper: Option<BTreeMap<String, String>>,
    #[serde(skip)]
    setting: Setting,
}

/// The whole run.
#[derive(Debug, Clone, Serialize)]
struct Report {
    world: String,
    seed: u64,
    estimator: EstimatorKind,
    /// How focused sampling proposed candidates, for people (`focused`, or imagined sampling's
    /// breadth and, for the oracle, who screened; the proxies' caps when not the default).
    sampling: String,
    configs: Vec<Row>,
    /// The shard this run ran (`--shard`); absent from a whole or merged run's report.
    #[serde(skip_serializing_if = "Option::is_none")]
    shard: Option<String>,
    wall_s: f64,
}

/// Runs `bench`.
pub fn run(args: &BenchArgs) -> Result<(String, i32), Failure> {
    let kind = args.world;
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
    if args.imagine && (args.pool == 0 || args.plan_best == 0) {
        return Err(Failure::input("--pool and --plan-best must be at least 1".into()));
    }
    if args.imagine && args.screen {
        return Err(Failure::input("--imagine and --screen are two ways to screen: pick one".into()));
    }
    if args.screen && args.estimator != EstimatorKind::Learned {
        return Err(Failure::input(format!(
            "--screen asks the estimator of every proposal, which only the learned one answers in \
             a millisecond: use --estimator learned (not {})",
            args.estimator.name()
        )));
    }
    let settings = settings(args, &World::generate(kind, args.seed))?;
    let sequences = args.sequences.unwrap_or(match kind {
        WorldKind::Restaurant => 200,
        WorldKind::Home => 100,
    });
    seed_end(args.seed, sequences)?;
    if let Some(shard) = args.shard {
        if shard.share_of(sequences as u64) == 0 {
            return Err(Failure::input(format!(
                "--shard {shard}: {sequences} sequences give shard {shard} none; cut them into at most {sequences} shards"
            )));
        }
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| Failure::input(format!("cannot create `{}`: {e}", args.out.display())))?;
    for (option, path) in [("--json", &args.json), ("--csv", &args.csv), ("--properties", &args.properties)] {
        if let Some(path) = path {
            crate::load::check_output(option, path)?;
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| Failure::input(format!("cannot start worker threads: {e}")))?;
    let clock = Instant::now();
    let mut rows = Vec::new();
    let mut totals = Vec::new();
    for setting in &settings {
        let records = if args.merge.is_empty() {
            pool.install(|| run_setting(args, setting, sequences))?
        } else {
            merge_setting(args, setting, sequences)?
        };
        write_plot(args, kind, setting, &records)?;
        let paper = paper_row(kind.name(), &setting.tasked, args.proactive);
        rows.push(Row { summary: summarise(setting, &records), paper, setting: setting.clone() });
        totals.push(crate::properties::RowTotals::of(setting, &records));
    }
    let report = Report {
        world: kind.name().to_string(),
        seed: args.seed,
        estimator: args.estimator,
        sampling: sampling_label(args),
        configs: rows,
        shard: args.shard.map(|s| s.to_string()),
        wall_s: clock.elapsed().as_secs_f64(),
    };
    write_outputs(args, &report)?;
    if let Some(path) = &args.properties {
        let value = crate::properties::bench(
            &report.world,
            report.estimator,
            &report.sampling,
            args.seed,
            report.shard.as_deref(),
            report.wall_s,
            &totals,
        );
        crate::properties::write(path, &value)?;
    }
    Ok((table(&report, args), 0))
}

fn settings(args: &BenchArgs, world: &World) -> Result<Vec<Setting>, Failure> {
    if args.table2 {
        return Ok(Setting::table2());
    }
    if args.proactive {
        return Ok(vec![Setting::proactive()]);
    }
    let robots = if args.robots.is_empty() { world.robot_ids() } else { args.robots.clone() };
    check_robots(world, &robots)?;
    Ok(vec![Setting::robots(&robots)])
}

/// Every robot exists and none is named twice (a robot twice would draw twice the tasks and
/// count its anticipatory cost twice).
pub fn check_robots(world: &World, robots: &[String]) -> Result<(), Failure> {
    for (i, r) in robots.iter().enumerate() {
        if r.is_empty() {
            return Err(Failure::input(format!(
                "--robots {}: an empty robot name (two commas, or one at an end)",
                robots.join(",")
            )));
        }
        world.robot(r).map_err(|e| Failure::input(e.to_string()))?;
        if robots[..i].contains(r) {
            return Err(Failure::input(format!("robot `{r}` is named twice in --robots")));
        }
    }
    Ok(())
}

fn options(args: &BenchArgs) -> ExperimentOptions {
    ExperimentOptions {
        tasks_per_robot: args.tasks_per_robot,
        estimator: args.estimator,
        sampling: SamplingOptions {
            max_proxies: args.max_proxies,
            placements_per_object: args.placements_per_object,
            screen: args.screen,
            imagine: imagine(args),
            proxy_expansions: args.proxy_expansions,
            workers: crate::step_threads::step_workers(args.step_threads),
            ..SamplingOptions::default()
        },
        proactive: ProactiveOptions { iterations: args.anneal_iterations, ..ProactiveOptions::default() },
    }
}

fn header(args: &BenchArgs, setting: &Setting) -> Header {
    Header {
        world: args.world.name().into(),
        config: setting.name.clone(),
        present: setting.present.clone(),
        tasked: setting.tasked.clone(),
        runs: setting.arms.iter().map(|r| r.name().to_string()).collect(),
        tasks_per_robot: args.tasks_per_robot,
        seed: args.seed,
        estimator: args.estimator,
        max_proxies: args.max_proxies,
        placements_per_object: args.placements_per_object,
        anneal_iterations: if setting.is_proactive() { args.anneal_iterations } else { 0 },
        screen: args.screen,
        imagine: imagine(args),
        proxy_expansions: args.proxy_expansions,
        shard: args.shard,
    }
}

fn imagine(args: &BenchArgs) -> Option<ImaginedScreen> {
    args.imagine.then_some(ImaginedScreen { pool: args.pool, plan_best: args.plan_best })
}

/// The setting's sequences `seed..seed + sequences`: those already in its results file, the
/// others run (in parallel) and appended.
fn run_setting(
    args: &BenchArgs,
    setting: &Setting,
    sequences: usize,
) -> Result<Vec<SequenceRecord>, Failure> {
    let stem = results_stem(args, setting);
    let path = match args.shard {
        Some(shard) => args.out.join(format!("{stem}.{}.jsonl", shard.file_tag())),
        None => args.out.join(format!("{stem}.jsonl")),
    };
    let file = ResultsFile::open(&path, &header(args, setting), args.fresh)?;
    let end = seed_end(args.seed, sequences)?;
    let ours = |seed: u64| args.shard.is_none_or(|s| s.holds(seed - args.seed));
    let mut done: Vec<SequenceRecord> =
        file.done.iter().filter(|r| (args.seed..end).contains(&r.seed) && ours(r.seed)).cloned().collect();
    let todo: Vec<u64> =
        (args.seed..end).filter(|&s| ours(s) && done.binary_search_by_key(&s, |r| r.seed).is_err()).collect();
    let options = options(args);
    let label = match args.shard {
        Some(shard) => format!("{} shard {shard}", setting.name),
        None => setting.name.clone(),
    };
    let progress = Progress::new(&label, done.len() + todo.len(), done.len());
    let fresh: Vec<Result<SequenceRecord, Failure>> = todo
        .par_iter()
        .map(|&seed| {
            let record = run_setting_sequence(args.world, setting, &options, seed)
                .map_err(|e| Failure::input(format!("sequence {seed}: {e}")))?;
            file.append(&record)?;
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

/// The results file's name without `.jsonl` (and without a shard's tag).
fn results_stem(args: &BenchArgs, setting: &Setting) -> String {
    format!("{}-{}", args.world.name(), setting.name)
}

/// `--merge`: the setting's sequences from the shards' files, written to `--out` as the
/// results file an unsharded run would have left there.
fn merge_setting(
    args: &BenchArgs,
    setting: &Setting,
    sequences: usize,
) -> Result<Vec<SequenceRecord>, Failure> {
    let stem = results_stem(args, setting);
    let seeds = args.seed..seed_end(args.seed, sequences)?;
    let header = header(args, setting);
    let records = crate::merge::merged_records(&args.merge, &stem, &header, seeds)?;
    let file = ResultsFile::open(&args.out.join(format!("{stem}.jsonl")), &header, true)?;
    for r in &records {
        file.append(r)?;
    }
    Ok(records)
}

/// The first seed after `sequences` sequences from `seed`.
fn seed_end(seed: u64, sequences: usize) -> Result<u64, Failure> {
    seed.checked_add(sequences as u64)
        .ok_or_else(|| Failure::input(format!("--seed {seed} plus {sequences} sequences overflows")))
}

fn write_plot(
    args: &BenchArgs,
    kind: WorldKind,
    config: &Setting,
    records: &[SequenceRecord],
) -> Result<(), Failure> {
    let series: Vec<Series<'_>> = config
        .arms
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
            Series { label: run.name(), colour: colour(run), values }
        })
        .collect();
    let title =
        format!("{} {}: mean cost per task over {} sequences", kind.name(), config.name, records.len());
    let svg = line_chart(&title, "mean task cost [s]", &series);
    let path = args.out.join(format!("{}-{}.svg", kind.name(), config.name));
    std::fs::write(&path, svg).map_err(|e| Failure::input(format!("cannot write `{}`: {e}", path.display())))
}

fn write_outputs(args: &BenchArgs, report: &Report) -> Result<(), Failure> {
    let json = serde_json::to_string_pretty(report).expect("json") + "\n";
    let stem = if args.table2 {
        "table2".to_string()
    } else if args.proactive {
        "proactive".into()
    } else {
        args.world.name().to_string()
    };
    let mut csv = String::from("world,robots,policy,sequences,mean_total_cost,ci95,mean_help_calls,failed_tasks,unsolvable_tasks,failure_cost_pct,mean_cost_without_failures,zero_cost_tasks_pct,mean_step_ms,median_step_ms\n");
    for c in &report.configs {
        for (name, p) in &c.summary.policies {
            let _ = writeln!(
                csv,
                "{},{},{name},{},{:.2},{:.2},{:.3},{},{},{:.2},{:.2},{:.2},{:.2},{:.2}",
                report.world,
                c.setting.name,
                c.summary.sequences,
                p.mean_total_cost,
                p.ci95,
                p.mean_help_calls,
                p.failed_tasks,
                p.unsolvable_tasks,
                p.failure_cost_pct,
                p.mean_cost_without_failures,
                p.zero_cost_tasks_pct,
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

/// Where an arm's steps that chose among candidates spent their time, per phase, and what
/// focused sampling did with its proxies.
fn phase_line(arm: &str, p: &PhaseProfile) -> String {
    let f = |s: &Spread| format!("{:.1}/{:.1}/{:.1}/{:.1}", s.mean, s.median, s.p95, s.max);
    let x = &p.proxies;
    format!(
        "{arm} step phases, ms mean/median/p95/max over {} steps: base plan {}, sampling {}, estimation {}, choice {}; whole step {}\n    \
         proxies per step: {:.1} proposed, {}{:.1} planned, {:.1} solved, {:.1} kept{}; states expanded per solved proxy {:.0}, per unsolved {:.0}; {:.0} evaluations per step",
        p.steps,
        f(&p.base_plan),
        f(&p.sampling),
        f(&p.estimation),
        f(&p.choice),
        f(&p.total),
        x.proposed,
        needing_help(x),
        x.planned,
        x.solved,
        x.accepted,
        screening(x),
        x.expanded_per_solved,
        x.expanded_per_failed,
        x.evaluated,
    )
}

/// How the candidates were proposed: the narrow focused sampling, or imagined sampling (the
/// oracle's screened by the learned models, which alone answer a pool a step in milliseconds).
fn sampling_label(args: &BenchArgs) -> String {
    let mut details = Vec::new();
    if args.imagine {
        details.push(format!("pool {}, best {} planned", args.pool, args.plan_best));
        if args.estimator != EstimatorKind::Learned {
            details.push("screened by the learned models".to_string());
        }
    }
    if args.proxy_expansions != ProxyExpansions::default() {
        details.push(format!("proxies searched to {} expansions", args.proxy_expansions));
    }
    let name = if args.imagine { "imagined" } else { "focused" };
    if details.is_empty() {
        name.to_string()
    } else {
        format!("{name} ({})", details.join(", "))
    }
}

/// The proxies proven to need more help than the base plan, if any were.
fn needing_help(x: &ProxyProfile) -> String {
    if x.needs_help > 0.0 {
        format!("{:.1} proven to need more help, ", x.needs_help)
    } else {
        String::new()
    }
}

/// What a screen did with the proposals, if one screened them.
fn screening(x: &ProxyProfile) -> String {
    if x.imagined > 0.0 {
        format!(", {:.1} imagined, {:.1} screened in", x.imagined, x.screened_in)
    } else if x.screened_out > 0.0 {
        format!(", {:.1} screened out", x.screened_out)
    } else {
        String::new()
    }
}

/// The table in the paper's layout, with our 95% intervals and help calls, the paper beside.
fn table(report: &Report, args: &BenchArgs) -> String {
    let mut out = String::new();
    let n = report.configs.first().map_or(0, |c| c.summary.sequences);
    let _ = writeln!(
        out,
        "{} world, {} estimator, {} sampling, {n} sequences per row, {}: mean total cost [s] ± 95% CI (mean help calls)",
        report.world,
        report.estimator,
        report.sampling,
        match &report.shard {
            Some(shard) => format!("shard {shard} of seeds {}..", report.seed),
            None => format!("seeds {}..{}", report.seed, report.seed.saturating_add(n as u64)),
        }
    );
    for c in &report.configs {
        let paper = &c.paper;
        let _ = writeln!(out, "\n{} ({} tasks per sequence)", c.setting.name, c.summary.tasks_per_sequence);
        for run in &c.setting.arms {
            let p = &c.summary.policies[run.name()];
            let paper_value = paper.as_ref().and_then(|row| {
                let key = if args.proactive { "courteous" } else { run.name() };
                row.get(key).filter(|v| !v.is_empty() && (!args.proactive || *run == Arm::CourteousProactive))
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
        for (k, v) in &c.summary.improvement_pct {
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
        // One line per measure, each policy's figure in the order of the arms.
        let per_arm = |figure: &dyn Fn(&ArmSummary) -> String| -> String {
            let each = c
                .setting
                .arms
                .iter()
                .map(|r| format!("{} {}", r.name(), figure(&c.summary.policies[r.name()])));
            each.collect::<Vec<_>>().join(", ")
        };
        let _ = writeln!(
            out,
            "  step time ms (mean/median): {}",
            per_arm(&|p| format!("{:.0}/{:.1}", p.mean_step_ms, p.median_step_ms))
        );
        let _ = writeln!(
            out,
            "  failed tasks: {}",
            per_arm(&|p| format!(
                "{} ({} unsolvable, {} at limits; {:.0}% of cost; {:.1} s without)",
                p.failed_tasks,
                p.unsolvable_tasks,
                p.failed_tasks - p.unsolvable_tasks,
                p.failure_cost_pct,
                p.mean_cost_without_failures
            ))
        );
        let _ = writeln!(
            out,
            "  tasks at no cost (goal already held): {}",
            per_arm(&|p| format!("{:.1}%", p.zero_cost_tasks_pct))
        );
        for arm in &c.setting.arms {
            if let Some(profile) = &c.summary.policies[arm.name()].phases {
                let _ = writeln!(out, "  {}", phase_line(arm.name(), profile));
            }
        }
    }
    let _ = writeln!(out, "\nwall time {} ; results in {}", duration(report.wall_s), args.out.display());
    out
}
