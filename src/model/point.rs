//! A shading point as the reference sees it ([`SurfacePoint`]), and one layer's value there:
//! its parametrization u (Eq. 4, warped where the layer and the mesh allow), its look (the
//! colour c(κ), the base colour, a MatCap; the warp T(κ) and a shift map; a mask) and its
//! profile value ρ (Eq. 5, or a ramp's texel).

use core::f64::consts::PI;

use bevy::math::{DMat3, DQuat, DVec2, DVec3, DVec4};

use super::badf::angle_between;
use super::color::Rgba;
use super::frame::{EvalContext, FrameSpace};
use super::layer::{Layer, ShadingType};
use super::light::{LightSample, LitPoint};
use super::texture::{RampTarget, TexelSource, TextureKey, face_angle, matcap_uv, ramp_uv};
use super::warp::tangent_frame;

/// A shading point as the reference takes it: the world normal and view direction (any
/// length; the fall-backs of [`Badf::eval`](super::Badf::eval)), the mesh's tangent and UVs,
/// the distance to the camera, the curvature and the surface's base colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// World-space normal, as shaded (flipped on back faces).
    pub n: DVec3,
    /// World-space direction towards the eye.
    pub v: DVec3,
    /// The mesh's interpolated world tangent (xyz, handedness w: the bitangent is
    /// `w · n × t`), as Bevy's vertex stage gives it; `None` for a mesh without tangents.
    pub tangent: Option<DVec4>,
    /// The textures' coordinates (the mesh's first UV set under the surface's UV transform),
    /// for the parameter maps; `None` for a mesh without UVs.
    pub uv: Option<DVec2>,
    /// Distance from the camera, world units (a ramp's depth axis); 1 by default.
    pub distance: f64,
    /// The mesh's world-from-local rotation and scale (its transform's linear part): a face
    /// shadow's up (+Y) and forward (+Z) axes; the identity by default.
    pub object: DMat3,
    /// View-centred mean curvature κ (0: flat).
    pub kappa: f64,
    /// Base colour (display-referred sRGB, straight alpha; white: a plain surface).
    pub base: Rgba,
}

impl SurfacePoint {
    /// A flat, white point without a tangent or UVs, at distance 1.
    pub fn new(n: DVec3, v: DVec3) -> Self {
        Self {
            n,
            v,
            tangent: None,
            uv: None,
            distance: 1.0,
            object: DMat3::IDENTITY,
            kappa: 0.0,
            base: Rgba::WHITE,
        }
    }

    /// The same point with the mesh's world tangent `tangent` (xyz, handedness w).
    pub fn with_tangent(mut self, tangent: DVec4) -> Self {
        self.tangent = Some(tangent);
        self
    }

    /// The same point with texture coordinates `uv`.
    pub fn with_uv(mut self, uv: DVec2) -> Self {
        self.uv = Some(uv);
        self
    }
}

/// Normal and view of one shading point, in world and in view space, its tangent frame, and
/// where its layer textures are read.
pub(super) struct Geometry<'a> {
    n: DVec3,
    v: DVec3,
    view_from_world: DQuat,
    world_from_view: DQuat,
    /// The warps' tangent frame (t, b) in world space, where the mesh has tangents.
    tangents: Option<(DVec3, DVec3)>,
    uv: Option<DVec2>,
    distance: f64,
    /// A face shadow's world up and forward axes (the object's +Y, +Z).
    face: (DVec3, DVec3),
    textures: &'a dyn TexelSource,
}

/// A layer's look at a point, before its light: the colour (straight sRGB), the warp of u
/// (T(κ) plus a shift map's, rad) and the mask (× ρ).
pub(super) struct Look {
    color: Rgba,
    warp: f64,
    mask: f64,
}

impl<'a> Geometry<'a> {
    pub(super) fn at(p: &SurfacePoint, ctx: &EvalContext, textures: &'a dyn TexelSource) -> Self {
        let world_from_view = ctx.world_from_view.normalize();
        let v = p.v.normalize_or(world_from_view * DVec3::Z);
        let n = p.n.normalize_or(v);
        Self {
            n,
            v,
            view_from_world: world_from_view.inverse(),
            world_from_view,
            tangents: p.tangent.and_then(|t| tangent_frame(n, t)),
            uv: p.uv,
            distance: p.distance,
            face: (p.object * DVec3::Y, p.object * DVec3::Z),
            textures,
        }
    }

    /// The warped u' of `layer` for world-space shading direction `d` and light `l`, if the
    /// layer is warped and the point has a tangent frame.
    fn warped(&self, layer: &Layer, d: DVec3, l: DVec3) -> Option<f64> {
        let (warp, frame) = (layer.warp?, self.tangents?);
        Some(warp.warped_angle(d.normalize_or(self.n), l.normalize_or(d), self.n, frame))
    }

    /// A face-shadow layer's u' = θ − π m + τ ([`FaceShadow`](super::FaceShadow)) for the
    /// light `l` in `space`, where the point has UVs and the map is there.
    fn face_u(&self, layer: &Layer, l: DVec3, space: FrameSpace) -> Option<f64> {
        let key = layer.textures.face_key()?;
        let uv = self.uv?;
        let (up, forward) = match space {
            FrameSpace::World => self.face,
            FrameSpace::View => (
                self.view_from_world * self.face.0,
                self.view_from_world * self.face.1,
            ),
        };
        let (theta, mirrored) = face_angle(l, up, forward);
        let at = if mirrored {
            DVec2::new(1.0 - uv.x, uv.y)
        } else {
            uv
        };
        let m = self.textures.texel(&key, at)?[0].clamp(0.0, 1.0);
        Some(theta - PI * m + layer.profile.offset)
    }

    /// u = angle(d_i, l_i) ∈ [0, π] of Eq. 4 for `layer` (a face shadow's u').
    pub(super) fn angle(&self, layer: &Layer, ctx: &EvalContext) -> f64 {
        if layer.shading != ShadingType::Screen
            && let Some(u) = self.face_u(
                layer,
                ctx.frame.to_space(layer.light_dir()),
                ctx.frame.space,
            )
        {
            return u;
        }
        let (d_world, light, space) = match layer.shading {
            ShadingType::Diffuse => (
                self.n,
                ctx.frame.to_space(layer.light_dir()),
                ctx.frame.space,
            ),
            ShadingType::Specular => (
                2.0 * self.n.dot(self.v) * self.n - self.v,
                ctx.frame.to_space(layer.light_dir()),
                ctx.frame.space,
            ),
            ShadingType::Screen => (self.n, layer.light_dir(), FrameSpace::View),
        };
        if layer.warp.is_some() {
            let light_world = match space {
                FrameSpace::World => light,
                FrameSpace::View => self.world_from_view * light,
            };
            if let Some(u) = self.warped(layer, d_world, light_world) {
                return u;
            }
        }
        let d = match space {
            FrameSpace::World => d_world,
            FrameSpace::View => self.view_from_world * d_world,
        };
        angle_between(d, light)
    }

    /// u = angle(d_i, l) for a scene light's world direction `l` (in view space for a screen
    /// layer, which compares the view-space normal).
    pub(super) fn angle_to(&self, layer: &Layer, l: DVec3) -> f64 {
        if layer.shading != ShadingType::Screen
            && let Some(u) = self.face_u(layer, l, FrameSpace::World)
        {
            return u;
        }
        if layer.warp.is_some() {
            let d = match layer.shading {
                ShadingType::Specular => 2.0 * self.n.dot(self.v) * self.n - self.v,
                _ => self.n,
            };
            if let Some(u) = self.warped(layer, d, l) {
                return u;
            }
        }
        match layer.shading {
            ShadingType::Diffuse => angle_between(self.n, l),
            ShadingType::Specular => angle_between(2.0 * self.n.dot(self.v) * self.n - self.v, l),
            ShadingType::Screen => {
                angle_between(self.view_from_world * self.n, self.view_from_world * l)
            }
        }
    }

    /// The texel of `key` at `uv`, where the source has the image.
    fn texel(&self, key: Option<TextureKey>, uv: Option<DVec2>) -> Option<[f64; 4]> {
        self.textures.texel(&key?, uv?)
    }

    /// A parameter map's value m ∈ [0, 1] (the red channel) at the point's UVs.
    fn map_value(&self, key: Option<TextureKey>) -> Option<f64> {
        self.texel(key, self.uv).map(|t| t[0].clamp(0.0, 1.0))
    }

    /// `layer`'s look at curvature `kappa` on base colour `base`: c(κ) (× the base colour for
    /// a `TimesBase` layer, × a MatCap's texel), T(κ) + s (2m − 1) of a shift map, a mask.
    pub(super) fn look(&self, layer: &Layer, kappa: f64, base: Rgba) -> Look {
        let mut color = layer.color_source.apply(layer.color_at(kappa), base);
        let t = &layer.textures;
        let at = matcap_uv(self.view_from_world * self.n, self.view_from_world * self.v);
        if let Some(m) = self.texel(t.matcap_key(), Some(at)) {
            color = times(color, m);
        }
        let mut warp = layer.shape.map_or(0.0, |s| s.warp(kappa));
        if let (Some(s), Some(m)) = (&t.shift_map, self.map_value(t.shift_key())) {
            warp += s.amount * (2.0 * m - 1.0);
        }
        let mask = self.map_value(t.mask_key()).unwrap_or(1.0);
        Look { color, warp, mask }
    }

    /// ρ and the colour of `layer` at parametrization `u` with its look `lk`: the profile at
    /// u − warp (or a ramp's red channel there), × the mask; the colour × a colour ramp's
    /// texel.
    pub(super) fn shade(&self, layer: &Layer, lk: &Look, u: f64) -> (f64, Rgba) {
        let x = u - lk.warp;
        let mut color = lk.color;
        let mut rho = None;
        if let Some(r) = &layer.textures.ramp {
            let y = r.axis.coordinate(self.distance, self.n.dot(self.v));
            if let Some(t) = self.texel(layer.textures.ramp_key(), Some(ramp_uv(x, y))) {
                match r.target {
                    RampTarget::Color => color = times(color, t),
                    RampTarget::Profile => rho = Some(t[0].clamp(0.0, 1.0)),
                }
            }
        }
        let rho = rho.unwrap_or_else(|| layer.profile.eval(x));
        (rho * lk.mask, color)
    }

    /// `C` with `layer` applied under the scene light `sample` (unlit without one).
    pub(super) fn apply_lit(
        &self,
        c: [f64; 4],
        layer: &Layer,
        kappa: f64,
        sample: Option<&LightSample>,
        lit: &LitPoint,
        base: Rgba,
    ) -> [f64; 4] {
        let lk = self.look(layer, kappa, base);
        let Some(s) = sample else {
            return layer.blend.apply(c, lk.color, 0.0);
        };
        let u = s.shadowed(self.angle_to(layer, s.direction), layer.scene.shadows);
        let (rho, color) = self.shade(layer, &lk, u);
        let rho = rho * s.factor(&layer.scene, lit.reference_illuminance);
        let color = if layer.scene.tint {
            let t = s.tint();
            Rgba::new(color.r * t[0], color.g * t[1], color.b * t[2], color.a)
        } else {
            color
        };
        layer.blend.apply(c, color, rho)
    }
}

/// `c` × a texel, channel by channel (straight RGBA), each clamped to `[0, 1]`.
fn times(c: Rgba, t: [f64; 4]) -> Rgba {
    let t = t.map(|x| x.clamp(0.0, 1.0));
    Rgba::new(c.r * t[0], c.g * t[1], c.b * t[2], c.a * t[3])
}
