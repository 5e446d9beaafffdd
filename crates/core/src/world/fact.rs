//! Ground atoms as the worlds write them, before they are numbered by a grounded task.

use serde::Serialize;
use std::fmt;

/// `(predicate arg ...)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Fact {
    /// Predicate name.
    pub predicate: String,
    /// Object names.
    pub args: Vec<String>,
}

impl Fact {
    /// The fact `(predicate args...)`.
    pub fn new(predicate: &str, args: &[&str]) -> Fact {
        Fact { predicate: predicate.to_string(), args: args.iter().map(|a| a.to_string()).collect() }
    }
}

impl fmt::Display for Fact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.predicate)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        write!(f, ")")
    }
}
