//! Focused sampling (Sec. V-A): candidate plans for one task that differ where it matters for
//! the future — where the objects the plan touches end up, and in what state.
//!
//! From the base (myopic) plan we collect the objects it moves or changes; for each we propose
//! other placements — in the home first every fixture some robot's goal names for it (the bin
//! for trash, the fridge for food), then the fixtures nearest to where the plan leaves it — and,
//! where the world has such states, the cleaned or refilled variant; each proposal augments the
//! task's goal ("and the pan on the counter"), and the proxy task is solved on the same
//! grounded task. Plans that miss the original goal or call for more help than the base plan
//! are rejected; candidates are deduplicated by terminal state.
//!
//! With an estimator cheap enough to ask once per proposal ([`screened_sampling`]), each proxy
//! is first solved from where the base plan ends (a short search: most of its goal already
//! holds there), which gives a plan for it at once, the base plan and that suffix; the
//! estimator then screens the proxies by the future those plans leave, and only those whose
//! future could still beat the best candidate get the search from the start that finds a
//! cheaper way to the same place. A proxy's plan costs at least as much as the base plan, so a
//! proxy whose future (plus the base plan's cost) is already no better than the best total is
//! not planned from the start.
//!
//! At the paper's breadth ([`imagined_sampling`], `SamplingOptions::imagine`), the pool is
//! widened to the lab sampler's (nearby untouched objects, every fixture, cleaned-and-placed
//! and refilled-and-placed variants, two objects placed at once: up to 200), each proposal is
//! applied to the base plan's end by direct edits ([`crate::world::edit::apply_to_state`]), the
//! estimator scores all the imagined ends in one batch, and only the best few whose future
//! beats the base plan's are planned.

use crate::error::CoreError;
use crate::planning::{
    help_calls, is_help, operators_without_help, plan_with_effort, plan_with_effort_shared,
    proxy_search_portfolio, Failure, SearchEffort,
};
use crate::workers::StepWorkers;
use crate::world::edit::Edit;
use crate::world::{restaurant, World, WorldKind};
use courtesy_planner::{
    Conjunction, FactId, Goal, Grounded, OpId, PairReachability, Plan, SearchOptions, State,
};
use serde::{Deserialize, Serialize};
use std::cell::{OnceCell, RefCell};
use std::collections::HashSet;
use web_time::{Duration, Instant};

mod imagined;
pub use imagined::{imagined_sampling, ImaginedScreen, NEARBY_WALK};

/// How broad the sampling is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SamplingOptions {
    /// Most proxies proposed per step (those the base plan already satisfies, or that
    /// contradict the goal, are proposed but not solved).
    pub max_proxies: usize,
    /// Placements proposed per object: the fixtures nearest to where the base plan leaves it
    /// (besides, in the home, every fixture a goal names for it).
    pub placements_per_object: usize,
    /// Wall-clock budget for solving proxies; proxies not reached are skipped. None by default:
    /// a clock makes the candidates depend on the machine's speed, and every proxy search is
    /// already bounded by expansions ([`proxy_search_portfolio`]), so the step is bounded too.
    pub time_budget: Option<Duration>,
    /// Whether an estimator cheap enough to ask of every proposal screens them before they are
    /// planned from the start ([`screened_sampling`]). Off by default: measured on held-out
    /// three-robot sequences it makes a learned courteous step 3x faster but halves
    /// courteous planning's saving over myopic (docs/results/README.md).
    pub screen: bool,
    /// Whether an estimator cheap enough to ask of every proposal screens a wide pool of them
    /// on imagined states before any is planned ([`imagined_sampling`]; it then replaces
    /// `max_proxies`, `placements_per_object` and `screen`). Off by default. An estimator that
    /// cannot screen (the oracle alone) samples as without it; `courtesy bench` gives the oracle
    /// the learned models' screen ([`crate::anticipatory_cost::ScreenedBy`]).
    pub imagine: Option<ImaginedScreen>,
    /// The expansion caps of the two searches that plan each proxy, weighted A* and then eager
    /// greedy search ([`proxy_search_portfolio`]). Most of a step's time is spent where a
    /// proxy reaches them: lower caps give fewer candidates and faster steps.
    pub proxy_expansions: ProxyExpansions,
    /// The threads that plan a step's proxies at once (one after another by default, and
    /// always in the browser). The candidates are gathered in the proxies' order, so they are
    /// the same for any number; it is not part of a run's settings.
    #[serde(skip)]
    pub workers: StepWorkers,
}

impl Default for SamplingOptions {
    fn default() -> Self {
        SamplingOptions {
            max_proxies: 12,
            placements_per_object: 4,
            time_budget: None,
            screen: false,
            imagine: None,
            proxy_expansions: ProxyExpansions::default(),
            workers: StepWorkers::default(),
        }
    }
}

impl SamplingOptions {
    /// The searches that plan each proxy: [`proxy_search_portfolio`] under these caps.
    pub fn proxy_portfolio(&self) -> [SearchOptions; 2] {
        let [mut astar, mut greedy] = proxy_search_portfolio();
        astar.max_expansions = self.proxy_expansions.astar;
        greedy.max_expansions = self.proxy_expansions.greedy;
        [astar, greedy]
    }
}

/// The expansion caps of a proxy's two searches ([`SamplingOptions::proxy_expansions`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProxyExpansions {
    /// Weighted A*'s (0: straight to greedy search).
    pub astar: u64,
    /// Eager greedy search's, after A* stopped at its cap.
    pub greedy: u64,
}

impl Default for ProxyExpansions {
    /// Those of [`proxy_search_portfolio`]: the first two stages of a task's searches.
    fn default() -> Self {
        let [astar, greedy] = proxy_search_portfolio();
        ProxyExpansions { astar: astar.max_expansions, greedy: greedy.max_expansions }
    }
}

impl std::str::FromStr for ProxyExpansions {
    type Err = String;
    /// `A,G`: A*'s cap, then greedy search's.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "`{s}` is not two expansion caps `A,G` (weighted A*'s, then greedy search's; e.g. 300,1000)"
            )
        };
        let (a, g) = s.split_once(',').ok_or_else(bad)?;
        let cap = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
        let caps = ProxyExpansions { astar: cap(a)?, greedy: cap(g)? };
        if caps.astar == 0 && caps.greedy == 0 {
            return Err(format!("`{s}`: at least one of the two searches needs expansions"));
        }
        Ok(caps)
    }
}

impl std::fmt::Display for ProxyExpansions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{}", self.astar, self.greedy)
    }
}

/// One candidate plan for the task.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The literals added to the goal, as PDDL (empty for the base plan).
    pub augmentation: Vec<String>,
    /// The plan.
    pub plan: Plan,
    /// Its terminal state.
    pub end: State,
    /// How many `help-*` actions it calls.
    pub help_calls: usize,
}

impl Candidate {
    /// The base plan as the first candidate.
    fn of_base(grounded: &Grounded, start: &State, base: &Plan) -> Candidate {
        let end = base.end_state(grounded.task(), start);
        Candidate {
            augmentation: Vec::new(),
            plan: base.clone(),
            end,
            help_calls: help_calls(grounded, base),
        }
    }
}

/// What one step's focused sampling did with its proxies: how many it proposed, planned,
/// solved and kept, and the search effort, so that a user can see where sampling's time goes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SamplingReport {
    /// Proxies proposed (at most [`SamplingOptions::max_proxies`]; in imagined sampling, at
    /// most [`ImaginedScreen::pool`]).
    pub proposed: u32,
    /// Of those, the ones planned (the rest already held at the base plan's end, or
    /// contradicted the goal); in screened sampling, the searches made, from the base plan's
    /// end and from the start.
    pub planned: u32,
    /// Of those, the ones a search solved.
    pub solved: u32,
    /// Of those, the ones kept as candidates (the rest missed the goal, called more help than
    /// the base plan, or ended where another candidate ends).
    pub accepted: u32,
    /// States expanded by the searches of the proxies that were solved.
    pub expanded_solved: u64,
    /// States expanded by the searches of the proxies that were not.
    pub expanded_failed: u64,
    /// Heuristic evaluations of all proxy searches.
    pub evaluated: u64,
    /// Screened sampling only: proxies given a plan through where the base plan ends (the base
    /// plan and a suffix), and kept as candidates.
    #[serde(default)]
    pub composed: u32,
    /// Screened sampling: proxies whose search from the start was skipped, because the future
    /// their composed plan leaves could not beat the best candidate; imagined sampling: the
    /// imagined proposals not planned.
    #[serde(default)]
    pub screened_out: u32,
    /// Imagined sampling only: proposals whose direct edits were legal and imagined an end of
    /// their own that reaches the goal, all scored in one batch.
    #[serde(default)]
    pub imagined: u32,
    /// Imagined sampling only: of those, the ones whose imagined future beat the base plan's
    /// (the best of them are planned).
    #[serde(default)]
    pub screened_in: u32,
    /// Proxies not planned because every plan for them calls more help than the base plan
    /// ([`HelpProof`]): planned, they would have been rejected. With `--imagine` they are
    /// refused before they are imagined, so the screen's best are all proposals that could be
    /// candidates.
    #[serde(default)]
    pub needs_help: u32,
}

impl SamplingReport {
    /// Plans `goal` from `from` with `portfolio`, counting the search as planned, solved or not,
    /// and its effort.
    fn search(
        &mut self,
        grounded: &Grounded,
        from: &State,
        goal: &Goal,
        portfolio: &[SearchOptions],
    ) -> Option<Plan> {
        self.count(plan_with_effort(grounded, from, goal, portfolio))
    }

    /// Counts a search made elsewhere ([`searched_at_once`]) as planned, solved or not, and its
    /// effort; its plan, if it found one.
    fn count(&mut self, (found, effort): (Result<Plan, Failure>, SearchEffort)) -> Option<Plan> {
        self.planned += 1;
        self.evaluated += effort.evaluated;
        match found {
            Ok(plan) => {
                self.solved += 1;
                self.expanded_solved += effort.expanded;
                Some(plan)
            }
            Err(_) => {
                self.expanded_failed += effort.expanded;
                None
            }
        }
    }
}

/// A goal augmentation: literals with their names, for people.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Proxy {
    pub(crate) names: Vec<String>,
    pub(crate) literals: Conjunction,
    /// The direct edits of the base plan's end that make the literals hold, as a plan for
    /// them would leave things ([`imagined_sampling`] scores the world they imagine).
    pub(crate) edits: Vec<Edit>,
}

/// Which proxies only plans with more help than the base plan's reach: whatever plan a search
/// found for them would be rejected ([`within_bounds`]), so skipping their searches leaves the
/// candidates as they were. They are a fifth of a three-robot step's search effort (a cook
/// asked to leave a pan clean, a server to leave a box full).
///
/// The proof is h² pair reachability from where their searches start, in two ways; either
/// suffices.
/// - **By parts**, with some help actions left out: a goal that it does not reach without a
///   set of actions has no plan without one of them. The help actions are split into the base
///   plan's, each on its own, and all others; every part proven necessary is a help call of its
///   own, since the parts share no action, so when more parts are necessary than the base plan
///   calls help, every plan calls more.
/// - **By count**, whichever help actions: the pairs reachable with at most k help calls, for
///   k up to the base plan's calls ([`PairReachability::with_one_more`]); a goal the last of
///   them does not reach needs one call more. This is what proves a help action needed twice:
///   the cook's pan washed by the Cleaner so that it can cook, then asked to be left clean, or a
///   box refilled by the Server, used, and asked to be left full. By parts alone, such proxies
///   were searched, often to both caps, for plans that could only be rejected; the count
///   leaves 0.91 of a learned three-robot step's evaluations (docs/results/README.md). It
///   cannot see everything: h² keeps pairs, not which calls made them.
struct HelpProof<'a> {
    grounded: &'a Grounded,
    from: &'a State,
    /// The task's operators other than help actions; `None` when it has none.
    without_help: Option<Vec<bool>>,
    /// The help calls allowed, and the help actions among them (each once).
    allowed: usize,
    allowed_ops: Vec<OpId>,
    /// The pairs without the help actions outside `allowed_ops`, then without each of them,
    /// each computed when first asked (a few milliseconds); `None` inside when the task has too
    /// many literals.
    others: OnceCell<Option<PairReachability>>,
    each: Vec<OnceCell<Option<PairReachability>>>,
    /// By count: the pairs reachable with at most 0, 1, ... help calls, as far as asked.
    calls: RefCell<Vec<Option<PairReachability>>>,
}

impl<'a> HelpProof<'a> {
    /// For plans from `from` that may call help `allowed` times, by the help actions of `plan`
    /// (the base plan, or none).
    fn new(grounded: &'a Grounded, from: &'a State, plan: Option<&Plan>) -> Self {
        let without_help = operators_without_help(grounded);
        let plan_ops = plan.map_or(&[][..], |p| &p.ops[..]);
        let mut allowed_ops: Vec<OpId> = plan_ops.iter().copied().filter(|&o| is_help(grounded, o)).collect();
        let allowed = allowed_ops.len();
        allowed_ops.sort_unstable();
        allowed_ops.dedup();
        let each = allowed_ops.iter().map(|_| OnceCell::new()).collect();
        let calls = RefCell::new(Vec::new());
        HelpProof { grounded, from, without_help, allowed, allowed_ops, others: OnceCell::new(), each, calls }
    }

    /// Whether every plan from `from` to `goal` is proven to call help more than allowed, by
    /// parts or by count. With no call allowed the two are one table (the pairs without any
    /// help action), so the count is not asked again.
    fn needs_more_help(&self, goal: &Goal) -> bool {
        self.by_parts(goal) || (self.allowed > 0 && self.by_count(goal))
    }

    /// The proof by count: no table of at most `allowed` calls reaches `goal`. The tables only
    /// grow with the count, so the first one that reaches the goal ends the proof, and later
    /// ones are not computed for it.
    fn by_count(&self, goal: &Goal) -> bool {
        let Some(without_help) = &self.without_help else { return false };
        let task = self.grounded.task();
        let mut calls = self.calls.borrow_mut();
        for k in 0..=self.allowed {
            if calls.len() == k {
                let help: Vec<bool> = without_help.iter().map(|&free| !free).collect();
                let table = match calls.last() {
                    None => PairReachability::from_state_with(task, self.from, without_help),
                    Some(fewer) => fewer.as_ref().map(|t| t.with_one_more(task, &help, without_help)),
                };
                calls.push(table);
            }
            if calls[k].as_ref().is_none_or(|t| t.reaches(goal)) {
                return false;
            }
        }
        true
    }

    /// The proof by parts.
    fn by_parts(&self, goal: &Goal) -> bool {
        let Some(without_help) = &self.without_help else { return false };
        // A help action called twice is one part for two calls: the parts cannot outnumber them.
        if self.allowed_ops.len() < self.allowed {
            return false;
        }
        let unreached = |cell: &OnceCell<Option<PairReachability>>, keep: &dyn Fn(usize) -> bool| {
            let pairs = cell.get_or_init(|| {
                let keep: Vec<bool> = (0..without_help.len()).map(keep).collect();
                PairReachability::from_state_with(self.grounded.task(), self.from, &keep)
            });
            pairs.as_ref().is_some_and(|p| !p.reaches(goal))
        };
        let allowed = |o: usize| self.allowed_ops.binary_search(&(o as OpId)).is_ok();
        unreached(&self.others, &|o| without_help[o] || allowed(o))
            && self.allowed_ops.iter().zip(&self.each).all(|(&a, cell)| unreached(cell, &|o| o != a as usize))
    }
}

/// The candidates for reaching `goal` from `start`: the base plan first, then the solved,
/// accepted, distinct proxies in the order they were proposed; and what became of the proxies.
pub fn focused_sampling(
    world: &World,
    grounded: &Grounded,
    start: &State,
    goal: &Goal,
    base: &Plan,
    options: &SamplingOptions,
) -> (Vec<Candidate>, SamplingReport) {
    let task = grounded.task();
    let first = Candidate::of_base(grounded, start, base);
    let (base_end, base_help) = (first.end.clone(), first.help_calls);
    let mut seen: HashSet<State> = HashSet::from([base_end.clone()]);
    let mut out = vec![first];
    let mut report = SamplingReport::default();
    let help = HelpProof::new(grounded, start, Some(base));
    let proposed: Vec<(Proxy, Option<Goal>, bool)> =
        proposals(world, grounded, start, base, &base_end, options)
            .map(|proxy| {
                let proxy_goal = proxy_goal(goal, &proxy, &base_end);
                let needs_help = proxy_goal.as_ref().is_some_and(|g| help.needs_more_help(g));
                (proxy, proxy_goal, needs_help)
            })
            .collect();
    let searched = searched_at_once(options, grounded, start, &proposed, |(_, g, needs_help)| {
        g.as_ref().filter(|_| !needs_help)
    });
    for ((proxy, _, needs_help), search) in proposed.into_iter().zip(searched) {
        let Some(search) = search else { break };
        report.proposed += 1;
        report.needs_help += u32::from(needs_help);
        let Some(search) = search else { continue };
        let Some(plan) = report.count(search) else { continue };
        let end = plan.end_state(task, start);
        let Some(help) = within_bounds(grounded, goal, base_help, &plan, &end) else { continue };
        if !seen.insert(end.clone()) {
            continue;
        }
        report.accepted += 1;
        out.push(Candidate { augmentation: proxy.names, plan, end, help_calls: help });
    }
    (out, report)
}

/// What [`searched_at_once`] did with one item: `None` when the sampling's time budget was
/// spent before it was reached (it and every later item are skipped), `Some(None)` when the
/// item has no goal to plan, else the search's answer and effort.
type Searched = Option<Option<(Result<Plan, Failure>, SearchEffort)>>;

/// Plans the goal `goal_of` each of `items` gives from `start` with the proxies' searches,
/// on the sampling's workers, the answers in the items' order. Each search is on its own (the
/// same grounded task and start, a portfolio of its own), so they may run at once; the time
/// budget, if any, is checked as each starts, as it was when they ran one after another.
/// One after another, the searches share their states' explorations
/// ([`plan_with_effort_shared`]): the same plans and efforts, less time.
fn searched_at_once<T: Sync>(
    options: &SamplingOptions,
    grounded: &Grounded,
    start: &State,
    items: &[T],
    goal_of: impl Fn(&T) -> Option<&Goal> + Sync,
) -> Vec<Searched> {
    let clock = Instant::now();
    let out_of_time = || options.time_budget.is_some_and(|b| clock.elapsed() > b);
    if options.workers.threads() < 2 {
        let portfolio = options.proxy_portfolio();
        let goals: Vec<Goal> = items.iter().filter_map(|item| goal_of(item).cloned()).collect();
        let goals = grounded.shared_goals(start, goals);
        let shared = RefCell::new(goals.evaluations(grounded.task()));
        let mut k = 0;
        return items
            .iter()
            .map(|item| {
                if out_of_time() {
                    return None;
                }
                Some(goal_of(item).map(|_| {
                    let searched = plan_with_effort_shared(grounded, start, (&shared, k), &portfolio);
                    shared.borrow_mut().done_with(k);
                    k += 1;
                    searched
                }))
            })
            .collect();
    }
    options.workers.map(items, |item| {
        if out_of_time() {
            return None;
        }
        Some(goal_of(item).map(|goal| plan_with_effort(grounded, start, goal, &options.proxy_portfolio())))
    })
}

/// The summed anticipatory cost of the robots whose future counts, for each of a batch of
/// terminal states, in plan-cost units: how [`screened_sampling`] asks the policy's estimator.
pub type Screen<'a> = dyn FnMut(&[State]) -> Result<Vec<f64>, CoreError> + 'a;

/// `screen`'s value for each of `ends`: a screen that does not answer each one is an error, so
/// neither sampler indexes past its answer or pairs values with the wrong ends.
fn screen_each(screen: &mut Screen<'_>, ends: &[State]) -> Result<Vec<f64>, CoreError> {
    let values = screen(ends)?;
    if values.len() != ends.len() {
        return Err(CoreError::Screen(format!(
            "the screen gave {} values for {} terminal states",
            values.len(),
            ends.len()
        )));
    }
    Ok(values)
}

/// Focused sampling screened by the estimator (see the module's documentation): the base plan,
/// then every proxy's composed plan (the base plan and a suffix from its end) in the order the
/// proxies were proposed, then the plans from the start of the proxies that passed the screen,
/// most promising first. The same checks as [`focused_sampling`] keep or reject each.
pub fn screened_sampling(
    world: &World,
    grounded: &Grounded,
    start: &State,
    goal: &Goal,
    base: &Plan,
    options: &SamplingOptions,
    screen: &mut Screen<'_>,
) -> Result<(Vec<Candidate>, SamplingReport), CoreError> {
    let task = grounded.task();
    let first = Candidate::of_base(grounded, start, base);
    let (base_end, base_help) = (first.end.clone(), first.help_calls);
    let mut seen: HashSet<State> = HashSet::from([base_end.clone()]);
    let mut out = vec![first];
    let mut report = SamplingReport::default();
    let portfolio = options.proxy_portfolio();
    // A suffix after the base plan may call no help of its own.
    let help_after = HelpProof::new(grounded, &base_end, None);
    let help_before = HelpProof::new(grounded, start, Some(base));
    // Each proxy's composed plan, from the base plan's end.
    let mut composed: Vec<(Goal, usize)> = Vec::new();
    for proxy in proposals(world, grounded, start, base, &base_end, options) {
        report.proposed += 1;
        let Some(proxy_goal) = proxy_goal(goal, &proxy, &base_end) else { continue };
        if help_after.needs_more_help(&proxy_goal) {
            report.needs_help += 1;
            continue;
        }
        let Some(suffix) = report.search(grounded, &base_end, &proxy_goal, &portfolio[..1]) else { continue };
        let plan = Plan {
            ops: base.ops.iter().chain(&suffix.ops).copied().collect(),
            cost: base.cost + suffix.cost,
        };
        let end = suffix.end_state(task, &base_end);
        let Some(help) = within_bounds(grounded, goal, base_help, &plan, &end) else { continue };
        if !seen.insert(end.clone()) {
            continue;
        }
        report.composed += 1;
        composed.push((proxy_goal, out.len()));
        out.push(Candidate { augmentation: proxy.names, plan, end, help_calls: help });
    }
    // The screen: each candidate's total so far, and what a proxy could at best achieve.
    let ends: Vec<State> = out.iter().map(|c| c.end.clone()).collect();
    let future = screen_each(screen, &ends)?;
    let totals = out.iter().zip(&future).map(|(c, f)| c.plan.cost as f64 + f);
    let mut best_total = totals.fold(f64::INFINITY, f64::min);
    let mut order: Vec<(f64, Goal, usize)> =
        composed.into_iter().map(|(g, i)| (base.cost as f64 + future[i], g, i)).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
    for (bound, proxy_goal, i) in order {
        if bound >= best_total {
            report.screened_out += 1;
            continue;
        }
        if help_before.needs_more_help(&proxy_goal) {
            report.needs_help += 1;
            continue;
        }
        let Some(plan) = report.search(grounded, start, &proxy_goal, &portfolio) else { continue };
        let end = plan.end_state(task, start);
        if plan.cost >= out[i].plan.cost {
            continue;
        }
        let Some(help) = within_bounds(grounded, goal, base_help, &plan, &end) else { continue };
        if !seen.insert(end.clone()) {
            continue;
        }
        report.accepted += 1;
        let value = screen_each(screen, std::slice::from_ref(&end))?[0];
        best_total = best_total.min(plan.cost as f64 + value);
        let augmentation = out[i].augmentation.clone();
        out.push(Candidate { augmentation, plan, end, help_calls: help });
    }
    Ok((out, report))
}

/// The proxies to try, at most [`SamplingOptions::max_proxies`] of them.
fn proposals(
    world: &World,
    grounded: &Grounded,
    start: &State,
    base: &Plan,
    base_end: &State,
    options: &SamplingOptions,
) -> impl Iterator<Item = Proxy> {
    let destinations = goal_destinations(world);
    let all = proxies(world, grounded, start, base, base_end, options.placements_per_object, &destinations);
    all.into_iter().take(options.max_proxies)
}

/// The task's goal with `proxy`'s literals; none when they contradict it or already hold where
/// the base plan ends (there is then nothing to plan).
fn proxy_goal(goal: &Goal, proxy: &Proxy, base_end: &State) -> Option<Goal> {
    let augmented = goal.and(&proxy.literals);
    (!augmented.alternatives.is_empty() && !augmented.holds(base_end)).then_some(augmented)
}

/// The help calls of a proxy's `plan` ending in `end`, if it is a candidate at all: it reaches
/// the task's goal and calls no more help than the base plan.
fn within_bounds(
    grounded: &Grounded,
    goal: &Goal,
    base_help: usize,
    plan: &Plan,
    end: &State,
) -> Option<usize> {
    let help = help_calls(grounded, plan);
    (goal.holds(end) && help <= base_help).then_some(help)
}

/// The objects the plan touches (named in its actions, or whose facts it changes), in the
/// world's object order.
fn touched_objects<'w>(
    world: &'w World,
    grounded: &Grounded,
    start: &State,
    base: &Plan,
    end: &State,
) -> Vec<&'w str> {
    let task = grounded.task();
    let mut names: HashSet<&str> = HashSet::new();
    for step in base.names(task) {
        names.extend(step.trim_matches(|c| c == '(' || c == ')').split(' ').skip(1));
    }
    let changed: Vec<&str> = task.describe(&symmetric_difference(start, end));
    for fact in changed {
        names.extend(fact.trim_matches(|c| c == '(' || c == ')').split(' ').skip(1));
    }
    world.objects.iter().map(|o| o.name.as_str()).filter(|o| names.contains(o)).collect()
}

fn symmetric_difference(a: &State, b: &State) -> State {
    let words: Vec<u64> = a.words().iter().zip(b.words()).map(|(x, y)| x ^ y).collect();
    State::from_words(&words)
}

/// The proxies, interleaved across objects so that a small budget still covers each of them:
/// first each object's state variant, then its placements nearest first.
fn proxies(
    world: &World,
    grounded: &Grounded,
    start: &State,
    base: &Plan,
    end: &State,
    placements_per_object: usize,
    destinations: &HashSet<FactId>,
) -> Vec<Proxy> {
    let per_object: Vec<Vec<Proxy>> = touched_objects(world, grounded, start, base, end)
        .into_iter()
        .map(|object| object_proposals(world, grounded, object, end, placements_per_object, destinations))
        .collect();
    let together = all_where_goals_want(&per_object, destinations);
    together.into_iter().chain(interleave(per_object)).collect()
}

/// One proposal that leaves every touched object at the nearest fixture a goal names for it:
/// a task that clears a surface of several things can put each where it belongs, which
/// single-literal proposals (one object moved, the rest as the base plan leaves them) never
/// reach. None when fewer than two objects have such a fixture.
fn all_where_goals_want(per_object: &[Vec<Proxy>], destinations: &HashSet<FactId>) -> Option<Proxy> {
    let nearest: Vec<&Proxy> = per_object
        .iter()
        .filter_map(|list| {
            list.iter().find(|p| p.literals.pos.first().is_some_and(|id| destinations.contains(id)))
        })
        .collect();
    (nearest.len() >= 2).then(|| joint(&nearest))
}

/// The proposals together: every literal, every edit.
pub(crate) fn joint(parts: &[&Proxy]) -> Proxy {
    Proxy {
        names: parts.iter().flat_map(|p| p.names.iter().cloned()).collect(),
        literals: Conjunction {
            pos: parts.iter().flat_map(|p| p.literals.pos.iter().copied()).collect(),
            neg: parts.iter().flat_map(|p| p.literals.neg.iter().copied()).collect(),
        },
        edits: parts.iter().flat_map(|p| p.edits.iter().cloned()).collect(),
    }
}

/// The placements some robot's goal asks for, `(at object fixture)`, over every task of every
/// robot's responsibilities — in the home, where goals name where things belong and a robot
/// that leaves an object there saves another the walk. The restaurant's goals name the dining
/// tables and the stove, which only their own tasks fill; its proposals stay the nearest
/// fixtures (issue 16 widens them).
pub(crate) fn goal_destinations(world: &World) -> HashSet<FactId> {
    if world.kind != WorldKind::Home {
        return HashSet::new();
    }
    let tasks = world.responsibilities.iter().flat_map(|r| r.tasks.iter().map(|(t, _)| t));
    // A generated goal always parses; one that does not names nothing.
    tasks
        .filter_map(|t| world.goal(t).ok())
        .flat_map(|g| g.alternatives.into_iter().flat_map(|c| c.pos))
        .collect()
}

/// What could be different about `object` in `state`: its cleaned or refilled variant, then
/// every other fixture in `destinations` (nearest first), then up to `placements` further
/// fixtures, nearest to where it is first.
pub(crate) fn object_proposals(
    world: &World,
    grounded: &Grounded,
    object: &str,
    state: &State,
    placements: usize,
    destinations: &HashSet<FactId>,
) -> Vec<Proxy> {
    let fact = |text: String| grounded.fact(&text).map(|id| (text, id));
    let holds = |text: String| grounded.fact(&text).is_some_and(|id| state.has(id));
    let mut mine = Vec::new();
    for predicate in state_flags(world.kind) {
        if let Some((name, id)) = fact(format!("({predicate} {object})")) {
            if state.has(id) {
                let mut edits = vec![set(object, predicate, false)];
                if *predicate == "dirty" {
                    // Washing empties it too.
                    let foods =
                        restaurant::FOOD_NAMES.iter().filter(|f| holds(format!("(contains {object} {f})")));
                    edits.extend(foods.map(|f| set(object, &format!("contains-{f}"), false)));
                }
                mine.push(literal(format!("(not {name})"), id, false, edits));
            }
        }
    }
    let here = world
        .layout
        .fixtures
        .iter()
        .position(|f| fact(format!("(at {object} {})", f.name)).is_some_and(|(_, id)| state.has(id)));
    if let Some(here) = here {
        // Taken from a dining table, a dish is left by its diner: dirty and empty.
        let mut taken = Vec::new();
        if world.kind == WorldKind::Restaurant && world.layout.fixtures[here].class == "dining-table" {
            taken.push(set(object, "dirty", true));
            let foods = restaurant::FOOD_NAMES.iter().filter(|f| holds(format!("(contains {object} {f})")));
            taken.extend(foods.map(|f| set(object, &format!("contains-{f}"), false)));
        }
        let mut others: Vec<usize> = (0..world.layout.fixtures.len()).filter(|&j| j != here).collect();
        others.sort_by_key(|&j| (world.travel[here][j], j));
        let moves: Vec<(String, FactId, usize)> = others
            .into_iter()
            .filter_map(|j| {
                fact(format!("(at {object} {})", world.layout.fixtures[j].name)).map(|(n, id)| (n, id, j))
            })
            .collect();
        let (named, rest): (Vec<_>, Vec<_>) =
            moves.into_iter().partition(|(_, id, _)| destinations.contains(id));
        mine.extend(named.into_iter().chain(rest.into_iter().take(placements)).map(|(name, id, j)| {
            let to = world.layout.fixtures[j].name.clone();
            let put = Edit::MoveObject { object: object.to_string(), to };
            literal(name, id, true, taken.iter().cloned().chain([put]).collect())
        }));
    }
    mine
}

fn literal(name: String, id: FactId, positive: bool, edits: Vec<Edit>) -> Proxy {
    let literals = if positive {
        Conjunction { pos: vec![id], neg: Vec::new() }
    } else {
        Conjunction { pos: Vec::new(), neg: vec![id] }
    };
    Proxy { names: vec![name], literals, edits }
}

fn set(object: &str, state: &str, on: bool) -> Edit {
    Edit::SetState { object: object.to_string(), state: state.to_string(), on }
}

fn interleave(lists: Vec<Vec<Proxy>>) -> Vec<Proxy> {
    let mut iters: Vec<_> = lists.into_iter().map(Vec::into_iter).collect();
    let mut out = Vec::new();
    loop {
        let before = out.len();
        for it in &mut iters {
            out.extend(it.next());
        }
        if out.len() == before {
            return out;
        }
    }
}

/// Object states a robot may choose to leave differently: the restaurant's dirty dishes and
/// empty boxes (cleaned or refilled); the home has none.
fn state_flags(kind: WorldKind) -> &'static [&'static str] {
    match kind {
        WorldKind::Restaurant => &["dirty", "empty"],
        WorldKind::Home => &[],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::{plan_task, plan_with, task_search_portfolio};

    /// The Cook's `make-oats` in the restaurant of seed 0 with the Server present, and its
    /// base plan.
    pub(super) fn cook_makes_oats() -> (World, std::sync::Arc<Grounded>, State, Goal, Plan) {
        let world = World::generate(WorldKind::Restaurant, 0);
        let g = world.grounded().unwrap();
        let present = ["cook".to_string(), "server".to_string()];
        let start = world.with_acting(&world.initial_state(&present).unwrap(), "cook").unwrap();
        let goal = world.goal(&world.task("cook", "make-oats", &[]).unwrap()).unwrap();
        let base = plan_task(&g, &start, &goal).unwrap();
        (world, g, start, goal, base)
    }

    #[test]
    fn proxies_planned_at_once_give_the_candidates_and_report_of_one_after_another() {
        let (world, g, start, goal, base) = cook_makes_oats();
        let serial = SamplingOptions::default();
        let at_once = SamplingOptions { workers: crate::workers::testing::backwards(), ..serial.clone() };
        let (a, report_a) = focused_sampling(&world, &g, &start, &goal, &base, &serial);
        let (b, report_b) = focused_sampling(&world, &g, &start, &goal, &base, &at_once);
        assert!(a.len() > 2, "{} candidates", a.len());
        assert_eq!((a, report_a), (b, report_b));
        // A spent time budget stops both at the first proxy.
        let spent = |o: &SamplingOptions| SamplingOptions { time_budget: Some(Duration::ZERO), ..o.clone() };
        let (a, report_a) = focused_sampling(&world, &g, &start, &goal, &base, &spent(&serial));
        let (b, report_b) = focused_sampling(&world, &g, &start, &goal, &base, &spent(&at_once));
        assert_eq!((a.len(), report_a.proposed), (1, 0));
        assert_eq!((b.len(), report_b.proposed), (1, 0));
    }

    #[test]
    fn the_proxies_searches_stop_at_the_sampling_options_caps() {
        let (world, g, start, goal, base) = cook_makes_oats();
        let [astar, greedy] = SamplingOptions::default().proxy_portfolio();
        assert_eq!(
            (astar.max_expansions, greedy.max_expansions),
            (proxy_search_portfolio()[0].max_expansions, proxy_search_portfolio()[1].max_expansions)
        );
        let (wide, wide_report) =
            focused_sampling(&world, &g, &start, &goal, &base, &SamplingOptions::default());
        assert!(wide.len() > 2 && wide_report.solved > 0, "{wide_report:?}");
        // Without expansions no proxy is solved (none holds at the start), yet each is planned.
        let capped = SamplingOptions {
            proxy_expansions: ProxyExpansions { astar: 0, greedy: 0 },
            ..SamplingOptions::default()
        };
        let (narrow, report) = focused_sampling(&world, &g, &start, &goal, &base, &capped);
        assert_eq!((narrow.len(), report.solved), (1, 0), "{report:?}");
        assert_eq!(report.planned, wide_report.planned);
        assert!(report.evaluated < wide_report.evaluated);
    }

    /// `task`'s step from `state`: where its robot starts, its goal, its base plan, where that
    /// ends and how many help calls it makes; `None` when the task has no plan.
    fn step(
        world: &World,
        g: &Grounded,
        state: &State,
        task: &crate::world::task::Task,
    ) -> Option<(State, Goal, Plan, State, usize)> {
        let start = world.with_acting(state, &task.robot).unwrap();
        let goal = world.goal(task).unwrap();
        let base = plan_task(g, &start, &goal).ok()?;
        let end = base.end_state(g.task(), &start);
        let help = help_calls(g, &base);
        Some((start, goal, base, end, help))
    }

    /// In a three-robot restaurant, the proxies that [`HelpProof`] keeps from their searches:
    /// whatever plan the proxies' searches find for one calls more help than the base plan, so
    /// it could not have been a candidate. Tasks whose base plan calls help and tasks whose plan
    /// calls none both have such proxies.
    #[test]
    fn proxies_proven_to_need_more_help_would_have_been_rejected() {
        let robots: Vec<String> = ["cook", "server", "cleaner"].map(String::from).to_vec();
        let world = World::generate(WorldKind::Restaurant, 1);
        let g = world.grounded().unwrap();
        let options = SamplingOptions::default();
        let init = world.initial_state(&robots).unwrap();
        let mut proven = [0, 0];
        for r in &world.responsibilities {
            for (task, _) in &r.tasks {
                let Some((start, goal, base, base_end, base_help)) = step(&world, &g, &init, task) else {
                    continue;
                };
                let help = HelpProof::new(&g, &start, Some(&base));
                let (_, report) = focused_sampling(&world, &g, &start, &goal, &base, &options);
                let mut here = 0;
                for proxy in proposals(&world, &g, &start, &base, &base_end, &options) {
                    let Some(proxy_goal) = proxy_goal(&goal, &proxy, &base_end) else { continue };
                    if !help.needs_more_help(&proxy_goal) {
                        continue;
                    }
                    here += 1;
                    let portfolio = options.proxy_portfolio();
                    if let Ok(plan) = plan_with_effort(&g, &start, &proxy_goal, &portfolio).0 {
                        let calls = help_calls(&g, &plan);
                        assert!(calls > base_help, "{:?}: {calls} help calls, base {base_help}", proxy.names);
                    }
                }
                assert_eq!(report.needs_help, here, "{task:?}");
                proven[usize::from(base_help > 0)] += here;
            }
        }
        assert!(proven[0] > 0 && proven[1] > 0, "proven without help / with: {proven:?}");
    }

    /// Along myopic three-robot sequences (each robot given its tasks in turn, development
    /// seeds' worlds), the proxies that only the proof by count refuses: each needs a help
    /// action twice or more help calls than the base plan, in ways that leaving out some help
    /// actions does not show (a pan washed so that it can cook, then asked to be left clean).
    /// Whatever plan a search finds for one calls more help than the base plan.
    #[test]
    fn proxies_proven_to_need_more_help_calls_by_count_would_have_been_rejected() {
        let robots: Vec<String> = ["cook", "server", "cleaner"].map(String::from).to_vec();
        let options = SamplingOptions::default();
        let (mut by_count_only, mut solved) = (0, 0);
        for seed in 31000..31004 {
            let world = World::generate(WorldKind::Restaurant, seed);
            let g = world.grounded().unwrap();
            let mut state = world.initial_state(&robots).unwrap();
            let turns = (0..10)
                .flat_map(|k| world.responsibilities.iter().map(move |r| &r.tasks[k % r.tasks.len()].0));
            for task in turns {
                let Some((start, goal, base, base_end, base_help)) = step(&world, &g, &state, task) else {
                    continue;
                };
                let help = HelpProof::new(&g, &start, Some(&base));
                for proxy in proposals(&world, &g, &start, &base, &base_end, &options) {
                    let Some(proxy_goal) = proxy_goal(&goal, &proxy, &base_end) else { continue };
                    if help.by_parts(&proxy_goal) || !help.needs_more_help(&proxy_goal) {
                        continue;
                    }
                    by_count_only += 1;
                    // A task's whole portfolio, more than the proxies' searches get.
                    if let Ok(plan) = plan_with(&g, &start, &proxy_goal, &task_search_portfolio()) {
                        solved += 1;
                        let calls = help_calls(&g, &plan);
                        assert!(calls > base_help, "{:?}: {calls} help calls, base {base_help}", proxy.names);
                    }
                }
                state = base_end;
            }
        }
        assert!(
            by_count_only > 0 && solved > 0,
            "proven by count only {by_count_only}, of them solved {solved}"
        );
    }

    #[test]
    fn proxy_expansions_read_as_two_caps_and_refuse_anything_else() {
        let caps: ProxyExpansions = "100, 300".parse().unwrap();
        assert_eq!(caps, ProxyExpansions { astar: 100, greedy: 300 });
        assert_eq!(caps.to_string().parse::<ProxyExpansions>(), Ok(caps));
        assert_eq!(ProxyExpansions::default().to_string(), "300,1000");
        for bad in ["300", "300,", "a,1000", "300,1000,5", "-1,300", "0,0"] {
            let err = bad.parse::<ProxyExpansions>().unwrap_err();
            assert!(err.contains(&format!("`{bad}`")), "{bad}: {err}");
        }
    }

    #[test]
    fn candidates_reach_the_goal_differ_and_start_with_the_base_plan() {
        let (world, g, start, goal, base) = cook_makes_oats();
        let options = SamplingOptions { max_proxies: 6, ..SamplingOptions::default() };
        let (candidates, report) = focused_sampling(&world, &g, &start, &goal, &base, &options);
        assert!(candidates.len() > 1 && candidates.len() <= 7, "{} candidates", candidates.len());
        assert_eq!(report.accepted as usize, candidates.len() - 1);
        assert!(report.proposed <= 6 && report.planned <= report.proposed);
        assert!(report.accepted <= report.solved && report.solved <= report.planned);
        assert!(report.expanded_solved > 0 && report.evaluated >= report.expanded_solved);
        assert_eq!(candidates[0].plan, base);
        assert!(candidates[0].augmentation.is_empty());
        let ends: HashSet<&State> = candidates.iter().map(|c| &c.end).collect();
        assert_eq!(ends.len(), candidates.len(), "terminal states repeat");
        for c in &candidates {
            assert!(goal.holds(&c.end), "{:?} misses the task's goal", c.augmentation);
            assert!(c.help_calls <= candidates[0].help_calls);
            assert_eq!(c.end, c.plan.end_state(g.task(), &start));
        }
        // The cooked pan is one of the objects proposed elsewhere than the stove.
        assert!(candidates.iter().any(|c| c.augmentation.iter().any(|a| a.starts_with("(at pan"))));
    }

    #[test]
    fn screened_sampling_composes_every_proxy_and_plans_from_the_start_only_what_could_win() {
        let (world, g, start, goal, base) = cook_makes_oats();
        let base_end = base.end_state(g.task(), &start);
        let options = SamplingOptions { max_proxies: 6, screen: true, ..SamplingOptions::default() };
        // A future that is the same everywhere: no proxy can beat the base plan, so none is
        // planned from the start, and the candidates are the base plan and the composed plans.
        let mut flat = |ends: &[State]| Ok(vec![0.0; ends.len()]);
        let (candidates, flat_report) =
            screened_sampling(&world, &g, &start, &goal, &base, &options, &mut flat).unwrap();
        let report = flat_report;
        assert!(report.composed > 0 && report.composed == report.screened_out, "{report:?}");
        assert_eq!((report.accepted, candidates.len()), (0, 1 + report.composed as usize));
        for c in &candidates[1..] {
            assert_eq!(
                c.plan.ops[..base.ops.len()],
                base.ops[..],
                "a composed plan starts with the base plan"
            );
            assert!(
                goal.holds(&c.end) && c.plan.cost > base.cost && c.help_calls <= candidates[0].help_calls
            );
            assert_eq!(c.end, c.plan.end_state(g.task(), &start));
        }
        // A future that punishes only where the base plan ends: composed proxies could win, so
        // they are planned from the start (cheapest future first) until a plan as cheap as the
        // base plan leaves no room for the rest; a plan cheaper than its composed one is kept.
        let mut dear_base =
            |ends: &[State]| Ok(ends.iter().map(|e| if *e == base_end { 1e9 } else { 0.0 }).collect());
        let (candidates, report) =
            screened_sampling(&world, &g, &start, &goal, &base, &options, &mut dear_base).unwrap();
        assert!(report.screened_out < report.composed && report.accepted > 0, "{report:?}");
        let again = report.composed - report.screened_out;
        assert_eq!(report.planned, flat_report.planned + again, "{report:?}");
        assert_eq!(candidates.len(), 1 + (report.composed + report.accepted) as usize);
        let ends: HashSet<&State> = candidates.iter().map(|c| &c.end).collect();
        assert_eq!(ends.len(), candidates.len(), "terminal states repeat");
        // An estimator that fails fails the sampling, with its error.
        let mut broken = |_: &[State]| {
            Err(CoreError::UnknownRobot {
                id: "nobody".into(),
                world: "restaurant".into(),
                known: "cook".into(),
            })
        };
        assert!(screened_sampling(&world, &g, &start, &goal, &base, &options, &mut broken).is_err());
        // A screen that does not answer every terminal state is an error, not a panic.
        let mut short = |_: &[State]| Ok(Vec::new());
        let err = screened_sampling(&world, &g, &start, &goal, &base, &options, &mut short).unwrap_err();
        assert!(err.to_string().contains("values for"), "{err}");
    }

    #[test]
    fn in_the_home_the_fixtures_goals_name_come_first_and_together() {
        let world = World::generate(WorldKind::Home, 3);
        let g = world.grounded().unwrap();
        let state = world.initial_state(&world.robot_ids()).unwrap();
        let destinations = goal_destinations(&world);
        let names = |p: &[Proxy]| p.iter().flat_map(|x| x.names.clone()).collect::<Vec<_>>();
        // Trash belongs only in the bin; with no nearest placements asked for, that is all.
        let wrapper = object_proposals(&world, &g, "wrapper", &state, 0, &destinations);
        assert_eq!(names(&wrapper), ["(at wrapper bin)"]);
        // Food: the fridge and the two tables goals set things on, then the nearest others.
        let apple = object_proposals(&world, &g, "apple", &state, 2, &destinations);
        let named: Vec<String> = names(&apple[..apple.len() - 2]);
        for fixture in ["fridge", "dining-table", "coffee-table"] {
            let place = format!("(at apple {fixture})");
            assert!(named.contains(&place) || world.init.iter().any(|f| f.to_string() == place), "{named:?}");
        }
        // One proposal puts both where they belong at once.
        let joint = all_where_goals_want(&[wrapper.clone(), apple.clone()], &destinations).unwrap();
        assert_eq!(joint.literals.pos, [wrapper[0].literals.pos[0], apple[0].literals.pos[0]]);
        assert!(all_where_goals_want(&[wrapper], &destinations).is_none());
        // The restaurant's proposals stay the nearest fixtures.
        assert!(goal_destinations(&World::generate(WorldKind::Restaurant, 3)).is_empty());
    }

    #[test]
    fn interleaving_takes_one_from_each_list_in_turn() {
        let p = |n: &str| Proxy {
            names: vec![n.to_string()],
            literals: Conjunction::default(),
            edits: Vec::new(),
        };
        let out = interleave(vec![vec![p("a1"), p("a2"), p("a3")], vec![p("b1")], vec![p("c1"), p("c2")]]);
        let names: Vec<&str> = out.iter().map(|x| x.names[0].as_str()).collect();
        assert_eq!(names, ["a1", "b1", "c1", "a2", "c2", "a3"]);
    }
}
