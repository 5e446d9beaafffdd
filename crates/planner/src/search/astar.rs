//! Eager A*: expand by f = g + w·h, ties on lower h, then first in first out. With w = 1 and an
//! admissible, consistent heuristic (blind, h_max) the first goal expanded is optimal; with
//! w > 1 (weighted A*) plans cost at most w times the optimum for an admissible h, and the
//! search is much faster. A state reached again more cheaply is reopened.

use super::{Limits, Outcome, SearchSpace};
use crate::heuristic::Heuristic;
use crate::state::State;
use crate::task::{Cost, Goal};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

pub(super) fn run(
    space: &mut SearchSpace<'_>,
    h: &mut dyn Heuristic,
    init: &State,
    goal: &Goal,
    limits: &mut Limits,
    weight: u32,
) -> Outcome {
    let f_of = |g: Cost, h: Cost| g.saturating_add(h.saturating_mul(weight as Cost));
    let mut open: BinaryHeap<Reverse<(Cost, Cost, u64, u32)>> = BinaryHeap::new();
    let mut seq = 0u64;
    let mut hval: Vec<Option<Cost>> = Vec::new();
    let root = space.root(init);
    if let Some(limit) = limits.evaluate(space) {
        return Outcome::LimitReached(limit);
    }
    let Some(h0) = h.evaluate(init) else { return Outcome::Unsolvable };
    hval.push(Some(h0));
    open.push(Reverse((f_of(0, h0), h0, seq, root)));
    let mut ops = Vec::new();
    while let Some(Reverse((f, hv, _, id))) = open.pop() {
        let g = space.nodes[id as usize].g;
        if f != f_of(g, hv) || space.nodes[id as usize].closed_at == Some(g) {
            continue; // stale entry
        }
        space.nodes[id as usize].closed_at = Some(g);
        let state = space.registry.get(id);
        if goal.holds(&state) {
            return Outcome::Solved(space.plan_to(id));
        }
        if let Some(limit) = limits.expand(space) {
            return Outcome::LimitReached(limit);
        }
        space.successors(&state, &mut ops);
        for &op in &ops {
            let (succ, cost) = space.apply(&state, op);
            let new_g = g.saturating_add(cost);
            let (sid, new) = space.register(&succ, id, op, new_g);
            let hs = if new {
                if let Some(limit) = limits.evaluate(space) {
                    return Outcome::LimitReached(limit);
                }
                let v = h.evaluate(&succ);
                hval.push(v);
                v
            } else if new_g < space.nodes[sid as usize].g {
                space.reparent(sid, id, op, new_g);
                hval[sid as usize]
            } else {
                continue;
            };
            if let Some(hs) = hs {
                seq += 1;
                open.push(Reverse((f_of(new_g, hs), hs, seq, sid)));
            }
        }
    }
    Outcome::Unsolvable
}
