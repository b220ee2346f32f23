// Mirrors src/output (inverse.rs, inverse_table.rs, table.rs): the authored output's inverse
// of the camera's display transform — the stimulus a BADF writes so that the camera's
// exposure, tonemapper and post saturation show the artist's colour — and the view's
// tonemapper, where the material pipeline does not know it (HDR views).
#define_import_path bevy_badf::output

#import bevy_pbr::mesh_view_bindings::view
#import bevy_badf::color::linear_to_srgb
#import bevy_badf::refine::{decode, inverse_texel, refine}
#import bevy_badf::hdr_refines::HDR_REFINES
#import bevy_badf::codes::{
    ACES_IN_INVERSE, ACES_OUT_INVERSE, CLIP_STEPS, CLIP_TOLERANCE, INVERSE_HEADER, INVERSE_MAX_DISPLAY,
    INVERSE_SLAB_AGX, INVERSE_SLAB_BLENDER_FILMIC,
    INVERSE_SLAB_SOMEWHAT_BORING, INVERSE_SLAB_TONY_MC_MAPFACE, INVERSE_TABLE_SIZE,
    TONEMAPPER_ACES_FITTED, TONEMAPPER_AGX, TONEMAPPER_BLENDER_FILMIC, TONEMAPPER_NONE,
    TONEMAPPER_PBR_NEUTRAL, TONEMAPPER_REINHARD, TONEMAPPER_REINHARD_LUMINANCE,
    TONEMAPPER_SOMEWHAT_BORING, TONEMAPPER_TONY_MC_MAPFACE,
}


// The view's tonemapper code (tonemap::tonemapper_code): from Bevy's shader defs on LDR
// views, from the table on the others (HDR ones: their tonemapping pass applies it).
fn view_tonemapper() -> u32 {
#ifdef TONEMAP_IN_SHADER
#ifdef TONEMAP_METHOD_REINHARD
    return TONEMAPPER_REINHARD;
#else ifdef TONEMAP_METHOD_REINHARD_LUMINANCE
    return TONEMAPPER_REINHARD_LUMINANCE;
#else ifdef TONEMAP_METHOD_ACES_FITTED
    return TONEMAPPER_ACES_FITTED;
#else ifdef TONEMAP_METHOD_AGX
    return TONEMAPPER_AGX;
#else ifdef TONEMAP_METHOD_SOMEWHAT_BORING_DISPLAY_TRANSFORM
    return TONEMAPPER_SOMEWHAT_BORING;
#else ifdef TONEMAP_METHOD_TONY_MC_MAPFACE
    return TONEMAPPER_TONY_MC_MAPFACE;
#else ifdef TONEMAP_METHOD_BLENDER_FILMIC
    return TONEMAPPER_BLENDER_FILMIC;
#else ifdef TONEMAP_METHOD_PBR_NEUTRAL
    return TONEMAPPER_PBR_NEUTRAL;
#else
    return TONEMAPPER_NONE;
#endif
#else
    return u32(inverse_texel(INVERSE_HEADER).x);
#endif
}

// Whether the camera grades (exposure, post saturation) after this fragment: Bevy's
// `tone_mapping` runs in the fragment on LDR views with a tonemapper, and in the tonemapping
// pass on HDR views unless their tonemapper is None (DisplayTransform::of_camera).
fn view_grades(tonemapper: u32) -> bool {
#ifdef TONEMAP_IN_SHADER
    return true;
#else
    return tonemapper != TONEMAPPER_NONE;
#endif
}

fn luminance(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// inverse::aces_fit_inverse, per channel.
fn aces_fit_inverse(f_in: vec3<f32>) -> vec3<f32> {
    let f = clamp(f_in, vec3<f32>(-0.000090537 / 0.238081), vec3<f32>(0.9999 / 0.983729));
    let a = 1.0 - 0.983729 * f;
    let b = 0.0245786 - 0.432951 * f;
    let c = -(0.000090537 + 0.238081 * f);
    return (-b + sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
}

// inverse::pbr_neutral_inverse.
fn pbr_neutral_inverse(y_in: vec3<f32>) -> vec3<f32> {
    let start = 0.8 - 0.04;
    let desaturation = 0.15;
    let y = clamp(y_in, vec3<f32>(0.0), vec3<f32>(INVERSE_MAX_DISPLAY));
    let m = max(y.r, max(y.g, y.b));
    var p = y;
    if m >= start {
        let d = 1.0 - start;
        let max_channel = d * d / (1.0 - m) - d + start;
        let g = 1.0 - 1.0 / (desaturation * (max_channel - m) + 1.0);
        p = (y - m * g) / (1.0 - g) * (max_channel / m);
    }
    let q = max(min(p.r, min(p.g, p.b)), 0.0);
    var offset = 0.04;
    if q < 0.04 {
        let x = sqrt(q / 6.25);
        offset = x - 6.25 * x * x;
    }
    return max(p + offset, vec3<f32>(0.0));
}

// Texel p of the 33³ grid of slab `slab`'s table.
fn table_texel(slab: u32, p: vec3<u32>) -> vec3<f32> {
    let n = INVERSE_TABLE_SIZE;
    return inverse_texel(((slab * n + p.z) * n + p.y) * n + p.x).rgb;
}

// InverseTable::sample: the encoded stimulus at display g (sRGB-encoded), trilinear.
fn table_at(slab: u32, g: vec3<f32>) -> vec3<f32> {
    let last = f32(INVERSE_TABLE_SIZE - 1u);
    let p = clamp(g, vec3<f32>(0.0), vec3<f32>(1.0)) * last;
    let i = min(floor(p), vec3<f32>(last - 1.0));
    let f = p - i;
    let b = vec3<u32>(i);
    let c00 = mix(table_texel(slab, b), table_texel(slab, b + vec3<u32>(1u, 0u, 0u)), f.x);
    let c10 = mix(table_texel(slab, b + vec3<u32>(0u, 1u, 0u)), table_texel(slab, b + vec3<u32>(1u, 1u, 0u)), f.x);
    let c01 = mix(table_texel(slab, b + vec3<u32>(0u, 0u, 1u)), table_texel(slab, b + vec3<u32>(1u, 0u, 1u)), f.x);
    let c11 = mix(table_texel(slab, b + vec3<u32>(0u, 1u, 1u)), table_texel(slab, b + vec3<u32>(1u, 1u, 1u)), f.x);
    return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}

// Whether the table's slab is filled (table::inverse_tonemapping_image's ready flags).
fn table_ready(slab: u32) -> bool {
    return inverse_texel(INVERSE_HEADER + 1u + slab).x > 0.5;
}

// Bevy's ACESFitted and tonemapping_pbr_neutral (tonemapping_shared.wgsl, which binds the
// view's LUT and so cannot be imported on HDR views), for the clip of inverse::reaches.
fn aces_fitted(c: vec3<f32>) -> vec3<f32> {
    let rgb_to_rrt = mat3x3<f32>(
        vec3(0.59719, 0.35458, 0.04823),
        vec3(0.07600, 0.90834, 0.01566),
        vec3(0.02840, 0.13383, 0.83777)
    );
    let odt_to_rgb = mat3x3<f32>(
        vec3(1.60475, -0.53108, -0.07367),
        vec3(-0.10208, 1.10813, -0.00605),
        vec3(-0.00327, -0.07276, 1.07602)
    );
    let v = c * rgb_to_rrt;
    let a = v * (v + 0.0245786) - 0.000090537;
    let b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return saturate((a / b) * odt_to_rgb);
}

fn pbr_neutral(c: vec3<f32>) -> vec3<f32> {
    let start = 0.8 - 0.04;
    let desaturation = 0.15;
    let x = min(c.r, min(c.g, c.b));
    let offset = select(0.04, x - 6.25 * x * x, x < 0.08);
    let p = c - offset;
    let max_channel = max(p.r, max(p.g, p.b));
    if max_channel < start {
        return p;
    }
    let d = 1.0 - start;
    let new_max = 1.0 - d * d / (max_channel + d - start);
    let color = p * (new_max / max_channel);
    let g = 1.0 - 1.0 / (desaturation * (max_channel - new_max) + 1.0);
    return mix(color, vec3(new_max), g);
}

// inverse::raw_inverse: the closed forms, unclipped.
fn raw_inverse(t: u32, y: vec3<f32>) -> vec3<f32> {
    if t == TONEMAPPER_REINHARD {
        let c = min(y, vec3<f32>(INVERSE_MAX_DISPLAY));
        return c / (1.0 - c);
    } else if t == TONEMAPPER_REINHARD_LUMINANCE {
        return y / (1.0 - min(luminance(y), INVERSE_MAX_DISPLAY));
    } else if t == TONEMAPPER_ACES_FITTED {
        return max(aces_fit_inverse(y * ACES_OUT_INVERSE) * ACES_IN_INVERSE, vec3<f32>(0.0));
    } else if t == TONEMAPPER_PBR_NEUTRAL {
        return pbr_neutral_inverse(y);
    }
    return y;
}

// inverse::reaches: stimulus x shows as y (within CLIP_TOLERANCE).
fn reaches(t: u32, x: vec3<f32>, y: vec3<f32>) -> bool {
    var shown = pbr_neutral(x);
    if t == TONEMAPPER_ACES_FITTED {
        shown = aces_fitted(x);
    }
    let d = abs(linear_to_srgb(saturate(shown)) - linear_to_srgb(saturate(y)));
    return max(d.r, max(d.g, d.b)) * 255.0 <= CLIP_TOLERANCE;
}

// inverse::analytic_inverse: the closed forms, AcesFitted's and KhronosPbrNeutral's with
// colours they cannot show clipped towards grey first.
fn analytic_inverse(t: u32, y: vec3<f32>) -> vec3<f32> {
    let x = raw_inverse(t, y);
    if (t != TONEMAPPER_ACES_FITTED && t != TONEMAPPER_PBR_NEUTRAL) || reaches(t, x, y) {
        return x;
    }
    let grey = vec3<f32>(luminance(y));
    var lo = 0.0;
    var hi = 1.0;
    for (var i = 0u; i < CLIP_STEPS; i++) {
        let mid = 0.5 * (lo + hi);
        let aim = grey + (y - grey) * mid;
        if reaches(t, raw_inverse(t, aim), aim) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return raw_inverse(t, grey + (y - grey) * lo);
}

// inverse::analytic_inverse and InverseTable::invert: the stimulus tonemapper `t` shows as y.
fn inverse_tonemap(t: u32, y_in: vec3<f32>) -> vec3<f32> {
    let y = max(y_in, vec3<f32>(0.0));
    if t == TONEMAPPER_NONE || t == TONEMAPPER_REINHARD || t == TONEMAPPER_REINHARD_LUMINANCE
        || t == TONEMAPPER_ACES_FITTED || t == TONEMAPPER_PBR_NEUTRAL {
        return analytic_inverse(t, y);
    }
    var slab = INVERSE_SLAB_TONY_MC_MAPFACE;
    if t == TONEMAPPER_SOMEWHAT_BORING {
        slab = INVERSE_SLAB_SOMEWHAT_BORING;
    } else if t == TONEMAPPER_AGX {
        slab = INVERSE_SLAB_AGX;
    } else if t == TONEMAPPER_BLENDER_FILMIC {
        slab = INVERSE_SLAB_BLENDER_FILMIC;
    }
    if !table_ready(slab) {
        // Still being built (or its LUT is missing): the tonemapper is not undone.
        return y;
    }
    // InverseTable::invert: the table's value at sRGB(y), refined, decoded. On views that
    // tonemap in the fragment t is a constant, and only its own path is compiled; on the
    // others, the refinement only where the HDR cameras' tonemapper is refined.
    let g = linear_to_srgb(min(y, vec3<f32>(1.0)));
    var e = table_at(slab, g);
#ifdef TONEMAP_IN_SHADER
    let refines = true;
#else
    let refines = HDR_REFINES;
#endif
    if refines {
        e = refine(t, slab, g, e);
    }
    return decode(t, e);
}

// inverse::authored_stimulus: what to write for the artist's colour c (linear, display
// referred) so that this view shows c.
fn authored_stimulus(c: vec3<f32>) -> vec3<f32> {
    let t = view_tonemapper();
    if !view_grades(t) {
        return c;
    }
    var y = max(c, vec3<f32>(0.0));
    let s = view.color_grading.post_saturation;
    if s > 0.0 && s != 1.0 {
        let l = luminance(y);
        y = max(l + (y - l) / s, vec3<f32>(0.0));
    }
    return inverse_tonemap(t, y) * exp2(-view.color_grading.exposure);
}
