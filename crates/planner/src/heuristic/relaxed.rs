//! The delete relaxation: relaxed operators and the exploration behind h_max, h_add and h_FF.
//!
//! Negative literals are not dropped: as Fast Downward's translator does, each fact f gets a
//! complement "not f" (index `n + f`), true in the relaxed start wherever f is false and added
//! by every operator that deletes f. Negative preconditions, effect conditions and goals then
//! count in the relaxation ("this pan must be washed first", "the stove must be cleared"), and
//! h_max stays admissible, since every real plan is still a relaxed plan. Each operator becomes one relaxed operator with all its adds (one precondition
//! counter for all its effects, rather than one unary operator per effect); a conditional effect
//! becomes its own relaxed operator whose preconditions include its condition.

use super::Heuristic;
use crate::state::State;
use crate::task::{literal_ids, Cost, FactId, Goal, OpId, Task};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Cost of an unreachable fact.
pub const INFINITE: Cost = Cost::MAX;

/// The relaxed task, built once per grounded task and shared by every heuristic instance.
#[derive(Debug, Clone)]
pub struct RelaxedTask {
    /// Facts of the task; relaxed facts are twice as many (facts and their complements).
    num_facts: usize,
    /// Relaxed operator u has preconditions `pre[pre_start[u]..pre_start[u+1]]`.
    pre_start: Vec<u32>,
    pre: Vec<FactId>,
    /// Its adds `eff[eff_start[u]..eff_start[u+1]]`, source operator and cost.
    eff_start: Vec<u32>,
    eff: Vec<FactId>,
    pub(crate) op: Vec<OpId>,
    cost: Vec<Cost>,
    /// Unary operators with fact f as a precondition: `watch[watch_start[f]..watch_start[f+1]]`.
    watch_start: Vec<u32>,
    watch: Vec<u32>,
    no_pre: Vec<u32>,
    /// Each unary operator's [`Pending`] before an exploration: all its preconditions left.
    initial_pending: Vec<Pending>,
    /// The unary operators with preconditions, in the order the exploration fires those whose
    /// preconditions all hold in the state it starts from ([`RelaxedTask::start_order`]).
    start_order: Vec<u32>,
    min_cost: Cost,
    max_cost: Cost,
}

/// What a unary operator waits for during an exploration: how many of its preconditions are
/// not yet reached, and their costs so far (summed for h_add, their maximum for h_max).
#[derive(Debug, Clone, Copy, Default)]
struct Pending {
    unsatisfied: u32,
    accumulated: Cost,
}

impl RelaxedTask {
    /// The relaxation of `task`.
    pub fn new(task: &Task) -> RelaxedTask {
        Self::restricted(task, &vec![true; task.operators.len()], false)
    }

    /// The relaxation of `task` with only the operators for which `keep` is true; with
    /// `unit_costs`, every operator costs 1 in it (the heuristic then counts actions).
    pub fn restricted(task: &Task, keep: &[bool], unit_costs: bool) -> RelaxedTask {
        let mut r = RelaxedTask {
            num_facts: task.num_facts(),
            pre_start: vec![0],
            pre: Vec::new(),
            eff_start: vec![0],
            eff: Vec::new(),
            op: Vec::new(),
            cost: Vec::new(),
            watch_start: Vec::new(),
            watch: Vec::new(),
            no_pre: Vec::new(),
            initial_pending: Vec::new(),
            start_order: Vec::new(),
            min_cost: 0,
            max_cost: 0,
        };
        let literals = |pos: &[FactId], neg: &[FactId]| literal_ids(task.num_facts(), pos, neg);
        for (i, o) in task.operators.iter().enumerate().filter(|(i, _)| keep[*i]) {
            let mut push = |pre: Vec<FactId>, add: &[FactId], del: &[FactId]| {
                if !changes_something(add, del) {
                    return;
                }
                r.pre.extend_from_slice(&pre);
                r.pre_start.push(r.pre.len() as u32);
                r.eff.extend_from_slice(&literals(add, del));
                r.eff_start.push(r.eff.len() as u32);
                r.op.push(i as OpId);
                r.cost.push(if unit_costs { 1 } else { o.cost });
            };
            let base = literals(&o.pre.pos, &o.pre.neg);
            push(base.clone(), &o.add, &o.del);
            for c in &o.conditional {
                let mut pre = base.clone();
                pre.extend(literals(&c.condition.pos, &c.condition.neg));
                pre.sort_unstable();
                pre.dedup();
                push(pre, &c.add, &c.del);
            }
        }
        r.initial_pending =
            r.pre_start.windows(2).map(|w| Pending { unsatisfied: w[1] - w[0], accumulated: 0 }).collect();
        r.max_cost = r.cost.iter().copied().max().unwrap_or(0);
        r.min_cost = r.cost.iter().copied().min().unwrap_or(0);
        r.start_order = r.start_order();
        let size = 2 * r.num_facts;
        let mut counts = vec![0u32; size + 1];
        for &f in &r.pre {
            counts[f as usize + 1] += 1;
        }
        for f in 0..size {
            counts[f + 1] += counts[f];
        }
        r.watch_start = counts.clone();
        r.watch = vec![0; r.pre.len()];
        let mut fill = counts;
        for u in 0..r.op.len() {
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

    /// The order in which the exploration, settling the start's facts from its bucket queue
    /// (a stack: the facts pushed in increasing order come out in decreasing order, each true
    /// one as fact f or its complement n + f), fires the operators whose preconditions all hold
    /// there: an operator fires when its precondition on the lowest fact is settled, and the
    /// operators waiting on one fact fire in increasing order. With no operator of cost 0
    /// nothing else is settled at cost 0 in between, so the order depends on no state.
    fn start_order(&self) -> Vec<u32> {
        let n = self.num_facts as FactId;
        let last_settled = |u: u32| self.pre_of(u).iter().map(|&l| l % n).min();
        let mut order: Vec<(FactId, u32)> =
            (0..self.op.len() as u32).filter_map(|u| last_settled(u).map(|f| (f, u))).collect();
        order.sort_unstable_by_key(|&(f, u)| (Reverse(f), u));
        order.into_iter().map(|(_, u)| u).collect()
    }

    /// The same relaxation choosing its exploration's queue as one whose dearest operator
    /// costs `max_cost` would: a restriction that drops the dearest operators must not switch
    /// from the bucket queue to the heap (or back), which would break ties among facts of
    /// equal cost in another order.
    pub fn with_queue_of(mut self, max_cost: Cost) -> RelaxedTask {
        self.max_cost = max_cost;
        self
    }

    /// The relaxed facts (facts and complements) reachable from `state`, as a set over the
    /// `2 × facts` relaxed facts: those to which an exploration gives a finite cost, found
    /// without costs or a queue, since a search asks it of its start only to prune.
    pub fn reachable_from(&self, state: &State) -> State {
        let n = self.num_facts as FactId;
        let mut reached = State::empty(2 * self.num_facts);
        let mut left: Vec<u32> = self.initial_pending.iter().map(|p| p.unsatisfied).collect();
        let mut work: Vec<FactId> = Vec::with_capacity(2 * self.num_facts);
        let reach = |l: FactId, reached: &mut State, work: &mut Vec<FactId>| {
            if !reached.has(l) {
                reached.insert(l);
                work.push(l);
            }
        };
        for f in 0..n {
            reach(if state.has(f) { f } else { n + f }, &mut reached, &mut work);
        }
        for &u in &self.no_pre {
            self.effects_of(u).iter().for_each(|&l| reach(l, &mut reached, &mut work));
        }
        while let Some(f) = work.pop() {
            for &u in self.watchers(f) {
                left[u as usize] -= 1;
                if left[u as usize] == 0 {
                    self.effects_of(u).iter().for_each(|&l| reach(l, &mut reached, &mut work));
                }
            }
        }
        reached
    }

    /// The cost of its dearest operator.
    pub fn max_cost(&self) -> Cost {
        self.max_cost
    }

    /// Whether relaxed fact `f` (a fact or a complement) holds in `s`.
    #[inline]
    pub(crate) fn holds(&self, s: &State, f: FactId) -> bool {
        let n = self.num_facts as FactId;
        if f < n {
            s.has(f)
        } else {
            !s.has(f - n)
        }
    }

    /// A conjunction's literals as relaxed facts.
    pub(crate) fn literals(&self, c: &crate::task::Conjunction) -> Vec<FactId> {
        let n = self.num_facts as FactId;
        c.pos.iter().copied().chain(c.neg.iter().map(|&f| n + f)).collect()
    }

    /// The preconditions of unary operator `u`.
    pub(crate) fn pre_of(&self, u: u32) -> &[FactId] {
        &self.pre[self.pre_start[u as usize] as usize..self.pre_start[u as usize + 1] as usize]
    }

    fn effects_of(&self, u: u32) -> &[FactId] {
        &self.eff[self.eff_start[u as usize] as usize..self.eff_start[u as usize + 1] as usize]
    }

    fn watchers(&self, f: FactId) -> &[u32] {
        &self.watch[self.watch_start[f as usize] as usize..self.watch_start[f as usize + 1] as usize]
    }
}

/// Whether an effect becomes a unary operator of the relaxation: one that adds and deletes
/// nothing cannot change a relaxed state, so [`RelaxedTask::restricted`] leaves it out and
/// [`max_relaxed_cost`] does not count its cost.
fn changes_something(add: &[FactId], del: &[FactId]) -> bool {
    !add.is_empty() || !del.is_empty()
}

/// The cost of the dearest operator among `keep` with an effect in the relaxation (with
/// `unit_costs`, 1 if there is one): the `max_cost` that [`RelaxedTask::restricted`] with the
/// same arguments reports, without building it.
pub fn max_relaxed_cost(task: &Task, keep: &[bool], unit_costs: bool) -> Cost {
    let has_effect = |o: &crate::task::Operator| {
        changes_something(&o.add, &o.del) || o.conditional.iter().any(|c| changes_something(&c.add, &c.del))
    };
    let kept = task.operators.iter().zip(keep).filter(|(o, &k)| k && has_effect(o));
    kept.map(|(o, _)| if unit_costs { 1 } else { o.cost }).max().unwrap_or(0)
}

/// The operators among `keep` that can matter to `goal` in the relaxation: those with an effect
/// that adds (or, through its complement, deletes) a goal literal or a precondition or
/// condition of an effect that matters, found backwards from the goal.
///
/// The relaxed exploration restricted to these gives every fact that matters the same cost
/// and the same best supporter as the unrestricted one, so h_max, h_add, h_FF and FF's preferred
/// operators are unchanged: the operators left out only add facts that no operator kept needs,
/// so they never lower a cost that matters, and the facts they would have put in the queue
/// leave the order of the others as it was (each cost's bucket is a stack; a fact that does not
/// matter only ever fires operators that do not matter).
pub fn goal_relevant(task: &Task, keep: &[bool], goal: &Goal) -> Vec<bool> {
    use crate::task::Conjunction;
    let n = task.num_facts() as FactId;
    let literals = |c: &Conjunction| -> Vec<FactId> {
        c.pos.iter().copied().chain(c.neg.iter().map(|&f| n + f)).collect()
    };
    // Every effect of a kept operator: its operator and what it needs (the precondition and
    // its condition); and for each relaxed fact, the effects that add it.
    let mut effects: Vec<(usize, [&Conjunction; 2])> = Vec::new();
    let mut adders: Vec<Vec<u32>> = vec![Vec::new(); 2 * n as usize];
    for (i, o) in task.operators.iter().enumerate().filter(|(i, _)| keep[*i]) {
        let base = std::iter::once(([&o.pre, &o.pre], &o.add, &o.del));
        let conditional = o.conditional.iter().map(|c| ([&o.pre, &c.condition], &c.add, &c.del));
        for (needs, add, del) in base.chain(conditional) {
            let e = effects.len() as u32;
            add.iter().for_each(|&f| adders[f as usize].push(e));
            del.iter().for_each(|&f| adders[(n + f) as usize].push(e));
            effects.push((i, needs));
        }
    }
    let mut matters = vec![false; 2 * n as usize];
    let mut work: Vec<FactId> = Vec::new();
    let need = |facts: Vec<FactId>, matters: &mut [bool], work: &mut Vec<FactId>| {
        for f in facts {
            if !std::mem::replace(&mut matters[f as usize], true) {
                work.push(f);
            }
        }
    };
    for alternative in &goal.alternatives {
        need(literals(alternative), &mut matters, &mut work);
    }
    let mut used = vec![false; effects.len()];
    let mut relevant = vec![false; task.operators.len()];
    while let Some(f) = work.pop() {
        for &e in &adders[f as usize] {
            if std::mem::replace(&mut used[e as usize], true) {
                continue;
            }
            let (op, needs) = effects[e as usize];
            relevant[op] = true;
            for c in needs {
                need(literals(c), &mut matters, &mut work);
            }
        }
    }
    relevant
}

/// How a unary operator's precondition costs combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// h_add
    Add,
    /// h_max
    Max,
}

/// Unit-like costs (every action at most this) use a bucket queue; larger ones a binary heap.
const BUCKET_COST_LIMIT: Cost = 1000;

/// The exploration's priority queue. Keys only grow during one exploration (a unary operator
/// fires at no less than the cost of the fact that fired it), which a bucket queue needs.
enum Queue {
    /// `top` is the highest bucket pushed to since the last clear, where `pop`'s scan ends;
    /// `filled` lists the buckets that were empty when pushed to, so that clearing touches only
    /// those: an exploration that stops at the goal's cost leaves a few facts in buckets up to a
    /// help action's cost above it, and clearing every bucket between would cost in proportion
    /// to the costs skipped, not to the facts pushed.
    Buckets {
        buckets: Vec<Vec<FactId>>,
        filled: Vec<usize>,
        current: usize,
        top: usize,
    },
    Heap(BinaryHeap<Reverse<(Cost, FactId)>>),
}

impl Queue {
    fn clear(&mut self) {
        match self {
            Queue::Buckets { buckets, filled, current, top } => {
                filled.drain(..).for_each(|c| buckets[c].clear());
                *current = 0;
                *top = 0;
            }
            Queue::Heap(h) => h.clear(),
        }
    }

    #[inline]
    fn push(&mut self, cost: Cost, f: FactId) {
        match self {
            Queue::Buckets { buckets, filled, top, .. } => {
                let c = cost as usize;
                if c >= buckets.len() {
                    buckets.resize_with(c + 1, Vec::new);
                }
                let bucket = &mut buckets[c];
                if bucket.is_empty() {
                    filled.push(c);
                }
                bucket.push(f);
                *top = (*top).max(c);
            }
            Queue::Heap(h) => h.push(Reverse((cost, f))),
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<(Cost, FactId)> {
        match self {
            Queue::Buckets { buckets, current, top, .. } => {
                while *current <= *top && *current < buckets.len() {
                    if let Some(f) = buckets[*current].pop() {
                        return Some((*current as Cost, f));
                    }
                    *current += 1;
                }
                None
            }
            Queue::Heap(h) => h.pop().map(|Reverse(x)| x),
        }
    }
}

/// One relaxed exploration's working memory, reused between evaluations.
pub struct RelaxedExploration<'t> {
    pub(crate) relaxed: &'t RelaxedTask,
    pub(crate) goal: &'t Goal,
    combine: Combine,
    pub(crate) fact_cost: Vec<Cost>,
    /// The unary operator that first reached each fact at its final cost (h_add's best
    /// supporter). Meaningful only for the facts the last exploration gave a finite cost and
    /// that do not hold in its state: every such cost was set together with its supporter
    /// (`relax`), so the other entries are left from earlier explorations, not cleared.
    pub(crate) reached_by: Vec<u32>,
    /// Per unary operator, what its preconditions have left and what they have cost so far.
    pending: Vec<Pending>,
    queue: Queue,
    /// Each goal alternative as relaxed facts.
    pub(crate) goal_facts: Vec<Vec<FactId>>,
    /// For each relaxed fact, the goal alternatives it belongs to (each pair once).
    alternatives_of: Vec<Vec<u32>>,
    /// Per alternative, how many of its facts have yet to be settled in this exploration.
    unsettled: Vec<u32>,
    /// The goal's literals, each once.
    goal_literals: Vec<FactId>,
    /// Each unary operator's adds that can matter to the goal ([`Effects::that_matter`]).
    effects: Effects,
    /// What the last exploration started from, kept so that the next one can start from the
    /// facts that changed; `None` when the start is settled from the queue.
    start: Option<Start>,
    /// When the goal's alternatives are those of several goals ([`RelaxedExploration::for_goals`]):
    /// which are whose, and where each goal's own exploration would have stopped.
    groups: Option<Groups>,
}

/// The goals of an exploration for several goals at once: goal k's alternatives are
/// `first[k]..first[k + 1]` of the exploration's, and during an exploration `open[k]` of them
/// are unsettled, `best[k]` is the value of its best settled one, and `done[k]` says whether
/// its own exploration would have stopped by now. The exploration stops once goal `target`'s
/// would have.
#[derive(Debug, Clone)]
struct Groups {
    first: Vec<u32>,
    goal_of: Vec<u32>,
    open: Vec<u32>,
    best: Vec<Cost>,
    done: Vec<bool>,
    target: usize,
}

impl Groups {
    fn new(first: Vec<u32>) -> Groups {
        let goals = first.len() - 1;
        let goal_of = (0..goals as u32)
            .flat_map(|k| (first[k as usize]..first[k as usize + 1]).map(move |_| k))
            .collect();
        Groups {
            first,
            goal_of,
            open: vec![0; goals],
            best: vec![INFINITE; goals],
            done: vec![true; goals],
            target: 0,
        }
    }

    /// Sets each goal up as a one-goal exploration starts: its non-empty alternatives open, and
    /// its bound 0 if one is empty; a goal with no alternative, or none open, is done already.
    fn start(&mut self, goal_facts: &[Vec<FactId>]) {
        for k in 0..self.open.len() {
            let alternatives = &goal_facts[self.first[k] as usize..self.first[k + 1] as usize];
            let open = alternatives.iter().filter(|alt| !alt.is_empty()).count();
            self.open[k] = open as u32;
            self.best[k] = if open < alternatives.len() { 0 } else { INFINITE };
            self.done[k] = open == 0;
        }
    }

    /// Marks done every goal whose own exploration would stop at a fact of cost `c` (its best
    /// settled alternative is cheaper); returns the lowest bound of the goals left.
    fn pass(&mut self, c: Cost) -> Cost {
        let mut lowest = INFINITE;
        for k in 0..self.open.len() {
            if self.done[k] {
                continue;
            }
            if c > self.best[k] {
                self.done[k] = true;
            } else {
                lowest = lowest.min(self.best[k]);
            }
        }
        lowest
    }

    /// Whether the exploration has gone as far as the target goal's own.
    fn target_done(&self) -> bool {
        self.done[self.target]
    }
}

/// The adds of each unary operator, `add[start[u]..start[u + 1]]`.
#[derive(Debug, Clone)]
struct Effects {
    start: Vec<u32>,
    add: Vec<FactId>,
}

impl Effects {
    /// The adds of `r`'s operators that some operator's precondition or `goal_literals` names,
    /// or all of them when the goal names no literal. Reaching any other literal changes nothing: it
    /// fires no operator and settles no goal, and once the goal's bound is passed every later
    /// literal stops the exploration as it would have, so every cost and supporter that a
    /// heuristic reads is the same, with fewer literals through the queue (complements that
    /// deletes add, say, that no negative precondition names).
    fn that_matter(r: &RelaxedTask, goal_literals: &[FactId]) -> Effects {
        let watched = |l: FactId| r.watch_start[l as usize + 1] > r.watch_start[l as usize];
        let matters =
            |l: &FactId| goal_literals.is_empty() || watched(*l) || goal_literals.binary_search(l).is_ok();
        let mut e = Effects { start: vec![0], add: Vec::with_capacity(r.eff.len()) };
        for u in 0..r.op.len() as u32 {
            e.add.extend(r.effects_of(u).iter().filter(|l| matters(l)));
            e.start.push(e.add.len() as u32);
        }
        e
    }

    #[inline]
    fn of(&self, u: u32) -> &[FactId] {
        &self.add[self.start[u as usize] as usize..self.start[u as usize + 1] as usize]
    }
}

/// The start of the last exploration: its state's words (empty before the first), and how many
/// preconditions of each unary operator are false in it.
#[derive(Debug, Clone, Default)]
struct Start {
    words: Vec<u64>,
    unsatisfied: Vec<u32>,
}

impl<'t> RelaxedExploration<'t> {
    /// For `goal`, combining costs by `combine`.
    pub fn new(relaxed: &'t RelaxedTask, goal: &'t Goal, combine: Combine) -> Self {
        let size = 2 * relaxed.num_facts;
        let goal_facts: Vec<Vec<FactId>> = goal.alternatives.iter().map(|a| relaxed.literals(a)).collect();
        let mut alternatives_of: Vec<Vec<u32>> = vec![Vec::new(); size];
        for (i, alt) in goal_facts.iter().enumerate() {
            for &f in alt {
                let of = &mut alternatives_of[f as usize];
                if of.last() != Some(&(i as u32)) {
                    of.push(i as u32);
                }
            }
        }
        let mut goal_literals: Vec<FactId> = goal_facts.iter().flatten().copied().collect();
        goal_literals.sort_unstable();
        goal_literals.dedup();
        RelaxedExploration {
            relaxed,
            goal,
            combine,
            effects: Effects::that_matter(relaxed, &goal_literals),
            goal_literals,
            start: Some(Start::default()),
            groups: None,
            fact_cost: vec![INFINITE; size],
            reached_by: vec![u32::MAX; size],
            pending: vec![Pending::default(); relaxed.op.len()],
            queue: if relaxed.max_cost <= BUCKET_COST_LIMIT {
                Queue::Buckets { buckets: Vec::new(), filled: Vec::new(), current: 0, top: 0 }
            } else {
                Queue::Heap(BinaryHeap::new())
            },
            unsettled: vec![0; goal_facts.len()],
            goal_facts,
            alternatives_of,
        }
    }

    /// One exploration for several goals at once: `goals`' alternatives are those of goal k
    /// for k in `first[k]..first[k + 1]` (`first` starts at 0 and ends at their count).
    /// [`explore_for`](Self::explore_for) goal k explores until k's own exploration
    /// ([`new`](Self::new) with that goal) would have stopped; every goal whose own would have
    /// stopped by then ([`goal_done`](Self::goal_done)) then has the best alternative
    /// ([`best_alternative_of`](Self::best_alternative_of)) and, for every fact its h_FF reads,
    /// the cost and best supporter that its own gives (other facts' costs, and
    /// [`reached`](Self::reached), may differ): the facts its own settles are settled at the same costs in the same order (a fact
    /// that matters only to another goal fires only operators that matter only to that one),
    /// and a settled fact's cost and supporter never change afterwards.
    pub fn for_goals(relaxed: &'t RelaxedTask, goals: &'t Goal, first: Vec<u32>, combine: Combine) -> Self {
        assert!(
            first.first() == Some(&0)
                && first.last() == Some(&(goals.alternatives.len() as u32))
                && first.windows(2).all(|w| w[0] <= w[1]),
            "the goals' alternatives must cover the goal's, in order"
        );
        let mut e = Self::new(relaxed, goals, combine);
        e.groups = Some(Groups::new(first));
        e
    }

    /// The exploration as it was before it started from what changed and followed only the
    /// literals that matter: every fact of each state settled from the queue, every literal
    /// followed. The reference that [`explore`](Self::explore) is tested against.
    pub fn settling_everything_from_the_queue(mut self) -> Self {
        self.start = None;
        self.effects = Effects::that_matter(self.relaxed, &[]);
        self
    }

    /// Computes the relaxed cost of every fact from `state` that can matter for the goal: the
    /// exploration stops once every goal alternative is settled, or once the costs being settled
    /// exceed the value of the best settled alternative (no other can then beat or tie it, and
    /// every fact its relaxed plan needs is settled). With no goal alternatives it explores all.
    /// An exploration [`for_goals`](Self::for_goals) goes as far as its first goal's would.
    pub fn explore(&mut self, state: &State) {
        if let Some(groups) = self.groups.as_mut() {
            groups.target = 0;
        }
        self.explore_combined(state);
    }

    /// [`explore`](Self::explore) of an exploration [`for_goals`](Self::for_goals), as far as
    /// goal `k`'s own exploration would go.
    pub fn explore_for(&mut self, state: &State, k: usize) {
        if let Some(groups) = self.groups.as_mut() {
            assert!(k < groups.open.len(), "goal {k} of {}", groups.open.len());
            groups.target = k;
        }
        self.explore_combined(state);
    }

    /// Whether goal `k`'s own exploration would have stopped by where the last one did (always,
    /// for an exploration of one goal).
    pub fn goal_done(&self, k: usize) -> bool {
        self.groups.as_ref().is_none_or(|g| g.done[k])
    }

    fn explore_combined(&mut self, state: &State) {
        match (self.combine, self.groups.is_some()) {
            (Combine::Add, false) => self.explore_combining::<true, false>(state),
            (Combine::Max, false) => self.explore_combining::<false, false>(state),
            (Combine::Add, true) => self.explore_combining::<true, true>(state),
            (Combine::Max, true) => self.explore_combining::<false, true>(state),
        }
    }

    /// [`explore`](Self::explore) with the combination fixed at compile time (`ADD`: h_add,
    /// else h_max), and the working vectors borrowed apart, so that the inner loop over an
    /// operator's watchers keeps them in registers: it is where most planning time goes.
    /// `GROUPS`: for several goals ([`for_goals`](Self::for_goals)), stopping once each goal's
    /// own exploration would have.
    fn explore_combining<const ADD: bool, const GROUPS: bool>(&mut self, state: &State) {
        let r = self.relaxed;
        let incremental = self.starts_from_what_changed(state);
        let RelaxedExploration {
            fact_cost,
            reached_by,
            pending,
            queue,
            goal_facts,
            alternatives_of,
            unsettled,
            goal_literals,
            effects,
            start,
            groups,
            ..
        } = self;
        // Slices, not vectors: a store through one vector's buffer would otherwise make the
        // compiler reload every other vector's pointer and length on each watcher visited.
        let (fact_cost, reached_by, pending) =
            (fact_cost.as_mut_slice(), reached_by.as_mut_slice(), pending.as_mut_slice());
        queue.clear();
        let n = r.num_facts;
        start_costs(fact_cost, state, n);
        for (left, alt) in unsettled.iter_mut().zip(goal_facts.iter()) {
            *left = alt.len() as u32;
        }
        let stops = !goal_facts.is_empty();
        let mut open_alternatives = goal_facts.iter().filter(|alt| !alt.is_empty()).count();
        let mut best_settled = if open_alternatives < goal_facts.len() { 0 } else { INFINITE };
        // With groups, `best_settled` is the lowest bound of the goals not done.
        if GROUPS {
            if let Some(groups) = groups.as_mut() {
                groups.start(goal_facts);
                best_settled = groups.pass(0);
            }
        }
        match start.as_mut().filter(|_| incremental) {
            // What settling the start's facts from the queue would leave, without the queue:
            // each operator's count of false preconditions, kept from the last start and
            // corrected for the facts that changed (the goal's true literals are counted off
            // and the operators that hold fired below, after those without preconditions).
            Some(start) => {
                start.update(r, state);
                for (p, &left) in pending.iter_mut().zip(&start.unsatisfied) {
                    *p = Pending { unsatisfied: left, accumulated: 0 };
                }
            }
            None => {
                pending.copy_from_slice(&r.initial_pending);
                for f in 0..n {
                    queue.push(0, if state.has(f as FactId) { f } else { n + f } as FactId);
                }
            }
        }
        for &u in &r.no_pre {
            relax(effects.of(u), u, r.cost[u as usize], fact_cost, reached_by, queue);
        }
        if incremental {
            for &l in goal_literals.iter().filter(|&&l| r.holds(state, l)) {
                alternatives_of[l as usize].iter().for_each(|&a| unsettled[a as usize] -= 1);
            }
            // In the order the queue would fire them.
            for &u in &r.start_order {
                if pending[u as usize].unsatisfied == 0 {
                    relax(effects.of(u), u, r.cost[u as usize], fact_cost, reached_by, queue);
                }
            }
        }
        while let Some((c, f)) = queue.pop() {
            if c > fact_cost[f as usize] {
                continue;
            }
            if GROUPS {
                if c > best_settled {
                    if let Some(groups) = groups.as_mut() {
                        best_settled = groups.pass(c);
                        if groups.target_done() {
                            break;
                        }
                    }
                }
            } else if stops && c > best_settled {
                break;
            }
            for &a in &alternatives_of[f as usize] {
                let left = &mut unsettled[a as usize];
                *left -= 1;
                if *left == 0 {
                    let value = value_of(&goal_facts[a as usize], fact_cost, ADD);
                    if GROUPS {
                        if let Some(groups) = groups.as_mut() {
                            settle_in_group(groups, a, value, &mut best_settled);
                        }
                    } else {
                        open_alternatives -= 1;
                        best_settled = best_settled.min(value);
                    }
                }
            }
            if GROUPS {
                if groups.as_ref().is_none_or(Groups::target_done) {
                    break;
                }
            } else if stops && open_alternatives == 0 {
                break;
            }
            for &u in r.watchers(f) {
                let p = &mut pending[u as usize];
                p.accumulated = if ADD { p.accumulated.saturating_add(c) } else { p.accumulated.max(c) };
                p.unsatisfied -= 1;
                if p.unsatisfied == 0 {
                    let cost = p.accumulated.saturating_add(r.cost[u as usize]);
                    relax(effects.of(u), u, cost, fact_cost, reached_by, queue);
                }
            }
        }
        // The queue ran dry before the target's exploration would have stopped: every goal's
        // costs are final, as its own exploration would have found them.
        if let Some(groups) = groups.as_mut().filter(|g| GROUPS && !g.target_done()) {
            groups.done.fill(true);
        }
    }

    /// Whether exploring `state` starts from the facts that changed since the last state
    /// explored rather than settling every fact of `state` from the queue: it gives the same
    /// costs and supporters when the queue is a bucket queue (a heap settles cost 0 in another
    /// order), no operator costs 0 (none then fires at cost 0 between the start's facts), and no
    /// goal alternative holds or is empty (settling one stops the exploration, or lowers its
    /// bound, part of the way through the start).
    pub fn starts_from_what_changed(&self, state: &State) -> bool {
        let r = self.relaxed;
        self.start.is_some()
            && r.min_cost > 0
            && matches!(self.queue, Queue::Buckets { .. })
            && self.goal_facts.iter().all(|alt| !alt.is_empty() && !alt.iter().all(|&l| r.holds(state, l)))
    }

    /// Whether fact `f` was reached by the last [`explore`](Self::explore) (after an early stop,
    /// facts reached at costs above the best goal alternative's count as reached too). With a
    /// goal, only the literals that it or some precondition names are followed; every other
    /// counts as unreached unless it holds in the state.
    pub fn reached(&self, f: FactId) -> bool {
        self.fact_cost[f as usize] != INFINITE
    }

    /// The value of goal alternative `i` from the current fact costs (`INFINITE` if a fact of
    /// it is unreached).
    fn alternative_value(&self, i: usize) -> Cost {
        value_of(&self.goal_facts[i], &self.fact_cost, self.combine == Combine::Add)
    }

    /// The value of each goal alternative after [`explore`](Self::explore); the best one's index.
    /// Alternatives left unsettled by an early stop have tentative costs above the best.
    pub fn best_alternative(&self) -> Option<(usize, Cost)> {
        self.best_among(0..self.goal_facts.len())
    }

    /// [`best_alternative`](Self::best_alternative) among goal `k`'s alternatives, of an
    /// exploration [`for_goals`](Self::for_goals) (of one made by [`new`](Self::new), among all).
    pub fn best_alternative_of(&self, k: usize) -> Option<(usize, Cost)> {
        match &self.groups {
            Some(g) => self.best_among(g.first[k] as usize..g.first[k + 1] as usize),
            None => self.best_alternative(),
        }
    }

    fn best_among(&self, alternatives: std::ops::Range<usize>) -> Option<(usize, Cost)> {
        let mut best: Option<(usize, Cost)> = None;
        for i in alternatives {
            let v = self.alternative_value(i);
            if v != INFINITE && best.is_none_or(|(_, b)| v < b) {
                best = Some((i, v));
            }
        }
        best
    }
}

impl Start {
    /// Moves the start to `state`: from scratch the first time, else by the facts that changed.
    fn update(&mut self, r: &RelaxedTask, state: &State) {
        let words = state.words();
        if self.words.len() != words.len() {
            self.unsatisfied = (0..r.op.len() as u32)
                .map(|u| r.pre_of(u).iter().filter(|&&l| !r.holds(state, l)).count() as u32)
                .collect();
            self.words = words.to_vec();
            return;
        }
        let n = r.num_facts as FactId;
        for (i, (old, &new)) in self.words.iter_mut().zip(words).enumerate() {
            let mut changed = *old ^ new;
            while changed != 0 {
                let f = (i * 64) as FactId + changed.trailing_zeros();
                changed &= changed - 1;
                // A state sets no bit past its facts; one that did is not this task's.
                if f >= n {
                    break;
                }
                let (now_true, now_false) = if state.has(f) { (f, n + f) } else { (n + f, f) };
                r.watchers(now_true).iter().for_each(|&u| self.unsatisfied[u as usize] -= 1);
                r.watchers(now_false).iter().for_each(|&u| self.unsatisfied[u as usize] += 1);
            }
            *old = new;
        }
    }
}

/// Each literal's cost at the start of an exploration: 0 for the literals that hold in `state`
/// (fact `f` or its complement `n + f`), [`INFINITE`] for the others, in one pass over the
/// state's words with no branch on the facts, where filling every cost and then zeroing the
/// literals that hold wrote each cost twice and branched per fact on whether it holds (fewer
/// instructions, not measurably less time: docs/results/README.md).
fn start_costs(fact_cost: &mut [Cost], state: &State, n: usize) {
    const _: () = assert!(INFINITE == Cost::MAX, "a fact's bit minus one must be its start cost");
    assert!(state.words().len() * 64 >= n, "a state of another task");
    let (facts, complements) = fact_cost.split_at_mut(n);
    let chunks = facts.chunks_mut(64).zip(complements.chunks_mut(64));
    for ((facts, complements), &word) in chunks.zip(state.words()) {
        for (b, (fact, complement)) in facts.iter_mut().zip(complements).enumerate() {
            let holds = word >> b & 1;
            *fact = holds.wrapping_sub(1);
            *complement = holds.wrapping_neg();
        }
    }
}

/// Unary operator `u` fires at `cost`: each of its adds that this reaches more cheaply than
/// before gets that cost and `u` as its best supporter.
#[inline]
fn relax(
    effects: &[FactId],
    u: u32,
    cost: Cost,
    fact_cost: &mut [Cost],
    reached_by: &mut [u32],
    queue: &mut Queue,
) {
    for &f in effects {
        if cost < fact_cost[f as usize] {
            fact_cost[f as usize] = cost;
            reached_by[f as usize] = u;
            queue.push(cost, f);
        }
    }
}

/// Alternative `a` of a group's goal is settled at `value`: the goal's bound falls to it, and
/// the goal is done once none of its alternatives is open.
fn settle_in_group(groups: &mut Groups, a: u32, value: Cost, lowest: &mut Cost) {
    let k = groups.goal_of[a as usize] as usize;
    if groups.done[k] {
        return;
    }
    groups.best[k] = groups.best[k].min(value);
    groups.open[k] -= 1;
    if groups.open[k] == 0 {
        groups.done[k] = true;
    } else {
        *lowest = (*lowest).min(groups.best[k]);
    }
}

/// The cost of reaching every fact of `facts` (`INFINITE` if one is unreached): their sum
/// (`add`) or their maximum.
fn value_of(facts: &[FactId], fact_cost: &[Cost], add: bool) -> Cost {
    let mut v: Cost = 0;
    for &f in facts {
        let c = fact_cost[f as usize];
        if c == INFINITE {
            return INFINITE;
        }
        v = if add { v.saturating_add(c) } else { v.max(c) };
    }
    v
}

impl Heuristic for RelaxedExploration<'_> {
    fn evaluate(&mut self, state: &State) -> Option<Cost> {
        // The best over several goals' alternatives is no goal's value.
        debug_assert!(self.groups.is_none(), "an exploration for several goals is no heuristic");
        if self.goal.holds(state) {
            return Some(0);
        }
        self.explore(state);
        self.best_alternative().map(|(_, v)| v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_start_costs_are_zero_for_the_literals_that_hold_and_infinite_for_the_rest() {
        // 130 facts: two full words and a partial third, so both ends of a word are crossed.
        let n = 130;
        let mut state = State::empty(n);
        for f in [0, 1, 63, 64, 100, 127, 128, 129] {
            state.insert(f);
        }
        let mut costs = vec![7; 2 * n];
        start_costs(&mut costs, &state, n);
        for f in 0..n {
            let (fact, complement) = (costs[f], costs[n + f]);
            if state.has(f as FactId) {
                assert_eq!((fact, complement), (0, INFINITE), "fact {f} holds");
            } else {
                assert_eq!((fact, complement), (INFINITE, 0), "fact {f} does not hold");
            }
        }
    }

    #[test]
    fn a_cleared_bucket_queue_holds_nothing_an_early_stop_left_behind() {
        let mut queue = Queue::Buckets { buckets: Vec::new(), filled: Vec::new(), current: 0, top: 0 };
        queue.push(5, 1);
        queue.push(5, 2);
        queue.push(900, 3);
        queue.push(1500, 4);
        assert_eq!(queue.pop(), Some((5, 2)));
        // An exploration that stops here leaves facts at 5, 900 and 1500; the next one's scan
        // passes their buckets.
        queue.clear();
        queue.push(2000, 9);
        assert_eq!(queue.pop(), Some((2000, 9)));
        assert_eq!(queue.pop(), None);
        // A bucket emptied by pops and filled again is cleared too.
        queue.clear();
        queue.push(3, 5);
        assert_eq!(queue.pop(), Some((3, 5)));
        queue.push(3, 6);
        queue.push(4, 7);
        queue.clear();
        queue.push(10, 8);
        assert_eq!(queue.pop(), Some((10, 8)));
        assert_eq!(queue.pop(), None);
    }
}
