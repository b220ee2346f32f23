//! How a BADF meets the camera's display transform: Bevy's exposure, tonemapper and post
//! saturation (`Tonemapping`, `ColorGrading`), on HDR cameras (a tonemapping pass after the
//! main pass) and on LDR ones (tonemapping in each material's fragment shader).
//!
//! A material's [`BadfOutput`] picks one of two meanings for its composite:
//!
//! - [`BadfOutput::Authored`] (the default): the composite is what the screen shows. The
//!   shader writes the stimulus that the camera's transform turns into the composite — its
//!   tonemapper inverted (in closed form for None, Reinhard, ReinhardLuminance, AcesFitted and
//!   KhronosPbrNeutral; by a table built from Bevy's own LUTs for TonyMcMapface, AgX and
//!   BlenderFilmic, and for SomewhatBoringDisplayTransform, refined in the fragment against
//!   the forward tonemapper, [`refine`]), its post saturation and exposure
//!   undone. On an LDR camera the composite is written as it is (the tonemapper and its
//!   inverse cancel), unless emission or fog is added to it. Colours the tonemapper cannot
//!   show are clipped towards the grey of their luminance (hue and brightness kept) to the
//!   most saturated one it can: [`BadfOutputWarnings`] says, once per tonemapper, how far off
//!   that is (the table in `docs/output.md` has each one's error).
//! - [`BadfOutput::Scene`]: the composite is linear radiance, tonemapped like a
//!   `StandardMaterial`'s (exactly as an unlit one of the composite's colour), for scenes that
//!   mix BADF and PBR objects under one exposure.
//!
//! Emission is scene-referred in both: added to the stimulus, tonemapped (and bloomed) like a
//! `StandardMaterial`'s. So is fog.
//!
//! The inverse tables live in one 3D data texture every BADF material binds at `@binding(12)`
//! ([`INVERSE_TONEMAPPING`]), filled for a tonemapper when a camera first uses it, with the
//! forward LUT each table is refined against. It also
//! holds the tonemapper of the HDR cameras, which the material's pipeline does not see (Bevy
//! gives materials the tonemapper of LDR views only; an LDR camera without a `Tonemapping`
//! counts as an HDR one with `Tonemapping::None`).

mod inverse;
mod inverse_table;
mod refine;
mod table;
mod tonemap;

use bevy::prelude::*;
use bevy::shader::ShaderDefVal;

use bevy::shader::Shader;
pub use inverse::{
    CLIP_STEPS, CLIP_TOLERANCE, MAX_DISPLAY, analytic_inside_error, analytic_inverse,
    authored_stimulus,
};
pub(crate) use inverse_table::MAX_RATIONAL;
pub use inverse_table::{Encoding, FORWARD_LUT_SIZES, InverseTable, TABLE_SIZE, TABLE_TONEMAPPERS};
pub use refine::{
    JACOBIAN_STEP, REFINE_STEPS, REFINED, STEP_DAMPING, STEP_HALVINGS, UNCONVERGED, refine, shown,
};
pub use table::{BadfOutputState, INVERSE_TONEMAPPING, SHORTFALL_BUDGET, Shortfall, shortfall};
pub(crate) use table::{inverse_tonemapping_image, update_inverse_tonemapping};
pub use tonemap::{
    ALL_TONEMAPPERS, DisplayTransform, Lut3d, LutError, ToneLuts, luminance, tonemap, tonemap_with,
    tonemapper_code, uses_lut,
};

/// What a [`BadfMaterial`](crate::material::BadfMaterial)'s composite means to the camera.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect)]
#[reflect(Default, Debug, Clone)]
pub enum BadfOutput {
    /// What the artist picked is what the screen shows, under every tonemapper (within the
    /// tonemapper's range), exposure and post saturation.
    #[default]
    Authored,
    /// The composite as linear radiance, tonemapped like an unlit `StandardMaterial`.
    Scene,
}

/// Every warning the output systems have given, in order, each cause once (a resource): the
/// log has them too; an app or a test can read them here.
#[derive(Resource, Clone, Debug, Default, PartialEq, Eq)]
pub struct BadfOutputWarnings(pub Vec<String>);

impl BadfOutputWarnings {
    /// Logs `message` as a warning and keeps it, unless it was given before.
    pub fn warn_once(&mut self, message: String) {
        if !self.0.contains(&message) {
            warn!("{message}");
            self.0.push(message);
        }
    }
}

/// The output's main-world systems (in `PostUpdate`).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BadfOutputSystems {
    /// What the output reads from other subsystems: whether some material is authored
    /// ([`AuthoredOutputInUse`], kept by the material plugin).
    Inputs,
    /// Fills [`INVERSE_TONEMAPPING`] for the cameras' tonemappers.
    Update,
}

/// Whether some BADF material has the authored output ([`BadfOutput::Authored`]): while none
/// has, the inverse tables are neither built nor updated. Kept by the material plugin (in
/// [`BadfOutputSystems::Inputs`]) when its assets change.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AuthoredOutputInUse(pub bool);

/// The generated `bevy_badf::hdr_refines` WGSL library ([`hdr_refines_shader`]): whether the
/// HDR cameras' tonemapper is refined (a table tonemapper's), as a constant, so that on HDR
/// views the refinement is compiled only where it runs — a software rasterizer pays for the
/// code of a branch not taken. [`update_inverse_tonemapping`] rewrites it when that changes
/// (the BADF pipelines are then compiled again, once).
pub(crate) const HDR_REFINES_SHADER: Handle<Shader> =
    bevy::asset::uuid_handle!("6b2e9d4c-1f3a-4c7e-9a58-0d2b7e4f1c63");

/// The `bevy_badf::hdr_refines` library: `const HDR_REFINES: bool = {refines};`.
pub(crate) fn hdr_refines_shader(refines: bool) -> Shader {
    Shader::from_wgsl(
        format!(
            "// Generated by bevy_badf (output::hdr_refines_shader): whether the HDR cameras' \
             tonemapper is refined.\n#define_import_path bevy_badf::hdr_refines\n\n\
             const HDR_REFINES: bool = {refines};\n"
        ),
        "bevy_badf/hdr_refines.wgsl",
    )
}

/// Adds the inverse tables and their system; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct BadfOutputPlugin;

impl Plugin for BadfOutputPlugin {
    fn build(&self, app: &mut App) {
        let image = inverse_tonemapping_image(&[], 0);
        app.world_mut()
            .resource_mut::<Assets<Image>>()
            .insert(&INVERSE_TONEMAPPING, image)
            .expect("a uuid handle can always be inserted");
        app.world_mut()
            .resource_mut::<Assets<Shader>>()
            .insert(&HDR_REFINES_SHADER, hdr_refines_shader(false))
            .expect("a uuid handle can always be inserted");
        bevy::shader::load_shader_library!(app, "shaders/refine.wgsl");
        bevy::shader::load_shader_library!(app, "shaders/output.wgsl");
        app.register_type::<BadfOutput>()
            .init_resource::<BadfOutputWarnings>()
            .init_resource::<BadfOutputState>()
            .init_resource::<AuthoredOutputInUse>()
            .configure_sets(
                PostUpdate,
                (BadfOutputSystems::Inputs, BadfOutputSystems::Update)
                    .chain()
                    .before(bevy::asset::AssetEventSystems),
            )
            .add_systems(
                PostUpdate,
                update_inverse_tonemapping
                    .run_if(|in_use: Res<AuthoredOutputInUse>| in_use.0)
                    .in_set(BadfOutputSystems::Update),
            );
    }
}

/// What the output adds to a material's pipeline, from the material's key (`scene`: its
/// output is [`BadfOutput::Scene`]; `emissive`) and the view's (`view`): `BADF_SCENE_OUTPUT`,
/// or for the authored output `BADF_OUTPUT_AS_AUTHORED` (an LDR view, which tonemaps in the
/// fragment, where nothing is added to the composite: written as it is) or
/// `BADF_OUTPUT_INVERSE` (the stimulus is written). Views that do not tonemap in the fragment
/// (HDR ones, and LDR ones without a `Tonemapping`) read their tonemapper from the table.
pub fn shader_defs(
    scene: bool,
    emissive: bool,
    view: bevy::pbr::MeshPipelineKey,
) -> Vec<ShaderDefVal> {
    use bevy::pbr::MeshPipelineKey as K;
    let def = if scene {
        "BADF_SCENE_OUTPUT"
    } else if view.contains(K::TONEMAP_IN_SHADER) && !emissive && !view.contains(K::DISTANCE_FOG) {
        "BADF_OUTPUT_AS_AUTHORED"
    } else {
        "BADF_OUTPUT_INVERSE"
    };
    vec![def.into()]
}

/// The refinement's numbers for `bevy_badf::codes` (part of [`codes_wgsl`]): the forward LUTs'
/// header, the log2 ranges of the LUTs' encodings, and the Gauss–Newton constants.
fn refine_codes() -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "const INVERSE_FORWARD_HEADER: u32 = {}u;\n",
        refine::FORWARD_HEADER
    ));
    for (name, (lo, hi)) in [
        ("AGX_EV", tonemap::AGX_EV_RANGE),
        ("FILMIC_EV", tonemap::FILMIC_EV_RANGE),
    ] {
        s.push_str(&format!(
            "const {name}: vec2<f32> = vec2<f32>({:?}, {:?});\n",
            lo as f32, hi as f32
        ));
    }
    s.push_str(&format!(
        "const REFINE_STEPS: u32 = {}u;\nconst REFINE_STEP_HALVINGS: u32 = {}u;\n\
         const REFINE_JACOBIAN_STEP: f32 = {:?};\nconst REFINE_DAMPING: f32 = {:?};\n\
         const REFINED: f32 = {:?};\nconst REFINE_UNCONVERGED: vec2<f32> = vec2<f32>({:?}, {:?});\n",
        refine::REFINE_STEPS,
        refine::STEP_HALVINGS,
        refine::JACOBIAN_STEP as f32,
        refine::STEP_DAMPING as f32,
        refine::REFINED as f32,
        refine::UNCONVERGED.0 as f32,
        refine::UNCONVERGED.1 as f32,
    ));
    s
}

/// The output's numbers for the generated `bevy_badf::codes` WGSL library: the tonemapper
/// codes (`TONEMAPPER_*`), the table's size and slabs, the inverses' limits, and the
/// refinement's numbers ([`refine_codes`]).
pub(crate) fn codes_wgsl() -> String {
    let names = [
        "NONE",
        "REINHARD",
        "REINHARD_LUMINANCE",
        "ACES_FITTED",
        "AGX",
        "SOMEWHAT_BORING",
        "TONY_MC_MAPFACE",
        "BLENDER_FILMIC",
        "PBR_NEUTRAL",
    ];
    let mut s = String::new();
    for (name, t) in names.iter().zip(ALL_TONEMAPPERS) {
        s.push_str(&format!(
            "const TONEMAPPER_{name}: u32 = {}u;\n",
            tonemapper_code(t)
        ));
    }
    for (i, t) in TABLE_TONEMAPPERS.iter().enumerate() {
        let name = names[tonemapper_code(*t) as usize];
        s.push_str(&format!("const INVERSE_SLAB_{name}: u32 = {i}u;\n"));
    }
    s.push_str(&format!("const INVERSE_TABLE_SIZE: u32 = {TABLE_SIZE}u;\n"));
    s.push_str(&format!(
        "const INVERSE_HEADER: u32 = {}u;\nconst INVERSE_SLICE_WIDTH: u32 = {}u;\n",
        table::HEADER_TEXEL,
        table::INVERSE_SLICE_WIDTH
    ));
    s.push_str(&refine_codes());
    for (name, m) in [
        ("ACES_IN_INVERSE", inverse::inverse_rows(tonemap::ACES_IN)),
        ("ACES_OUT_INVERSE", inverse::inverse_rows(tonemap::ACES_OUT)),
        ("AGX_INSET", tonemap::AGX_INSET),
    ] {
        // `v * M` dots v with M's columns: the rows, as Bevy writes its ACES matrices.
        let cols: Vec<String> = m
            .iter()
            .map(|r| {
                format!(
                    "vec3<f32>({:?}, {:?}, {:?})",
                    r[0] as f32, r[1] as f32, r[2] as f32
                )
            })
            .collect();
        s.push_str(&format!(
            "const {name}: mat3x3<f32> = mat3x3<f32>({});\n",
            cols.join(", ")
        ));
    }
    s.push_str(&format!(
        "const CLIP_TOLERANCE: f32 = {CLIP_TOLERANCE:?};\n"
    ));
    s.push_str(&format!("const CLIP_STEPS: u32 = {CLIP_STEPS}u;\n"));
    s.push_str(&format!(
        "const INVERSE_MAX_DISPLAY: f32 = {MAX_DISPLAY:?};\n"
    ));
    s.push_str(&format!(
        "const INVERSE_MAX_RATIONAL: f32 = {MAX_RATIONAL:?};\n"
    ));
    s
}
