//! The layered BADF (Eqs. 1–2): a background colour C0 and a stack of layers, composited
//! bottom to top; and the f64 reference evaluator `eval(n, v, …)`.

use bevy::math::DVec3;
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::MAX_LAYERS;
use super::color::Rgba;
use super::error::{BadfError, ErrorKind};
use super::frame::EvalContext;
use super::keys::Keys;
use super::layer::Layer;
use super::light::{LightSample, LightSource, LitPoint};
use super::point::{Geometry, SurfacePoint};
use super::texture::MAX_LAYER_TEXTURES;
use super::texture::{NoTexels, TexelSource, TextureKey};

/// A layered Bidirectional Appearance Distribution Function: `ρ_A(n, v) = C_L(n, v)` with
/// `C_i = (ρ_i c_i) ⊙_i C_{i−1}` over the background `C_0` (Eq. 2).
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Badf {
    /// Background colour C_0 (display-referred sRGB, straight alpha).
    #[serde(default = "default_background")]
    pub background: Rgba,
    /// Layers, bottom first; at most [`MAX_LAYERS`].
    #[serde(default)]
    pub layers: Vec<Layer>,
}

fn default_background() -> Rgba {
    Rgba::BLACK
}

impl Default for Badf {
    fn default() -> Self {
        Self {
            background: Rgba::BLACK,
            layers: Vec::new(),
        }
    }
}

impl Badf {
    /// A validated BADF; see [`Badf::validate`].
    pub fn new(background: Rgba, layers: Vec<Layer>) -> Result<Self, BadfError> {
        let badf = Self { background, layers };
        badf.validate()?;
        Ok(badf)
    }

    /// Checks the background, the layer count (≤ [`MAX_LAYERS`]) and every layer. Error paths
    /// read `background.r`, `layers`, `layers[2].profile.cut_off`, ….
    pub fn validate(&self) -> Result<(), BadfError> {
        self.background
            .validate()
            .map_err(|e| e.within("background"))?;
        if self.layers.len() > MAX_LAYERS {
            return Err(BadfError::new(
                "layers",
                ErrorKind::TooMany {
                    what: "layers",
                    count: self.layers.len(),
                    max: MAX_LAYERS,
                },
            ));
        }
        for (i, layer) in self.layers.iter().enumerate() {
            layer
                .validate()
                .map_err(|e| e.within(&format!("layers[{i}]")))?;
        }
        self.validate_texture_count()
    }

    /// At most [`MAX_LAYER_TEXTURES`] distinct textures; the error names the first use past
    /// the limit (`layers[3].ramp.image`).
    fn validate_texture_count(&self) -> Result<(), BadfError> {
        let mut keys: Vec<TextureKey> = Vec::new();
        for (i, layer) in self.layers.iter().enumerate() {
            for (field, k) in layer.textures.keys() {
                if keys.contains(&k) {
                    continue;
                }
                keys.push(k);
                if keys.len() > MAX_LAYER_TEXTURES {
                    return Err(BadfError::new(
                        format!("layers[{i}].{field}.image"),
                        ErrorKind::TooMany {
                            what: "distinct layer textures (image, filter, addressing)",
                            count: keys.len(),
                            max: MAX_LAYER_TEXTURES,
                        },
                    ));
                }
            }
        }
        Ok(())
    }

    /// The reference BADF value: RGBA (display-referred sRGB, straight alpha, each in [0, 1])
    /// for world-space normal `n` and view direction `v` (surface → eye). Neither needs unit
    /// length; a zero `v` falls back to the camera's backward axis and a zero `n` to `v`,
    /// exactly as the shader does. Evaluated in f64: the oracle the GPU is tested against.
    ///
    /// This is the value at curvature κ = 0 (a flat surface); see
    /// [`Badf::eval_with_curvature`].
    pub fn eval(&self, n: DVec3, v: DVec3, ctx: &EvalContext) -> [f64; 4] {
        self.eval_with_curvature(n, v, 0.0, ctx)
    }

    /// The reference value of the 5D BADF of Eq. 6 at view-centred mean curvature `kappa`
    /// (convex positive, the units of `crate::curvature`; any value, ±∞ included). Layers
    /// without shape features do not depend on κ.
    pub fn eval_with_curvature(
        &self,
        n: DVec3,
        v: DVec3,
        kappa: f64,
        ctx: &EvalContext,
    ) -> [f64; 4] {
        self.eval_lit(n, v, kappa, ctx, &LitPoint::default())
    }

    /// The reference value with scene lights: as [`Badf::eval_with_curvature`], with each
    /// layer bound to a scene light lit by what `lit` says the shading point receives (see
    /// [`SceneLight`](super::SceneLight)): a layer bound to the sun or a channel is applied
    /// once, unlit (ρ = 0) when that light is absent; a per-light layer once per light of its
    /// kind that holds the point, combined by its [`LightCombine`](super::LightCombine) (by
    /// default the changes added, `C + Σ_j (C_j − C)` clamped; not at all when there is none).
    /// Layers with a fixed direction are as in the paper.
    pub fn eval_lit(
        &self,
        n: DVec3,
        v: DVec3,
        kappa: f64,
        ctx: &EvalContext,
        lit: &LitPoint,
    ) -> [f64; 4] {
        self.eval_surface(n, v, kappa, ctx, lit, Rgba::WHITE)
    }

    /// The reference value on a surface of base colour `base` (display-referred sRGB, straight
    /// alpha, each channel in [0, 1]: a textured model's factor × texture × vertex colour):
    /// as [`Badf::eval_lit`], with the colour of every [`ColorSource::TimesBase`](super::ColorSource::TimesBase) layer
    /// multiplied by `base`'s RGB, and the composite's alpha multiplied by `base.a`. A white
    /// base gives [`Badf::eval_lit`].
    pub fn eval_surface(
        &self,
        n: DVec3,
        v: DVec3,
        kappa: f64,
        ctx: &EvalContext,
        lit: &LitPoint,
        base: Rgba,
    ) -> [f64; 4] {
        let point = SurfacePoint {
            kappa,
            base,
            ..SurfacePoint::new(n, v)
        };
        self.eval_point(&point, ctx, lit)
    }

    /// The reference value at a surface point with everything the shader knows of it: as
    /// [`Badf::eval_surface`], and with the mesh's tangent where it has one, so that warped
    /// layers ([`Layer::warp`](super::Layer::warp)) are warped; without a tangent they are
    /// drawn unwarped, as on the GPU.
    pub fn eval_point(&self, p: &SurfacePoint, ctx: &EvalContext, lit: &LitPoint) -> [f64; 4] {
        self.eval_textured(p, ctx, lit, &NoTexels)
    }

    /// The reference value with the layers' textures ([`Layer::textures`]) read from
    /// `textures`: as [`Badf::eval_point`], with ramps, MatCaps and parameter maps where the
    /// source has their images (a layer is drawn without a texture the source lacks, as the
    /// GPU draws one that is missing or failed to load).
    pub fn eval_textured(
        &self,
        p: &SurfacePoint,
        ctx: &EvalContext,
        lit: &LitPoint,
        textures: &dyn TexelSource,
    ) -> [f64; 4] {
        let (kappa, base) = (p.kappa, p.base);
        let geo = Geometry::at(p, ctx, textures);
        let mut c = self.background.to_array();
        for layer in &self.layers {
            let one = |c, s: Option<&LightSample>| geo.apply_lit(c, layer, kappa, s, lit, base);
            c = match layer.scene.source {
                LightSource::Frame => {
                    let lk = geo.look(layer, kappa, base);
                    let (rho, color) = geo.shade(layer, &lk, geo.angle(layer, ctx));
                    layer.blend.apply(c, color, rho)
                }
                LightSource::Sun => one(c, lit.sun.as_ref()),
                LightSource::Channel(k) => {
                    one(c, lit.channels.get(k as usize).and_then(Option::as_ref))
                }
                LightSource::PointLights => per_light(c, layer, &lit.points, &[], one),
                LightSource::SpotLights => per_light(c, layer, &[], &lit.spots, one),
                LightSource::AllLights => per_light(c, layer, &lit.points, &lit.spots, one),
            };
        }
        c[3] = (c[3] * base.a).clamp(0.0, 1.0);
        c
    }

    /// The parametrization u_i = angle(d_i, l_i) ∈ [0, π] (rad, Eq. 4) of layer `index` at
    /// world-space normal `n` and view direction `v`, with the same fall-backs as
    /// [`Badf::eval`]; `None` when there is no such layer. The profile's offset, fall-off and
    /// cut-off are values of u, so the isocurves u = τ, f, c of Figure 3 are where this
    /// equals them.
    pub fn layer_parameter(
        &self,
        index: usize,
        n: DVec3,
        v: DVec3,
        ctx: &EvalContext,
    ) -> Option<f64> {
        self.layer_parameter_at(index, &SurfacePoint::new(n, v), ctx)
    }

    /// [`Badf::layer_parameter`] at a surface point: u' of a warped layer where `p` has a
    /// tangent (what the isocurves of a warped layer follow).
    pub fn layer_parameter_at(
        &self,
        index: usize,
        p: &SurfacePoint,
        ctx: &EvalContext,
    ) -> Option<f64> {
        let layer = self.layers.get(index)?;
        Some(Geometry::at(p, ctx, &NoTexels).angle(layer, ctx))
    }

    /// Whether some layer is warped (so the shader reads the mesh's tangents).
    pub fn uses_warp(&self) -> bool {
        self.layers.iter().any(|l| l.warp.is_some())
    }

    /// The distinct textures the layers read, in the order of first use (the material's
    /// texture slots).
    pub fn texture_keys(&self) -> Vec<TextureKey> {
        let mut keys: Vec<TextureKey> = Vec::new();
        for (_, k) in self.layers.iter().flat_map(|l| l.textures.keys()) {
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
        keys
    }

    /// Whether some layer has shape features (so the BADF needs the curvature pass).
    pub fn uses_shape(&self) -> bool {
        self.layers.iter().any(|l| l.shape.is_some())
    }
}

/// Validates a BADF and its keys: the one entry point every consumer (the material, the preset
/// loader, the editor, the keyed reference) uses. See [`Badf::validate`] and
/// [`Keys::validate`]; key paths start with `keys`.
pub fn validate(badf: &Badf, keys: &Keys) -> Result<(), BadfError> {
    badf.validate()?;
    keys.validate(badf).map_err(|e| e.within("keys"))
}

/// A per-light layer over `c`: the lights that hold the point, each applied alone over `c`,
/// combined by the layer's [`LightCombine`](super::LightCombine) (Sum:
/// `clamp(c + Σ_j (one(c, light j) − c), 0, 1)`), so their order does not matter (see
/// [`SceneLight`](super::SceneLight)).
fn per_light(
    c: [f64; 4],
    layer: &Layer,
    points: &[LightSample],
    spots: &[LightSample],
    one: impl Fn([f64; 4], Option<&LightSample>) -> [f64; 4],
) -> [f64; 4] {
    let held = points.iter().chain(spots).filter(|s| s.in_range);
    layer
        .scene
        .combine
        .combine(c, held.map(|s| (one(c, Some(s)), s.illuminance)))
}

/// The angle between two directions, `atan2(|a × b|, a · b)` ∈ [0, π]: accurate everywhere,
/// unlike `acos` near 0 and π. Zero when either vector is zero.
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}
