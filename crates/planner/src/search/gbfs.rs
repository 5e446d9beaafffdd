//! Eager greedy best-first search: expand by h alone, states evaluated when generated, with
//! preferred operators in an alternation open list. No reopening: plans are not optimal.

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
    let mut open = AlternationOpen::new();
    let mut preferred: Vec<Vec<OpId>> = Vec::new();
    let mut closed: Vec<bool> = Vec::new();
    let root = space.root(init);
    if let Some(limit) = limits.evaluate(space) {
        return Outcome::LimitReached(limit);
    }
    let Some(h0) = h.evaluate(init) else { return Outcome::Unsolvable };
    preferred.push(h.preferred().to_vec());
    closed.push(false);
    open.push(h0, root, false);
    let mut best: Cost = h0;
    let mut ops = Vec::new();
    while let Some(id) = open.pop() {
        if closed[id as usize] {
            continue;
        }
        closed[id as usize] = true;
        let state = space.registry.get(id);
        if goal.holds(&state) {
            return Outcome::Solved(space.plan_to(id));
        }
        if let Some(limit) = limits.expand(space) {
            return Outcome::LimitReached(limit);
        }
        let g = space.nodes[id as usize].g;
        let pref = std::mem::take(&mut preferred[id as usize]);
        space.successors(&state, &mut ops);
        for &op in &ops {
            let (succ, cost) = space.apply(&state, op);
            let (sid, new) = space.register(&succ, id, op, g.saturating_add(cost));
            if !new {
                continue;
            }
            if let Some(limit) = limits.evaluate(space) {
                return Outcome::LimitReached(limit);
            }
            let hs = h.evaluate(&succ);
            preferred.push(h.preferred().to_vec());
            closed.push(false);
            let Some(hs) = hs else {
                closed[sid as usize] = true;
                continue;
            };
            if hs < best {
                best = hs;
                open.boost();
            }
            open.push(hs, sid, pref.binary_search(&op).is_ok());
        }
    }
    Outcome::Unsolvable
}
