//! Preset file ↔ model: degrees ↔ radians, Euler angles ↔ the frame's rotation, file defaults,
//! and validation in the file's own units with paths into the file.

use bevy::math::{DQuat, DVec2, DVec3, EulerRot};

use super::error::{FieldError, PresetError, PresetProblem};
use super::locate::{locate, offset_of, path_at};
use super::schema::*;
use crate::model::{
    AxisKey, Badf, BadfError, ErrorKind, IlluminationFrame, Key, KeyAxis, Keys, Layer, LayerKey,
    LayerTextures, Profile, Rgba, SceneLight, Shape, Warp,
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

fn rad(deg: f64) -> f64 {
    deg.to_radians()
}

fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// The step, degrees, to which the editor turns the illumination frame
/// ([`round_frame_rotation`]): its Euler angles are multiples of it, and a file stores them
/// as such (`110.99`, not `110.98622192035255`).
pub const FRAME_ANGLE_STEP_DEGREES: f64 = 0.01;

/// A frame angle as the file writes it, degrees: rounded to 1e-9° (far below what a rotation
/// can tell apart: 1.7e-11 rad), so an angle that is a multiple of
/// [`FRAME_ANGLE_STEP_DEGREES`] is written as that multiple, not with the last bits of the
/// degree ↔ radian conversion; −0 as 0.
fn frame_angle(rad: f64) -> f64 {
    let d = rad.to_degrees();
    // `+ 0.0`: −0.0 (a rounded-away tiny angle) is written as 0.0.
    let rounded = (d * 1e9).round() / 1e9 + 0.0;
    if rounded.is_finite() { rounded } else { d }
}

/// `rotation` with its Euler angles (yaw, pitch, roll: YXZ, as a file holds them) rounded to
/// multiples of [`FRAME_ANGLE_STEP_DEGREES`]: what the editor keeps when it turns the frame,
/// so the saved file holds the angles as the editor shows them and loads back as the same
/// rotation (to 1e-9°). At most 0.005° per angle from `rotation`; unit length.
pub fn round_frame_rotation(rotation: DQuat) -> DQuat {
    let (yaw, pitch, roll) = rotation.normalize().to_euler(EulerRot::YXZ);
    let step = |a: f64| {
        ((a.to_degrees() / FRAME_ANGLE_STEP_DEGREES).round() * FRAME_ANGLE_STEP_DEGREES)
            .to_radians()
    };
    DQuat::from_euler(EulerRot::YXZ, step(yaw), step(pitch), step(roll)).normalize()
}

fn vec3((x, y, z): (f64, f64, f64)) -> DVec3 {
    DVec3::new(x, y, z)
}

fn rgba(c: FileColor) -> Rgba {
    let [r, g, b, a] = c.0;
    Rgba::new(r, g, b, a)
}

fn color(c: Rgba) -> FileColor {
    FileColor(c.to_array())
}

/// A model error as a file error: the path into the file (`layers[2].profile.cut_off` →
/// `layers[2].cut_off`, `background.r` → `background`: colours and vectors are tuples in the
/// file) and angles in degrees.
fn file_error(e: BadfError) -> FieldError {
    // The model's nesting (`profile`, `scene`) is flat in the file.
    let mut path = e.path.replace(".profile.", ".").replace(".scene.", ".");
    for suffix in [".r", ".g", ".b", ".a", ".x", ".y", ".z"] {
        if let Some(stripped) = path.strip_suffix(suffix) {
            path = stripped.to_string();
            break;
        }
    }
    FieldError {
        path,
        problem: PresetProblem::Invalid(e.kind.in_degrees()),
    }
}

impl LayerDef {
    fn to_layer(&self) -> Layer {
        Layer {
            light: vec3(self.light),
            shading: self.shading,
            profile: Profile {
                offset: rad(self.offset),
                fall_off: rad(self.fall_off),
                cut_off: rad(self.cut_off),
            },
            color: rgba(self.color),
            blend: self.blend,
            shape: self.shape.as_ref().map(|s| Shape {
                slope: s.slope,
                offset: rad(s.offset),
                convex: rgba(s.convex.unwrap_or(self.color)),
                concave: rgba(s.concave.unwrap_or(self.color)),
            }),
            scene: SceneLight {
                source: self.source,
                tint: self.tint,
                intensity: self.intensity,
                shadows: self.shadows,
                combine: self.combine,
                max_intensity: self.max_intensity,
            },
            color_source: self.color_source,
            warp: self.warp.as_ref().map(WarpDef::to_warp),
            textures: LayerTextures {
                ramp: self.ramp.clone(),
                matcap: self.matcap.clone(),
                shift_map: self.shift_map.as_ref().map(ShiftMapDef::to_model),
                mask_map: self.mask_map.clone(),
                face_shadow: self.face_shadow.clone(),
            },
        }
    }
}

impl WarpDef {
    fn to_warp(&self) -> Warp {
        let pair = |(x, y): (f64, f64)| DVec2::new(x, y);
        let angles = |(x, y): (f64, f64)| DVec2::new(rad(x), rad(y));
        Warp {
            translation: angles(self.translation),
            rotation: rad(self.rotation),
            split: angles(self.split),
            scale: pair(self.scale),
            squareness: self.squareness,
        }
    }

    fn of(w: &Warp) -> Self {
        Self {
            translation: (deg(w.translation.x), deg(w.translation.y)),
            rotation: deg(w.rotation),
            split: (deg(w.split.x), deg(w.split.y)),
            scale: (w.scale.x, w.scale.y),
            squareness: w.squareness,
        }
    }
}

impl LayerKeyDef {
    fn to_layer_key(&self) -> LayerKey {
        let l = self;
        LayerKey {
            light: l.light.map(vec3),
            offset: l.offset.map(rad),
            fall_off: l.fall_off.map(rad),
            cut_off: l.cut_off.map(rad),
            color: l.color.map(rgba),
            slope: l.slope,
            shape_offset: l.shape_offset.map(rad),
            convex: l.convex.map(rgba),
            concave: l.concave.map(rgba),
        }
    }

    fn of(l: &LayerKey) -> Self {
        LayerKeyDef {
            light: l.light.map(Into::into),
            offset: l.offset.map(deg),
            fall_off: l.fall_off.map(deg),
            cut_off: l.cut_off.map(deg),
            color: l.color.map(color),
            slope: l.slope,
            shape_offset: l.shape_offset.map(deg),
            convex: l.convex.map(color),
            concave: l.concave.map(color),
        }
    }
}

impl KeysDef {
    fn to_keys(&self) -> Keys {
        Keys {
            source: self.source,
            level: self.level,
            keys: self
                .keys
                .iter()
                .map(|key| Key {
                    direction: vec3(key.direction),
                    layers: key.layers.iter().map(LayerKeyDef::to_layer_key).collect(),
                })
                .collect(),
            axis: self.axis.as_ref().map(|axis| KeyAxis {
                source: axis.source,
                keys: axis
                    .keys
                    .iter()
                    .map(|key| AxisKey {
                        at: key.at,
                        layers: key.layers.iter().map(LayerKeyDef::to_layer_key).collect(),
                    })
                    .collect(),
            }),
        }
    }
}

impl PresetFile {
    /// The preset in model terms, validated by the model ([`crate::model::validate`]), with
    /// errors in the file's terms: paths into the file and angles in degrees.
    pub fn to_preset(&self, default_name: &str) -> Result<Preset, FieldError> {
        if self.version != FORMAT_VERSION {
            return Err(FieldError {
                path: "version".into(),
                problem: PresetProblem::Version {
                    found: self.version,
                    supported: FORMAT_VERSION,
                },
            });
        }
        let badf = Badf {
            background: rgba(self.background),
            layers: self.layers.iter().map(LayerDef::to_layer).collect(),
        };
        let keys = self.keys.as_ref().map(KeysDef::to_keys).unwrap_or_default();
        crate::model::validate(&badf, &keys).map_err(file_error)?;
        let (yaw, pitch, roll) = self.frame.rotation;
        if let Some(value) = [yaw, pitch, roll].into_iter().find(|v| !v.is_finite()) {
            return Err(FieldError {
                path: "frame.rotation".into(),
                problem: PresetProblem::Invalid(ErrorKind::NotFinite { value }),
            });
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

    /// The file for a preset (radians → degrees, rotation → Euler angles, to 1e-9°). Loading
    /// it back gives the same preset up to the last bits of the degree ↔ radian conversion.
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
                source: l.scene.source,
                tint: l.scene.tint,
                intensity: l.scene.intensity,
                shadows: l.scene.shadows,
                combine: l.scene.combine,
                max_intensity: l.scene.max_intensity,
                color_source: l.color_source,
                warp: l.warp.as_ref().map(WarpDef::of),
                ramp: l.textures.ramp.clone(),
                matcap: l.textures.matcap.clone(),
                shift_map: l.textures.shift_map.as_ref().map(ShiftMapDef::of),
                mask_map: l.textures.mask_map.clone(),
                face_shadow: l.textures.face_shadow.clone(),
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
                    layers: k.layers.iter().map(LayerKeyDef::of).collect(),
                })
                .collect(),
            axis: p.keys.axis.as_ref().map(|axis| AxisDef {
                source: axis.source,
                keys: axis
                    .keys
                    .iter()
                    .map(|k| AxisKeyDef {
                        at: k.at,
                        layers: k.layers.iter().map(LayerKeyDef::of).collect(),
                    })
                    .collect(),
            }),
        });
        PresetFile {
            version: FORMAT_VERSION,
            name: Some(p.name.clone()),
            background: color(p.badf.background),
            frame: FrameDef {
                space: p.frame.space,
                rotation: (frame_angle(yaw), frame_angle(pitch), frame_angle(roll)),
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
            problem: PresetProblem::Syntax(Box::new(e.code)),
        }
    })?;
    let stem = std::path::Path::new(file)
        .file_name()
        .and_then(|n| n.to_str())
        .map(|n| n.trim_end_matches(".badf.ron").to_string())
        .unwrap_or_default();
    doc.to_preset(&stem).map_err(|e| {
        let pos = locate(text, &e.path);
        PresetError {
            file: file.to_string(),
            line: pos.line,
            col: pos.col,
            path: e.path,
            problem: e.problem,
        }
    })
}
