//! Lazy greedy best-first search: successors enter the open list with their parent's h and are
//! evaluated only when taken out, so most are never evaluated. Preferred successors go first and
//! into the preferred queue of an alternation open list. Fast Downward's `lazy_greedy`.

use super::open::AlternationOpen;
use super::{Limits, Outcome, SearchSpace};
use crate::heuristic::Heuristic;
use crate::state::State;
use crate::task::{Cost, Goal, OpId};

pub(super) fn run(
    space: &mut SearchSpace<'_>,
    h: &mut dyn Heuristic,
    init: &State,
    goal: &Goal,
    limits: &mut Limits,
) -> Outcome {
    let mut open: AlternationOpen<(u32, OpId)> = AlternationOpen::new();
    let root = space.root(init);
    if let Some(limit) = limits.evaluate(space) {
        return Outcome::LimitReached(limit);
    }
    let Some(h0) = h.evaluate(init) else { return Outcome::Unsolvable };
    let mut best: Cost = h0;
    let mut ops = Vec::new();
    let mut current = (root, init.clone(), h0);
    loop {
        let (id, state, hv) = current;
        if goal.holds(&state) {
            return Outcome::Solved(space.plan_to(id));
        }
        if let Some(limit) = limits.expand(space) {
            return Outcome::LimitReached(limit);
        }
        space.successors(&state, &mut ops);
        let pref = h.preferred();
        // Preferred first, so that among equal keys they are taken first.
        for pass in [true, false] {
            for &op in &ops {
                let is_pref = pref.binary_search(&op).is_ok();
                if is_pref == pass {
                    space.stats.generated += 1;
                    open.push(hv, (id, op), is_pref);
                }
            }
        }
        current = loop {
            let Some((parent, op)) = open.pop() else { return Outcome::Unsolvable };
            let parent_state = space.registry.get(parent);
            let (succ, cost) = space.apply_uncounted(&parent_state, op);
            let g = space.nodes[parent as usize].g.saturating_add(cost);
            let (sid, new) = space.register(&succ, parent, op, g);
            if !new {
                continue;
            }
            if let Some(limit) = limits.evaluate(space) {
                return Outcome::LimitReached(limit);
            }
            if let Some(hs) = h.evaluate(&succ) {
                if hs < best {
                    best = hs;
                    open.boost();
                }
                break (sid, succ, hs);
            }
        };
    }
}
