//! # courtesy (command line)
//!
//! The native front end of Courtesy's planner core: solve PDDL tasks (`plan`), check plans
//! (`validate`), benchmark the planner against reference figures (`bench-planner`), draw
//! worlds (`world`), run persistent task sequences in them (`simulate`) and run the paper's
//! experiments (`bench`).

mod bench_cmd;
mod bench_planner;
mod datagen_cmd;
mod load;
mod merge;
mod model_cmd;
mod paper;
mod plan_cmd;
mod plot;
mod progress;
mod properties;
mod results_file;
mod shard;
mod simulate_cmd;
mod step_threads;
mod validate_cmd;
mod world_cmd;

use clap::{Parser, Subcommand};
use courtesy_planner::{Algorithm, HeuristicKind, SearchOptions};
use std::io::Write as _;
use std::process::ExitCode;
use std::time::Duration;

// glibc's allocator took a quarter of a second to free a large grounded task after a time-out,
// past `--time-limit`; mimalloc frees it at once (and plans the IPC suite as fast).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const EXIT_CODES: &str = "Exit codes: 0 solved (plan) or valid (validate); 1 input error (unreadable \
file, PDDL error with file:line:column, bad option); 2 the task is unsolvable; 3 a limit was reached \
(expansions, states, memory, time; for validate, its bound on quantifier work); 4 the plan is invalid.";

/// Courteous anticipatory task planning: the planner core on the command line.
#[derive(Parser, Debug)]
#[command(name = "courtesy", version, about, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Solve a PDDL task and print the plan in IPC format.
    #[command(after_help = EXIT_CODES)]
    Plan(plan_cmd::PlanArgs),
    /// Check a plan against a PDDL domain and problem (lifted semantics, independent of grounding).
    #[command(after_help = EXIT_CODES)]
    Validate(validate_cmd::ValidateArgs),
    /// Time parsing, grounding and search on a suite of IPC instances, against reference figures.
    BenchPlanner(bench_planner::BenchArgs),
    /// Draw a world (restaurant or home) from a seed: describe it, picture it as SVG, export a
    /// task as PDDL for any planner.
    World(world_cmd::WorldArgs),
    /// Run a persistent task sequence in a world and print each task's cost.
    Simulate(simulate_cmd::SimulateArgs),
    /// The paper's experiments: myopic vs selfish vs courteous planning on the same sequences
    /// (Table II with --table2, the home with --world home), or the proactive helper.
    Bench(bench_cmd::BenchArgs),
    /// Training data for a robot's learned estimator: scene graphs of states labelled with the
    /// oracle's anticipatory cost, as safetensors.
    Datagen(datagen_cmd::DatagenArgs),
    /// Check a learned estimator's ONNX file as the planner will run it (tract): its metadata,
    /// parity with PyTorch on its fixture, and optionally its throughput.
    Model(model_cmd::ModelArgs),
}

/// Search options shared by commands that plan.
#[derive(clap::Args, Debug, Clone)]
pub struct SearchArgs {
    /// Search algorithm: astar, gbfs (eager greedy) or lazy-gbfs.
    #[arg(long, default_value = "astar")]
    pub search: Algorithm,
    /// Heuristic: ff, add, max or blind. A* with ff is the paper's "ff-astar".
    #[arg(long, default_value = "ff")]
    pub heuristic: HeuristicKind,
    /// Give up after this many expansions (at least 1).
    #[arg(long, default_value_t = courtesy_planner::search::ONE_TASK_MAX_EXPANSIONS, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_expansions: u64,
    /// Refuse to ground more than this many reachable action instances (operators): an action
    /// with many parameters over many objects would otherwise fill the memory.
    #[arg(long, default_value_t = courtesy_planner::DEFAULT_MAX_INSTANCES, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub max_operators: usize,
    /// Give up once the search's states take this many MiB (a task of many facts has large
    /// states).
    #[arg(long, default_value_t = courtesy_planner::search::DEFAULT_MAX_MEMORY >> 20, value_parser = clap::value_parser!(u64).range(1..=1 << 24))]
    pub max_memory_mb: u64,
    /// Give up after this many seconds (for `plan`: reading, grounding and search together).
    #[arg(long, default_value_t = courtesy_planner::search::ONE_TASK_TIME_LIMIT_S, value_parser = parse_seconds)]
    pub time_limit: f64,
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x > 0.0 && x < 1e9 => Ok(x),
        _ => Err(format!("`{s}` is not a number of seconds above 0 and below 1e9")),
    }
}

impl SearchArgs {
    /// As library options.
    pub fn options(&self) -> SearchOptions {
        SearchOptions {
            algorithm: self.search,
            heuristic: self.heuristic,
            max_expansions: self.max_expansions,
            time_limit: Some(Duration::from_secs_f64(self.time_limit)),
            max_memory: self.max_memory_mb << 20,
            ..SearchOptions::default()
        }
    }

    /// Grounding's bounds, giving up at `deadline` if there is one.
    pub fn ground_limits(&self, deadline: Option<std::time::Instant>) -> courtesy_planner::GroundLimits {
        courtesy_planner::GroundLimits::instances(self.max_operators).until(deadline)
    }
}

fn main() -> ExitCode {
    // A usage error (an unknown option, a bad value, an unknown policy or estimator) is an input
    // error, exit 1 as documented, not clap's own 2, which here means "unsolvable".
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() {
                load::exit::INPUT as u8
            } else {
                load::exit::OK as u8
            });
        }
    };
    let json = matches!(&cli.command, Command::Plan(a) if a.json)
        || matches!(&cli.command, Command::Validate(a) if a.json);
    let result = match &cli.command {
        Command::Plan(a) => plan_cmd::run(a),
        Command::Validate(a) => validate_cmd::run(a),
        Command::BenchPlanner(a) => bench_planner::run(a),
        Command::World(a) => world_cmd::run(a),
        Command::Simulate(a) => simulate_cmd::run(a),
        Command::Bench(a) => bench_cmd::run(a),
        Command::Datagen(a) => datagen_cmd::run(a),
        Command::Model(a) => model_cmd::run(a),
    };
    // A run that failed before it had figures still tells Downward Lab's parser why.
    if let Err(f) = &result {
        let asked = match &cli.command {
            Command::Plan(a) => a.properties.as_ref().map(|p| ("plan", p)),
            Command::Simulate(a) => a.properties.as_ref().map(|p| ("simulate", p)),
            Command::Bench(a) => a.properties.as_ref().map(|p| ("bench", p)),
            _ => None,
        };
        if let Some((command, path)) = asked {
            let _ = properties::write(path, &properties::of_failure(command, f));
        }
    }
    let (stdout, code, stderr) = match result {
        Ok((out, code)) => (out, code, String::new()),
        Err(f) => {
            let out = if json {
                serde_json::to_string_pretty(&f.json).expect("json") + "\n"
            } else {
                String::new()
            };
            let mut message = f.message;
            if !message.ends_with('\n') {
                message.push('\n');
            }
            (out, f.code, message)
        }
    };
    let _ = std::io::stderr().write_all(stderr.as_bytes());
    ExitCode::from(emit(&stdout, code) as u8)
}

/// Writes the command's output; the exit code to end with. A reader that closed the pipe
/// early (`courtesy plan ... | head -1`) wanted no more: that ends quietly with the command's
/// own code. Any other failure to write (a full disk) is an input error, said on stderr.
fn emit(out: &str, code: i32) -> i32 {
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(out.as_bytes()).and_then(|()| stdout.flush()) {
        Ok(()) => code,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => code,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "cannot write the output: {e}");
            load::exit::INPUT
        }
    }
}
