//! `courtesy validate`: check a plan file against a domain and problem.

use crate::load::{exit, load, read, Failure};
use courtesy_planner::plan::parse_plan;
use courtesy_planner::validate::{validate, ValidationError};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `validate`.
#[derive(clap::Args, Debug)]
pub struct ValidateArgs {
    /// The domain file.
    #[arg(long)]
    pub domain: PathBuf,
    /// The problem file.
    #[arg(long)]
    pub problem: PathBuf,
    /// The plan file (IPC format).
    #[arg(long)]
    pub plan: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `validate`.
pub fn run(args: &ValidateArgs) -> Result<(String, i32), Failure> {
    let loaded = load(&args.domain, &args.problem)?;
    let src = read(&args.plan)?;
    let steps = parse_plan(&src.name, &src.text).map_err(|e| {
        let mut f = Failure::input(e.to_string());
        f.json["error"]["line"] = json!(e.line);
        f.json["error"]["file"] = json!(e.file);
        f
    })?;
    let (report, text, code) = match validate(&loaded.domain, &loaded.problem, &steps) {
        Ok(cost) => (
            json!({"valid": true, "cost": cost, "steps": steps.len()}),
            format!("valid: {} step(s), cost {cost}\n", steps.len()),
            exit::OK,
        ),
        // Giving up is not a verdict: a limit stopped the check, as a limit stops a search.
        Err(e @ ValidationError::TooMuchWork { .. }) => (
            json!({"valid": null, "error": {"message": e.to_string(), "step": e.step()}}),
            format!("not checked: {e}\n"),
            exit::LIMIT,
        ),
        Err(e) => {
            let step = e.step();
            (
                json!({"valid": false, "error": {"message": e.to_string(), "step": step}}),
                format!("invalid: {e}\n"),
                exit::INVALID_PLAN,
            )
        }
    };
    if args.json {
        return Ok((serde_json::to_string_pretty(&report).expect("json") + "\n", code));
    }
    Ok((text, code))
}
