//! Running policies through tasks: persistent [`sequence`]s, interactive [`session`]s and the
//! [`scenario`]s that reproduce them, the paper's [`experiment`]s and their [`statistics`], and
//! the learned estimators' training data ([`dataset`]).

pub mod dataset;
pub mod experiment;
pub mod scenario;
pub mod sequence;
pub mod session;
pub mod statistics;
