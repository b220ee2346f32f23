//! The crate's shape, read from its sources: which files may write the material asset, and
//! that its modules import each other without a cycle.

use std::collections::{BTreeMap, BTreeSet};

/// Every `.rs` file of `src/`: its path under `src/` (with `/`) and its text without `//`
/// comments.
fn sources() -> Vec<(String, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut dirs = vec![root.clone()];
    let mut out = Vec::new();
    while let Some(path) = dirs.pop() {
        if path.is_dir() {
            dirs.extend(std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().path()));
            continue;
        }
        if path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let text: String = std::fs::read_to_string(&path)
            .unwrap()
            .lines()
            .map(|l| l.split("//").next().unwrap_or(""))
            .collect::<Vec<_>>()
            .join("\n");
        let name = path
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        out.push((name, text));
    }
    assert!(out.len() > 50, "read {} files of src/", out.len());
    out
}

/// The top-level module a file of `src/` belongs to (`material/asset.rs` → `material`).
fn module_of(file: &str) -> &str {
    file.split('/').next().unwrap().trim_end_matches(".rs")
}

/// The crate's module graph: each top-level module and the others it names (`crate::x`).
fn module_graph(files: &[(String, String)]) -> BTreeMap<String, BTreeSet<String>> {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (file, text) in files {
        let from = module_of(file);
        if from == "lib" {
            continue;
        }
        let entry = graph.entry(from.to_string()).or_default();
        for (i, _) in text.match_indices("crate::") {
            let to: String = text[i + 7..]
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                .collect();
            if !to.is_empty() && to != from {
                entry.insert(to);
            }
        }
    }
    graph
}

/// A cycle of `graph`, if it has one (depth-first search).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        graph: &BTreeMap<String, BTreeSet<String>>,
        node: &str,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(start) = path.iter().position(|n| n == node) {
            let mut cycle = path[start..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(c) = visit(graph, next, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|n| visit(graph, n, &mut Vec::new(), &mut done))
}

#[test]
fn the_modules_of_src_import_each_other_without_a_cycle() {
    let graph = module_graph(&sources());
    let edges: usize = graph.values().map(BTreeSet::len).sum();
    assert!(graph.len() >= 10 && edges >= 20, "{graph:?}");
    assert_eq!(find_cycle(&graph), None, "{graph:#?}");
}

#[test]
fn the_cycle_finder_sees_a_cycle() {
    let mut graph = module_graph(&sources());
    // The edge the output's table once had: output → material → output.
    graph.get_mut("output").unwrap().insert("material".into());
    let cycle = find_cycle(&graph).expect("a cycle");
    assert_eq!(cycle.first(), cycle.last());
    assert!(cycle.contains(&"output".to_string()), "{cycle:?}");
}

/// The files of `src/` that may write `Assets<BadfMaterial>`, and why: the loader's converter
/// (scene import), the editor, the last-good validation (it puts back an invalid edit), the
/// `BadfKeys` component (keys are still per material) and the headless swatches (tooling that
/// adds materials). No other system may write the asset.
const MATERIAL_WRITERS: [&str; 5] = [
    "editor/mod.rs",
    "headless/swatch.rs",
    "material/keyed.rs",
    "material/validate.rs",
    "scene/mod.rs",
];

#[test]
fn only_the_loader_editor_validation_and_keys_write_materials() {
    let files = sources();
    let mut writers: Vec<&str> = files
        .iter()
        .filter(|(_, text)| {
            let text = text.replace(char::is_whitespace, "");
            [
                "ResMut<Assets<BadfMaterial>>",
                "resource_mut::<Assets<BadfMaterial>>",
            ]
            .iter()
            .any(|w| text.contains(w))
        })
        .map(|(name, _)| name.as_str())
        .collect();
    writers.sort();
    assert_eq!(writers, MATERIAL_WRITERS);
}
