//! A playground task shared by link: `#play&s=<search>&h=<heuristic>&d=<domain>&p=<problem>`,
//! the texts percent-encoded. Only small tasks fit a link (about 8,000 characters of PDDL:
//! encoding doubles it); a larger one is refused with its size.

use super::TaskText;
use courtesy_planner::{Algorithm, HeuristicKind};

/// The fragment's first word: what tells the page to open the playground.
pub const PREFIX: &str = "play";

/// The longest link the page makes (browsers and chat tools cut longer ones).
pub const MAX_LINK: usize = 16_000;

/// What a playground link holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Shared {
    /// The task, if the link has one.
    pub task: Option<TaskText>,
    /// The search.
    pub algorithm: Algorithm,
    /// The heuristic.
    pub heuristic: HeuristicKind,
}

/// Whether `fragment` (without `#`) is a playground link.
pub fn is_playground(fragment: &str) -> bool {
    fragment == PREFIX || fragment.starts_with(&format!("{PREFIX}&"))
}

/// The link's fragment for a task planned with `algorithm` and `heuristic`; an error if it would
/// be longer than [`MAX_LINK`].
pub fn encode(task: &TaskText, algorithm: Algorithm, heuristic: HeuristicKind) -> Result<String, String> {
    let text = format!(
        "{PREFIX}&s={}&h={}&d={}&p={}",
        algorithm.name(),
        heuristic.name(),
        escape(&task.domain),
        escape(&task.problem)
    );
    if text.len() > MAX_LINK {
        return Err(format!(
            "this task takes {} characters as a link, more than the {MAX_LINK} a link may hold: share the files instead",
            text.len()
        ));
    }
    Ok(text)
}

/// Reads a playground fragment (without `#`).
pub fn decode(fragment: &str) -> Result<Shared, String> {
    let mut shared = Shared { task: None, algorithm: Algorithm::Astar, heuristic: HeuristicKind::FF };
    let mut parts = fragment.split('&');
    if parts.next() != Some(PREFIX) {
        return Err(format!("a playground link starts with `{PREFIX}`"));
    }
    let (mut domain, mut problem) = (None, None);
    for part in parts {
        let (key, value) = part.split_once('=').ok_or_else(|| format!("`{part}` is not key=value"))?;
        let value = unescape(value).map_err(|e| format!("`{key}`: {e}"))?;
        match key {
            "s" => shared.algorithm = value.parse().map_err(|e| format!("`s`: {e}"))?,
            "h" => shared.heuristic = value.parse().map_err(|e| format!("`h`: {e}"))?,
            "d" => domain = Some(value),
            "p" => problem = Some(value),
            _ => return Err(format!("unknown key `{key}` (expected s, h, d or p)")),
        }
    }
    shared.task = match (domain, problem) {
        (Some(domain), Some(problem)) => Some(TaskText { domain, problem }),
        (None, None) => None,
        _ => return Err("the link has a domain or a problem but not both".into()),
    };
    Ok(shared)
}

/// Percent-encodes everything but unreserved characters, so the text survives any URL handling.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

fn unescape(text: &str) -> Result<String, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3).ok_or_else(|| format!("a `%` at {i} without two hex digits"))?;
            out.push(
                u8::from_str_radix(hex, 16).map_err(|_| format!("`%{hex}` at {i} is not a hex escape"))?,
            );
            i += 3;
        } else {
            out.push(if bytes[i] == b'+' { b' ' } else { bytes[i] });
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "the text is not UTF-8".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::playground::examples::EXAMPLES;

    #[test]
    fn a_shared_task_reads_back_as_it_was() {
        let task = TaskText { domain: "(define (domain d) ; é & = %\n)".into(), problem: "p +\t".into() };
        let text = encode(&task, Algorithm::LazyGbfs, HeuristicKind::Add).unwrap();
        assert!(is_playground(&text));
        let back = decode(&text).unwrap();
        assert_eq!(
            back,
            Shared { task: Some(task), algorithm: Algorithm::LazyGbfs, heuristic: HeuristicKind::Add }
        );
    }

    #[test]
    fn every_shipped_example_fits_a_link() {
        for e in EXAMPLES {
            assert!(encode(&e.task(), Algorithm::Astar, HeuristicKind::FF).is_ok(), "{}", e.name);
        }
    }

    #[test]
    fn a_large_task_is_refused_with_its_size() {
        let task = TaskText { domain: "(".repeat(MAX_LINK), problem: String::new() };
        let e = encode(&task, Algorithm::Astar, HeuristicKind::FF).unwrap_err();
        assert!(e.contains("more than the 16000"), "{e}");
    }

    #[test]
    fn bad_links_say_what_is_wrong() {
        assert!(decode("play&s=dfs").unwrap_err().contains("unknown search `dfs`"));
        assert!(decode("play&d=%ZZ&p=x").unwrap_err().contains("`%ZZ` at 0"));
        assert!(decode("play&d=x").unwrap_err().contains("not both"));
        assert!(decode("play&q=1").unwrap_err().contains("unknown key `q`"));
        assert!(decode("play&d").unwrap_err().contains("not key=value"));
        assert_eq!(decode("play").unwrap().task, None);
        assert!(!is_playground("player&x") && !is_playground("w=home"));
    }
}
