//! Plans in the IPC format: one `(action arg ...)` per line, `;` comments, and a closing
//! `; cost = N (general cost)` or `(unit cost)` line.

use std::fmt::Write;

/// One step of a plan file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlanStep {
    /// The action name, lower-cased.
    pub action: String,
    /// Its arguments, lower-cased.
    pub args: Vec<String>,
    /// 1-based line in the file.
    pub line: usize,
}

impl std::fmt::Display for PlanStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}", self.action)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        write!(f, ")")
    }
}

/// A line of a plan file that is not a step.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}: expected `(action arg ...)`, found `{text}`")]
pub struct PlanFormatError {
    /// The file's name.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// The offending text.
    pub text: String,
}

/// Reads a plan file's steps. Lines may carry a `N:` time prefix and `[D]` duration suffix, as
/// some planners write them.
pub fn parse_plan(file: &str, text: &str) -> Result<Vec<PlanStep>, PlanFormatError> {
    let mut steps = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split(';').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let err = || PlanFormatError { file: file.to_string(), line: i + 1, text: raw.trim().to_string() };
        let body = match line.split_once(':') {
            Some((t, rest)) if t.trim().parse::<f64>().is_ok() => rest.trim(),
            _ => line,
        };
        let body = match body.rfind('[') {
            Some(p) if body.ends_with(']') => body[..p].trim(),
            _ => body,
        };
        let inner = body.strip_prefix('(').and_then(|b| b.strip_suffix(')')).ok_or_else(err)?;
        if inner.contains(['(', ')']) {
            return Err(err());
        }
        let mut words = inner.split_whitespace().map(str::to_lowercase);
        let action = words.next().ok_or_else(err)?;
        steps.push(PlanStep { action, args: words.collect(), line: i + 1 });
    }
    Ok(steps)
}

/// The steps of a plan given as `(op arg ...)` strings, as [`crate::Plan::names`] returns them
/// (numbered as lines 1, 2, ...), ready for [`crate::validate::validate`].
pub fn steps_of<S: AsRef<str>>(names: &[S]) -> Result<Vec<PlanStep>, PlanFormatError> {
    let text: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
    parse_plan("plan", &text.join("\n"))
}

/// Writes steps (`(op arg ...)` strings) and the cost line.
pub fn write_plan<S: AsRef<str>>(steps: &[S], cost: u64, has_costs: bool) -> String {
    let mut out = String::new();
    for s in steps {
        out.push_str(s.as_ref());
        out.push('\n');
    }
    let kind = if has_costs { "general cost" } else { "unit cost" };
    let _ = writeln!(out, "; cost = {cost} ({kind})");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_tolerant_reading() {
        let text = write_plan(&["(pick ball1 rooma left)", "(move rooma roomb)"], 2, false);
        assert_eq!(text, "(pick ball1 rooma left)\n(move rooma roomb)\n; cost = 2 (unit cost)\n");
        let steps = parse_plan("p", &text).unwrap();
        assert_eq!(steps[1].to_string(), "(move rooma roomb)");
        let steps = parse_plan("p", "0.000: (Move A B) [1]\n\n; x\n").unwrap();
        assert_eq!(steps[0].args, vec!["a", "b"]);
        assert_eq!(steps_of(&["(move rooma roomb)"]).unwrap()[0].args, vec!["rooma", "roomb"]);
        let e = parse_plan("p", "(a)\nmove a b\n").unwrap_err();
        assert_eq!((e.line, e.text.as_str()), (2, "move a b"));
    }
}
