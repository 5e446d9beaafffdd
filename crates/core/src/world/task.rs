//! Tasks and responsibilities: what a robot may be asked to do, and how likely each request is.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A request to one robot: a task id (kebab-case) with its arguments, e.g. `serve-food table2`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Task {
    /// The robot asked.
    pub robot: String,
    /// The task id, e.g. `make-pasta`.
    pub id: String,
    /// Its arguments, e.g. a table.
    pub args: Vec<String>,
}

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.id)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        Ok(())
    }
}

/// A robot's responsibilities: every task it may be assigned, with its probability P_r(τ).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Responsibilities {
    /// The robot.
    pub robot: String,
    /// Tasks and probabilities (summing to 1).
    pub tasks: Vec<(Task, f64)>,
}

impl Responsibilities {
    /// Builds the distribution from `(id, weight, argument choices)`: each id's weight is shared
    /// equally among its argument choices (one empty choice for a task without arguments).
    pub fn new(robot: &str, kinds: &[(&str, f64, Vec<Vec<String>>)]) -> Responsibilities {
        let total: f64 = kinds.iter().map(|k| k.1).sum();
        let mut tasks = Vec::new();
        for (id, weight, choices) in kinds {
            let choices = if choices.is_empty() { vec![Vec::new()] } else { choices.clone() };
            let each = weight / total / choices.len() as f64;
            for args in choices {
                tasks.push((Task { robot: robot.to_string(), id: id.to_string(), args }, each));
            }
        }
        Responsibilities { robot: robot.to_string(), tasks }
    }

    /// The task ids, without repetition, in order.
    pub fn ids(&self) -> Vec<&str> {
        let mut ids: Vec<&str> = Vec::new();
        for (t, _) in &self.tasks {
            if !ids.contains(&t.id.as_str()) {
                ids.push(&t.id);
            }
        }
        ids
    }

    /// Draws a task with `u` uniform in [0, 1) among those `keep` keeps, their probabilities
    /// renormalised; none if it keeps none.
    pub fn draw_among(&self, u: f64, keep: impl Fn(&Task) -> bool) -> Option<&Task> {
        let kept: Vec<&(Task, f64)> = self.tasks.iter().filter(|(t, _)| keep(t)).collect();
        let total: f64 = kept.iter().map(|(_, p)| p).sum();
        let mut acc = 0.0;
        for (t, p) in &kept {
            acc += p / total;
            if u < acc {
                return Some(t);
            }
        }
        kept.last().map(|(t, _)| t)
    }

    /// Draws a task with `u` uniform in [0, 1).
    pub fn draw(&self, u: f64) -> &Task {
        let mut acc = 0.0;
        for (t, p) in &self.tasks {
            acc += p;
            if u < acc {
                return t;
            }
        }
        &self.tasks.last().expect("responsibilities are never empty").0
    }
}

/// A goal's "no item at any of `places`", as one universal per group of items: a group
/// `(class, condition)` covers the items of `class` for which `condition` (a formula of `?i`)
/// holds, all of them without one. Grounded, the same goal as one negated atom per item or one
/// universal over every item; but Fast Downward multiplies out the other places of every item a
/// negation covers, in its translator (negated atoms: the home's `clear-*` never translated) or
/// its search (one universal: lama-first solved none of the restaurant's `clear-table`), so each
/// group is kept to a few items (domains/README.md, *Checked with Fast Downward*).
pub(crate) fn no_item_at<'a>(
    groups: impl IntoIterator<Item = (&'a str, Option<String>)>,
    places: &[&str],
) -> Vec<String> {
    let off: Vec<String> = places.iter().map(|p| format!("(not (at ?i {p}))")).collect();
    let off = if off.len() == 1 { off[0].clone() } else { format!("(and {})", off.join(" ")) };
    groups
        .into_iter()
        .map(|(class, condition)| match condition {
            Some(c) => format!("(forall (?i - {class}) (imply {c} {off}))"),
            None => format!("(forall (?i - {class}) {off})"),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_shared_among_arguments() {
        let r = Responsibilities::new(
            "server",
            &[("a", 1.0, vec![]), ("b", 1.0, vec![vec!["x".into()], vec!["y".into()]])],
        );
        let p: Vec<f64> = r.tasks.iter().map(|t| t.1).collect();
        assert_eq!(p, vec![0.5, 0.25, 0.25]);
        assert_eq!(r.draw(0.6).to_string(), "b x");
        assert_eq!(r.draw(0.99).to_string(), "b y");
        assert_eq!(r.ids(), vec!["a", "b"]);
        // Among the b tasks, each is half of what is kept.
        let is_b = |t: &Task| t.id == "b";
        assert_eq!(r.draw_among(0.4, is_b).unwrap().to_string(), "b x");
        assert_eq!(r.draw_among(0.6, is_b).unwrap().to_string(), "b y");
        assert_eq!(r.draw_among(0.6, |t| t.id == "a").unwrap().to_string(), "a");
        assert!(r.draw_among(0.1, |_| false).is_none());
    }
}
