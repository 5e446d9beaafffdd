//! The core's modules are layered after the paper — world, planning, anticipatory cost, focused
//! sampling, policies, runs — and each imports only from itself and the layers before it, so a
//! reader can stop at any layer and have read everything it rests on. This test reads the
//! sources and fails on an import from a later layer, or on a cycle among the files of a layer.

#![cfg(not(target_arch = "wasm32"))]

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, first to last; `error`, `cost` and `workers` are below all.
const LAYERS: [&str; 9] = [
    "error",
    "cost",
    "workers",
    "world",
    "planning",
    "anticipatory_cost",
    "focused_sampling",
    "policy",
    "run",
];

/// Every `crate::a::b...` path in `code` (comments left out), as its segments; a group
/// (`crate::world::{fact, layout::Point}`) gives one path per item.
fn crate_paths(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for line in code.lines().map(str::trim_start).filter(|l| !l.starts_with("//")) {
        let mut rest = line;
        while let Some(at) = rest.find("crate::") {
            rest = &rest[at + "crate::".len()..];
            let prefix = segments(rest);
            let after: String = prefix.iter().map(|s| format!("{s}::")).collect();
            match rest.strip_prefix(after.as_str()).and_then(|r| r.strip_prefix('{')) {
                Some(group) => {
                    let end = group.find('}').unwrap_or(group.len());
                    for item in group[..end].split(',') {
                        let mut path = prefix.clone();
                        path.extend(segments(item.trim()));
                        out.push(path);
                    }
                }
                None => out.push(prefix),
            }
        }
    }
    out.retain(|p| !p.is_empty());
    out
}

fn segments(path: &str) -> Vec<String> {
    path.split("::")
        .map(|s| s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>())
        .take_while(|s| !s.is_empty())
        .collect()
}

/// A file's module path below the crate root (`world/edit.rs` -> [world, edit]).
fn module_of(relative: &Path) -> Vec<String> {
    let mut parts: Vec<String> = relative.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    let last = parts.pop().unwrap_or_default();
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_string());
    }
    parts
}

/// Problems in `files` (module path -> code): imports from later layers, cycles among the
/// files of a folder.
fn problems(files: &BTreeMap<Vec<String>, String>) -> Vec<String> {
    let layer = |name: &str| LAYERS.iter().position(|l| *l == name);
    let mut out = Vec::new();
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (module, code) in files {
        let Some(top) = module.first() else { continue };
        let Some(mine) = layer(top) else {
            out.push(format!("`{}` is in no layer: add it to LAYERS", module.join("::")));
            continue;
        };
        for path in crate_paths(code) {
            match layer(&path[0]) {
                Some(theirs) if theirs > mine => out.push(format!(
                    "`{}` imports `crate::{}` from a later layer",
                    module.join("::"),
                    path.join("::")
                )),
                // A sibling in the same folder: an edge for the cycle check.
                Some(theirs) if theirs == mine && module.len() == 2 && path.len() >= 2 => {
                    let sibling = vec![path[0].clone(), path[1].clone()];
                    if sibling != *module && files.contains_key(&sibling) {
                        edges.entry(module.clone()).or_default().insert(sibling);
                    }
                }
                Some(_) => {}
                None => out.push(format!(
                    "`{}` imports `crate::{}`, in no layer",
                    module.join("::"),
                    path.join("::")
                )),
            }
        }
    }
    for start in edges.keys() {
        let mut stack = vec![(start.clone(), vec![start.clone()])];
        while let Some((at, trail)) = stack.pop() {
            for next in edges.get(&at).into_iter().flatten() {
                if next == start {
                    let names: Vec<String> = trail.iter().map(|m| m.join("::")).collect();
                    out.push(format!("import cycle: {} -> {}", names.join(" -> "), start.join("::")));
                } else if !trail.contains(next) {
                    let mut t = trail.clone();
                    t.push(next.clone());
                    stack.push((next.clone(), t));
                }
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

fn sources(root: &Path, dir: &Path, out: &mut BTreeMap<Vec<String>, String>) {
    for entry in std::fs::read_dir(dir).expect("a source folder") {
        let path = entry.expect("an entry").path();
        if path.is_dir() {
            sources(root, &path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let module = module_of(path.strip_prefix(root).expect("below the root"));
            if !module.is_empty() {
                out.insert(module, std::fs::read_to_string(&path).expect("a readable source"));
            }
        }
    }
}

#[test]
fn every_module_imports_only_from_its_own_and_earlier_layers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = BTreeMap::new();
    sources(&root, &root, &mut files);
    assert!(files.len() > 20, "read only {} files", files.len());
    let found = problems(&files);
    assert!(found.is_empty(), "layering broken:\n{}", found.join("\n"));
}

#[test]
fn the_check_sees_a_later_layer_and_a_cycle() {
    let file =
        |m: &str, code: &str| (m.split("::").map(str::to_string).collect::<Vec<_>>(), code.to_string());
    let files = BTreeMap::from([
        file("world::edit", "use crate::planning::plan_task;\nuse crate::world::{fact, layout::Point};"),
        file("world::fact", "// crate::run::session is only mentioned\nuse crate::world::layout::Point;"),
        file("world::layout", "use crate::world::edit::Edit;"),
        file("planning", "use crate::world::World;"),
    ]);
    let found = problems(&files);
    assert!(
        found
            .iter()
            .any(|p| p.contains("`world::edit` imports `crate::planning::plan_task` from a later layer")),
        "{found:?}"
    );
    assert!(found.iter().any(|p| p.starts_with("import cycle") && p.contains("world::edit")), "{found:?}");
    assert!(!found.iter().any(|p| p.contains("run::session")), "{found:?}");
}
