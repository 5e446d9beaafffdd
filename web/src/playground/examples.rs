//! The IPC tasks the site ships for the playground's "Open an example" menu: small instances of
//! the public IPC benchmark collection (copied unchanged into `tests/ipc`, with their reference
//! results), one per feature the planner reads.

use super::TaskText;

/// One shipped task.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Example {
    /// Its menu entry.
    pub name: &'static str,
    /// The domain's PDDL.
    pub domain: &'static str,
    /// The problem's PDDL.
    pub problem: &'static str,
}

impl Example {
    /// As texts to edit.
    pub fn task(&self) -> TaskText {
        TaskText { domain: self.domain.to_string(), problem: self.problem.to_string() }
    }
}

macro_rules! ipc {
    ($name:literal, $dir:literal, $problem:literal) => {
        Example {
            name: $name,
            domain: include_str!(concat!("../../../tests/ipc/", $dir, "/domain.pddl")),
            problem: include_str!(concat!("../../../tests/ipc/", $dir, "/", $problem)),
        }
    };
}

/// The examples, the default first.
pub const EXAMPLES: &[Example] = &[
    ipc!("Gripper, problem 1 (STRIPS)", "gripper", "prob01.pddl"),
    ipc!("Blocksworld, 4 blocks (typing)", "blocks", "probBLOCKS-4-0.pddl"),
    ipc!("Logistics, problem 4-0 (typing)", "logistics00", "probLOGISTICS-4-0.pddl"),
    ipc!("Elevators, p01 (action costs)", "elevators-opt08-strips", "p01.pddl"),
    ipc!("Miconic, f3-0 (ADL: quantifiers, conditional effects)", "miconic-fulladl", "f3-0.pddl"),
];
