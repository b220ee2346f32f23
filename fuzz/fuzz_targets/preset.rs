//! Fuzzes the preset parser and validator: any bytes either load into a valid BADF or fail with
//! an error that has a position and a message; nothing panics (the body of
//! `tests/suite/preset_fuzz.rs`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match bevy_badf::preset::parse_preset(&text, "fuzz.badf.ron") {
        Ok(p) => {
            assert!(p.badf.validate().is_ok());
            assert!(p.keys.validate(&p.badf).is_ok());
        }
        Err(e) => {
            assert!(e.line >= 1 && e.col >= 1, "{e}");
            assert!(!e.message.is_empty(), "{e}");
        }
    }
});
