//! Errors of the core: each names what was wrong and what would be right.

use courtesy_planner::{GoalError, GroundError};

/// What can go wrong when setting up or running worlds and task sequences.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CoreError {
    /// A robot id this world does not have.
    #[error("unknown robot `{id}` in the {world}: expected one of {known}")]
    UnknownRobot {
        /// The id given.
        id: String,
        /// The world kind.
        world: String,
        /// The robots it has, comma-separated.
        known: String,
    },
    /// A task id not among the robot's responsibilities.
    #[error("`{task}` is not among the responsibilities of `{robot}`: expected one of {known}")]
    UnknownTask {
        /// The task given.
        task: String,
        /// The robot.
        robot: String,
        /// Its tasks.
        known: String,
    },
    /// A task named without the argument it takes, or with arguments it does not take.
    #[error("`{task}` of `{robot}` is given as one of: {known}")]
    TaskArgument {
        /// The task given.
        task: String,
        /// The robot.
        robot: String,
        /// The tasks of that name, with their arguments.
        known: String,
    },
    /// A world kind that does not exist.
    #[error("unknown world `{0}`: expected `restaurant` or `home`")]
    UnknownWorld(String),
    /// No robot was given.
    #[error("no robots given: at least one robot must be present")]
    NoRobots,
    /// The world's PDDL could not be grounded (a bug in a world generator).
    #[error("grounding the world failed: {0}")]
    Ground(#[from] GroundError),
    /// A task goal did not parse against the domain (a bug in a world generator).
    #[error("task goal: {0}")]
    Goal(#[from] GoalError),
    /// An edit that cannot be made to the world.
    #[error("cannot {edit}: {reason}")]
    Edit {
        /// The edit, in its text form.
        edit: String,
        /// Why not.
        reason: String,
    },
    /// A part of a scenario's text that does not read.
    #[error("cannot read `{part}` of the scenario: {reason}")]
    Scenario {
        /// The offending part.
        part: String,
        /// What was expected.
        reason: String,
    },
    /// A learned model that cannot be used for a robot.
    #[error("the learned model of `{robot}`: {reason}")]
    Model {
        /// The robot.
        robot: String,
        /// Why not.
        reason: String,
    },
    /// An estimator's screen of focused sampling's proposals that did not answer each of them.
    #[error("focused sampling's screen: {0}")]
    Screen(String),
    /// A feature schema that does not read, or a world it cannot describe.
    #[error("scene-graph schema: {0}")]
    Schema(String),
    /// A policy name that does not exist.
    #[error("unknown policy `{0}`: expected myopic, selfish or courteous")]
    UnknownPolicy(String),
    /// A sequence longer than any run here would finish (its tasks are drawn up front).
    #[error("{robots} robots x {per_robot} tasks each is more than the {most} tasks a sequence may have")]
    SequenceTooLong {
        /// Robots tasked.
        robots: usize,
        /// Tasks per robot asked for.
        per_robot: usize,
        /// The most tasks a sequence may have.
        most: usize,
    },
    /// Something this build of the core was compiled without.
    #[error("the {what} is not in this build: enable courtesy-core's `{feature}` feature")]
    NotBuilt {
        /// What is missing.
        what: String,
        /// The cargo feature that brings it.
        feature: String,
    },
    /// A policy a session was not started with.
    #[error("this session does not plan with the {0} policy")]
    PolicyNotInSession(String),
    /// An estimator that does not exist or is not available.
    #[error("unknown estimator `{0}`: expected `oracle` or `learned`")]
    UnknownEstimator(String),
}
