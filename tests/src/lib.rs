//! Shared helpers for the cross-crate scenarios in this folder: where the fixtures are, and how
//! to load a domain/problem pair from them.

use courtesy_pddl::{parse_domain, parse_problem, Domain, Problem, Source};
use std::path::{Path, PathBuf};

/// This folder (`tests/` at the top of the workspace).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Reads a file, panicking with its path: fixtures are part of the repository.
pub fn read(path: &Path) -> Source {
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    Source::new(path.display().to_string(), text)
}

/// Parses a domain and problem that are known to be correct.
pub fn load(domain: &Path, problem: &Path) -> (Domain, Problem) {
    let d = parse_domain(&read(domain)).unwrap_or_else(|e| panic!("{}", e.render()));
    let p = parse_problem(&read(problem), &d).unwrap_or_else(|e| panic!("{}", e.render()));
    (d, p)
}

/// One IPC instance of `ipc/instances.csv`, with its reference optimal cost.
#[derive(Debug, Clone)]
pub struct IpcInstance {
    /// Domain folder name.
    pub domain: String,
    /// Problem name.
    pub problem: String,
    /// Path of the domain file.
    pub domain_file: PathBuf,
    /// Path of the problem file.
    pub problem_file: PathBuf,
    /// Fast Downward's optimal cost.
    pub optimal_cost: u64,
}

/// The IPC instances with their optimal costs.
pub fn ipc_instances() -> Vec<IpcInstance> {
    let dir = root().join("ipc");
    let csv = |name: &str| {
        let text = std::fs::read_to_string(dir.join(name)).expect("ipc csv");
        text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>()).collect::<Vec<_>>()
    };
    let results = csv("results.csv");
    csv("instances.csv")
        .into_iter()
        .map(|row| {
            let optimal = results
                .iter()
                .find(|r| r[0] == row[0] && r[1] == row[1])
                .and_then(|r| r[2].parse().ok())
                .unwrap_or_else(|| panic!("no optimal cost for {}/{}", row[0], row[1]));
            IpcInstance {
                domain_file: dir.join(&row[0]).join(&row[2]),
                problem_file: dir.join(&row[0]).join(&row[3]),
                domain: row[0].clone(),
                problem: row[1].clone(),
                optimal_cost: optimal,
            }
        })
        .collect()
}
