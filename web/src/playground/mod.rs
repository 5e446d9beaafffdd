//! The PDDL playground: plan any domain and problem pasted into the page, validate a plan
//! against them, and step through a plan fact by fact.
//!
//! Planning is `courtesy plan`'s: the same parser, grounder, search and budget
//! ([`ONE_TASK_MAX_EXPANSIONS`], [`ONE_TASK_TIME_LIMIT_S`]), so the page finds the same plans at
//! the same costs as the CLI for the same search and heuristic. [`handle`] knows nothing of the
//! page: the playground's worker ([`crate::worker::playground_handle`]) posts what it says, and
//! tests call it directly. The worker is its own, so that Stop can end a search by ending the worker.

pub mod examples;
pub mod link;
pub mod page;

use courtesy_pddl::{parse_domain, parse_problem, Domain, PddlError, Problem, Source};
use courtesy_planner::plan::{parse_plan, write_plan};
use courtesy_planner::search::{ONE_TASK_MAX_EXPANSIONS, ONE_TASK_TIME_LIMIT_S};
use courtesy_planner::validate::validate;
use courtesy_planner::{
    Algorithm, GroundError, GroundLimits, Grounded, HeuristicKind, Outcome, Progress, SearchOptions,
    SearchStats, State, Task, DEFAULT_MAX_INSTANCES,
};
use serde::{Deserialize, Serialize};
use std::rc::Rc;
use web_time::{Duration, Instant};

/// Milliseconds between a search's progress reports: the page redraws on each.
const PROGRESS_MS: f64 = 100.0;

/// A domain and a problem, as typed.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct TaskText {
    /// The domain's PDDL.
    pub domain: String,
    /// The problem's PDDL.
    pub problem: String,
}

/// What the page asks of the playground's worker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum PlayRequest {
    /// Plan the task.
    Plan {
        /// The task.
        task: TaskText,
        /// The search.
        algorithm: Algorithm,
        /// Its heuristic.
        heuristic: HeuristicKind,
    },
    /// Check a plan (IPC format) against the task.
    Validate {
        /// The task.
        task: TaskText,
        /// The plan's text.
        plan: String,
    },
}

/// Which text an error is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Which {
    /// The domain.
    Domain,
    /// The problem.
    Problem,
    /// The plan being validated.
    Plan,
}

impl Which {
    /// The file name errors in it are given under (as the CLI names its files).
    pub fn file(self) -> &'static str {
        match self {
            Which::Domain => "domain.pddl",
            Which::Problem => "problem.pddl",
            Which::Plan => "plan",
        }
    }
}

/// An error at a place in one of the texts.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Located {
    /// The text it is in.
    pub which: Which,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// Characters underlined from `column`.
    pub width: usize,
    /// What is wrong.
    pub message: String,
}

impl Located {
    fn pddl(which: Which, e: &PddlError) -> Located {
        Located { which, line: e.line, column: e.column, width: e.width(), message: e.message.clone() }
    }

    /// `file:line:col: message`, as the CLI says it.
    pub fn said(&self) -> String {
        format!("{}:{}:{}: {}", self.which.file(), self.line, self.column, self.message)
    }
}

/// Where a search has got to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Stage {
    /// Instantiating the actions.
    Grounding,
    /// Searching.
    Searching,
}

/// One step of a found plan: its action, cost and what it changes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlannedStep {
    /// `(action arg ...)`.
    pub action: String,
    /// Its cost (1 in a task without costs).
    pub cost: u64,
    /// Facts it makes true that were false.
    pub adds: Vec<String>,
    /// Facts it makes false that were true.
    pub deletes: Vec<String>,
}

/// A found plan and what finding it took.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Planned {
    /// The steps.
    pub steps: Vec<PlannedStep>,
    /// Their total cost.
    pub cost: u64,
    /// The plan in IPC format, as `courtesy plan --out` writes it.
    pub ipc: String,
    /// The facts true initially.
    pub init: Vec<String>,
    /// Ground facts.
    pub facts: usize,
    /// Ground operators.
    pub operators: usize,
    /// The search's counters.
    pub stats: Counters,
    /// Grounding's wall time, milliseconds.
    pub ground_ms: f64,
}

/// A search's counters, as the page shows them.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Counters {
    /// States expanded.
    pub expanded: u64,
    /// Successors generated.
    pub generated: u64,
    /// Wall time, milliseconds.
    pub ms: f64,
}

impl From<&SearchStats> for Counters {
    fn from(s: &SearchStats) -> Counters {
        Counters { expanded: s.expanded, generated: s.generated, ms: s.search_ms }
    }
}

/// What the playground's worker answers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum PlayResponse {
    /// Still working.
    Progress {
        /// On what.
        stage: Stage,
        /// The search's counters so far (zero while grounding).
        counters: Counters,
    },
    /// A plan.
    Planned(Planned),
    /// No plan: the task is unsolvable or a limit was reached first (the reason says which).
    NoPlan {
        /// Why, as the CLI says it.
        reason: String,
        /// The search's counters.
        counters: Counters,
    },
    /// A text does not read.
    Located(Located),
    /// The plan is valid.
    Valid {
        /// Its cost.
        cost: u64,
        /// Its length.
        steps: usize,
    },
    /// The validator gave up before a verdict (quantifiers over too many objects), as
    /// `courtesy validate` gives up: no verdict.
    NotChecked {
        /// Why.
        reason: String,
    },
    /// The plan is not valid.
    Invalid {
        /// The first failing step (from 1), or `None` if the plan ran but missed the goal.
        step: Option<usize>,
        /// Its line in the plan's text.
        line: Option<usize>,
        /// Why.
        reason: String,
    },
    /// Anything else that went wrong (a task too large to ground, say).
    Failed {
        /// What.
        error: String,
    },
}

/// Reads the domain, then the problem against it.
pub fn read(task: &TaskText) -> Result<(Domain, Problem), Located> {
    let domain = parse_domain(&Source::new(Which::Domain.file(), task.domain.as_str()))
        .map_err(|e| Located::pddl(Which::Domain, &e))?;
    let problem = parse_problem(&Source::new(Which::Problem.file(), task.problem.as_str()), &domain)
        .map_err(|e| Located::pddl(Which::Problem, &e))?;
    Ok((domain, problem))
}

/// Answers `request`, telling `post` each response as it is ready (progress first).
pub fn handle(request: PlayRequest, post: Rc<dyn Fn(PlayResponse)>) {
    crate::constructors::run_once();
    let answer = match request {
        PlayRequest::Plan { task, algorithm, heuristic } => plan(&task, algorithm, heuristic, post.clone()),
        PlayRequest::Validate { task, plan } => check(&task, &plan),
    };
    post(answer);
}

/// Plans `task` as `courtesy plan --search algorithm --heuristic heuristic` does.
pub fn plan(
    task: &TaskText,
    algorithm: Algorithm,
    heuristic: HeuristicKind,
    post: Rc<dyn Fn(PlayResponse)>,
) -> PlayResponse {
    // As the CLI's, the time limit covers reading, grounding and search together.
    let deadline = Instant::now() + Duration::from_secs_f64(ONE_TASK_TIME_LIMIT_S);
    let (domain, problem) = match read(task) {
        Ok(t) => t,
        Err(e) => return PlayResponse::Located(e),
    };
    post(PlayResponse::Progress { stage: Stage::Grounding, counters: Counters::default() });
    let clock = Instant::now();
    let limits = GroundLimits::instances(DEFAULT_MAX_INSTANCES).until(Some(deadline));
    let grounded = match Grounded::with_limits(domain, problem, limits) {
        Ok(g) => g,
        Err(e @ GroundError::TimeLimit { .. }) => {
            return PlayResponse::NoPlan { reason: e.to_string(), counters: Counters::default() }
        }
        Err(e) => return PlayResponse::Failed { error: e.to_string() },
    };
    let ground_ms = clock.elapsed().as_secs_f64() * 1e3;
    let (watch, told) = (post.clone(), std::cell::Cell::new(f64::NEG_INFINITY));
    let options = SearchOptions {
        algorithm,
        heuristic,
        max_expansions: ONE_TASK_MAX_EXPANSIONS,
        time_limit: Some(deadline.saturating_duration_since(Instant::now())),
        progress: Some(Progress(Rc::new(move |s: &SearchStats| {
            if s.search_ms - told.get() >= PROGRESS_MS {
                told.set(s.search_ms);
                watch(PlayResponse::Progress { stage: Stage::Searching, counters: s.into() });
            }
        }))),
        ..SearchOptions::default()
    };
    post(PlayResponse::Progress { stage: Stage::Searching, counters: Counters::default() });
    let result = grounded.search(grounded.init(), grounded.goal(), &options);
    let counters = Counters::from(&result.stats);
    let t = grounded.task();
    match result.outcome {
        Outcome::Solved(plan) => {
            let names = plan.names(t);
            PlayResponse::Planned(Planned {
                steps: planned_steps(t, grounded.init(), &plan.ops),
                cost: plan.cost,
                ipc: write_plan(&names, plan.cost, t.has_costs),
                init: t.describe(grounded.init()).into_iter().map(str::to_string).collect(),
                facts: t.num_facts(),
                operators: t.operators.len(),
                stats: counters,
                ground_ms,
            })
        }
        Outcome::Unsolvable => {
            PlayResponse::NoPlan { reason: "the task has no plan (search space exhausted)".into(), counters }
        }
        Outcome::LimitReached(limit) => {
            PlayResponse::NoPlan { reason: format!("{limit} reached before a plan was found"), counters }
        }
    }
}

/// Each step of `ops` from `init`, with the facts it adds and deletes.
fn planned_steps(task: &Task, init: &State, ops: &[courtesy_planner::OpId]) -> Vec<PlannedStep> {
    let mut state = init.clone();
    ops.iter()
        .map(|&o| {
            let op = &task.operators[o as usize];
            let next = op.apply(&state);
            let name = |f: courtesy_planner::FactId| task.facts[f as usize].clone();
            let adds = next.facts().filter(|&f| !state.has(f)).map(name).collect();
            let deletes = state.facts().filter(|&f| !next.has(f)).map(name).collect();
            state = next;
            PlannedStep { action: op.name.clone(), cost: op.cost, adds, deletes }
        })
        .collect()
}

/// Validates `plan` against `task` on the lifted task, as `courtesy validate` does.
pub fn check(task: &TaskText, plan: &str) -> PlayResponse {
    let (domain, problem) = match read(task) {
        Ok(t) => t,
        Err(e) => return PlayResponse::Located(e),
    };
    let steps = match parse_plan(Which::Plan.file(), plan) {
        Ok(s) => s,
        Err(e) => {
            let width = e.text.chars().count().max(1);
            let message = format!("expected `(action arg ...)`, found `{}`", e.text);
            // The error's text is the line trimmed: underline it where it starts.
            let raw = plan.lines().nth(e.line - 1).unwrap_or("");
            let column = raw.chars().take_while(|c| c.is_whitespace()).count() + 1;
            return PlayResponse::Located(Located {
                which: Which::Plan,
                line: e.line,
                column,
                width,
                message,
            });
        }
    };
    match validate(&domain, &problem, &steps) {
        Ok(cost) => PlayResponse::Valid { cost, steps: steps.len() },
        Err(e @ courtesy_planner::validate::ValidationError::TooMuchWork { .. }) => {
            PlayResponse::NotChecked { reason: e.to_string() }
        }
        Err(e) => {
            let step = e.step();
            let line = step.and_then(|s| steps.get(s - 1)).map(|s| s.line);
            PlayResponse::Invalid { step, line, reason: e.to_string() }
        }
    }
}

/// The facts true after the first `k` steps of a plan from `init`, sorted; facts the `k`-th
/// step added are marked `true`.
pub fn state_after(init: &[String], steps: &[PlannedStep], k: usize) -> Vec<(String, bool)> {
    let mut facts: std::collections::BTreeSet<&str> = init.iter().map(String::as_str).collect();
    for s in &steps[..k.min(steps.len())] {
        for d in &s.deletes {
            facts.remove(d.as_str());
        }
        facts.extend(s.adds.iter().map(String::as_str));
    }
    let new: Vec<&str> = k
        .checked_sub(1)
        .and_then(|i| steps.get(i))
        .map_or(Vec::new(), |s| s.adds.iter().map(String::as_str).collect());
    facts.into_iter().map(|f| (f.to_string(), new.contains(&f))).collect()
}

/// The byte range of `text` an error at `line`:`column` covering `width` characters underlines,
/// clamped to the text (an error at its very end underlines nothing).
pub fn span_of(text: &str, line: usize, column: usize, width: usize) -> std::ops::Range<usize> {
    let mut start = text.len();
    let mut offset = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            let body = l.trim_end_matches(['\n', '\r']);
            start = offset + body.char_indices().nth(column.saturating_sub(1)).map_or(body.len(), |(b, _)| b);
            break;
        }
        offset += l.len();
    }
    let rest = &text[start..];
    let end = start
        + rest
            .char_indices()
            .take_while(|&(_, c)| c != '\n')
            .nth(width)
            .map_or_else(|| rest.find('\n').unwrap_or(rest.len()), |(b, _)| b);
    start..end
}

#[cfg(test)]
mod tests;
