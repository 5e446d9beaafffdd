//! Build tasks of the Courtesy web app, run as `cargo xtask <verb>`:
//!
//! - `dist`: builds the page into `dist/` — `index.html`, `style.css`, `worker.js` and the wasm
//!   module with its JS glue under `pkg/` — a complete static site.
//! - `serve [--port N]`: `dist`, then serves `dist/` on 127.0.0.1 and prints the URL.
//! - `e2e [--screenshots DIR]`: `dist`, then drives headless Chromium through ChromeDriver over
//!   a real page load: edits the kitchen, steps tasks, checks the costs shown against the CLI's
//!   for the same scenario (`--cli PATH`: with this `courtesy` binary instead of `cargo run`),
//!   and measures time to interactive and step times.
//! - `loads DIR [DIR ...] [--rounds N] [--steps N] [--latency MS] [--out FILE]`: the page's load timings from fresh
//!   browsers, built sites side by side (see [`loads`]).
//!
//! `std`, `serde_json` and `clap`: the machine's Chromium, ChromeDriver and wasm-bindgen do the rest.

mod dist;
mod e2e;
mod e2e_playground;
mod loads;
mod serve;
mod webdriver;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// The workspace root (xtask lives one level below it).
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask is inside the workspace").to_path_buf()
}

/// Build tasks of the Courtesy web app.
#[derive(Parser, Debug)]
#[command(name = "cargo xtask")]
struct Args {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand, Debug)]
enum Task {
    /// Build the page into `dist/`: a complete static site.
    Dist,
    /// Build, then serve `dist/` on 127.0.0.1 and print the URL.
    Serve {
        /// The port.
        #[arg(long, default_value_t = 8000)]
        port: u16,
        /// Serve the `dist/` already built.
        #[arg(long)]
        no_build: bool,
    },
    /// Build, then drive headless Chromium through ChromeDriver over a real page load.
    E2e {
        /// Where the screenshots and report go (default: target/e2e).
        #[arg(long)]
        screenshots: Option<PathBuf>,
        /// The `courtesy` binary to compare with (default: `cargo run`).
        #[arg(long)]
        cli: Option<PathBuf>,
        /// Test the `dist/` already built.
        #[arg(long)]
        no_build: bool,
    },
    /// Load built sites (`cargo xtask dist` outputs) in fresh headless browsers, alternating,
    /// and print each one's load timings: medians, ranges and ratios to the first.
    Loads {
        /// The built sites, e.g. `dist` and a copy of an earlier build.
        #[arg(required = true)]
        sites: Vec<PathBuf>,
        /// How many times each site is loaded.
        #[arg(long, default_value_t = 10)]
        rounds: usize,
        /// After each load, run this many random steps of the default restaurant and time
        /// their courteous planning.
        #[arg(long, default_value_t = 0)]
        steps: usize,
        /// Also write every load's marks here, as JSON.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Hold back every answer of the sites' servers this many milliseconds, as a distant
        /// host's round trip would (0: the local server as it is).
        #[arg(long, default_value_t = 0)]
        latency: u64,
    },
}

fn run(task: Task) -> Result<(), String> {
    if let Task::Loads { sites, rounds, steps, out, latency } = &task {
        let report = loads::run(sites, *rounds, *steps, std::time::Duration::from_millis(*latency))?;
        if let Some(out) = out {
            let text = serde_json::to_string_pretty(&report).expect("json") + "\n";
            std::fs::write(out, text).map_err(|e| format!("{}: {e}", out.display()))?;
        }
        return Ok(());
    }
    let no_build = matches!(task, Task::Serve { no_build: true, .. } | Task::E2e { no_build: true, .. });
    let root = root();
    let dist = root.join("dist");
    if !no_build {
        dist::build(&root, &dist)?;
    } else if !dist.join("pkg").exists() {
        return Err(format!("{} has no build: run `cargo xtask dist` first", dist.display()));
    }
    match task {
        Task::Dist | Task::Loads { .. } => Ok(()),
        Task::Serve { port, .. } => serve::serve_forever(&dist, port),
        Task::E2e { screenshots, cli, .. } => {
            let shots = screenshots.unwrap_or_else(|| root.join("target/e2e"));
            let cli = e2e::Cli { root: root.clone(), binary: cli };
            if let Some(exe) = cli.binary.as_ref().filter(|p| !p.is_file()) {
                return Err(format!(
                    "--cli {}: no such file (build it with `cargo build -p courtesy`)",
                    exe.display()
                ));
            }
            e2e::run(&cli, &dist, &shots)
        }
    }
}

fn main() -> ExitCode {
    match run(Args::parse().task) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
