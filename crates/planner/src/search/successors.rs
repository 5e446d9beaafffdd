//! Which operators apply in a state, without testing every operator: each operator is filed
//! under one of its positive preconditions and only the files of true facts are opened.

use crate::state::State;
use crate::task::{OpId, Task};

/// The successor generator of one task.
#[derive(Debug, Clone)]
pub struct SuccessorGenerator {
    by_fact: Vec<Vec<OpId>>,
    always: Vec<OpId>,
}

impl SuccessorGenerator {
    /// Files every operator of `task` under its least-shared positive precondition.
    pub fn new(task: &Task) -> Self {
        Self::restricted(task, &vec![true; task.operators.len()])
    }

    /// Like [`new`](Self::new), with only the operators for which `keep` is true.
    pub fn restricted(task: &Task, keep: &[bool]) -> Self {
        let mut users = vec![0u32; task.num_facts()];
        for o in &task.operators {
            for &f in &o.pre.pos {
                users[f as usize] += 1;
            }
        }
        let mut by_fact = vec![Vec::new(); task.num_facts()];
        let mut always = Vec::new();
        for (i, o) in task.operators.iter().enumerate().filter(|(i, _)| keep[*i]) {
            match o.pre.pos.iter().min_by_key(|&&f| (users[f as usize], f)) {
                Some(&f) => by_fact[f as usize].push(i as OpId),
                None => always.push(i as OpId),
            }
        }
        SuccessorGenerator { by_fact, always }
    }

    /// The operators applicable in `s`, in increasing id order, into `out`.
    pub fn applicable(&self, task: &Task, s: &State, out: &mut Vec<OpId>) {
        out.clear();
        out.extend(self.always.iter().copied().filter(|&o| task.operators[o as usize].applicable(s)));
        for f in s.facts() {
            for &o in &self.by_fact[f as usize] {
                if task.operators[o as usize].applicable(s) {
                    out.push(o);
                }
            }
        }
        out.sort_unstable();
    }
}
