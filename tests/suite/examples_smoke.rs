//! The benchmark and debug-output examples run end to end in a short smoke mode, so they never
//! rot (`cargo test` builds them; this runs the built binaries).

use std::path::PathBuf;
use std::process::Command;

/// The built example `name` (beside this test's own binary).
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    let dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>");
    dir.join("examples").join(name)
}

fn run(name: &str, args: &[&str]) -> String {
    let out = Command::new(example(name))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap_or_else(|e| panic!("{name}: {e} (is the example built?)"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{name} {args:?} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// Every example binary has a generated `--help`: it exits 0 with a usage line that names the
/// binary, and lists the binary's options.
#[test]
fn every_example_prints_its_help() {
    // Each binary, with one of its flags.
    let mut examples = vec![
        ("bench_frame", "--sizes"),
        ("curvature_accuracy", "--no-svg"),
        ("error_report", "--smoke"),
        ("gallery", "--cell"),
        ("key_levels", "--max-level"),
        ("key_weights", "--keys"),
        ("render", "--kappa-scale"),
    ];
    if cfg!(feature = "windowed") {
        examples.extend([("editor", "--preset"), ("showcase", "--screenshot")]);
    }
    for (name, flag) in examples {
        let out = run(name, &["--help"]);
        let usage = format!("Usage: {name} ");
        assert!(
            out.lines().any(|l| l.starts_with(&usage)),
            "{name} --help has no `{usage}` line:\n{out}"
        );
        assert!(
            out.lines().any(|l| l.trim_start().starts_with(flag)),
            "{name} --help does not list {flag}:\n{out}"
        );
    }
}

#[test]
fn bench_frame_smoke() {
    let out = run("bench_frame", &["--smoke"]);
    assert!(
        out.contains("| StandardMaterial + 1 directional light |"),
        "{out}"
    );
    assert!(out.contains("prepass → curvature → main"), "{out}");
    assert_eq!(out.matches("\n| BADF ").count(), 34, "{out}");
    // The lit and textured rows: a baseline with the same lights (or texture), and the
    // scene-light (or texture) defs; and the unlit floor.
    assert_eq!(out.matches("\n| StandardMaterial").count(), 8, "{out}");
    assert!(
        out.contains("\n| StandardMaterial unlit (floor) |"),
        "{out}"
    );
    // The crowd rows: 1 000 entities, a material each against one material's overrides.
    for row in [
        "\n| StandardMaterial x1000 entities |",
        "\n| BADF 4 layers x1000 entities: 1000 materials |",
        "\n| BADF 4 layers x1000 entities: one material + 1000 overrides |",
    ] {
        assert!(out.contains(row), "no `{row}` row:\n{out}");
    }
    // The HDR rows: the baseline on its HDR camera, and the inverse of each family.
    assert!(
        out.contains("\n| StandardMaterial on an HDR camera: TonyMcMapface |"),
        "{out}"
    );
    assert!(
        out.contains(
            "\n| BADF 4 layers on an HDR camera: TonyMcMapface (table + refinement against the LUT) |"
        ),
        "{out}"
    );
    let lit = |row: &str| {
        out.lines()
            .find(|l| l.starts_with(row))
            .unwrap_or_else(|| panic!("no `{row}` row:\n{out}"))
            .to_string()
    };
    assert!(
        lit("| BADF 4 layers + sun with shadows |").contains("SUN SHADOWS"),
        "{out}"
    );
    for combine in ["", " (Max)", " (Dominant)"] {
        let row = format!("| BADF 4 layers + sun with shadows + 8 point lights{combine} |");
        assert!(lit(&row).contains("PER_LIGHT"), "{out}");
    }
    assert!(!lit("| BADF 4 layers |").contains("LIT"), "{out}");
    // Keys per draw (the vertex stage) and per pixel; the pass at radii 1–4.
    assert!(
        lit("| BADF 4 layers + keys |").contains("KEYS_PER_DRAW"),
        "{out}"
    );
    let per_pixel = lit("| BADF 4 layers + keys per pixel |");
    assert!(
        per_pixel.contains("KEYS_PER_PIXEL") && !per_pixel.contains("KEYS_PER_DRAW"),
        "{out}"
    );
    for r in 1..=4 {
        assert!(
            lit(&format!("| BADF 4 layers + shape (radius {r}) |")).contains("curvature"),
            "{out}"
        );
    }
    lit("| StandardMaterial + base colour texture |");
    assert!(
        lit("| BADF 4 layers + base colour texture |").contains("BASE_COLOR_TEXTURE"),
        "{out}"
    );
}

/// `render --mesh FILE.glb` draws the file's whole scene, and `gallery --gltf` adds it as a
/// fourth column.
#[cfg(feature = "gltf")]
#[test]
fn render_and_gallery_draw_a_whole_gltf_scene() {
    let dir = std::env::temp_dir().join(format!("bevy_badf_gltf_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("presets")).unwrap();
    let png = dir.join("toy.png").to_string_lossy().into_owned();
    let out = run(
        "render",
        &[
            "--preset",
            "assets/presets/game_toon.badf.ron",
            "--mesh",
            "assets/models/textured_toy.glb",
            "--size",
            "96",
            "--out",
            &png,
        ],
    );
    assert!(out.contains("textured_toy.glb: 3 meshes"), "{out}");
    let image = image::open(&png).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (96, 96));
    std::fs::copy(
        "assets/presets/game_toon.badf.ron",
        dir.join("presets/game_toon.badf.ron"),
    )
    .unwrap();
    let sheet = dir.join("sheet.png").to_string_lossy().into_owned();
    let presets = dir.join("presets").to_string_lossy().into_owned();
    let args = ["--presets", &presets, "--cell", "32", "--out", &sheet];
    run(
        "gallery",
        &[&args[..], &["--gltf", "assets/models/textured_toy.glb"]].concat(),
    );
    // Two blocks per sheet row of four 32-pixel cells and an 8-pixel gap (three cells
    // without the model).
    let (w, _) = image::image_dimensions(&sheet).unwrap();
    assert_eq!(w, 2 * (4 * 32 + 8) + 8);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn curvature_accuracy_smoke() {
    let out = run("curvature_accuracy", &["--smoke"]);
    assert!(out.contains("| 2 | 5×5 |"), "{out}");
}

#[test]
fn render_writes_the_curvature_as_openexr() {
    let dir = std::env::temp_dir().join(format!("bevy_badf_aov_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for aov in ["curvature", "normal"] {
        let path = dir.join(format!("{aov}.exr"));
        let path_s = path.to_string_lossy().into_owned();
        run(
            "render",
            &[
                "--preset",
                "assets/presets/minimal.badf.ron",
                "--mesh",
                "blob",
                "--size",
                "64",
                "--aov",
                aov,
                "--out",
                &path_s,
            ],
        );
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(
            &bytes[..4],
            &[0x76, 0x2f, 0x31, 0x01],
            "OpenEXR magic number"
        );
        let header = String::from_utf8_lossy(&bytes[..bytes.len().min(400)]).into_owned();
        let channel = if aov == "curvature" { "Y" } else { "R" };
        assert!(
            header.contains("channels") && header.contains(channel),
            "{header}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn error_report_smoke_writes_every_section_and_plot() {
    let dir = std::env::temp_dir().join(format!("bevy_badf_report_smoke_{}", std::process::id()));
    let out = dir.join("report.md");
    let out_s = out.to_string_lossy().into_owned();
    let stdout = run("error_report", &["--smoke", "--out", &out_s]);
    let text = std::fs::read_to_string(&out).unwrap();
    for section in [
        "## (a)",
        "## (b)",
        "## (c)",
        "## (d)",
        "| 16 | ",
        "cartoon step",
    ] {
        assert!(text.contains(section), "{section} missing:\n{text}");
    }
    for svg in [
        "error-shading.svg",
        "key-levels.svg",
        "curvature-accuracy.svg",
        "error-fast-path.svg",
    ] {
        let figure = std::fs::read_to_string(dir.join("images").join(svg)).unwrap();
        assert!(
            figure.starts_with("<svg") && figure.contains("<polyline"),
            "{svg}"
        );
    }
    assert!(stdout.contains("wrote"), "{stdout}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs a windowed example for a few frames on a display: the session's own, or a virtual X
/// server from `xvfb-run` (which `.ci/run` installs), and checks its screenshot.
#[cfg(feature = "windowed")]
fn run_windowed(name: &str, args: &[&str]) {
    let dir = std::env::temp_dir().join(format!("bevy_badf_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("shot.png");
    let shot_s = shot.to_string_lossy().into_owned();
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--frames", "3", "--screenshot", &shot_s]);
    let exe = example(name);
    let display = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty());
    let mut cmd = if display {
        Command::new(&exe)
    } else {
        let mut c = Command::new("xvfb-run");
        c.args(["-a", "-s", "-screen 0 1600x1000x24"]).arg(&exe);
        c
    };
    let out = cmd
        .args(&all)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap_or_else(|e| {
            panic!("{name}: {e} (no DISPLAY: install xvfb so `xvfb-run` can give it one)")
        });
    assert!(
        out.status.success(),
        "{name} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let image = image::open(&shot).expect("a PNG screenshot").to_rgb8();
    assert!(
        image.width() >= 640 && image.height() >= 360,
        "{:?}",
        image.dimensions()
    );
    // Not a blank frame: the scene and the UI give many distinct colours.
    let mut colors: Vec<[u8; 3]> = image.pixels().step_by(97).map(|p| p.0).collect();
    colors.sort();
    colors.dedup();
    assert!(colors.len() > 50, "{name}: only {} colours", colors.len());
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(feature = "windowed")]
#[test]
fn the_editor_starts_renders_and_exits() {
    run_windowed("editor", &["--preset", "assets/presets/figure1.badf.ron"]);
}

#[cfg(feature = "windowed")]
#[test]
fn the_showcase_starts_renders_and_exits() {
    run_windowed("showcase", &[]);
}
