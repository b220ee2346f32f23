//! The inverse-tonemapping texture every BADF material binds, and the system that fills it for
//! the cameras' tonemappers and warns where a tonemapper cannot show every authored colour.

use bevy::asset::{RenderAssetUsages, uuid_handle};
use bevy::camera::Hdr;
use bevy::core_pipeline::tonemapping::{Tonemapping, TonemappingLuts};
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
use bevy::render::view::ColorGrading;
use bevy::tasks::{AsyncComputeTaskPool, Task, block_on, futures_lite::future};

use super::inverse::{analytic_inside_error, analytic_inverse};
use super::inverse_table::{InverseTable, TABLE_SIZE, TABLE_TONEMAPPERS, table_slab};
use super::refine::{FORWARD_HEADER, FORWARD_TEXELS, forward_offset};
use super::tonemap::{ALL_TONEMAPPERS, ToneLuts, encode_srgb, tonemap, tonemapper_code, uses_lut};
use super::{BadfOutputWarnings, HDR_REFINES_SHADER, hdr_refines_shader};
use crate::model::srgb_to_linear;

/// The 3D data texture every BADF material binds at `@binding(12)` (`Rgba32Float`, read with
/// `textureLoad`), as one run of texels ([`INVERSE_SLICE_WIDTH`]² a slice, red fastest: texel
/// i is at (i mod w, ⌊i / w⌋ mod w, ⌊i / w²⌋)), so that its depth stays within WebGL2's 256 —
///
/// - one slab of [`TABLE_SIZE`]³ texels per table tonemapper ([`TABLE_TONEMAPPERS`] order;
///   zeros until a camera uses it);
/// - then the header ([`HEADER_TEXEL`], [`TABLE_SIZE`]² texels): texel 0's x is the HDR
///   cameras' tonemapper code, texel `1 + slab` has x = 1 once that slab is filled (until then
///   the shader writes the composite unchanged), and texel `FORWARD_HEADER + slab` holds (the
///   edge of the slab's forward LUT, its first texel) once that LUT is stored (x = 0: none);
/// - then the forward LUTs the tables were solved against (`InverseTable::forward`), texel
///   after texel, at the reserved offsets of `FORWARD_LUT_SIZES`, which the refinement of
///   the inverse evaluates (`shaders/refine.wgsl`).
pub const INVERSE_TONEMAPPING: Handle<Image> = uuid_handle!("8f4c2b1e-3a7d-4e59-b6c0-9d2e1f7a5c38");

/// The first texel of [`INVERSE_TONEMAPPING`]'s header: after the table slabs.
pub(crate) const HEADER_TEXEL: usize =
    TABLE_TONEMAPPERS.len() * TABLE_SIZE * TABLE_SIZE * TABLE_SIZE;

/// The width and height of [`INVERSE_TONEMAPPING`]'s slices.
pub(crate) const INVERSE_SLICE_WIDTH: usize = 64;

/// The texture's bytes for `tables` (each in its slab, its forward LUT after the header) and
/// the HDR cameras' tonemapper code.
pub(crate) fn inverse_tonemapping_image(tables: &[InverseTable], hdr_code: u32) -> Image {
    let n = TABLE_SIZE;
    let header = HEADER_TEXEL;
    let forward = header + n * n;
    let slice = INVERSE_SLICE_WIDTH * INVERSE_SLICE_WIDTH;
    let depth = (forward + FORWARD_TEXELS).div_ceil(slice);
    let mut data = vec![0.0f32; slice * depth * 4];
    for t in tables {
        let Some(slab) = table_slab(t.tonemapping) else {
            continue;
        };
        for (i, e) in t.e.iter().enumerate() {
            let o = (slab * n * n * n + i) * 4;
            data[o..o + 3].copy_from_slice(e);
        }
        data[(header + 1 + slab) * 4] = 1.0;
        if let Some(lut) = &t.forward {
            let first = forward_offset(slab);
            for (i, texel) in lut.texels.iter().enumerate() {
                let o = (forward + first + i) * 4;
                data[o..o + 3].copy_from_slice(texel);
            }
            let o = (header + FORWARD_HEADER + slab) * 4;
            data[o] = lut.size as f32;
            data[o + 1] = first as f32;
        }
    }
    data[header * 4] = hdr_code as f32;
    Image::new(
        Extent3d {
            width: INVERSE_SLICE_WIDTH as u32,
            height: INVERSE_SLICE_WIDTH as u32,
            depth_or_array_layers: depth as u32,
        },
        TextureDimension::D3,
        bytemuck::cast_slice(&data).to_vec(),
        TextureFormat::Rgba32Float,
        RenderAssetUsages::RENDER_WORLD | RenderAssetUsages::MAIN_WORLD,
    )
}

/// How well the authored output can show colours under a tonemapper: how far the tonemapper
/// falls short of the whole sRGB cube, and how far its inverse errs inside its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shortfall {
    /// Largest error over a [`TABLE_SIZE`]³ grid of the sRGB cube between a colour and what
    /// the authored output shows for it, 1/255 (sRGB-encoded, largest channel): mostly
    /// colours the tonemapper cannot show.
    pub max: f64,
    /// The colour (sRGB-encoded) where it is.
    pub worst: DVec3,
    /// Largest error, 1/255, over [`INSIDE_SAMPLES`] colours the tonemapper can show: what
    /// the table's refined inverse shows ([`InverseTable::encoded_inverse`]), or the closed
    /// form's round trip ([`analytic_inside_error`]).
    pub inside: f64,
    /// For a table tonemapper, the same over the same colours for the table's trilinear
    /// value alone, before it is refined (`None` for a closed form).
    pub inside_unrefined: Option<f64>,
}

impl Shortfall {
    /// Whether the shortfall is within [`SHORTFALL_BUDGET`] both over the cube and inside
    /// the range.
    pub fn within_budget(&self) -> bool {
        self.max <= SHORTFALL_BUDGET && self.inside <= SHORTFALL_BUDGET
    }
}

/// Colours [`shortfall`] samples inside a table tonemapper's range.
pub(crate) const INSIDE_SAMPLES: usize = 4000;

/// The shortfall of `t`: over the [`TABLE_SIZE`]³ grid of the sRGB cube, the colour shown for
/// each grid colour through [`analytic_inverse`] (for a table tonemapper: its grid residual,
/// and its interpolation error inside its range over [`INSIDE_SAMPLES`] colours). `None`
/// when `t` cannot be modelled (a missing LUT or table).
pub fn shortfall(
    t: Tonemapping,
    luts: &ToneLuts,
    table: Option<&InverseTable>,
) -> Option<Shortfall> {
    if let Some(table) = table.filter(|x| x.tonemapping == t) {
        let inside = table.interpolation_error(luts, INSIDE_SAMPLES);
        return Some(Shortfall {
            max: table.max_residual,
            worst: table.worst,
            inside: inside.refined,
            inside_unrefined: Some(inside.table),
        });
    }
    let n = TABLE_SIZE;
    let mut out = Shortfall {
        max: 0.0,
        worst: DVec3::ZERO,
        inside: analytic_inside_error(t, INSIDE_SAMPLES)?.0,
        inside_unrefined: None,
    };
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let g = DVec3::new(x as f64, y as f64, z as f64) / (n - 1) as f64;
                let c = DVec3::from(g.to_array().map(srgb_to_linear));
                let shown = encode_srgb(tonemap(t, analytic_inverse(t, c)?, luts)?);
                let err = (shown - g).abs().max_element() * 255.0;
                if err > out.max {
                    out.max = err;
                    out.worst = g;
                }
            }
        }
    }
    Some(out)
}

/// A table built off the frame, with its shortfall.
type BuiltTable = (InverseTable, Option<Shortfall>);

/// A table being built off the frame (`None` when it cannot be built).
type PendingTable = Task<Option<BuiltTable>>;

/// What the output knows (a resource): the tables built, the tonemappers looked at and their
/// shortfalls, the HDR cameras' tonemapper.
#[derive(Resource, Debug)]
pub struct BadfOutputState {
    /// The inverse tables built so far.
    pub tables: Vec<InverseTable>,
    /// Every tonemapper a camera has used since start, with its shortfall (`None`: it cannot
    /// be modelled — its LUT is missing).
    pub seen: Vec<(Tonemapping, Option<Shortfall>)>,
    /// The tonemapper of the HDR cameras and of LDR ones without a `Tonemapping` (`None`
    /// for those; the first one's, by entity, when they differ).
    pub hdr: Tonemapping,
    /// Tables being built off the frame (on the async compute pool), with the camera that
    /// asked first.
    pending: Vec<(Tonemapping, Entity, PendingTable)>,
    /// What was last written to the texture: the HDR code and the number of tables.
    written: Option<(u32, usize)>,
}

impl Default for BadfOutputState {
    fn default() -> Self {
        Self {
            tables: Vec::new(),
            seen: Vec::new(),
            hdr: Tonemapping::None,
            pending: Vec::new(),
            written: None,
        }
    }
}

impl BadfOutputState {
    /// Whether the authored output under `t` is in place: a closed-form tonemapper, or a
    /// table tonemapper whose table is built (until then, and for a tonemapper whose LUT is
    /// missing, the shader does not undo the tonemapper).
    pub fn ready(&self, t: Tonemapping) -> bool {
        table_slab(t).is_none() || self.tables.iter().any(|x| x.tonemapping == t)
    }
}

/// The largest shortfall, 1/255, a tonemapper may have without a warning: the crate's budget
/// for a GPU pixel against its reference.
pub const SHORTFALL_BUDGET: f64 = 2.0;

/// What [`update_inverse_tonemapping`] reads of a camera: its entity, whether it is active,
/// its tonemapper, whether it is HDR, and its grading.
pub(crate) type OutputCamera = (
    Entity,
    &'static Camera,
    Option<&'static Tonemapping>,
    Has<Hdr>,
    Option<&'static ColorGrading>,
);

/// One camera as [`update_inverse_tonemapping`] reads it ([`OutputCamera`]).
type OutputCameraItem<'a> = (
    Entity,
    &'a Camera,
    Option<&'a Tonemapping>,
    bool,
    Option<&'a ColorGrading>,
);

/// Warns once when `t`'s shortfall is over [`SHORTFALL_BUDGET`] (over the cube or inside its
/// range).
fn note_shortfall(
    warnings: &mut BadfOutputWarnings,
    entity: Entity,
    t: Tonemapping,
    s: Option<Shortfall>,
) {
    if let Some(s) = s.filter(|s| !s.within_budget()) {
        let w = s.worst * 255.0;
        warnings.warn_once(format!(
            "camera {entity}: Tonemapping::{t:?} cannot show every authored BADF colour on HDR \
             cameras: up to {:.1}/255 off over the sRGB cube (the worst near sRGB ({:.0}, {:.0}, \
             {:.0})), {:.1}/255 inside its range; docs/output.md lists each tonemapper's error — \
             an LDR camera (no `Hdr`) shows authored colours under every tonemapper, and \
             Tonemapping::None, Reinhard and ReinhardLuminance on HDR ones too",
            s.max, w.x, w.y, w.z, s.inside
        ));
    }
}

/// One warning for a camera's colour grading that the authored output does not undo (sections,
/// or on an HDR camera hue, temperature or tint).
fn warn_of_grading(warnings: &mut BadfOutputWarnings, entity: Entity, g: &ColorGrading, hdr: bool) {
    let sections = g.all_sections().any(|s| *s != default());
    let global = g.global.hue != 0.0 || g.global.temperature != 0.0 || g.global.tint != 0.0;
    if sections || (global && hdr) {
        warnings.warn_once(format!(
            "camera {entity}: its ColorGrading has {} — the BADF authored output undoes \
             only the exposure and the post saturation, so authored colours shift there",
            if sections {
                "sectional grading (shadows, midtones, highlights)"
            } else {
                "hue, temperature or tint"
            }
        ));
    }
}

/// Builds tonemapper `t`'s inverse table and its shortfall on the async compute pool (~0.3–4 s
/// of CPU, release: off the frame); `None` if it cannot be built.
fn spawn_table(t: Tonemapping, luts: ToneLuts) -> PendingTable {
    AsyncComputeTaskPool::get().spawn(async move {
        let start = std::time::Instant::now();
        let table = InverseTable::build(t, &luts)?;
        let s = shortfall(t, &luts, Some(&table));
        debug!(
            "bevy_badf: inverse table for Tonemapping::{t:?} built in {:.0} ms",
            start.elapsed().as_secs_f64() * 1e3
        );
        Some((table, s))
    })
}

/// Moves the tables finished since the last frame from `state.pending` to `state.tables`,
/// noting their shortfall.
fn collect_finished_tables(state: &mut BadfOutputState, warnings: &mut BadfOutputWarnings) {
    let mut i = 0;
    while i < state.pending.len() {
        if !state.pending[i].2.is_finished() {
            i += 1;
            continue;
        }
        let (t, entity, mut task) = state.pending.swap_remove(i);
        let done = block_on(future::poll_once(&mut task)).expect("a finished task");
        let s = done.as_ref().and_then(|d| d.1);
        note_shortfall(warnings, entity, t, s);
        state.seen.push((t, s));
        if let Some((table, _)) = done {
            state.tables.push(table);
        }
    }
}

/// The tonemapper of the views that do not tonemap in the fragment — HDR ones, and LDR ones
/// without a tonemapper (which tonemap nothing) — the first camera's; one warning where two
/// of them differ.
fn hdr_tonemapper(active: &[OutputCameraItem], warnings: &mut BadfOutputWarnings) -> Tonemapping {
    let hdr: Vec<_> = active.iter().filter(|c| c.3 || c.2.is_none()).collect();
    let of = |c: &OutputCameraItem| c.2.copied().unwrap_or(Tonemapping::None);
    let hdr_tonemapping = hdr.first().map_or(Tonemapping::None, |c| of(c));
    if let Some(other) = hdr.iter().find(|c| of(c) != hdr_tonemapping) {
        warnings.warn_once(format!(
            "HDR cameras {} and {} use different tonemappers; BADF materials in the authored \
             output undo {}'s (Tonemapping::{hdr_tonemapping:?}) on every HDR camera",
            hdr[0].0, other.0, hdr[0].0
        ));
    }
    hdr_tonemapping
}

/// Fills [`INVERSE_TONEMAPPING`] for every tonemapper an active camera uses (building a
/// table on the async compute pool the first time one needs it), writes the HDR cameras' tonemapper, and warns once
/// ([`BadfOutputWarnings`]) for each tonemapper that cannot show every authored colour within
/// [`SHORTFALL_BUDGET`], for HDR cameras with different tonemappers, and for colour grading
/// the authored output does not undo. Nothing happens while no material is authored.
pub(crate) fn update_inverse_tonemapping(
    cameras: Query<OutputCamera>,
    in_use: Res<super::AuthoredOutputInUse>,
    luts: Option<Res<TonemappingLuts>>,
    mut images: ResMut<Assets<Image>>,
    mut shaders: ResMut<Assets<Shader>>,
    mut state: ResMut<BadfOutputState>,
    mut warnings: ResMut<BadfOutputWarnings>,
) {
    if !in_use.0 {
        return;
    }
    let mut active: Vec<_> = cameras.iter().filter(|c| c.1.is_active).collect();
    active.sort_by_key(|c| c.0);
    let mut decoded: Option<ToneLuts> = None;
    for &(entity, _, tonemapping, hdr, grading) in &active {
        let t = tonemapping.copied().unwrap_or(Tonemapping::None);
        if let Some(g) = grading {
            warn_of_grading(&mut warnings, entity, g, hdr);
        }
        if state.seen.iter().any(|s| s.0 == t) || state.pending.iter().any(|p| p.0 == t) {
            continue;
        }
        let luts = decoded.get_or_insert_with(|| {
            luts.as_deref()
                .map_or_else(ToneLuts::default, |l| ToneLuts::from_assets(l, &images))
        });
        if uses_lut(t) && luts.for_tonemapper(t).is_none() {
            warnings.warn_once(format!(
                "camera {entity}: Tonemapping::{t:?} needs bevy's `tonemapping_luts` feature \
                 (its LUT is not loaded); the BADF authored output cannot undo it"
            ));
            state.seen.push((t, None));
            continue;
        }
        if table_slab(t).is_some() {
            state
                .pending
                .push((t, entity, spawn_table(t, luts.clone())));
            continue;
        }
        let s = shortfall(t, luts, None);
        note_shortfall(&mut warnings, entity, t, s);
        state.seen.push((t, s));
    }
    collect_finished_tables(&mut state, &mut warnings);
    state.hdr = hdr_tonemapper(&active, &mut warnings);
    let now = (tonemapper_code(state.hdr), state.tables.len());
    // A new table or HDR tonemapper changes `now`: the texture is rewritten only then.
    if state.written != Some(now) {
        // The library starts without the refinement (BadfOutputPlugin).
        let refined = |t: Tonemapping| table_slab(t).is_some();
        let before = state
            .written
            .is_some_and(|(code, _)| refined(ALL_TONEMAPPERS[code as usize]));
        if refined(state.hdr) != before {
            shaders
                .insert(&HDR_REFINES_SHADER, hdr_refines_shader(refined(state.hdr)))
                .expect("a uuid handle can always be inserted");
        }
        state.written = Some(now);
        let image = inverse_tonemapping_image(&state.tables, now.0);
        if let Some(mut i) = images.get_mut(&INVERSE_TONEMAPPING) {
            i.data = image.data;
        }
    }
}
