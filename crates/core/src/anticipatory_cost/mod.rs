//! Anticipatory cost: V_ap^r(s), the expected cost for robot r of one task drawn from its
//! responsibilities, starting from state s (the paper's Eq. 3 sums it over robots).
//!
//! An [`Estimator`] answers it for a batch of states. The [`oracle`] computes it exactly,
//! planning every task of r's responsibilities from s on the world's grounded task; the
//! learned estimators (`learned`, one GNN per robot over the [`scene_graph`] of s) approximate
//! it and are judged against it.

#[cfg(feature = "learned")]
pub mod learned;
pub mod oracle;
pub mod scene_graph;

pub use oracle::OracleEstimator;

use crate::error::CoreError;
use crate::workers::StepWorkers;
use crate::world::World;
use courtesy_planner::State;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Estimates each robot's anticipatory cost, in tenths of a second (the plan-cost unit).
pub trait Estimator {
    /// A short name: `oracle`, `learned`.
    fn name(&self) -> &'static str;

    /// `V_ap^r(s)` for every state (rows) and robot (columns, in the order of `robots`).
    fn anticipatory_costs(&mut self, states: &[State], robots: &[String])
        -> Result<Vec<Vec<f64>>, CoreError>;

    /// Whether a batch costs so little (about a millisecond) that focused sampling may ask it
    /// of every proposal before planning any ([`crate::screened_sampling`]). The oracle, which
    /// plans every task of every robot for each state, does not.
    fn screens_proposals(&self) -> bool {
        false
    }

    /// The values focused sampling screens proposals by, for an estimator that screens: its
    /// anticipatory costs, unless another estimator screens for it ([`ScreenedBy`]).
    fn screening_costs(&mut self, states: &[State], robots: &[String]) -> Result<Vec<Vec<f64>>, CoreError> {
        self.anticipatory_costs(states, robots)
    }

    /// Lends the estimator a step's workers for the searches a batch needs (the oracle plans
    /// each robot's tasks from each state on its own); one that searches nothing ignores them.
    fn lend_workers(&mut self, _workers: &StepWorkers) {}
}

/// An estimator whose candidates are proposed by another's screen: `exact` judges the
/// candidates a step plans, `screen` (cheap enough to ask of every proposal) chooses which
/// proposals get planned. So the oracle, the exact reference, can weigh the wide pool that only
/// the learned models can screen; its results are labelled so.
pub struct ScreenedBy<E, S> {
    /// Judges the planned candidates.
    pub exact: E,
    /// Screens the proposals.
    pub screen: S,
}

impl<E: Estimator, S: Estimator> Estimator for ScreenedBy<E, S> {
    fn name(&self) -> &'static str {
        self.exact.name()
    }

    fn anticipatory_costs(
        &mut self,
        states: &[State],
        robots: &[String],
    ) -> Result<Vec<Vec<f64>>, CoreError> {
        self.exact.anticipatory_costs(states, robots)
    }

    fn screens_proposals(&self) -> bool {
        true
    }

    fn screening_costs(&mut self, states: &[State], robots: &[String]) -> Result<Vec<Vec<f64>>, CoreError> {
        self.screen.anticipatory_costs(states, robots)
    }

    fn lend_workers(&mut self, workers: &StepWorkers) {
        self.exact.lend_workers(workers);
        self.screen.lend_workers(workers);
    }
}

/// One estimator shared by several users (e.g. the selfish and courteous policies and the
/// proactive helper of one benchmark sequence), so that its cache serves them all. The oracle's
/// values depend only on the state, so sharing changes no result, only the time taken.
pub struct Shared<E>(pub std::rc::Rc<std::cell::RefCell<E>>);

impl<E> Clone for Shared<E> {
    fn clone(&self) -> Self {
        Shared(self.0.clone())
    }
}

impl<E> Shared<E> {
    /// Shares `estimator`.
    pub fn new(estimator: E) -> Shared<E> {
        Shared(std::rc::Rc::new(std::cell::RefCell::new(estimator)))
    }
}

impl<E: Estimator> Estimator for Shared<E> {
    fn name(&self) -> &'static str {
        self.0.borrow().name()
    }

    fn anticipatory_costs(
        &mut self,
        states: &[State],
        robots: &[String],
    ) -> Result<Vec<Vec<f64>>, CoreError> {
        self.0.borrow_mut().anticipatory_costs(states, robots)
    }

    fn screens_proposals(&self) -> bool {
        self.0.borrow().screens_proposals()
    }

    fn screening_costs(&mut self, states: &[State], robots: &[String]) -> Result<Vec<Vec<f64>>, CoreError> {
        self.0.borrow_mut().screening_costs(states, robots)
    }

    fn lend_workers(&mut self, workers: &StepWorkers) {
        self.0.borrow_mut().lend_workers(workers);
    }
}

impl Estimator for Box<dyn Estimator> {
    fn name(&self) -> &'static str {
        self.as_ref().name()
    }

    fn anticipatory_costs(
        &mut self,
        states: &[State],
        robots: &[String],
    ) -> Result<Vec<Vec<f64>>, CoreError> {
        self.as_mut().anticipatory_costs(states, robots)
    }

    fn screens_proposals(&self) -> bool {
        self.as_ref().screens_proposals()
    }

    fn screening_costs(&mut self, states: &[State], robots: &[String]) -> Result<Vec<Vec<f64>>, CoreError> {
        self.as_mut().screening_costs(states, robots)
    }

    fn lend_workers(&mut self, workers: &StepWorkers) {
        self.as_mut().lend_workers(workers);
    }
}

/// The estimators of anticipatory cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EstimatorKind {
    /// Exact: plans every task of each robot's responsibilities ([`OracleEstimator`]).
    Oracle,
    /// Each robot's shipped GNN (`models/<world>/<robot>.onnx`).
    Learned,
}

impl EstimatorKind {
    /// Every estimator.
    pub const ALL: [EstimatorKind; 2] = [EstimatorKind::Oracle, EstimatorKind::Learned];

    /// `oracle` or `learned`.
    pub fn name(self) -> &'static str {
        match self {
            EstimatorKind::Oracle => "oracle",
            EstimatorKind::Learned => "learned",
        }
    }

    /// This estimator for `world` (the learned one with the models built into this program).
    pub fn build(self, world: &World) -> Result<Box<dyn Estimator>, CoreError> {
        match self {
            EstimatorKind::Oracle => Ok(Box::new(OracleEstimator::new(world)?)),
            #[cfg(feature = "learned")]
            EstimatorKind::Learned => Ok(Box::new(learned::LearnedEstimator::shipped(world)?)),
            #[cfg(not(feature = "learned"))]
            EstimatorKind::Learned => {
                Err(CoreError::NotBuilt { what: "learned estimator".into(), feature: "learned".into() })
            }
        }
    }
}

impl fmt::Display for EstimatorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for EstimatorKind {
    type Err = CoreError;

    fn from_str(s: &str) -> Result<EstimatorKind, CoreError> {
        EstimatorKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| CoreError::UnknownEstimator(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An estimator that says `value` of everything.
    struct Constant(f64, &'static str);

    impl Estimator for Constant {
        fn name(&self) -> &'static str {
            self.1
        }

        fn anticipatory_costs(
            &mut self,
            states: &[State],
            robots: &[String],
        ) -> Result<Vec<Vec<f64>>, CoreError> {
            Ok(vec![vec![self.0; robots.len()]; states.len()])
        }
    }

    #[test]
    fn a_screened_estimator_judges_with_one_and_screens_with_the_other() {
        let (states, robots) = (vec![State::empty(4); 2], vec!["cook".to_string()]);
        let mut plain = Constant(1.0, "exact");
        assert!(!plain.screens_proposals());
        assert_eq!(plain.screening_costs(&states, &robots).unwrap(), [[1.0], [1.0]]);
        let mut both =
            Shared::new(ScreenedBy { exact: Constant(1.0, "exact"), screen: Constant(2.0, "cheap") });
        assert!(both.screens_proposals() && both.name() == "exact");
        assert_eq!(both.anticipatory_costs(&states, &robots).unwrap(), [[1.0], [1.0]]);
        assert_eq!(both.screening_costs(&states, &robots).unwrap(), [[2.0], [2.0]]);
    }

    #[test]
    fn estimator_kinds_read_and_print_their_names() {
        for kind in EstimatorKind::ALL {
            assert_eq!(kind.name().parse::<EstimatorKind>().unwrap(), kind);
            assert_eq!(kind.to_string(), kind.name());
        }
        let err = "psychic".parse::<EstimatorKind>().unwrap_err().to_string();
        assert!(err.contains("unknown estimator `psychic`: expected `oracle` or `learned`"), "{err}");
    }
}
