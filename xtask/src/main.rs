//! Build tasks of the Courtesy web app, run as `cargo xtask <verb>`:
//!
//! - `dist`: builds the page into `dist/` — `index.html`, `style.css`, `worker.js` and the wasm
//!   module with its JS glue under `pkg/` — a complete static site.
//! - `serve [--port N]`: `dist`, then serves `dist/` on 127.0.0.1 and prints the URL.
//! - `e2e [--screenshots DIR]`: `dist`, then drives headless Chromium through ChromeDriver over
//!   a real page load: edits the kitchen, steps tasks, checks the costs shown against the CLI's
//!   for the same scenario (`--cli PATH`: with this `courtesy` binary instead of `cargo run`),
//!   and measures time to interactive and step times.
//!
//! Only `std` and `serde_json`: the machine's Chromium, ChromeDriver and wasm-bindgen do the rest.

mod dist;
mod e2e;
mod serve;
mod webdriver;

use std::path::PathBuf;
use std::process::ExitCode;

/// The workspace root (xtask lives one level below it).
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask is inside the workspace").to_path_buf()
}

const USAGE: &str =
    "usage: cargo xtask dist | serve [--port N] [--no-build] | e2e [--screenshots DIR] [--cli PATH] [--no-build]";

fn flag_value(args: &[String], name: &str) -> Result<Option<String>, String> {
    match args.iter().position(|a| a == name) {
        Some(i) => args.get(i + 1).cloned().map(Some).ok_or_else(|| format!("{name} needs a value")),
        None => Ok(None),
    }
}

fn run(args: &[String]) -> Result<(), String> {
    let verb = args.first().map(String::as_str);
    let rest = args.get(1..).unwrap_or_default();
    let known: &[&str] = match verb {
        Some("dist") => &[],
        Some("serve") => &["--port", "--no-build"],
        Some("e2e") => &["--screenshots", "--cli", "--no-build"],
        _ => return Err(USAGE.into()),
    };
    let mut i = 0;
    while i < rest.len() {
        let a = rest[i].as_str();
        if !known.contains(&a) {
            return Err(format!("unknown option `{a}` for `{}`\n{USAGE}", verb.unwrap_or("")));
        }
        i += if a == "--no-build" { 1 } else { 2 };
    }
    let build = !rest.iter().any(|a| a == "--no-build");
    let root = root();
    let dist = root.join("dist");
    if build {
        dist::build(&root, &dist)?;
    } else if !dist.join("pkg").exists() {
        return Err(format!("{} has no build: run `cargo xtask dist` first", dist.display()));
    }
    match verb {
        Some("serve") => {
            let port = match flag_value(rest, "--port")? {
                Some(p) => {
                    p.parse::<u16>().map_err(|_| format!("--port must be a port number, not `{p}`"))?
                }
                None => 8000,
            };
            serve::serve_forever(&dist, port)
        }
        Some("e2e") => {
            let shots = flag_value(rest, "--screenshots")?
                .map(PathBuf::from)
                .unwrap_or_else(|| root.join("target/e2e"));
            let cli = e2e::Cli { root: root.clone(), binary: flag_value(rest, "--cli")?.map(PathBuf::from) };
            if let Some(exe) = cli.binary.as_ref().filter(|p| !p.is_file()) {
                return Err(format!(
                    "--cli {}: no such file (build it with `cargo build -p courtesy`)",
                    exe.display()
                ));
            }
            e2e::run(&cli, &dist, &shots)
        }
        _ => Ok(()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
