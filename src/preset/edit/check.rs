//! The rewrite's safety net: whether a text loads back as the preset it was written for.

use bevy::math::DQuat;

use super::compact;
use crate::preset::{Preset, PresetFile};

/// Whether `text` loads as `new`: the same name (written, not taken from the file's name),
/// the same rotation and the same file otherwise, numbers equal to a relative 1e-12 (the
/// round-off of the degree ↔ radian conversion).
pub(super) fn reloads_as(text: &str, new: &Preset) -> bool {
    let Ok(file) = PresetFile::from_ron(text) else {
        return false;
    };
    let Ok(mut got) = file.to_preset("") else {
        return false;
    };
    if file.name.is_none()
        || got.name != new.name
        || got.frame.rotation.dot(new.frame.rotation).abs() < 1.0 - 1e-13
    {
        return false;
    }
    let mut want = new.clone();
    got.frame.rotation = DQuat::IDENTITY;
    want.frame.rotation = DQuat::IDENTITY;
    close_numbers(
        &compact(&PresetFile::from_preset(&got)),
        &compact(&PresetFile::from_preset(&want)),
    )
}

/// Whether two texts are equal but for their numbers, which may differ by a relative 1e-12.
fn close_numbers(mut x: &str, mut y: &str) -> bool {
    fn number(s: &str) -> Option<(f64, &str)> {
        let first = s.chars().next()?;
        if !(first.is_ascii_digit() || first == '-') {
            return None;
        }
        let n = s
            .find(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+')))
            .unwrap_or(s.len());
        Some((s[..n].parse().ok()?, &s[n..]))
    }
    loop {
        match (number(x), number(y)) {
            (Some((p, xr)), Some((q, yr))) => {
                if (p - q).abs() > 1e-12 * p.abs().max(q.abs()).max(1.0) {
                    return false;
                }
                (x, y) = (xr, yr);
            }
            (None, None) => match (x.chars().next(), y.chars().next()) {
                (None, None) => return true,
                (Some(c), Some(d)) if c == d => (x, y) = (&x[c.len_utf8()..], &y[d.len_utf8()..]),
                _ => return false,
            },
            _ => return false,
        }
    }
}
