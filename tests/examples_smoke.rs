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

#[test]
fn bench_frame_smoke() {
    let out = run("bench_frame", &["--smoke"]);
    assert!(
        out.contains("| StandardMaterial + 1 directional light |"),
        "{out}"
    );
    assert!(out.contains("prepass → curvature → main"), "{out}");
    assert_eq!(out.matches("\n| BADF ").count(), 8, "{out}");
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
