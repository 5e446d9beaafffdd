//! The paper's experiments (Sec. VI): the same worlds and task sequences planned by several
//! policies, one [`Setting`] per row — Table II's seven robot subsets, the home, and the
//! proactive run with a free helper absent, idle or readying the world — and what is reported
//! of them. Files, progress and output formats are the caller's (`courtesy bench`).

use crate::anticipatory_cost::{Estimator, EstimatorKind, ScreenedBy, Shared};
use crate::cost::plan_seconds;
use crate::error::CoreError;
use crate::focused_sampling::SamplingOptions;
use crate::planning::{Failure, FAILED_TASK_COST};
use crate::policy::proactive::{Proactive, ProactiveOptions};
use crate::policy::{Interlude, PolicyKind, StepPhases};
use crate::run::sequence::{draw_sequence, run_sequence_with, Assignment, SequenceResult};
use crate::run::statistics::{mean_ci95, median, spread, Spread};
use crate::world::{World, WorldKind};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One way of running a sequence: a policy, and what a robot present without tasks does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Arm {
    /// The myopic baseline.
    Myopic,
    /// Selfish anticipatory planning (Eq. 2).
    Selfish,
    /// Courteous anticipatory planning (Eq. 3), among the tasked robots only (a helper absent).
    Courteous,
    /// Courteous, with the helper present (so it can be called to help) but never acting.
    CourteousIdleHelper,
    /// Courteous, with the helper readying the world between tasks.
    CourteousProactive,
}

impl Arm {
    /// Its name in results files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Arm::Myopic => "myopic",
            Arm::Selfish => "selfish",
            Arm::Courteous => "courteous",
            Arm::CourteousIdleHelper => "courteous_idle_helper",
            Arm::CourteousProactive => "courteous_proactive",
        }
    }

    /// The policy the tasked robots plan with.
    pub fn policy(self) -> PolicyKind {
        match self {
            Arm::Myopic => PolicyKind::Myopic,
            Arm::Selfish => PolicyKind::Selfish,
            Arm::Courteous | Arm::CourteousIdleHelper | Arm::CourteousProactive => PolicyKind::Courteous,
        }
    }

    /// The three policies of Table II.
    pub fn policies() -> Vec<Arm> {
        vec![Arm::Myopic, Arm::Selfish, Arm::Courteous]
    }
}

/// One row of an experiment: who is present, who receives tasks, which arms run.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The robots present joined by `+` (the proactive run: `cook+server+free-cleaner`).
    pub name: String,
    /// The robots present.
    pub present: Vec<String>,
    /// The robots that receive tasks.
    pub tasked: Vec<String>,
    /// The arms, in the order they are reported.
    pub arms: Vec<Arm>,
}

impl Setting {
    /// `robots` present and tasked, under the three policies.
    pub fn robots(robots: &[String]) -> Setting {
        Setting {
            name: robots.join("+"),
            present: robots.to_vec(),
            tasked: robots.to_vec(),
            arms: Arm::policies(),
        }
    }

    /// Table II's rows: every subset of the restaurant's robots, in the paper's order.
    pub fn table2() -> Vec<Setting> {
        let rows: [&[&str]; 7] = [
            &["cook"],
            &["cleaner"],
            &["server"],
            &["cook", "cleaner"],
            &["cleaner", "server"],
            &["cook", "server"],
            &["cook", "cleaner", "server"],
        ];
        rows.iter().map(|r| Setting::robots(&named(r))).collect()
    }

    /// The proactive run: Cook and Server plan courteously, a free Cleaner absent, idle, or
    /// readying the restaurant between tasks.
    pub fn proactive() -> Setting {
        Setting {
            name: "cook+server+free-cleaner".into(),
            present: named(&["cook", "server", "cleaner"]),
            tasked: named(&["cook", "server"]),
            arms: vec![Arm::Courteous, Arm::CourteousIdleHelper, Arm::CourteousProactive],
        }
    }

    /// Whether a helper readies the world in some arm.
    pub fn is_proactive(&self) -> bool {
        self.arms.contains(&Arm::CourteousProactive)
    }
}

/// `part` as a percentage of `whole`; 0 when the whole is nothing.
fn percent(part: f64, whole: f64) -> f64 {
    if whole > 0.0 {
        part / whole * 100.0
    } else {
        0.0
    }
}

fn named(robots: &[&str]) -> Vec<String> {
    robots.iter().map(|r| r.to_string()).collect()
}

/// How the sequences of an experiment are made and planned.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentOptions {
    /// Tasks per tasked robot in each sequence.
    pub tasks_per_robot: usize,
    /// The anticipatory cost estimator.
    pub estimator: EstimatorKind,
    /// Focused sampling's breadth.
    pub sampling: SamplingOptions,
    /// The proactive helper's budget and schedule.
    pub proactive: ProactiveOptions,
}

/// What one arm did in one sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmRecord {
    /// Sum of the task costs, in seconds.
    pub total_cost: f64,
    /// Help calls in all.
    pub help_calls: usize,
    /// Tasks with no plan.
    pub failed: usize,
    /// Of those, the ones proven unsolvable (the rest reached the searches' limits).
    #[serde(default)]
    pub unsolvable: usize,
    /// Tasks planned at no cost: their goal held when they arrived.
    #[serde(default)]
    pub zero_cost: usize,
    /// Each task's cost, in seconds.
    pub step_costs: Vec<f64>,
    /// Each task's planning time, in milliseconds.
    pub step_ms: Vec<f64>,
    /// Where the time went, for each step that chose among candidates.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub step_phases: Vec<StepPhases>,
    /// Cost of the helper's interludes, in seconds (not in `total_cost`).
    pub helper_cost: f64,
}

impl ArmRecord {
    /// The figures of one sequence's result.
    pub fn of(r: &SequenceResult) -> ArmRecord {
        ArmRecord {
            total_cost: r.total_cost,
            help_calls: r.help_calls,
            failed: r.steps.iter().filter(|s| s.failed).count(),
            unsolvable: r.steps.iter().filter(|s| s.failure == Some(Failure::Unsolvable)).count(),
            zero_cost: r.steps.iter().filter(|s| !s.failed && s.cost == 0.0).count(),
            step_costs: r.steps.iter().map(|s| s.cost).collect(),
            step_ms: r.steps.iter().map(|s| s.planner_ms).collect(),
            step_phases: r.steps.iter().filter_map(|s| s.phases).collect(),
            helper_cost: r.interludes.iter().map(|s| s.cost).sum(),
        }
    }
}

/// Every arm of one sequence, by arm name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceRecord {
    /// The world's and the sequence's seed.
    pub seed: u64,
    /// Each arm's record, by [`Arm::name`].
    pub runs: BTreeMap<String, ArmRecord>,
}

/// The estimator of `options`; with imagined sampling, one that cannot screen proposals (the
/// oracle) has them screened by the learned models.
fn estimator_for(world: &World, options: &ExperimentOptions) -> Result<Box<dyn Estimator>, CoreError> {
    let estimator = options.estimator.build(world)?;
    if options.sampling.imagine.is_none() || estimator.screens_proposals() {
        return Ok(estimator);
    }
    let screen = EstimatorKind::Learned.build(world)?;
    Ok(Box::new(ScreenedBy { exact: estimator, screen }))
}

/// Plans sequence `seed` of `setting` in the `kind` world of that seed under every arm: the same
/// world and tasks for all, one estimator shared by all (the oracle's cache is exact, so sharing
/// only saves time).
pub fn run_setting_sequence(
    kind: WorldKind,
    setting: &Setting,
    options: &ExperimentOptions,
    seed: u64,
) -> Result<SequenceRecord, CoreError> {
    let world = World::generate(kind, seed);
    let tasks = draw_sequence(&world, &setting.tasked, options.tasks_per_robot, seed)?;
    let shared = Shared::new(estimator_for(&world, options)?);
    let estimator = || -> Result<Box<dyn Estimator>, CoreError> { Ok(Box::new(shared.clone())) };
    let mut runs = BTreeMap::new();
    for &arm in &setting.arms {
        let mut policy = arm.policy().build(estimator, &options.sampling)?;
        // Without a helper only the tasked robots are present; with one, all of them.
        let present = if arm == Arm::Courteous { &setting.tasked } else { &setting.present };
        let mut helper = match arm {
            Arm::CourteousProactive => {
                let robot = setting
                    .present
                    .iter()
                    .find(|r| !setting.tasked.contains(r))
                    .ok_or(CoreError::NoRobots)?;
                Some(Proactive::new(
                    &world,
                    robot,
                    &setting.tasked,
                    estimator()?,
                    options.proactive.clone(),
                    seed,
                )?)
            }
            _ => None,
        };
        let interlude = helper.as_mut().map(|h| h as &mut dyn Interlude);
        let result =
            run_sequence_with(&world, present, &tasks, policy.as_mut(), seed, Assignment::Needed, interlude)?;
        runs.insert(arm.name().to_string(), ArmRecord::of(&result));
    }
    Ok(SequenceRecord { seed, runs })
}

/// One arm's figures over a setting's sequences.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmSummary {
    /// Mean total cost per sequence, in seconds.
    pub mean_total_cost: f64,
    /// Half-width of its 95% confidence interval (Student's t).
    pub ci95: f64,
    /// Mean help calls per sequence.
    pub mean_help_calls: f64,
    /// Tasks with no plan, over all sequences.
    pub failed_tasks: usize,
    /// Of those, the ones proven unsolvable; the others reached every search's limits.
    pub unsolvable_tasks: usize,
    /// Percent of the total cost that is failure charges ([`FAILED_TASK_COST`] per failed task).
    pub failure_cost_pct: f64,
    /// Mean total cost per sequence with the failed tasks' charges left out, in seconds.
    pub mean_cost_without_failures: f64,
    /// Percent of the tasks that cost nothing (their goal already held).
    pub zero_cost_tasks_pct: f64,
    /// Mean planning time per task, in milliseconds.
    pub mean_step_ms: f64,
    /// Median planning time per task, in milliseconds.
    pub median_step_ms: f64,
    /// Where the time of its steps that chose among candidates went (the anticipatory arms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phases: Option<PhaseProfile>,
    /// Mean cost of the helper's interludes per sequence (the proactive arm only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_helper_cost: Option<f64>,
}

/// The spread of each phase of the steps that chose among candidates, in milliseconds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseProfile {
    /// How many steps.
    pub steps: usize,
    /// Planning the task itself.
    pub base_plan: Spread,
    /// Focused sampling's proxy searches.
    pub sampling: Spread,
    /// The estimator.
    pub estimation: Spread,
    /// Scoring and choosing.
    pub choice: Spread,
    /// The whole step.
    pub total: Spread,
    /// What focused sampling did with its proxies, per step.
    pub proxies: ProxyProfile,
}

/// Focused sampling's proxies per step, on average over the steps that chose among candidates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProxyProfile {
    /// Proposed per step.
    pub proposed: f64,
    /// Proven per step to need more help than the base plan, so not planned.
    pub needs_help: f64,
    /// Planned per step.
    pub planned: f64,
    /// Solved per step.
    pub solved: f64,
    /// Kept as candidates per step (screened sampling's composed plans included).
    pub accepted: f64,
    /// Screened sampling: proxies per step whose search from the start the screen skipped;
    /// imagined sampling: imagined proposals per step not planned.
    pub screened_out: f64,
    /// Imagined sampling only: proposals imagined per step.
    pub imagined: f64,
    /// Imagined sampling only: of those, screened in per step (their future beat the base plan's).
    pub screened_in: f64,
    /// States expanded per solved proxy (NaN for none).
    pub expanded_per_solved: f64,
    /// States expanded per proxy planned but not solved (NaN for none).
    pub expanded_per_failed: f64,
    /// Heuristic evaluations per step.
    pub evaluated: f64,
}

impl ProxyProfile {
    fn of(phases: &[StepPhases]) -> ProxyProfile {
        let sum = |f: fn(&StepPhases) -> f64| phases.iter().map(f).sum::<f64>();
        let per_step = |f: fn(&StepPhases) -> f64| sum(f) / phases.len() as f64;
        let solved = sum(|p| p.proxies.solved as f64);
        let failed = sum(|p| (p.proxies.planned - p.proxies.solved) as f64);
        let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::NAN };
        ProxyProfile {
            proposed: per_step(|p| p.proxies.proposed as f64),
            needs_help: per_step(|p| p.proxies.needs_help as f64),
            planned: per_step(|p| p.proxies.planned as f64),
            solved: per_step(|p| p.proxies.solved as f64),
            accepted: per_step(|p| (p.proxies.accepted + p.proxies.composed) as f64),
            screened_out: per_step(|p| p.proxies.screened_out as f64),
            imagined: per_step(|p| p.proxies.imagined as f64),
            screened_in: per_step(|p| p.proxies.screened_in as f64),
            expanded_per_solved: ratio(sum(|p| p.proxies.expanded_solved as f64), solved),
            expanded_per_failed: ratio(sum(|p| p.proxies.expanded_failed as f64), failed),
            evaluated: per_step(|p| p.proxies.evaluated as f64),
        }
    }
}

impl PhaseProfile {
    /// The profile of `phases`; none for no steps.
    pub fn of(phases: &[StepPhases]) -> Option<PhaseProfile> {
        let of = |f: fn(&StepPhases) -> f64| spread(phases.iter().map(f).collect());
        (!phases.is_empty()).then(|| PhaseProfile {
            steps: phases.len(),
            base_plan: of(|p| p.base_plan_ms),
            sampling: of(|p| p.sampling_ms),
            estimation: of(|p| p.estimation_ms),
            choice: of(|p| p.choice_ms),
            total: of(|p| p.base_plan_ms + p.sampling_ms + p.estimation_ms + p.choice_ms),
            proxies: ProxyProfile::of(phases),
        })
    }
}

/// One setting's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettingSummary {
    /// The robots present.
    pub robots: Vec<String>,
    /// The robots that receive tasks.
    pub tasked: Vec<String>,
    /// Sequences summarised.
    pub sequences: usize,
    /// Tasks in each.
    pub tasks_per_sequence: usize,
    /// Each arm's figures, by name.
    pub policies: BTreeMap<String, ArmSummary>,
    /// Percent lower mean total cost of the best courteous arm than the arm named
    /// (`courteous_vs_myopic`, ...).
    pub improvement_pct: BTreeMap<String, f64>,
}

/// The figures of `records`, the sequences of `setting`.
pub fn summarise(setting: &Setting, records: &[SequenceRecord]) -> SettingSummary {
    let mut policies = BTreeMap::new();
    for &arm in &setting.arms {
        let rs: Vec<&ArmRecord> = records.iter().filter_map(|r| r.runs.get(arm.name())).collect();
        let per_sequence =
            |f: &dyn Fn(&ArmRecord) -> f64| rs.iter().map(|r| f(r)).sum::<f64>() / rs.len().max(1) as f64;
        let totals: Vec<f64> = rs.iter().map(|r| r.total_cost).collect();
        let (mean, ci) = mean_ci95(&totals);
        let ms: Vec<f64> = rs.iter().flat_map(|r| r.step_ms.iter().copied()).collect();
        let charge = plan_seconds(FAILED_TASK_COST);
        let failed: usize = rs.iter().map(|r| r.failed).sum();
        let tasks: usize = rs.iter().map(|r| r.step_costs.len()).sum();
        let all_cost: f64 = totals.iter().sum();
        policies.insert(
            arm.name().to_string(),
            ArmSummary {
                mean_total_cost: mean,
                ci95: ci,
                mean_help_calls: per_sequence(&|r| r.help_calls as f64),
                failed_tasks: failed,
                unsolvable_tasks: rs.iter().map(|r| r.unsolvable).sum(),
                failure_cost_pct: percent(failed as f64 * charge, all_cost),
                mean_cost_without_failures: per_sequence(&|r| r.total_cost - r.failed as f64 * charge),
                zero_cost_tasks_pct: percent(
                    rs.iter().map(|r| r.zero_cost).sum::<usize>() as f64,
                    tasks as f64,
                ),
                mean_step_ms: ms.iter().sum::<f64>() / ms.len().max(1) as f64,
                median_step_ms: median(ms),
                phases: PhaseProfile::of(
                    &rs.iter().flat_map(|r| r.step_phases.iter().copied()).collect::<Vec<_>>(),
                ),
                mean_helper_cost: (arm == Arm::CourteousProactive).then(|| per_sequence(&|r| r.helper_cost)),
            },
        );
    }
    let best = if setting.is_proactive() { Arm::CourteousProactive } else { Arm::Courteous }.name();
    let mut improvement_pct = BTreeMap::new();
    if let Some(c) = policies.get(best).map(|p| p.mean_total_cost) {
        for (name, p) in &policies {
            if name != best {
                improvement_pct
                    .insert(format!("{best}_vs_{name}"), (p.mean_total_cost - c) / p.mean_total_cost * 100.0);
            }
        }
    }
    SettingSummary {
        robots: setting.present.clone(),
        tasked: setting.tasked.clone(),
        sequences: records.len(),
        tasks_per_sequence: records
            .first()
            .and_then(|r| r.runs.values().next())
            .map_or(0, |r| r.step_costs.len()),
        policies,
        improvement_pct,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table2_has_every_robot_subset_under_three_policies() {
        let rows = Setting::table2();
        let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "cook",
                "cleaner",
                "server",
                "cook+cleaner",
                "cleaner+server",
                "cook+server",
                "cook+cleaner+server"
            ]
        );
        assert!(rows.iter().all(|r| r.arms == Arm::policies() && r.present == r.tasked));
        let p = Setting::proactive();
        assert!(p.is_proactive() && !rows[6].is_proactive());
        assert_eq!(p.tasked, ["cook", "server"]);
    }

    #[test]
    fn a_sequence_runs_every_arm_on_the_same_tasks_and_summarises() {
        let setting = Setting::robots(&["cook".to_string(), "server".to_string()]);
        let options = ExperimentOptions {
            tasks_per_robot: 2,
            estimator: EstimatorKind::Oracle,
            sampling: SamplingOptions { max_proxies: 3, ..SamplingOptions::default() },
            proactive: ProactiveOptions::default(),
        };
        let records: Vec<SequenceRecord> = (0..2)
            .map(|seed| run_setting_sequence(WorldKind::Restaurant, &setting, &options, seed).unwrap())
            .collect();
        for r in &records {
            assert_eq!(
                r.runs.keys().map(String::as_str).collect::<Vec<_>>(),
                ["courteous", "myopic", "selfish"]
            );
            for run in r.runs.values() {
                assert_eq!(run.step_costs.len(), 4);
                assert!((run.step_costs.iter().sum::<f64>() - run.total_cost).abs() < 1e-9);
            }
            // Every step but the last (planned myopically) and the failed ones chose among
            // candidates, and its phases add up to no more than the step's time.
            assert!(r.runs["myopic"].step_phases.is_empty());
            for arm in ["selfish", "courteous"] {
                let run = &r.runs[arm];
                assert!(!run.step_phases.is_empty() && run.step_phases.len() <= 3, "{arm}: {run:?}");
                let spent: f64 = run
                    .step_phases
                    .iter()
                    .map(|p| p.base_plan_ms + p.sampling_ms + p.estimation_ms + p.choice_ms)
                    .sum();
                assert!(spent <= run.step_ms.iter().sum::<f64>() + 1e-6, "{arm}: {run:?}");
            }
        }
        let s = summarise(&setting, &records);
        assert_eq!((s.sequences, s.tasks_per_sequence), (2, 4));
        let myopic = s.policies["myopic"].mean_total_cost;
        let courteous = s.policies["courteous"].mean_total_cost;
        let want = (myopic - courteous) / myopic * 100.0;
        assert!((s.improvement_pct["courteous_vs_myopic"] - want).abs() < 1e-9);
        assert_eq!(s.improvement_pct.len(), 2);
        assert!(s.policies["myopic"].phases.is_none());
        let profile = s.policies["courteous"].phases.as_ref().unwrap();
        let steps: usize = records.iter().map(|r| r.runs["courteous"].step_phases.len()).sum();
        assert_eq!(profile.steps, steps);
        assert!(profile.sampling.max >= profile.sampling.p95 && profile.sampling.p95 >= 0.0);
        // What sampling did, averaged from the steps' own reports.
        let x = &profile.proxies;
        let phases: Vec<StepPhases> =
            records.iter().flat_map(|r| r.runs["courteous"].step_phases.iter().copied()).collect();
        let planned: u32 = phases.iter().map(|p| p.proxies.planned).sum();
        assert!((x.planned - planned as f64 / steps as f64).abs() < 1e-9);
        assert!(x.proposed >= x.planned && x.planned >= x.solved && x.solved >= x.accepted);
        assert!(planned > 0 && x.evaluated > 0.0, "{x:?}");
    }
}
