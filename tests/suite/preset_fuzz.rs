//! The preset parser and validator never panic: arbitrary text, arbitrary bytes and mutated
//! shipped presets either load (and are then valid) or fail with an error whose position lies
//! inside the text and whose message is not empty; and every shipped preset loads.

use bevy_badf::preset::parse_preset;
use proptest::prelude::*;

fn shipped() -> Vec<String> {
    let mut files: Vec<_> = std::fs::read_dir("assets/presets")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".badf.ron"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect()
}

fn check(text: &str) -> Result<(), TestCaseError> {
    match parse_preset(text, "fuzz.badf.ron") {
        Ok(p) => {
            prop_assert!(bevy_badf::model::validate(&p.badf, &p.keys).is_ok());
        }
        Err(e) => {
            // The position is a real place in the text: a line it has, a column on that line
            // (one past its last character at most, where a value is missing at its end).
            let lines: Vec<&str> = text.split('\n').collect();
            prop_assert!(e.line >= 1 && e.line <= lines.len(), "{e}");
            let width = lines[e.line - 1].chars().count();
            prop_assert!(e.col >= 1 && e.col <= width + 1, "{e} (line of {width})");
            prop_assert!(!e.message().is_empty(), "{e}");
        }
    }
    Ok(())
}

/// A shipped preset with `n` random edits: deletions, insertions of RON-ish tokens, swaps.
fn mutated() -> impl Strategy<Value = String> {
    let tokens = prop_oneof![
        Just("("),
        Just(")"),
        Just("["),
        Just("]"),
        Just(","),
        Just(":"),
        Just("\""),
        Just("//"),
        Just("NaN"),
        Just("inf"),
        Just("-1e308"),
        Just("1e999"),
        Just("180.0000001"),
        Just("Some("),
        Just("layers"),
        Just("cut_off"),
        Just("shape: ("),
        Just("slope: 1e300"),
        Just("offset: -181"),
        Just("concave"),
        Just("shape_offset"),
        Just("é"),
        Just("\u{85}"),
        Just("\u{a0}"),
        Just("🎨"),
        Just("/*"),
    ];
    (
        0..16usize,
        proptest::collection::vec((any::<prop::sample::Index>(), 0..3u8, tokens), 1..8),
    )
        .prop_map(|(which, edits)| {
            let files = shipped();
            let mut s: Vec<char> = files[which % files.len()].chars().collect();
            for (at, kind, token) in edits {
                let i = at.index(s.len().max(1)).min(s.len());
                match kind {
                    0 if i < s.len() => {
                        s.remove(i);
                    }
                    1 => s.splice(i..i, token.chars()).for_each(drop),
                    _ if i + 1 < s.len() => s.swap(i, i + 1),
                    _ => {}
                }
            }
            s.into_iter().collect()
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 1500,
        failure_persistence: Some(Box::new(proptest::test_runner::FileFailurePersistence::Direct(
            "tests/preset_fuzz.proptest-regressions",
        ))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        check(&text)?;
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn mutated_presets_never_panic(text in mutated()) {
        check(&text)?;
    }
}

#[test]
fn every_shipped_preset_parses() {
    let presets = shipped();
    assert!(presets.len() >= 20, "{} shipped presets", presets.len());
    for text in &presets {
        let preset = parse_preset(text, "shipped.badf.ron").unwrap_or_else(|e| panic!("{e}"));
        assert!(!preset.badf.layers.is_empty(), "{}: no layers", preset.name);
    }
}
