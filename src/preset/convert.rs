//! Preset file ↔ model: degrees ↔ radians, Euler angles ↔ the frame's rotation, file defaults,
//! and validation in the file's own units with paths into the file.

use core::f64::consts::PI;

use bevy::math::{DQuat, DVec3, EulerRot};

use super::error::PresetError;
use super::locate::{locate, offset_of, path_at};
use super::schema::*;
use crate::model::{
    Badf, ErrorKind, IlluminationFrame, Key, Keys, Layer, LayerKey, Profile, Rgba, Shape,
};

/// RON as presets use it: `implicit_some`, so `name: "Toon"` needs no `Some(…)`.
fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// A preset in model terms (radians).
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    /// Display name.
    pub name: String,
    /// The BADF.
    pub badf: Badf,
    /// The illumination frame's default.
    pub frame: IlluminationFrame,
    /// Key directions (empty: none).
    pub keys: Keys,
}

/// A validation failure before it is given a position: field path and message.
type Invalid = (String, String);

fn rad(deg: f64) -> f64 {
    (deg * (PI / 180.0)).clamp(0.0, PI)
}

/// A signed angle (shape offset), degrees → radians in `[−π, π]`.
fn signed_rad(deg: f64) -> f64 {
    (deg * (PI / 180.0)).clamp(-PI, PI)
}

/// Checks a shape offset in degrees, `[−180°, 180°]`.
fn shape_angle(path: String, v: f64) -> Result<(), Invalid> {
    if !v.is_finite() {
        return Err((path, format!("{v} is not a finite number")));
    }
    if !(-180.0..=180.0).contains(&v) {
        return Err((
            path,
            format!("{v}° is out of range (allowed: −180° ≤ value ≤ 180°)"),
        ));
    }
    Ok(())
}

fn deg(rad: f64) -> f64 {
    rad * (180.0 / PI)
}

fn vec3((x, y, z): (f64, f64, f64)) -> DVec3 {
    DVec3::new(x, y, z)
}

fn rgba(c: Color) -> Rgba {
    let [r, g, b, a] = c.0;
    Rgba::new(r, g, b, a)
}

fn color(c: Rgba) -> Color {
    Color(c.to_array())
}

/// Checks an angle in degrees.
fn angle(path: String, v: f64, lo: f64, allowed_lo: &str) -> Result<(), Invalid> {
    if !v.is_finite() {
        return Err((path, format!("{v} is not a finite number")));
    }
    if v < lo || v > 180.0 {
        return Err((
            path,
            format!("{v}° is out of range (allowed: {allowed_lo} ≤ value ≤ 180°)"),
        ));
    }
    Ok(())
}

/// Checks offset ≤ fall-off ≤ cut-off in [0°, 180°].
fn profile(prefix: &str, t: f64, f: f64, c: f64) -> Result<(), Invalid> {
    angle(format!("{prefix}offset"), t, 0.0, "0°")?;
    angle(format!("{prefix}fall_off"), f, t, &format!("offset ({t}°)"))?;
    angle(
        format!("{prefix}cut_off"),
        c,
        f,
        &format!("fall_off ({f}°)"),
    )
}

/// A model error's path into the file: `layers[2].profile.cut_off` → `layers[2].cut_off`,
/// `background.r` → `background` (colours and vectors are tuples in the file).
fn file_path(model_path: &str) -> String {
    let p = model_path.replace(".profile.", ".");
    for suffix in [".r", ".g", ".b", ".a", ".x", ".y", ".z"] {
        if let Some(stripped) = p.strip_suffix(suffix) {
            return stripped.to_string();
        }
    }
    p
}

fn kind_message(kind: &ErrorKind) -> String {
    crate::model::BadfError::new("", kind.clone())
        .to_string()
        .trim_start_matches("badf: ")
        .to_string()
}

impl PresetFile {
    /// The preset in model terms, validated: angles in degrees first (messages in degrees),
    /// then the model's own checks (colours, lights, layer and key counts, key spacing).
    pub fn to_preset(&self, default_name: &str) -> Result<Preset, Invalid> {
        if self.version != FORMAT_VERSION {
            return Err((
                "version".into(),
                format!(
                    "{} is not a supported format version (this build reads version {FORMAT_VERSION})",
                    self.version
                ),
            ));
        }
        for (i, l) in self.layers.iter().enumerate() {
            profile(&format!("layers[{i}]."), l.offset, l.fall_off, l.cut_off)?;
            if let Some(shape) = &l.shape {
                shape_angle(format!("layers[{i}].shape.offset"), shape.offset)?;
            }
        }
        let layers: Vec<Layer> = self
            .layers
            .iter()
            .map(|l| Layer {
                light: vec3(l.light),
                shading: l.shading,
                profile: Profile {
                    offset: rad(l.offset),
                    fall_off: rad(l.fall_off),
                    cut_off: rad(l.cut_off),
                },
                color: rgba(l.color),
                blend: l.blend,
                shape: l.shape.as_ref().map(|s| Shape {
                    slope: s.slope,
                    offset: signed_rad(s.offset),
                    convex: rgba(s.convex.unwrap_or(l.color)),
                    concave: rgba(s.concave.unwrap_or(l.color)),
                }),
            })
            .collect();
        let badf = Badf {
            background: rgba(self.background),
            layers,
        };
        badf.validate()
            .map_err(|e| (file_path(&e.path), kind_message(&e.kind)))?;
        let (yaw, pitch, roll) = self.frame.rotation;
        for (name, v) in [("yaw", yaw), ("pitch", pitch), ("roll", roll)] {
            if !v.is_finite() {
                return Err((
                    "frame.rotation".into(),
                    format!("{name} {v} is not a finite number"),
                ));
            }
        }
        let frame = IlluminationFrame {
            rotation: DQuat::from_euler(
                EulerRot::YXZ,
                yaw.to_radians(),
                pitch.to_radians(),
                roll.to_radians(),
            ),
            space: self.frame.space,
        };
        let keys = match &self.keys {
            None => Keys::default(),
            Some(k) => self.keys_to_model(k, &badf)?,
        };
        Ok(Preset {
            name: self
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            badf,
            frame,
            keys,
        })
    }

    fn keys_to_model(&self, k: &KeysDef, badf: &Badf) -> Result<Keys, Invalid> {
        for (ki, key) in k.keys.iter().enumerate() {
            for (i, (lk, base)) in key.layers.iter().zip(&self.layers).enumerate() {
                let t = lk.offset.unwrap_or(base.offset);
                let f = lk.fall_off.unwrap_or(base.fall_off);
                let c = lk.cut_off.unwrap_or(base.cut_off);
                profile(&format!("keys.keys[{ki}].layers[{i}]."), t, f, c)?;
                if let Some(t) = lk.shape_offset {
                    shape_angle(format!("keys.keys[{ki}].layers[{i}].shape_offset"), t)?;
                }
            }
        }
        let keys = Keys {
            source: k.source,
            level: k.level,
            keys: k
                .keys
                .iter()
                .map(|key| Key {
                    direction: vec3(key.direction),
                    layers: key
                        .layers
                        .iter()
                        .map(|l| LayerKey {
                            light: l.light.map(vec3),
                            offset: l.offset.map(rad),
                            fall_off: l.fall_off.map(rad),
                            cut_off: l.cut_off.map(rad),
                            color: l.color.map(rgba),
                            slope: l.slope,
                            shape_offset: l.shape_offset.map(signed_rad),
                            convex: l.convex.map(rgba),
                            concave: l.concave.map(rgba),
                        })
                        .collect(),
                })
                .collect(),
        };
        keys.validate(badf).map_err(|e| {
            (
                format!("keys.{}", file_path(&e.path)),
                kind_message(&e.kind),
            )
        })?;
        if keys.level > crate::keys::MAX_LEVEL {
            return Err((
                "keys.level".into(),
                format!(
                    "{} is out of range (allowed: 0 ≤ level ≤ {})",
                    keys.level,
                    crate::keys::MAX_LEVEL
                ),
            ));
        }
        if !keys.is_empty() {
            crate::keys::check_spacing(&keys.directions(), keys.level).map_err(|e| {
                let path = match &e {
                    crate::keys::KeyError::TooClose { b, .. } => {
                        format!("keys.keys[{b}].direction")
                    }
                    crate::keys::KeyError::BadDirection { index, .. } => {
                        format!("keys.keys[{index}].direction")
                    }
                    _ => "keys.keys".into(),
                };
                (path, e.to_string())
            })?;
        }
        Ok(keys)
    }

    /// The file for a preset (radians → degrees, rotation → Euler angles). Loading it back
    /// gives the same preset up to the last bit of the degree ↔ radian conversion.
    pub fn from_preset(p: &Preset) -> PresetFile {
        let (yaw, pitch, roll) = p.frame.rotation.to_euler(EulerRot::YXZ);
        let layers: Vec<LayerDef> = p
            .badf
            .layers
            .iter()
            .map(|l| LayerDef {
                shading: l.shading,
                light: l.light.into(),
                offset: deg(l.profile.offset),
                fall_off: deg(l.profile.fall_off),
                cut_off: deg(l.profile.cut_off),
                color: color(l.color),
                blend: l.blend,
                shape: l.shape.map(|s| ShapeDef {
                    slope: s.slope,
                    offset: deg(s.offset),
                    convex: Some(color(s.convex)),
                    concave: Some(color(s.concave)),
                }),
            })
            .collect();
        let keys = (!p.keys.is_empty()).then(|| KeysDef {
            source: p.keys.source,
            level: p.keys.level,
            keys: p
                .keys
                .keys
                .iter()
                .map(|k| KeyDef {
                    direction: k.direction.into(),
                    layers: k
                        .layers
                        .iter()
                        .map(|l| LayerKeyDef {
                            light: l.light.map(Into::into),
                            offset: l.offset.map(deg),
                            fall_off: l.fall_off.map(deg),
                            cut_off: l.cut_off.map(deg),
                            color: l.color.map(color),
                            slope: l.slope,
                            shape_offset: l.shape_offset.map(deg),
                            convex: l.convex.map(color),
                            concave: l.concave.map(color),
                        })
                        .collect(),
                })
                .collect(),
        });
        PresetFile {
            version: FORMAT_VERSION,
            name: Some(p.name.clone()),
            background: color(p.badf.background),
            frame: FrameDef {
                space: p.frame.space,
                rotation: (yaw.to_degrees(), pitch.to_degrees(), roll.to_degrees()),
            },
            layers,
            keys,
        }
    }

    /// The file as pretty RON, floats written so they read back bit for bit.
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(4)
            .struct_names(false)
            .indentor("    ".to_string());
        ron_options()
            .to_string_pretty(self, config)
            .expect("a preset always serialises")
    }

    /// Parses a file (RON with `implicit_some`: optional fields are written plainly).
    pub fn from_ron(text: &str) -> Result<PresetFile, ron::error::SpannedError> {
        ron_options().from_str(text)
    }
}

/// Parses and validates a preset text; errors carry `file`, line:column and the field path.
pub fn parse_preset(text: &str, file: &str) -> Result<Preset, PresetError> {
    let doc = PresetFile::from_ron(text).map_err(|e| {
        let (line, col) = (e.span.start.line, e.span.start.col);
        let mut path = path_at(text, offset_of(text, line, col));
        if let ron::Error::MissingStructField { field, .. } = &e.code {
            // Reported at the end of the struct that lacks it: name the field itself.
            path = if path.is_empty() {
                field.to_string()
            } else {
                format!("{path}.{field}")
            };
        }
        PresetError {
            file: file.to_string(),
            line,
            col,
            path,
            message: e.code.to_string(),
        }
    })?;
    let stem = std::path::Path::new(file)
        .file_name()
        .and_then(|n| n.to_str())
        .map(|n| n.trim_end_matches(".badf.ron").to_string())
        .unwrap_or_default();
    doc.to_preset(&stem).map_err(|(path, message)| {
        let pos = locate(text, &path).unwrap_or(super::locate::Position { line: 1, col: 1 });
        PresetError {
            file: file.to_string(),
            line: pos.line,
            col: pos.col,
            path,
            message,
        }
    })
}
