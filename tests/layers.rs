//! The module layers of docs/ARCHITECTURE.md have no back-edges: in the
//! core, the CLI, the bench crate and the trace crate, the graph of `crate::module` uses
//! between top-level modules (code only: comments, doc links and unit-test
//! modules excluded) has no cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The code of a file without comment lines and without its trailing
/// `#[cfg(test)] mod tests` block.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]\nmod tests").next().unwrap_or("");
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Top-level module → the top-level modules its code names via `crate::`.
fn module_graph(root: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut files = Vec::new();
    sources(root, &mut files);
    let is_module =
        |name: &str| root.join(format!("{name}.rs")).exists() || root.join(name).is_dir();
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let relative = file.strip_prefix(root).unwrap();
        let first = relative
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = first.trim_end_matches(".rs").to_string();
        if module == "lib" || module == "main" {
            continue;
        }
        let text = code(&fs::read_to_string(&file).unwrap());
        let uses = graph.entry(module.clone()).or_default();
        for (i, _) in text.match_indices("crate::") {
            let name: String = text[i + 7..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() && name != module && is_module(&name) {
                uses.insert(name);
            }
        }
    }
    graph
}

/// A cycle of `graph` if it has one (depth-first search).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(node.to_string(), 1);
        stack.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            match state.get(next.as_str()) {
                Some(1) => {
                    let start = stack.iter().position(|n| n == next).unwrap();
                    let mut cycle = stack[start..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(next, graph, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(node.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in graph.keys() {
        if !state.contains_key(node.as_str()) {
            if let Some(c) = visit(node, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn crate_modules_have_no_cycles() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    for dir in ["src", "cli/src", "bench/src", "trace/src"] {
        let graph = module_graph(&workspace.join(dir));
        assert!(graph.len() > 3, "{dir}: {} modules", graph.len());
        if let Some(cycle) = find_cycle(&graph) {
            panic!("{dir}: module cycle {}", cycle.join(" → "));
        }
    }
}

/// The core's layers as docs/ARCHITECTURE.md lists them, bottom up.
const CORE_LAYERS: &[&[&str]] = &[
    &["error", "constants", "turns"],
    &["geometry", "effects", "mimo", "waveform", "frontend"],
    &["array", "pattern", "rcs", "options", "design", "budget"],
    &["path", "config"],
    &["screen", "target", "noise", "processing", "angle"],
    &["reference"],
    &["synth"],
    &["scenes"],
    &["strategies"],
];

#[test]
fn core_modules_use_only_lower_layers() {
    let graph = module_graph(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    let layer = |m: &str| CORE_LAYERS.iter().position(|l| l.contains(&m));
    for (module, uses) in &graph {
        let Some(own) = layer(module) else {
            panic!("module `{module}` is in no layer of docs/ARCHITECTURE.md");
        };
        for used in uses {
            let below = layer(used).is_some_and(|l| l < own);
            assert!(
                below,
                "`{module}` uses `{used}`, which is not in a lower layer"
            );
        }
    }
}

#[test]
fn a_back_edge_is_found() {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    graph
        .entry("effects".into())
        .or_default()
        .insert("error".into());
    graph
        .entry("screen".into())
        .or_default()
        .insert("effects".into());
    assert_eq!(find_cycle(&graph), None);
    graph
        .entry("effects".into())
        .or_default()
        .insert("screen".into());
    assert!(find_cycle(&graph).is_some());
}
