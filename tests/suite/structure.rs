//! The crate's shape, read from its sources: which files may write the material asset, that
//! its modules import each other without a cycle, and that its files and functions (Rust and
//! WGSL) stay small.

use std::collections::{BTreeMap, BTreeSet};

/// Every file of `src/` whose extension is one of `extensions`: its path under `src/` (with
/// `/`) and its text.
fn files_of(extensions: &[&str]) -> Vec<(String, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut dirs = vec![root.clone()];
    let mut out = Vec::new();
    while let Some(path) = dirs.pop() {
        if path.is_dir() {
            dirs.extend(std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().path()));
            continue;
        }
        if path
            .extension()
            .is_none_or(|e| !extensions.iter().any(|x| e == *x))
        {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let name = path
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        out.push((name, text));
    }
    out
}

/// Every `.rs` file of `src/` ([`files_of`]), its text without `//` comments.
fn sources() -> Vec<(String, String)> {
    let out: Vec<_> = files_of(&["rs"])
        .into_iter()
        .map(|(name, text)| {
            let code = text
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            (name, code)
        })
        .collect();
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
/// (scene import), the editor, the last-good validation (it puts back an invalid edit) and the
/// headless swatches (tooling that adds materials). No other system may write the asset.
const MATERIAL_WRITERS: [&str; 4] = [
    "editor/mod.rs",
    "headless/swatch.rs",
    "material/validate.rs",
    "scene/mod.rs",
];

#[test]
fn only_the_loader_editor_validation_and_tooling_write_materials() {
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

/// The functions of `text` (Rust or WGSL) with their length in lines, from the `fn` line to
/// the line of the brace that closes the body; declarations without a body are skipped.
/// Braces inside comments and string and character literals do not count.
fn function_lengths(text: &str) -> Vec<(String, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (start, line) in lines.iter().enumerate() {
        let mut rest = line.trim_start();
        for prefix in [
            "pub(crate) ",
            "pub(super) ",
            "pub ",
            "const ",
            "unsafe ",
            "async ",
        ] {
            rest = rest.strip_prefix(prefix).unwrap_or(rest);
        }
        let Some(signature) = rest.strip_prefix("fn ") else {
            continue;
        };
        let name: String = signature
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let (mut depth, mut opened, mut in_string) = (0usize, false, false);
        // Brackets and parentheses open in the signature (`-> [f64; 4]` is no declaration's end).
        let mut nested = 0usize;
        'body: for (i, l) in lines.iter().enumerate().skip(start) {
            let chars: Vec<char> = l.chars().collect();
            let mut k = 0;
            while k < chars.len() {
                let c = chars[k];
                if in_string {
                    match c {
                        '\\' => k += 1,
                        '"' => in_string = false,
                        _ => {}
                    }
                } else {
                    match c {
                        '"' => in_string = true,
                        '/' if chars.get(k + 1) == Some(&'/') => break,
                        // A character literal ('{', b'}', '\n'); a lifetime has no closing quote.
                        '\'' if chars.get(k + 2) == Some(&'\'') => k += 2,
                        '\'' if chars.get(k + 1) == Some(&'\\') => k += 3,
                        '{' => {
                            depth += 1;
                            opened = true;
                        }
                        '}' => {
                            depth = depth.saturating_sub(1);
                            if opened && depth == 0 {
                                out.push((name.clone(), i - start + 1));
                                break 'body;
                            }
                        }
                        '(' | '[' => nested += 1,
                        ')' | ']' => nested = nested.saturating_sub(1),
                        ';' if !opened && nested == 0 => break 'body,
                        _ => {}
                    }
                }
                k += 1;
            }
        }
    }
    out
}

/// The longest file and function `src/` may hold, in lines (Rust and WGSL).
const MAX_FILE_LINES: usize = 400;
const MAX_FUNCTION_LINES: usize = 80;

#[test]
fn no_file_of_src_is_over_400_lines_nor_a_function_over_80() {
    let files = files_of(&["rs", "wgsl"]);
    let wgsl = files.iter().filter(|(f, _)| f.ends_with(".wgsl")).count();
    assert!(
        files.len() > 60 && wgsl > 10,
        "read {} files, {wgsl} WGSL",
        files.len()
    );
    let mut too_long = Vec::new();
    let mut functions = 0;
    for (file, text) in &files {
        let lines = text.lines().count();
        if lines > MAX_FILE_LINES {
            too_long.push(format!("{file}: {lines} lines (at most {MAX_FILE_LINES})"));
        }
        let measured = function_lengths(text);
        let declared = text
            .lines()
            .map(str::trim_start)
            .filter(|l| !l.starts_with("//") && (l.starts_with("fn ") || l.contains(" fn ")))
            .count();
        assert!(
            measured.len() * 10 >= declared * 9,
            "{file}: {} functions measured of ~{declared}",
            measured.len()
        );
        for (name, n) in measured {
            functions += 1;
            if n > MAX_FUNCTION_LINES {
                too_long.push(format!(
                    "{file}: fn {name} is {n} lines (at most {MAX_FUNCTION_LINES})"
                ));
            }
        }
    }
    assert!(functions > 600, "measured {functions} functions");
    assert!(too_long.is_empty(), "{}", too_long.join("\n"));
}

/// The measure can fail: an 81-line function is 81 lines, braces in strings and character
/// literals do not end a body, and a declaration without a body is no function.
#[test]
fn the_function_measure_counts_a_body_to_its_closing_brace() {
    let long = format!("pub(crate) fn long() {{\n{}}}\n", "    x();\n".repeat(79));
    assert_eq!(function_lengths(&long), vec![("long".to_string(), 81)]);
    let tricky = "fn f(c: [u8; 2]) -> bool {\n    let s = \"}} // {\";\n    // }\n    c == b'}' || c == b'\\'' || c == b'{'\n}\nfn g();\n";
    assert_eq!(function_lengths(tricky), vec![("f".to_string(), 5)]);
    let wgsl = "fn layer(i: u32) -> f32 {\n    if i > 0u {\n        return 1.0;\n    }\n    return 0.0;\n}\n";
    assert_eq!(function_lengths(wgsl), vec![("layer".to_string(), 6)]);
}
