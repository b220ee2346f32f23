//! Bevy's display transform in f64: `tone_mapping` of `bevy_core_pipeline::tonemapping`
//! (0.19.1) — the camera's exposure, its tonemapper and the post-tonemapping saturation — for
//! every [`Tonemapping`] Bevy offers. The LUT-based ones (TonyMcMapface, AgX, BlenderFilmic)
//! sample Bevy's own lookup tables ([`ToneLuts`], decoded from the `TonemappingLuts` images)
//! trilinearly, as the GPU's filtering does. This is the reference the authored output's
//! inverse is built against and the scene output is tested with.

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::image::Image;
use bevy::math::DVec3;
use bevy::render::render_resource::{TextureDimension, TextureFormat};

/// Every tonemapper, in the order of Bevy's `TONEMAP_METHOD_*` pipeline-key codes (which
/// [`tonemapper_code`] gives).
pub const ALL_TONEMAPPERS: [Tonemapping; 9] = [
    Tonemapping::None,
    Tonemapping::Reinhard,
    Tonemapping::ReinhardLuminance,
    Tonemapping::AcesFitted,
    Tonemapping::AgX,
    Tonemapping::SomewhatBoringDisplayTransform,
    Tonemapping::TonyMcMapface,
    Tonemapping::BlenderFilmic,
    Tonemapping::KhronosPbrNeutral,
];

/// The code the shaders use for `t`, `0 ..= 8` (Bevy's `TONEMAP_METHOD_*` order).
pub fn tonemapper_code(t: Tonemapping) -> u32 {
    ALL_TONEMAPPERS
        .iter()
        .position(|x| *x == t)
        .expect("every tonemapper is listed") as u32
}

/// Rec. 709 luminance (Bevy's `tonemapping_luminance`).
pub fn luminance(c: DVec3) -> f64 {
    c.dot(DVec3::new(0.2126, 0.7152, 0.0722))
}

/// `rows · c`: Bevy's WGSL writes these matrices as `c * mat3x3(rows…)`.
pub(crate) fn rows(m: [[f64; 3]; 3], c: DVec3) -> DVec3 {
    DVec3::new(
        DVec3::from(m[0]).dot(c),
        DVec3::from(m[1]).dot(c),
        DVec3::from(m[2]).dot(c),
    )
}

/// One of Bevy's 3D lookup tables, decoded to f32 RGB; `size`³ texels, red along x.
#[derive(Clone, Debug, PartialEq)]
pub struct Lut3d {
    /// Texels per axis (≥ 2).
    pub size: usize,
    /// `size`³ texels, x fastest, then y, then z.
    pub texels: Vec<[f32; 3]>,
}

/// Why a LUT image could not be decoded.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LutError {
    /// Not a cube of at least 2³ texels (Bevy's 1×1×1 placeholder without its
    /// `tonemapping_luts` feature, for one).
    #[error(
        "the LUT is {width}×{height}×{depth}, not a 3D cube of at least 2³ texels \
         (is bevy's `tonemapping_luts` feature on?)"
    )]
    Shape {
        /// Width, texels.
        width: u32,
        /// Height, texels.
        height: u32,
        /// Depth, texels.
        depth: u32,
    },
    /// A texel format other than Bevy's (`Rgba16Float`, `Rgb9e5Ufloat`, `Rgba32Float`).
    #[error("the LUT's format {0:?} is not one Bevy ships its LUTs in")]
    Format(TextureFormat),
    /// The image holds no (or too few) bytes on the CPU.
    #[error("the LUT image has no data in the main world")]
    NoData,
}

/// `Rgb9e5Ufloat` (shared exponent) to RGB.
fn rgb9e5(v: u32) -> [f32; 3] {
    let e = (v >> 27) as i32 - 15 - 9;
    let scale = 2f32.powi(e);
    [v & 0x1ff, (v >> 9) & 0x1ff, (v >> 18) & 0x1ff].map(|m| m as f32 * scale)
}

impl Lut3d {
    /// Decodes a LUT image as Bevy's `TonemappingLuts` holds it.
    ///
    /// # Errors
    /// [`LutError`] when the image is not a cube in one of Bevy's LUT formats.
    pub fn from_image(image: &Image) -> Result<Self, LutError> {
        let d = image.texture_descriptor.size;
        let (w, h, z) = (d.width, d.height, d.depth_or_array_layers);
        if image.texture_descriptor.dimension != TextureDimension::D3 || w != h || w != z || w < 2 {
            return Err(LutError::Shape {
                width: w,
                height: h,
                depth: z,
            });
        }
        let n = (w * h * z) as usize;
        let data = image.data.as_deref().ok_or(LutError::NoData)?;
        let format = image.texture_descriptor.format;
        let texel_bytes = match format {
            TextureFormat::Rgba16Float => 8,
            TextureFormat::Rgb9e5Ufloat => 4,
            TextureFormat::Rgba32Float => 16,
            other => return Err(LutError::Format(other)),
        };
        if data.len() < n * texel_bytes {
            return Err(LutError::NoData);
        }
        let texels = data[..n * texel_bytes]
            .chunks_exact(texel_bytes)
            .map(|b| match format {
                TextureFormat::Rgba16Float => {
                    [0, 2, 4].map(|i| half::f16::from_le_bytes([b[i], b[i + 1]]).to_f32())
                }
                TextureFormat::Rgb9e5Ufloat => rgb9e5(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                _ => [0, 4, 8].map(|i| f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]])),
            })
            .collect();
        Ok(Self {
            size: w as usize,
            texels,
        })
    }

    /// The LUT at `e ∈ [0, 1]³` (clamped), trilinear between texel centres: e = 0 is the
    /// first texel's centre and e = 1 the last's, as Bevy's `applyLUT3D` and Tony McMapface's
    /// lookup place them.
    pub fn sample(&self, e: DVec3) -> DVec3 {
        trilinear(self.size, &self.texels, e)
    }
}

/// `grid` (`size`³ points of RGB, x fastest) at `p ∈ [0, 1]³` (clamped), trilinear: p = 0 is
/// the first point and p = 1 the last. Bevy's LUTs and the inverse tables are both read so.
pub(crate) fn trilinear(size: usize, grid: &[[f32; 3]], p: DVec3) -> DVec3 {
    let last = (size - 1) as f64;
    let p = p.clamp(DVec3::ZERO, DVec3::ONE) * last;
    let i = p.floor().min(DVec3::splat(last - 1.0));
    let f = p - i;
    let (x, y, z) = (i.x as usize, i.y as usize, i.z as usize);
    let at = |x: usize, y: usize, z: usize| {
        let t = grid[(z * size + y) * size + x];
        DVec3::new(f64::from(t[0]), f64::from(t[1]), f64::from(t[2]))
    };
    let lerp = |a: DVec3, b: DVec3, t: f64| a + (b - a) * t;
    let c00 = lerp(at(x, y, z), at(x + 1, y, z), f.x);
    let c10 = lerp(at(x, y + 1, z), at(x + 1, y + 1, z), f.x);
    let c01 = lerp(at(x, y, z + 1), at(x + 1, y, z + 1), f.x);
    let c11 = lerp(at(x, y + 1, z + 1), at(x + 1, y + 1, z + 1), f.x);
    lerp(lerp(c00, c10, f.y), lerp(c01, c11, f.y), f.z)
}

/// Linear colour `c`, clamped to `[0, 1]`, sRGB-encoded (what an 8-bit sRGB target stores).
pub(crate) fn encode_srgb(c: DVec3) -> DVec3 {
    DVec3::from(
        c.clamp(DVec3::ZERO, DVec3::ONE)
            .to_array()
            .map(crate::model::linear_to_srgb),
    )
}

/// Bevy's three tonemapping LUTs, where decoded (`None`: that tonemapper cannot be modelled).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ToneLuts {
    /// TonyMcMapface's (48³).
    pub tony_mc_mapface: Option<Lut3d>,
    /// AgX's (32³).
    pub agx: Option<Lut3d>,
    /// BlenderFilmic's (64³).
    pub blender_filmic: Option<Lut3d>,
}

impl ToneLuts {
    /// Decodes Bevy's LUTs from their images (each one that is not a LUT, Bevy's placeholder
    /// without its `tonemapping_luts` feature for one, stays `None`).
    pub fn from_assets(
        luts: &bevy::core_pipeline::tonemapping::TonemappingLuts,
        images: &bevy::asset::Assets<Image>,
    ) -> Self {
        let decode =
            |h: &bevy::asset::Handle<Image>| images.get(h).and_then(|i| Lut3d::from_image(i).ok());
        Self {
            tony_mc_mapface: decode(&luts.tony_mc_mapface),
            agx: decode(&luts.agx),
            blender_filmic: decode(&luts.blender_filmic),
        }
    }

    /// The LUT `t` samples, if `t` is LUT-based (and its LUT was decoded).
    pub fn for_tonemapper(&self, t: Tonemapping) -> Option<&Lut3d> {
        match t {
            Tonemapping::TonyMcMapface => self.tony_mc_mapface.as_ref(),
            Tonemapping::AgX => self.agx.as_ref(),
            Tonemapping::BlenderFilmic => self.blender_filmic.as_ref(),
            _ => None,
        }
    }
}

/// Whether `t` samples one of Bevy's LUTs.
pub fn uses_lut(t: Tonemapping) -> bool {
    matches!(
        t,
        Tonemapping::TonyMcMapface | Tonemapping::AgX | Tonemapping::BlenderFilmic
    )
}

/// The `convertOpenDomainToNormalizedLog2_` of Bevy's AgX and Filmic: log2 of the stimulus
/// over mid grey (0.18), over `(min_ev, max_ev)` (e.g. [`AGX_EV_RANGE`]), normalised to `[0, 1]`.
pub fn log2_encode(c: DVec3, (min_ev, max_ev): (f64, f64)) -> DVec3 {
    let c = c.max(DVec3::ZERO);
    let c = DVec3::select(
        c.cmplt(DVec3::splat(0.000_030_517_57)),
        c + 0.000_015_258_78,
        c,
    );
    let l = (c / 0.18)
        .to_array()
        .map(|v| v.log2().clamp(min_ev, max_ev));
    (DVec3::from(l) - min_ev) / (max_ev - min_ev)
}

fn tonemap_curve(v: f64) -> f64 {
    1.0 - (-v).exp()
}

/// SomewhatBoringDisplayTransform.
fn somewhat_boring(c: DVec3) -> DVec3 {
    let m = [
        [0.2126, 0.7152, 0.0722],
        [-0.1146, -0.3854, 0.5],
        [0.5, -0.4542, -0.0458],
    ];
    let ycbcr = rows(m, c);
    let bt = tonemap_curve(ycbcr.y.hypot(ycbcr.z) * 2.4);
    let desat = ((bt - 0.7) * 0.8).max(0.0).powi(2);
    let desat_col = c + (DVec3::splat(ycbcr.x) - c) * desat;
    let tm_luma = tonemap_curve(ycbcr.x);
    let tm0 = c * (tm_luma / luminance(c).max(1e-5)).max(0.0);
    let tm1 = DVec3::from(desat_col.to_array().map(tonemap_curve));
    (tm0 + (tm1 - tm0) * (bt * bt)) * 0.97
}

/// The ACES fit's matrices (sRGB → RRT_SAT; ODT_SAT → sRGB), as rows.
pub const ACES_IN: [[f64; 3]; 3] = [
    [0.59719, 0.35458, 0.04823],
    [0.07600, 0.90834, 0.01566],
    [0.02840, 0.13383, 0.83777],
];
/// See [`ACES_IN`].
pub const ACES_OUT: [[f64; 3]; 3] = [
    [1.60475, -0.53108, -0.07367],
    [-0.10208, 1.10813, -0.00605],
    [-0.00327, -0.07276, 1.07602],
];

/// `RRTAndODTFit`, per channel.
pub fn aces_fit(v: f64) -> f64 {
    (v * (v + 0.024_578_6) - 0.000_090_537) / (v * (0.983_729 * v + 0.432_951) + 0.238_081)
}

fn aces_fitted(c: DVec3) -> DVec3 {
    let a = rows(ACES_IN, c);
    let f = DVec3::from(a.to_array().map(aces_fit));
    rows(ACES_OUT, f).clamp(DVec3::ZERO, DVec3::ONE)
}

/// AgX's inset matrix (rows), before its log encoding.
pub const AGX_INSET: [[f64; 3]; 3] = [
    [0.842_479_06, 0.078_433_6, 0.079_223_75],
    [0.042_328_24, 0.878_468_64, 0.079_166_13],
    [0.042_375_65, 0.078_433_6, 0.879_142_97],
];

/// The log2 range (EV from mid grey 0.18: darkest, brightest) AgX's LUT is indexed over.
pub const AGX_EV_RANGE: (f64, f64) = (-10.0, 6.5);
/// The log2 range BlenderFilmic's LUT is indexed over (Bevy's `Blender_-11_12` LUT).
pub const FILMIC_EV_RANGE: (f64, f64) = (-11.0, 12.0);

/// PBR Neutral's start of compression (K_s) and desaturation speed (K_d).
pub const PBR_NEUTRAL_START: f64 = 0.8 - 0.04;
/// See [`PBR_NEUTRAL_START`].
pub const PBR_NEUTRAL_DESATURATION: f64 = 0.15;

fn pbr_neutral(c: DVec3) -> DVec3 {
    let x = c.min_element();
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let p = c - offset;
    let max = p.max_element();
    if max < PBR_NEUTRAL_START {
        return p;
    }
    let d = 1.0 - PBR_NEUTRAL_START;
    let new_max = 1.0 - d * d / (max + d - PBR_NEUTRAL_START);
    let color = p * (new_max / max);
    let g = 1.0 - 1.0 / (PBR_NEUTRAL_DESATURATION * (max - new_max) + 1.0);
    color + (DVec3::splat(new_max) - color) * g
}

/// The tonemapper alone (Bevy's `tone_mapping` between its exposure and its post saturation)
/// on a stimulus `c` ≥ 0; `None` when `t` needs a LUT that `luts` lacks. The output is what
/// the target stores before clamping (ACES clamps itself).
pub fn tonemap(t: Tonemapping, c: DVec3, luts: &ToneLuts) -> Option<DVec3> {
    tonemap_with(t, c, luts.for_tonemapper(t))
}

/// [`tonemap`] with `t`'s own LUT given (`None` for the tonemappers without one; `None` for
/// one with a LUT gives `None`).
pub fn tonemap_with(t: Tonemapping, c: DVec3, lut: Option<&Lut3d>) -> Option<DVec3> {
    let c = c.max(DVec3::ZERO);
    Some(match t {
        Tonemapping::None => c,
        Tonemapping::Reinhard => c / (c + 1.0),
        Tonemapping::ReinhardLuminance => {
            let l = luminance(c);
            // 0 / 0 at black: the GPU's NaN, which the target stores as 0.
            if l > 0.0 {
                c * (l / (1.0 + l) / l)
            } else {
                DVec3::ZERO
            }
        }
        Tonemapping::AcesFitted => aces_fitted(c),
        Tonemapping::AgX => lut?.sample(log2_encode(rows(AGX_INSET, c), AGX_EV_RANGE)),
        Tonemapping::SomewhatBoringDisplayTransform => somewhat_boring(c),
        Tonemapping::TonyMcMapface => lut?.sample(c / (c + 1.0)),
        Tonemapping::BlenderFilmic => lut?.sample(log2_encode(c, FILMIC_EV_RANGE)),
        Tonemapping::KhronosPbrNeutral => pbr_neutral(c),
    })
}

/// What a camera does to a linear colour after the material's fragment: its exposure and post
/// saturation (`ColorGrading`) and its tonemapper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayTransform {
    /// The camera's tonemapper.
    pub tonemapping: Tonemapping,
    /// `ColorGrading::global.exposure`, EV (finite): the stimulus is scaled by 2^exposure.
    pub exposure: f64,
    /// `ColorGrading::global.post_saturation` (finite, ≥ 0; 1 leaves the colour alone).
    pub post_saturation: f64,
}

impl DisplayTransform {
    /// `t` with Bevy's default grading (exposure 0, post saturation 1).
    pub fn new(tonemapping: Tonemapping) -> Self {
        Self {
            tonemapping,
            exposure: 0.0,
            post_saturation: 1.0,
        }
    }

    /// What camera `(tonemapping, hdr, grading)` applies after a material's fragment: Bevy
    /// runs `tone_mapping` (exposure, tonemapper, post saturation) in the fragment on LDR views
    /// with a tonemapper, and in the tonemapping pass on HDR views unless their tonemapper is
    /// `None`; otherwise nothing (the identity).
    pub fn of_camera(
        tonemapping: Option<Tonemapping>,
        hdr: bool,
        grading: Option<&bevy::render::view::ColorGrading>,
    ) -> Self {
        let graded = match tonemapping {
            None => false,
            Some(Tonemapping::None) => !hdr,
            Some(_) => true,
        };
        let mut out = Self::new(tonemapping.unwrap_or(Tonemapping::None));
        if graded && let Some(g) = grading {
            out.exposure = f64::from(g.global.exposure);
            out.post_saturation = f64::from(g.global.post_saturation);
        }
        out
    }

    /// Bevy's `tone_mapping` of linear `c` (no hue rotation, white balance or sectional
    /// grading): the displayed linear colour before the target clamps it; `None` when the
    /// tonemapper's LUT is missing.
    pub fn apply(&self, c: DVec3, luts: &ToneLuts) -> Option<DVec3> {
        let c = c.max(DVec3::ZERO) * self.exposure.exp2();
        let t = tonemap(self.tonemapping, c, luts)?;
        let l = luminance(t);
        Some(DVec3::splat(l) + (t - l) * self.post_saturation)
    }
}
