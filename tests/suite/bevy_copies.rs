//! Copies of Bevy that fail loudly. Where the crate mirrors a piece of Bevy 0.19.1 — the mesh
//! vertex stage and its `VertexOutput`, the prepass fragment, `apply_fog`, the spot-light
//! packing its shader decodes, the order of a view's directional lights, the tonemapping curves its f64 reference and inverse follow —
//! the piece's text in Bevy's sources (found through `cargo metadata`) is hashed and held
//! against the hash it had when the copy was made. A Bevy release that changes one fails here,
//! naming Bevy's file and item and the crate's file to re-diff; after re-diffing, record the new
//! hash.

use std::path::PathBuf;
use std::process::Command;

/// A mirrored piece: Bevy's package and file, the item's opening text (the item runs to the
/// brace that closes the first one after it; empty: the whole file), the FNV-1a hash of that
/// text in 0.19.1, and the crate's files that copy it.
struct Mirrored {
    package: &'static str,
    file: &'static str,
    item: &'static str,
    hash: u64,
    ours: &'static str,
}

const MIRRORED: &[Mirrored] = &[
    Mirrored {
        package: "bevy_pbr",
        file: "src/render/mesh.wgsl",
        item: "fn vertex(",
        hash: 0x96a36fb70b204bc2,
        ours: "src/material/shaders/badf_vertex.wgsl",
    },
    Mirrored {
        package: "bevy_pbr",
        file: "src/render/mesh.wgsl",
        item: "fn morph_vertex(",
        hash: 0x26db7546b260f7ac,
        ours: "src/material/shaders/badf_vertex.wgsl",
    },
    Mirrored {
        package: "bevy_pbr",
        file: "src/render/forward_io.wgsl",
        item: "struct VertexOutput {",
        hash: 0xb45b1ce3c5c26fdd,
        ours: "src/material/shaders/vertex_io.wgsl",
    },
    Mirrored {
        package: "bevy_pbr",
        file: "src/prepass/prepass.wgsl",
        item: "fn fragment(",
        hash: 0xf3b47d35bb9de11d,
        ours: "src/material/shaders/badf_prepass.wgsl",
    },
    Mirrored {
        package: "bevy_pbr",
        file: "src/render/pbr_functions.wgsl",
        item: "fn apply_fog(",
        hash: 0xad53179ab79d6f05,
        ours: "src/material/shaders/fog.wgsl, src/material/fog.rs",
    },
    Mirrored {
        package: "bevy_pbr",
        file: "src/render/light.rs",
        item: "let (light_custom_data, spot_light_tan_angle) = match light.spot_light_angles {",
        hash: 0xda0f6747aba4b64a,
        ours: "src/lights/shaders/scene_lights.wgsl (clustered_sample), src/model/light.rs",
    },
    Mirrored {
        package: "bevy_pbr",
        file: "src/render/pbr_lighting.wgsl",
        item: "fn spot_light(",
        hash: 0xd506d10267c1352b,
        ours: "src/lights/shaders/scene_lights.wgsl (clustered_sample), src/model/light.rs",
    },
    Mirrored {
        package: "bevy_pbr",
        file: "src/render/light.rs",
        item: "directional_light_entities.sort_by_cached_key(|entity| {",
        hash: 0x7e772a6968137a57,
        ours: "src/lights/indices.rs (resolve_light_indices: the sort key)",
    },
    Mirrored {
        package: "bevy_pbr",
        file: "src/render/light.rs",
        item: "for (index, light_entity) in directional_light_entities",
        hash: 0xe231ae44dc7f1cdf,
        ours: "src/lights/indices.rs (directional_index: a view's lights, by render layers)",
    },
    Mirrored {
        package: "bevy_core_pipeline",
        file: "src/tonemapping/tonemapping_shared.wgsl",
        item: "",
        hash: 0x36505c482201e94b,
        ours: "src/output/tonemap.rs, src/output/inverse.rs",
    },
];

/// FNV-1a, 64 bits, of `text` with `\r` dropped (a checkout's line endings do not count).
fn fnv1a(text: &str) -> u64 {
    text.bytes()
        .filter(|b| *b != b'\r')
        .fold(0xcbf2_9ce4_8422_2325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        })
}

/// The item that starts at `opening` and ends at the brace closing the first one after it
/// (the whole text for an empty `opening`); `None` if it is not there or never closes.
fn item_text<'a>(source: &'a str, opening: &str) -> Option<&'a str> {
    if opening.is_empty() {
        return Some(source);
    }
    let start = source.find(opening)?;
    let open = start + source[start..].find('{')?;
    let mut depth = 0usize;
    for (i, c) in source[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(&source[start..=open + i]);
                }
            }
            _ => {}
        }
    }
    None
}

/// The source directory and version of each of `packages`, from `cargo metadata`.
fn package_dirs(packages: &[&str]) -> Vec<(String, String, PathBuf)> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let host = Command::new("rustc")
        .arg("-vV")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("host: ").map(str::to_owned))
        })
        .expect("rustc -vV names the host");
    let run = |offline: bool| {
        let mut c = Command::new(&cargo);
        c.current_dir(env!("CARGO_MANIFEST_DIR")).args([
            "metadata",
            "--format-version",
            "1",
            "--filter-platform",
            &host,
        ]);
        if offline {
            c.arg("--offline");
        }
        c.output().ok().filter(|o| o.status.success())
    };
    let out = run(true)
        .or_else(|| run(false))
        .expect("cargo metadata runs");
    let json = String::from_utf8(out.stdout).expect("cargo metadata writes UTF-8");
    let field = |chunk: &str, name: &str| -> Option<String> {
        let key = format!("\"{name}\":\"");
        let at = chunk.find(&key)? + key.len();
        Some(chunk[at..at + chunk[at..].find('"')?].to_owned())
    };
    packages
        .iter()
        .map(|p| {
            // The package's own entry (a dependency's entry names a `req`, not a version); its
            // manifest path is the first after it (dependencies and targets have none).
            let at = json
                .find(&format!("{{\"name\":\"{p}\",\"version\":\""))
                .unwrap_or_else(|| panic!("cargo metadata lists no package {p}"));
            let chunk = &json[at..];
            let version = field(chunk, "version").expect("a package has a version");
            let manifest = field(chunk, "manifest_path").expect("a package has a manifest");
            let dir = PathBuf::from(manifest)
                .parent()
                .expect("a manifest is in a directory")
                .to_path_buf();
            (p.to_string(), version, dir)
        })
        .collect()
}

#[test]
fn the_mirrored_pieces_of_bevy_are_the_ones_copied() {
    let dirs = package_dirs(&["bevy_pbr", "bevy_core_pipeline"]);
    let mut changed = Vec::new();
    let mut checked = 0;
    for m in MIRRORED {
        let (_, version, dir) = dirs
            .iter()
            .find(|(p, ..)| p == m.package)
            .expect("every package was looked up");
        assert_eq!(
            version, "0.19.1",
            "{}: the crate's copies were made from 0.19.1; re-diff {} against {} {version}",
            m.package, m.ours, m.package
        );
        let path = dir.join(m.file);
        let source = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (Bevy moved the file)", path.display()));
        let Some(text) = item_text(&source, m.item) else {
            changed.push(format!(
                "{}/{}: `{}` is gone; re-diff {}",
                m.package, m.file, m.item, m.ours
            ));
            continue;
        };
        let hash = fnv1a(text);
        if hash != m.hash {
            changed.push(format!(
                "{}/{} `{}`: hash {hash:#018x}, copied from {:#018x}: re-diff {} against it, \
                 then record the new hash in tests/suite/bevy_copies.rs",
                m.package, m.file, m.item, m.hash, m.ours
            ));
        }
        checked += 1;
    }
    assert!(changed.is_empty(), "{}", changed.join("\n"));
    assert_eq!(checked, MIRRORED.len());
}

/// The check can fail: one character changed inside an item changes its hash, an item that is
/// gone or never closes is not found, and the item ends at its own closing brace.
#[test]
fn the_item_hash_sees_a_one_character_change() {
    let source = "const A = 1;\nfn vertex(x: f32) -> f32 {\n    if x > 0.0 { return x; }\n    return -x;\n}\nfn other() {}\n";
    let item = item_text(source, "fn vertex(").unwrap();
    assert!(item.ends_with("return -x;\n}"), "{item:?}");
    let changed = source.replace("-x;", "+x;");
    assert_ne!(
        fnv1a(item),
        fnv1a(item_text(&changed, "fn vertex(").unwrap())
    );
    // A change outside the item does not count.
    let outside = source.replace("A = 1", "A = 2");
    assert_eq!(
        fnv1a(item),
        fnv1a(item_text(&outside, "fn vertex(").unwrap())
    );
    assert_eq!(item_text(source, "fn fragment("), None);
    assert_eq!(item_text("fn vertex() { {", "fn vertex("), None);
    assert_eq!(fnv1a("a\r\nb"), fnv1a("a\nb"));
}
