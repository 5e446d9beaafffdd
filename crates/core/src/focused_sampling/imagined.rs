//! Focused sampling at the paper's breadth, screened on imagined states (issue 16).
//!
//! A proxy's plan costs at least the base plan's, so what can make it worth planning is only
//! the future it leaves. That future can be judged before any planning: each proposal is
//! applied to the base plan's end by direct edits (the object put where the proposal wants it,
//! washed or refilled, the acting robot beside it), and the estimator scores all of those
//! imagined ends in one batch. Only the proposals whose imagined future beats the base plan's
//! are planned, best first and at most [`ImaginedScreen::plan_best`] of them; so the pool can
//! be as wide as the lab's sampler (objects near the plan as well as those it touches, every
//! fixture, cleaned-and-placed and refilled-and-placed variants, two objects placed at once)
//! while the searches stay as few as the narrow pool's.

use super::{
    interleave, joint, object_proposals, proxy_goal, screen_each, searched_at_once, touched_objects,
    within_bounds, Candidate, HelpProof, Proxy, SamplingOptions, SamplingReport, Screen,
};
use crate::error::CoreError;
use crate::world::edit::{apply_to_state, Edit};
use crate::world::World;
use courtesy_planner::{Goal, Grounded, Plan, State};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

/// How wide the imagined pool is and how much of it is planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ImaginedScreen {
    /// Most proposals imagined and scored per step.
    pub pool: usize,
    /// Most proposals planned per step: the best of those whose imagined future beats the
    /// base plan's.
    pub plan_best: usize,
}

impl Default for ImaginedScreen {
    fn default() -> Self {
        ImaginedScreen { pool: 200, plan_best: 12 }
    }
}

/// An untouched object is proposed too when it stands within this walk (plan-cost units,
/// tenths of a second) of a fixture the base plan visits: a robot passing by could move it.
pub const NEARBY_WALK: u64 = 40;

/// Placements combined with a cleaned or refilled variant, nearest first.
const COMBINED_PLACEMENTS: usize = 3;

/// Placements per object in a joint proposal of two objects the plan touches.
const JOINT_PLACEMENTS: usize = 2;

/// Focused sampling screened on imagined states: the base plan first, then the planned,
/// accepted, distinct proposals in the order the screen ranked them. The same checks as
/// [`super::focused_sampling`] keep or reject each; a proposal whose edit is illegal is skipped,
/// and one proven to need more help than the base plan calls ([`HelpProof`], by parts) is
/// refused before it is imagined: its plan would be rejected, so it must not take one of the
/// planned places. The proof by count is not asked here: it refuses other proposals before the
/// screen, which then plans others in their places, and on 20 development sequences that made
/// courteous plans 0.8% dearer, no faster (docs/results/README.md, *Proxies proven to need
/// more help calls, counted*).
pub fn imagined_sampling(
    world: &World,
    grounded: &Grounded,
    start: &State,
    goal: &Goal,
    base: &Plan,
    options: &SamplingOptions,
    screen: &mut Screen<'_>,
) -> Result<(Vec<Candidate>, SamplingReport), CoreError> {
    let wide = options.imagine.unwrap_or_default();
    let task = grounded.task();
    let first = Candidate::of_base(grounded, start, base);
    let (base_end, base_help) = (first.end.clone(), first.help_calls);
    let mut seen: HashSet<State> = HashSet::from([base_end.clone()]);
    let mut report = SamplingReport::default();
    let acting = acting_robot(world, grounded, start);
    let help = HelpProof::new(grounded, start, Some(base));
    let mut imagined: Vec<(State, Proxy, Goal)> = Vec::new();
    for proxy in wide_proposals(world, grounded, start, base, &base_end).into_iter().take(wide.pool) {
        report.proposed += 1;
        let Some(proxy_goal) = proxy_goal(goal, &proxy, &base_end) else { continue };
        if help.by_parts(&proxy_goal) {
            report.needs_help += 1;
            continue;
        }
        let Ok(end) = imagine(world, grounded, &base_end, &proxy, acting) else { continue };
        if !proxy_goal.holds(&end) || !seen.insert(end.clone()) {
            continue;
        }
        imagined.push((end, proxy, proxy_goal));
    }
    report.imagined = imagined.len() as u32;
    let ends: Vec<State> =
        std::iter::once(base_end.clone()).chain(imagined.iter().map(|(e, _, _)| e.clone())).collect();
    let future = screen_each(screen, &ends)?;
    let mut order: Vec<usize> = (0..imagined.len()).filter(|&i| future[i + 1] < future[0]).collect();
    order.sort_by(|&a, &b| future[a + 1].total_cmp(&future[b + 1]).then(a.cmp(&b)));
    report.screened_in = order.len() as u32;
    report.screened_out = report.imagined - report.screened_in.min(wide.plan_best as u32);
    order.truncate(wide.plan_best);
    let mut out = vec![first];
    seen = HashSet::from([base_end]);
    let planned: Vec<&(State, Proxy, Goal)> = order.iter().map(|&i| &imagined[i]).collect();
    let searched = searched_at_once(options, grounded, start, &planned, |(_, _, g)| Some(g));
    for ((_, proxy, _), search) in planned.into_iter().zip(searched) {
        let Some(Some(search)) = search else { break };
        let Some(plan) = report.count(search) else { continue };
        let end = plan.end_state(task, start);
        let Some(help) = within_bounds(grounded, goal, base_help, &plan, &end) else { continue };
        if !seen.insert(end.clone()) {
            continue;
        }
        report.accepted += 1;
        out.push(Candidate { augmentation: proxy.names.clone(), plan, end, help_calls: help });
    }
    Ok((out, report))
}

/// The robot acting in `state`, if any.
fn acting_robot<'w>(world: &'w World, grounded: &Grounded, state: &State) -> Option<&'w str> {
    let acting = |id: &str| grounded.fact(&format!("(acting {id})")).is_some_and(|f| state.has(f));
    world.robots.iter().map(|r| r.id.as_str()).find(|id| acting(id))
}

/// `end` with `proxy`'s edits made, and the acting robot beside the last object it placed
/// (where a plan for the proposal would leave it) if it reaches there; an error names the
/// first illegal edit.
pub(crate) fn imagine(
    world: &World,
    grounded: &Grounded,
    end: &State,
    proxy: &Proxy,
    acting: Option<&str>,
) -> Result<State, CoreError> {
    let mut state = end.clone();
    for edit in &proxy.edits {
        state = apply_to_state(world, grounded, &state, edit)?;
    }
    let last_place = proxy.edits.iter().rev().find_map(|e| match e {
        Edit::MoveObject { to, .. } => Some(to),
        _ => None,
    });
    if let (Some(robot), Some(to)) = (acting, last_place) {
        let beside = Edit::MoveRobot { robot: robot.to_string(), to: to.clone() };
        // A robot that cannot reach the fixture stays where it was (such a proposal is not
        // refused here: its search then finds no plan, as a help call cannot place things).
        if let Ok(moved) = apply_to_state(world, grounded, &state, &beside) {
            state = moved;
        }
    }
    Ok(state)
}

/// The wide pool: for each object the plan touches, then each untouched object near the
/// fixtures it visits (nearest first), its state variants, every other fixture (those goals
/// name first, then nearest first), and each variant combined with the nearest placements;
/// then two touched objects placed at once. Interleaved across objects, so a small pool still
/// covers each of them.
pub(crate) fn wide_proposals(
    world: &World,
    grounded: &Grounded,
    start: &State,
    base: &Plan,
    end: &State,
) -> Vec<Proxy> {
    let destinations = super::goal_destinations(world);
    let touched = touched_objects(world, grounded, start, base, end);
    let nearby = nearby_objects(world, grounded, base, end, &touched);
    let every = world.layout.fixtures.len();
    let mut lists: Vec<Vec<Proxy>> = Vec::new();
    let mut placed: Vec<Vec<Proxy>> = Vec::new();
    for object in touched.iter().chain(&nearby) {
        let mut mine = object_proposals(world, grounded, object, end, every, &destinations);
        let (variants, places): (Vec<&Proxy>, Vec<&Proxy>) =
            mine.iter().partition(|p| p.literals.pos.is_empty());
        let combined: Vec<Proxy> = variants
            .iter()
            .flat_map(|v| places.iter().take(COMBINED_PLACEMENTS).map(move |p| variant_then_place(v, p)))
            .collect();
        if touched.contains(object) {
            placed.push(places.iter().take(JOINT_PLACEMENTS).map(|p| (*p).clone()).collect());
        }
        mine.extend(combined);
        lists.push(mine);
    }
    let mut pairs = Vec::new();
    for (i, a) in placed.iter().enumerate() {
        for b in &placed[i + 1..] {
            pairs.extend(a.iter().flat_map(|x| b.iter().map(move |y| joint(&[x, y]))));
        }
    }
    lists.push(pairs);
    interleave(lists)
}

/// A state variant (washed, refilled) and a placement of the same object, with the edits in a
/// plan's order: taken from where it stands (a diner's dish becomes dirty), made clean or full,
/// then put down.
fn variant_then_place(variant: &Proxy, place: &Proxy) -> Proxy {
    let (put, taken) = place.edits.split_last().expect("a placement moves its object");
    let mut out = joint(&[variant, place]);
    out.edits = taken.iter().chain(&variant.edits).chain(std::iter::once(put)).cloned().collect();
    out
}

/// Untouched objects standing within [`NEARBY_WALK`] of a fixture the base plan names, nearest
/// first (then in the world's order).
fn nearby_objects<'w>(
    world: &'w World,
    grounded: &Grounded,
    base: &Plan,
    end: &State,
    touched: &[&str],
) -> Vec<&'w str> {
    let fixtures = &world.layout.fixtures;
    let mut named: HashSet<&str> = HashSet::new();
    for step in base.names(grounded.task()) {
        named.extend(step.trim_matches(|c| c == '(' || c == ')').split(' ').skip(1));
    }
    let visited: Vec<usize> =
        (0..fixtures.len()).filter(|&j| named.contains(fixtures[j].name.as_str())).collect();
    let mut near: Vec<(u64, usize, &str)> = Vec::new();
    for (k, object) in world.objects.iter().enumerate() {
        if touched.contains(&object.name.as_str()) {
            continue;
        }
        let at = |j: usize| grounded.fact(&format!("(at {} {})", object.name, fixtures[j].name));
        let Some(here) = (0..fixtures.len()).find(|&j| at(j).is_some_and(|id| end.has(id))) else { continue };
        let walk = visited.iter().map(|&v| world.travel[v][here]).min();
        if let Some(walk) = walk.filter(|&w| w <= NEARBY_WALK) {
            near.push((walk, k, object.name.as_str()));
        }
    }
    near.sort();
    near.into_iter().map(|(_, _, name)| name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::focused_sampling::tests::cook_makes_oats;
    use crate::focused_sampling::{goal_destinations, proxies};

    #[test]
    fn the_wide_pool_adds_nearby_objects_every_fixture_combined_variants_and_pairs() {
        let (world, g, start, _, base) = cook_makes_oats();
        let end = base.end_state(g.task(), &start);
        let wide = wide_proposals(&world, &g, &start, &base, &end);
        let narrow = proxies(&world, &g, &start, &base, &end, 4, &goal_destinations(&world));
        assert!(wide.len() > 3 * narrow.len(), "{} wide, {} narrow", wide.len(), narrow.len());
        let touched = touched_objects(&world, &g, &start, &base, &end);
        let object =
            |name: &str| name.trim_matches(|c| c == '(' || c == ')').split(' ').nth(1).unwrap().to_string();
        let about =
            |p: &Proxy| p.names.iter().map(|n| object(n.trim_start_matches("(not "))).collect::<Vec<_>>();
        assert!(
            wide.iter().any(|p| about(p).iter().all(|o| !touched.contains(&o.as_str()))),
            "no nearby object"
        );
        let combined = wide.iter().find(|p| p.literals.neg.len() == 1 && p.literals.pos.len() == 1).unwrap();
        assert!(matches!(combined.edits.last(), Some(Edit::MoveObject { .. })), "{:?}", combined.edits);
        let pair = wide.iter().find(|p| p.literals.pos.len() == 2).expect("two objects placed at once");
        assert_ne!(about(pair)[0], about(pair)[1]);
        assert!(wide.iter().all(|p| !p.edits.is_empty() && !p.names.is_empty()));
    }

    #[test]
    fn imagined_sampling_plans_only_the_best_proposals_that_beat_the_base_plan() {
        let (world, g, start, goal, base) = cook_makes_oats();
        let base_end = base.end_state(g.task(), &start);
        let imagine = ImaginedScreen { pool: 150, plan_best: 4 };
        let options = SamplingOptions { imagine: Some(imagine), ..SamplingOptions::default() };
        // A future the same everywhere: nothing beats the base plan, nothing is planned.
        let mut flat = |ends: &[State]| Ok(vec![0.0; ends.len()]);
        let (candidates, report) =
            imagined_sampling(&world, &g, &start, &goal, &base, &options, &mut flat).unwrap();
        assert!(
            report.proposed <= 150 && report.imagined > 10 && report.imagined <= report.proposed,
            "{report:?}"
        );
        assert_eq!((report.screened_in, report.planned, candidates.len()), (0, 0, 1));
        // Proposals proven to need more help than the base plan calls are refused before the
        // screen, so they are counted even though nothing is planned, and never imagined.
        assert!(
            report.needs_help > 0 && report.imagined + report.needs_help <= report.proposed,
            "{report:?}"
        );
        // A future that likes only ends with something newly at the sink: those are screened
        // in, the best few planned, and each candidate kept leaves something at the sink.
        let at_sink: Vec<_> =
            world.objects.iter().filter_map(|o| g.fact(&format!("(at {} sink)", o.name))).collect();
        let new_at_sink = |e: &State| at_sink.iter().any(|&f| e.has(f) && !base_end.has(f));
        let mut sink =
            |ends: &[State]| Ok(ends.iter().map(|e| if new_at_sink(e) { 0.0 } else { 100.0 }).collect());
        let (candidates, report) =
            imagined_sampling(&world, &g, &start, &goal, &base, &options, &mut sink).unwrap();
        assert!(report.screened_in > 4 && report.planned == 4, "{report:?}");
        // Planned at once, the same candidates and report.
        let at_once = SamplingOptions { workers: crate::workers::testing::backwards(), ..options.clone() };
        let again = imagined_sampling(&world, &g, &start, &goal, &base, &at_once, &mut sink).unwrap();
        assert_eq!(again, (candidates.clone(), report));
        assert_eq!(report.screened_out, report.imagined - 4);
        assert!(report.accepted > 0 && candidates.len() == 1 + report.accepted as usize, "{report:?}");
        assert_eq!(candidates[0].plan, base);
        for c in &candidates[1..] {
            assert!(new_at_sink(&c.end), "{:?} leaves nothing new at the sink", c.augmentation);
            assert!(goal.holds(&c.end) && c.help_calls <= candidates[0].help_calls);
            assert_eq!(c.end, c.plan.end_state(g.task(), &start));
        }
        // A screen that does not answer every imagined end is an error, not a panic.
        let mut short = |_: &[State]| Ok(vec![0.0]);
        let err = imagined_sampling(&world, &g, &start, &goal, &base, &options, &mut short).unwrap_err();
        assert!(err.to_string().contains("values for"), "{err}");
        // An estimator that fails fails the sampling.
        let mut broken = |_: &[State]| Err(CoreError::UnknownPolicy("none".into()));
        assert!(imagined_sampling(&world, &g, &start, &goal, &base, &options, &mut broken).is_err());
    }

    #[test]
    fn an_illegal_edit_imagines_nothing_and_a_legal_one_puts_the_robot_beside() {
        let (world, g, start, _, base) = cook_makes_oats();
        let end = base.end_state(g.task(), &start);
        let put = |object: &str, to: &str| Proxy {
            names: vec![format!("(at {object} {to})")],
            literals: Default::default(),
            edits: vec![Edit::MoveObject { object: object.into(), to: to.into() }],
        };
        let at = |s: &State, fact: String| g.fact(&fact).is_some_and(|id| s.has(id));
        let bowl = &world.objects.iter().find(|o| o.class == "bowl").unwrap().name;
        // Something on the stove, then a bowl there too: illegal.
        let pans: Vec<&str> =
            world.objects.iter().filter(|o| o.class == "pan").map(|o| o.name.as_str()).collect();
        let full = pans.iter().find_map(|p| imagine(&world, &g, &end, &put(p, "stove"), None).ok()).unwrap();
        let err = imagine(&world, &g, &full, &put(bowl, "stove"), Some("cook")).unwrap_err().to_string();
        assert!(err.contains("the stove holds one item"), "{err}");
        // A bowl to the sink: the cook is imagined beside it.
        let state = imagine(&world, &g, &end, &put(bowl, "sink"), Some("cook")).unwrap();
        assert!(at(&state, format!("(at {bowl} sink)")) && at(&state, "(robot-at cook sink)".into()));
        // To a dining table, which only the Server reaches: the cleaner stays where it was.
        let table = &world.layout.fixtures.iter().find(|f| f.class == "dining-table").unwrap().name;
        let state = imagine(&world, &g, &end, &put(bowl, table), Some("cleaner")).unwrap();
        assert!(at(&state, format!("(at {bowl} {table})")));
        assert!(!at(&state, format!("(robot-at cleaner {table})")));
        let moved_robot: Vec<String> = world
            .layout
            .fixtures
            .iter()
            .map(|f| format!("(robot-at cleaner {})", f.name))
            .filter(|f| g.fact(f).is_some_and(|id| end.has(id) != state.has(id)))
            .collect();
        assert!(moved_robot.is_empty(), "{moved_robot:?}");
    }
}
