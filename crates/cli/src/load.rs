//! Reading PDDL files from disk into checked ASTs, with errors a person can act on.

use courtesy_pddl::{self as pddl, PddlError, Source};
use serde_json::json;
use std::path::Path;
use std::time::Instant;

/// A failure of the command, with its exit code and the JSON form `--json` prints.
#[derive(Debug)]
pub struct Failure {
    /// Process exit code.
    pub code: i32,
    /// For people (stderr).
    pub message: String,
    /// For machines (`--json`).
    pub json: serde_json::Value,
}

/// Exit codes, as documented in `--help` and the README.
pub mod exit {
    /// Solved, or the plan is valid.
    pub const OK: i32 = 0;
    /// Bad input: unreadable file, PDDL error, bad option value.
    pub const INPUT: i32 = 1;
    /// The task has no plan.
    pub const UNSOLVABLE: i32 = 2;
    /// A node or time limit stopped the search.
    pub const LIMIT: i32 = 3;
    /// The plan is not valid.
    pub const INVALID_PLAN: i32 = 4;
}

/// Checks, before any work, that `path` (given as `option`) can be written: its folder exists
/// and it is not a folder itself. A long run should not fail only at its end.
pub fn check_output(option: &str, path: &Path) -> Result<(), Failure> {
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !folder.is_dir() {
        return Err(Failure::input(format!(
            "{option} {}: the folder `{}` does not exist",
            path.display(),
            folder.display()
        )));
    }
    if path.is_dir() {
        return Err(Failure::input(format!("{option} {}: is a folder, not a file", path.display())));
    }
    Ok(())
}

impl Failure {
    /// An input error.
    pub fn input(message: String) -> Failure {
        Failure {
            code: exit::INPUT,
            json: json!({ "solved": false, "error": { "message": message } }),
            message,
        }
    }

    fn pddl(e: &PddlError) -> Failure {
        Failure {
            code: exit::INPUT,
            message: e.render(),
            json: json!({ "solved": false, "error": {
                "message": e.message, "file": e.file, "line": e.line, "column": e.column, "text": e.text,
            }}),
        }
    }
}

/// Reads a file, naming it in the error.
pub fn read(path: &Path) -> Result<Source, Failure> {
    let cannot = |e: std::io::Error| Failure::input(format!("cannot read `{}`: {e}", path.display()));
    let meta = std::fs::metadata(path).map_err(cannot)?;
    // A pipe (`--plan /dev/stdin`) is read like a file; a device such as `/dev/zero` never ends.
    #[cfg(unix)]
    let readable = meta.is_file() || std::os::unix::fs::FileTypeExt::is_fifo(&meta.file_type());
    #[cfg(not(unix))]
    let readable = meta.is_file();
    if !readable {
        return Err(Failure::input(format!("`{}` is not a file", path.display())));
    }
    let mut text = Vec::new();
    let file = std::fs::File::open(path).map_err(cannot)?;
    std::io::Read::read_to_end(&mut std::io::Read::take(file, MAX_INPUT_BYTES + 1), &mut text)
        .map_err(cannot)?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(Failure::input(format!(
            "`{}` is larger than {} MiB, more than any task or plan this planner can ground or check",
            path.display(),
            MAX_INPUT_BYTES >> 20
        )));
    }
    let text = String::from_utf8(text).map_err(|e| {
        Failure::input(format!(
            "`{}` is not UTF-8 text (byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })?;
    Ok(Source::new(path.display().to_string(), text))
}

/// The largest input file read: a PDDL file this big would ground past any bound anyway.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// A parsed domain and problem, and how long parsing took.
pub struct Loaded {
    /// The domain.
    pub domain: pddl::Domain,
    /// The problem.
    pub problem: pddl::Problem,
    /// Milliseconds spent parsing and checking both.
    pub parse_ms: f64,
}

/// Reads and checks a domain and a problem file.
pub fn load(domain: &Path, problem: &Path) -> Result<Loaded, Failure> {
    let (ds, ps) = (read(domain)?, read(problem)?);
    let start = Instant::now();
    let d = pddl::parse_domain(&ds).map_err(|e| Failure::pddl(&e))?;
    let p = pddl::parse_problem(&ps, &d).map_err(|e| Failure::pddl(&e))?;
    Ok(Loaded { domain: d, problem: p, parse_ms: start.elapsed().as_secs_f64() * 1e3 })
}
