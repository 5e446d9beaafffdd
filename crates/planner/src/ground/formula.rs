//! Ground formulas: conditions instantiated under a binding, simplified against the static
//! facts and reachability, then brought to disjunctive normal form.

use super::budget::Budget;
use super::lifted::*;
use crate::task::{Conjunction, FactId};
use rustc_hash::FxHashMap;

/// More alternatives than this in one precondition or goal is refused as too complex to ground.
pub const MAX_DNF: usize = 4096;

/// A ground formula in negation normal form.
#[derive(Debug, Clone, PartialEq)]
pub enum GFormula {
    Const(bool),
    /// Fact, and whether it must be true (`false`: must be false).
    Lit(FactId, bool),
    And(Vec<GFormula>),
    Or(Vec<GFormula>),
}

/// What a ground atom is: decided by the static facts or reachability, or a fact of the task.
pub trait AtomOracle {
    /// `Ok(fact)` for a fluent fact, `Err(value)` for an atom whose value never changes.
    fn lookup(&self, key: &[u32]) -> Result<FactId, bool>;
}

/// The oracle of the grounded task.
pub struct Facts<'a> {
    pub u: &'a Universe,
    pub fact_of: &'a FxHashMap<AtomKey, FactId>,
}

impl AtomOracle for Facts<'_> {
    fn lookup(&self, key: &[u32]) -> Result<FactId, bool> {
        if self.u.is_static[key[0] as usize] {
            Err(self.u.static_atoms.contains(key))
        } else {
            // A fluent atom relaxed reachability never reached is false in every reachable state.
            self.fact_of.get(key).copied().ok_or(false)
        }
    }
}

fn and(parts: Vec<GFormula>) -> GFormula {
    let mut out = Vec::with_capacity(parts.len());
    for p in parts {
        match p {
            GFormula::Const(true) => {}
            GFormula::Const(false) => return GFormula::Const(false),
            GFormula::And(inner) => out.extend(inner),
            p => out.push(p),
        }
    }
    match out.len() {
        0 => GFormula::Const(true),
        1 => out.pop().unwrap(),
        _ => GFormula::And(out),
    }
}

fn or(parts: Vec<GFormula>) -> GFormula {
    let mut out = Vec::with_capacity(parts.len());
    for p in parts {
        match p {
            GFormula::Const(false) => {}
            GFormula::Const(true) => return GFormula::Const(true),
            GFormula::Or(inner) => out.extend(inner),
            p => out.push(p),
        }
    }
    match out.len() {
        0 => GFormula::Const(false),
        1 => out.pop().unwrap(),
        _ => GFormula::Or(out),
    }
}

/// Instantiates `c` under `binding`; `positive` is false under an odd number of negations.
/// Quantifiers are expanded within `budget`; once it runs out the result is incomplete, so the
/// caller must check the budget.
pub(crate) fn ground(
    c: &LCond,
    binding: &mut Vec<ObjId>,
    positive: bool,
    o: &dyn AtomOracle,
    budget: &Budget,
) -> GFormula {
    match c {
        LCond::Bool(b) => GFormula::Const(*b == positive),
        LCond::Atom(_) if !budget.literal() => GFormula::Const(false),
        LCond::Atom(a) => match with_key(a, binding, |k| o.lookup(k)) {
            Ok(f) => GFormula::Lit(f, positive),
            Err(v) => GFormula::Const(v == positive),
        },
        LCond::Eq(a, b) => GFormula::Const((value(*a, binding) == value(*b, binding)) == positive),
        LCond::Not(c) => ground(c, binding, !positive, o, budget),
        LCond::And(cs) => {
            let parts = cs.iter().map(|c| ground(c, binding, positive, o, budget)).collect();
            if positive {
                and(parts)
            } else {
                or(parts)
            }
        }
        LCond::Or(cs) => {
            let parts = cs.iter().map(|c| ground(c, binding, positive, o, budget)).collect();
            if positive {
                or(parts)
            } else {
                and(parts)
            }
        }
        LCond::Exists(vars, body) | LCond::Forall(vars, body) => {
            let mut parts = Vec::new();
            budget.forall(vars, binding, &mut |b| parts.push(ground(body, b, positive, o, budget)));
            let conjunctive = matches!(c, LCond::Forall(..)) == positive;
            if conjunctive {
                and(parts)
            } else {
                or(parts)
            }
        }
    }
}

/// A conjunction as sorted literals; `None` if contradictory.
fn normalise(mut lits: Vec<(FactId, bool)>) -> Option<Vec<(FactId, bool)>> {
    lits.sort_unstable();
    lits.dedup();
    if lits.windows(2).any(|w| w[0].0 == w[1].0) {
        return None;
    }
    Some(lits)
}

/// The formula's disjunctive normal form, or `Err` if it has more than [`MAX_DNF`] alternatives.
/// Contradictory and repeated alternatives are dropped; an empty result means unsatisfiable.
pub fn dnf(f: &GFormula) -> Result<Vec<Conjunction>, usize> {
    let lits = dnf_lits(f)?;
    Ok(lits
        .into_iter()
        .map(|c| Conjunction {
            pos: c.iter().filter(|l| l.1).map(|l| l.0).collect(),
            neg: c.iter().filter(|l| !l.1).map(|l| l.0).collect(),
        })
        .collect())
}

fn dnf_lits(f: &GFormula) -> Result<Vec<Vec<(FactId, bool)>>, usize> {
    Ok(match f {
        GFormula::Const(true) => vec![vec![]],
        GFormula::Const(false) => vec![],
        GFormula::Lit(x, p) => vec![vec![(*x, *p)]],
        GFormula::Or(parts) => {
            let mut out = Vec::new();
            for p in parts {
                out.extend(dnf_lits(p)?);
                if out.len() > MAX_DNF {
                    return Err(out.len());
                }
            }
            out.sort();
            out.dedup();
            out
        }
        GFormula::And(parts) => {
            // Parts of one alternative (literals, conjunctions) extend every alternative in
            // place and are normalised only before the next distribution and at the end: a
            // conjunction of n literals (an expanded `forall`) costs O(n log n), not O(n²).
            let mut acc: Vec<Vec<(FactId, bool)>> = vec![vec![]];
            let normalise_all = |acc: Vec<Vec<(FactId, bool)>>| {
                let mut out: Vec<_> = acc.into_iter().filter_map(normalise).collect();
                out.sort();
                out.dedup();
                out
            };
            for p in parts {
                let d = dnf_lits(p)?;
                if d.len() == 1 {
                    acc.iter_mut().for_each(|a| a.extend_from_slice(&d[0]));
                    continue;
                }
                acc = normalise_all(acc);
                if acc.len() * d.len() > MAX_DNF {
                    return Err(acc.len() * d.len());
                }
                let mut next = Vec::with_capacity(acc.len() * d.len());
                for a in &acc {
                    for b in &d {
                        let mut c = a.clone();
                        c.extend_from_slice(b);
                        next.push(c);
                    }
                }
                acc = next;
                if acc.is_empty() {
                    break;
                }
            }
            normalise_all(acc)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use GFormula::*;

    #[test]
    fn dnf_distributes_and_drops_contradictions() {
        // (a or b) and (not a)  ->  (b and not a)
        let f = And(vec![Or(vec![Lit(0, true), Lit(1, true)]), Lit(0, false)]);
        let d = dnf(&f).unwrap();
        assert_eq!(d, vec![Conjunction { pos: vec![1], neg: vec![0] }]);
        assert_eq!(dnf(&Const(false)).unwrap(), vec![]);
        assert_eq!(dnf(&Const(true)).unwrap(), vec![Conjunction::default()]);
    }

    #[test]
    fn dnf_refuses_blow_up() {
        let clause = |i: u32| Or(vec![Lit(2 * i, true), Lit(2 * i + 1, true)]);
        let f = And((0..20).map(clause).collect());
        assert!(dnf(&f).is_err());
    }
}
