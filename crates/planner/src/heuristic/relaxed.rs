//! The delete relaxation: unary operators and the exploration behind h_max, h_add and h_FF.
//!
//! Negative preconditions and goals are dropped, which only relaxes further, so h_max stays
//! admissible. A conditional effect becomes a unary operator whose preconditions include its
//! condition.

use super::Heuristic;
use crate::state::State;
use crate::task::{Cost, FactId, Goal, OpId, Task};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Cost of an unreachable fact.
pub const INFINITE: Cost = Cost::MAX;

/// The relaxed task, built once per grounded task and shared by every heuristic instance.
#[derive(Debug, Clone)]
pub struct RelaxedTask {
    num_facts: usize,
    /// Unary operator u has preconditions `pre[pre_start[u]..pre_start[u+1]]`.
    pre_start: Vec<u32>,
    pre: Vec<FactId>,
    /// Its single effect, source operator and cost.
    pub(crate) eff: Vec<FactId>,
    pub(crate) op: Vec<OpId>,
    cost: Vec<Cost>,
    /// Unary operators with fact f as a precondition: `watch[watch_start[f]..watch_start[f+1]]`.
    watch_start: Vec<u32>,
    watch: Vec<u32>,
    no_pre: Vec<u32>,
}

impl RelaxedTask {
    /// The relaxation of `task`.
    pub fn new(task: &Task) -> RelaxedTask {
        let mut r = RelaxedTask {
            num_facts: task.num_facts(),
            pre_start: vec![0],
            pre: Vec::new(),
            eff: Vec::new(),
            op: Vec::new(),
            cost: Vec::new(),
            watch_start: Vec::new(),
            watch: Vec::new(),
            no_pre: Vec::new(),
        };
        for (i, o) in task.operators.iter().enumerate() {
            let mut push = |pre: Vec<FactId>, adds: &[FactId]| {
                for &a in adds {
                    r.pre.extend_from_slice(&pre);
                    r.pre_start.push(r.pre.len() as u32);
                    r.eff.push(a);
                    r.op.push(i as OpId);
                    r.cost.push(o.cost);
                }
            };
            let mut base = o.pre.pos.clone();
            base.sort_unstable();
            base.dedup();
            push(base.clone(), &o.add);
            for c in &o.conditional {
                let mut pre = base.clone();
                pre.extend_from_slice(&c.condition.pos);
                pre.sort_unstable();
                pre.dedup();
                push(pre, &c.add);
            }
        }
        let mut counts = vec![0u32; r.num_facts + 1];
        for &f in &r.pre {
            counts[f as usize + 1] += 1;
        }
        for f in 0..r.num_facts {
            counts[f + 1] += counts[f];
        }
        r.watch_start = counts.clone();
        r.watch = vec![0; r.pre.len()];
        let mut fill = counts;
        for u in 0..r.eff.len() {
            let (a, b) = (r.pre_start[u] as usize, r.pre_start[u + 1] as usize);
            if a == b {
                r.no_pre.push(u as u32);
            }
            for &f in &r.pre[a..b] {
                r.watch[fill[f as usize] as usize] = u as u32;
                fill[f as usize] += 1;
            }
        }
        r
    }

    /// The preconditions of unary operator `u`.
    pub(crate) fn pre_of(&self, u: u32) -> &[FactId] {
        &self.pre[self.pre_start[u as usize] as usize..self.pre_start[u as usize + 1] as usize]
    }

    fn watchers(&self, f: FactId) -> &[u32] {
        &self.watch[self.watch_start[f as usize] as usize..self.watch_start[f as usize + 1] as usize]
    }
}

/// How a unary operator's precondition costs combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// h_add
    Add,
    /// h_max
    Max,
}

/// One relaxed exploration's working memory, reused between evaluations.
pub struct RelaxedExploration<'t> {
    pub(crate) relaxed: &'t RelaxedTask,
    pub(crate) goal: &'t Goal,
    combine: Combine,
    pub(crate) fact_cost: Vec<Cost>,
    /// The unary operator that first reached each fact at its final cost (h_add's best supporter).
    pub(crate) reached_by: Vec<u32>,
    unsatisfied: Vec<u32>,
    accumulated: Vec<Cost>,
    heap: BinaryHeap<Reverse<(Cost, FactId)>>,
}

impl<'t> RelaxedExploration<'t> {
    /// For `goal`, combining costs by `combine`.
    pub fn new(relaxed: &'t RelaxedTask, goal: &'t Goal, combine: Combine) -> Self {
        RelaxedExploration {
            relaxed,
            goal,
            combine,
            fact_cost: vec![INFINITE; relaxed.num_facts],
            reached_by: vec![u32::MAX; relaxed.num_facts],
            unsatisfied: vec![0; relaxed.eff.len()],
            accumulated: vec![0; relaxed.eff.len()],
            heap: BinaryHeap::new(),
        }
    }

    fn relax(&mut self, u: u32, cost: Cost) {
        let f = self.relaxed.eff[u as usize];
        if cost < self.fact_cost[f as usize] {
            self.fact_cost[f as usize] = cost;
            self.reached_by[f as usize] = u;
            self.heap.push(Reverse((cost, f)));
        }
    }

    /// Computes every fact's relaxed cost from `state` (stopping early when the goal is a single
    /// conjunction and all of it is settled).
    pub fn explore(&mut self, state: &State) {
        let r = self.relaxed;
        self.fact_cost.fill(INFINITE);
        self.reached_by.fill(u32::MAX);
        self.accumulated.fill(0);
        for u in 0..r.eff.len() {
            self.unsatisfied[u] = r.pre_start[u + 1] - r.pre_start[u];
        }
        self.heap.clear();
        for f in state.facts() {
            self.fact_cost[f as usize] = 0;
            self.heap.push(Reverse((0, f)));
        }
        for &u in &r.no_pre {
            self.relax(u, r.cost[u as usize]);
        }
        let mut goals_left = match self.goal.alternatives.as_slice() {
            [only] => {
                let mut g = only.pos.clone();
                g.sort_unstable();
                g.dedup();
                g.len()
            }
            _ => usize::MAX,
        };
        let single = self.goal.alternatives.len() == 1;
        while let Some(Reverse((c, f))) = self.heap.pop() {
            if c > self.fact_cost[f as usize] {
                continue;
            }
            if single && self.goal.alternatives[0].pos.contains(&f) {
                goals_left -= 1;
                if goals_left == 0 {
                    break;
                }
            }
            for &u in r.watchers(f) {
                let ui = u as usize;
                self.accumulated[ui] = match self.combine {
                    Combine::Add => self.accumulated[ui].saturating_add(c),
                    Combine::Max => self.accumulated[ui].max(c),
                };
                self.unsatisfied[ui] -= 1;
                if self.unsatisfied[ui] == 0 {
                    self.relax(u, self.accumulated[ui].saturating_add(r.cost[ui]));
                }
            }
        }
    }

    /// The value of each goal alternative after [`explore`](Self::explore); the best one's index.
    pub fn best_alternative(&self) -> Option<(usize, Cost)> {
        let mut best: Option<(usize, Cost)> = None;
        for (i, alt) in self.goal.alternatives.iter().enumerate() {
            let mut v: Cost = 0;
            for &f in &alt.pos {
                let c = self.fact_cost[f as usize];
                if c == INFINITE {
                    v = INFINITE;
                    break;
                }
                v = match self.combine {
                    Combine::Add => v.saturating_add(c),
                    Combine::Max => v.max(c),
                };
            }
            if v != INFINITE && best.is_none_or(|(_, b)| v < b) {
                best = Some((i, v));
            }
        }
        best
    }
}

impl Heuristic for RelaxedExploration<'_> {
    fn evaluate(&mut self, state: &State) -> Option<Cost> {
        if self.goal.holds(state) {
            return Some(0);
        }
        self.explore(state);
        self.best_alternative().map(|(_, v)| v)
    }
}
