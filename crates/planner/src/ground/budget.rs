//! The bounds on grounding's work, so that no input can take unbounded time or memory: how many
//! action instances it may make, how much work (candidate bindings, quantifier assignments,
//! literals) it may spend on the way, how large one formula may grow, and until when it may run.

use super::lifted::{ObjId, VarId};
use super::GroundError;
use std::cell::Cell;
use std::rc::Rc;
use web_time::Instant;

/// The most reachable action instances grounding makes by default: far beyond the paper's
/// worlds (a few thousand) and the IPC suite's largest (tens of thousands), and small enough to
/// stay within a browser tab's memory.
pub const DEFAULT_MAX_INSTANCES: usize = 2_000_000;

/// Units of work grounding may spend per instance it is allowed to make (so 128 million under
/// the default bound, about half a second). A unit is one candidate binding tried by relaxed
/// reachability, one assignment of a quantifier's variables or one literal made. The IPC suite
/// spends 3 per instance it makes in most domains and 112 at most (tetris): far below this
/// budget unless the instance bound is set near the task's size. It stops inputs whose
/// parameters or quantifiers multiply out far beyond what they let through.
pub const WORK_PER_INSTANCE: u64 = 64;

/// The most literals one ground formula (a precondition, an effect condition, the goal) may
/// have once its quantifiers are expanded: far beyond any real task's, small enough that
/// building it takes a few megabytes.
pub const MAX_FORMULA_LITERALS: u64 = 100_000;

/// How often (in units of work) the clock is read: often enough that a deadline is overrun by
/// well under a millisecond, rarely enough that reading it costs nothing measurable.
const CLOCK_EVERY: u64 = 4096;

/// What grounding may spend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GroundLimits {
    /// The most reachable action instances.
    pub max_instances: usize,
    /// When to give up (`None`: never; the instance bound still bounds the work).
    pub deadline: Option<Instant>,
}

impl Default for GroundLimits {
    /// [`DEFAULT_MAX_INSTANCES`], no deadline.
    fn default() -> Self {
        GroundLimits { max_instances: DEFAULT_MAX_INSTANCES, deadline: None }
    }
}

impl GroundLimits {
    /// At most `max_instances` instances, no deadline.
    pub fn instances(max_instances: usize) -> Self {
        GroundLimits { max_instances, deadline: None }
    }

    /// The same bounds, giving up at `deadline`.
    pub fn until(self, deadline: Option<Instant>) -> Self {
        GroundLimits { deadline, ..self }
    }
}

/// Counts grounding's units of work against [`GroundLimits`].
pub(crate) struct Budget {
    limits: GroundLimits,
    max_work: u64,
    work: Cell<u64>,
    ticks: Cell<u64>,
    out_of_time: Cell<bool>,
    /// Literals in the formula being grounded.
    literals: Cell<u64>,
}

impl Budget {
    pub fn new(limits: GroundLimits) -> Self {
        Budget {
            limits,
            max_work: (limits.max_instances as u64).saturating_mul(WORK_PER_INSTANCE).max(1 << 20),
            work: Cell::new(0),
            ticks: Cell::new(0),
            out_of_time: Cell::new(false),
            literals: Cell::new(0),
        }
    }

    pub fn max_instances(&self) -> usize {
        self.limits.max_instances
    }

    /// One unit of work done; false once the work or the time is used up.
    pub fn step(&self) -> bool {
        self.count(&self.work)
    }

    /// Adds one to `counter`, reading the clock every [`CLOCK_EVERY`]; says [`Budget::ok`].
    fn count(&self, counter: &Cell<u64>) -> bool {
        let n = counter.get() + 1;
        counter.set(n);
        if n % CLOCK_EVERY == 0 && self.limits.deadline.is_some_and(|d| Instant::now() >= d) {
            self.out_of_time.set(true);
        }
        self.ok()
    }

    /// A new formula is being grounded.
    pub fn begin_formula(&self) {
        self.literals.set(0);
    }

    /// One literal of the current formula made (a unit of work); false once it has too many or
    /// the work or time is used up.
    pub fn literal(&self) -> bool {
        self.literals.set(self.literals.get() + 1);
        self.step()
    }

    /// Bookkeeping done that does not count as work but takes time; false once the time is up.
    pub fn tick(&self) -> bool {
        self.count(&self.ticks)
    }

    /// Whether there is work and time left.
    pub fn ok(&self) -> bool {
        self.work.get() <= self.max_work
            && !self.out_of_time.get()
            && self.literals.get() <= MAX_FORMULA_LITERALS
    }

    /// Calls `f` once per assignment of `vars`, each a unit of work, until the budget runs out.
    pub fn forall(
        &self,
        vars: &[(VarId, Rc<[ObjId]>)],
        binding: &mut Vec<ObjId>,
        f: &mut dyn FnMut(&mut Vec<ObjId>),
    ) {
        let Some(((v, objs), rest)) = vars.split_first() else {
            if self.step() {
                f(binding);
            }
            return;
        };
        for &o in objs.iter() {
            if !self.ok() {
                break;
            }
            binding[*v as usize] = o;
            self.forall(rest, binding, f);
        }
        binding[*v as usize] = u32::MAX;
    }

    /// Why the budget stopped grounding `what()` during `stage`; `None` while it has not.
    pub fn exceeded(&self, what: impl Fn() -> String, stage: &'static str) -> Option<GroundError> {
        if self.out_of_time.get() {
            Some(GroundError::TimeLimit { stage })
        } else if self.literals.get() > MAX_FORMULA_LITERALS {
            Some(GroundError::FormulaTooLarge { what: what(), limit: MAX_FORMULA_LITERALS })
        } else if !self.ok() {
            Some(GroundError::TooMuchWork { action: what(), work: self.max_work })
        } else {
            None
        }
    }

    /// `Err` if the budget stopped grounding `what()` during `stage`.
    pub fn check(&self, what: impl Fn() -> String, stage: &'static str) -> Result<(), GroundError> {
        self.exceeded(what, stage).map_or(Ok(()), Err)
    }
}
