//! The broken-PDDL corpus: every file in `fixtures/broken/` starts with
//! `; expect: KIND LINE:COLUMN MESSAGE` (and, for a problem, `; problem-of: DOMAIN`), and must
//! fail with exactly that kind, at exactly that place, with that message.

use courtesy_pddl::{parse_domain, parse_problem, ErrorKind};
use courtesy_scenarios::{read, root};

fn kind(name: &str) -> ErrorKind {
    match name {
        "UnbalancedParens" => ErrorKind::UnbalancedParens,
        "Syntax" => ErrorKind::Syntax,
        "Undeclared" => ErrorKind::Undeclared,
        "Duplicate" => ErrorKind::Duplicate,
        "Arity" => ErrorKind::Arity,
        "TypeMismatch" => ErrorKind::TypeMismatch,
        "UnsupportedRequirement" => ErrorKind::UnsupportedRequirement,
        "Value" => ErrorKind::Value,
        other => panic!("unknown kind {other} in a fixture header"),
    }
}

#[test]
fn every_broken_file_fails_with_the_expected_error_and_location() {
    let dir = root().join("fixtures/broken");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= 20, "the corpus shrank to {} files", files.len());
    let mut failures = Vec::new();
    for path in files {
        let src = read(&path);
        let header =
            |key: &str| src.text.split(['\n', '\r']).find_map(|l| l.strip_prefix(key)).map(str::trim);
        let expect =
            header("; expect:").unwrap_or_else(|| panic!("{} has no `; expect:` line", path.display()));
        let mut parts = expect.splitn(3, ' ');
        let (k, at, message) = (parts.next().unwrap(), parts.next().unwrap(), parts.next().unwrap_or(""));
        let (line, column) = at.split_once(':').unwrap();
        let result = match header("; problem-of:") {
            Some(domain) => {
                let d =
                    parse_domain(&read(&dir.join(domain))).expect("the domain of a problem fixture parses");
                parse_problem(&src, &d).map(|_| ())
            }
            None => parse_domain(&src).map(|_| ()),
        };
        match result {
            Ok(()) => failures.push(format!("{}: parsed without error", path.display())),
            Err(e) => {
                let got = (e.kind, e.line.to_string(), e.column.to_string());
                let want = (kind(k), line.to_string(), column.to_string());
                if got != want || !e.message.contains(message) {
                    failures.push(format!(
                        "{}:\n  want {want:?} `{message}`\n  got  {got:?} `{}`",
                        path.display(),
                        e.message
                    ));
                }
                assert!(e.to_string().contains(&e.file), "the error names its file");
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_corpus_base_files_parse() {
    let dir = root().join("fixtures/ok");
    courtesy_scenarios::load(&dir.join("domain.pddl"), &dir.join("problem.pddl"));
}

#[test]
fn a_byte_order_mark_and_lone_carriage_returns_are_read_as_white_space() {
    let dir = root().join("fixtures/encodings");
    for name in ["bom-domain.pddl", "cr-domain.pddl"] {
        let domain = parse_domain(&read(&dir.join(name))).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(domain.actions.len(), 1, "{name}");
    }
}
