// Mirrors src/output/refine.rs (and the forward tonemappers of src/output/tonemap.rs it
// evaluates): the table inverse refined by damped Gauss–Newton steps in the table's encoded
// space, against the forward LUT stored after the texture's header (output::table).
#define_import_path bevy_badf::refine

#import bevy_badf::bindings::badf_inverse_tonemapping
#import bevy_badf::color::linear_to_srgb
#import bevy_badf::codes::{
    AGX_EV, AGX_INSET, FILMIC_EV, INVERSE_FORWARD_HEADER, INVERSE_HEADER, INVERSE_MAX_RATIONAL, INVERSE_SLICE_WIDTH,
    INVERSE_TABLE_SIZE, REFINE_DAMPING, REFINE_JACOBIAN_STEP, REFINE_STEP_HALVINGS,
    REFINE_STEPS, REFINE_UNCONVERGED, REFINED, TONEMAPPER_AGX, TONEMAPPER_BLENDER_FILMIC, TONEMAPPER_SOMEWHAT_BORING,
}

// Texel i of the texture's run of texels (table::INVERSE_TONEMAPPING).
fn inverse_texel(i: u32) -> vec4<f32> {
    let w = INVERSE_SLICE_WIDTH;
    return textureLoad(badf_inverse_tonemapping, vec3<i32>(i32(i % w), i32((i / w) % w), i32(i / (w * w))), 0);
}

// A stored forward LUT: its edge (0: none) and its first texel in the forward section.
struct ForwardLut {
    size: u32,
    first: u32,
}

// The header of slab `slab`'s forward LUT (table::inverse_tonemapping_image).
fn forward_lut(slab: u32) -> ForwardLut {
    let h = inverse_texel(INVERSE_HEADER + INVERSE_FORWARD_HEADER + slab);
    return ForwardLut(u32(h.x), u32(h.y));
}

// Texel i of the forward section, which runs on from the end of the header.
fn forward_texel(i: u32) -> vec3<f32> {
    let n = INVERSE_TABLE_SIZE;
    return inverse_texel(INVERSE_HEADER + n * n + i).rgb;
}

// Lut3d::sample: trilinear between the texels, e clamped to the cube.
fn forward_sample(lut: ForwardLut, e: vec3<f32>) -> vec3<f32> {
    let last = f32(lut.size - 1u);
    let p = clamp(e, vec3<f32>(0.0), vec3<f32>(1.0)) * last;
    let i = min(floor(p), vec3<f32>(last - 1.0));
    let f = p - i;
    let n = lut.size;
    let b = lut.first + (u32(i.z) * n + u32(i.y)) * n + u32(i.x);
    let c00 = mix(forward_texel(b), forward_texel(b + 1u), f.x);
    let c10 = mix(forward_texel(b + n), forward_texel(b + n + 1u), f.x);
    let c01 = mix(forward_texel(b + n * n), forward_texel(b + n * n + 1u), f.x);
    let c11 = mix(forward_texel(b + n * n + n), forward_texel(b + n * n + n + 1u), f.x);
    return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}

// Encoding::Log2::decode over the log2 range ev (darkest, brightest EV from mid grey).
fn decode_log2(e: vec3<f32>, ev: vec2<f32>) -> vec3<f32> {
    return 0.18 * exp2(clamp(e, vec3<f32>(0.0), vec3<f32>(1.0)) * (ev.y - ev.x) + ev.x);
}

// Encoding::of(t).decode: the stimulus of encoded e.
fn decode(t: u32, e: vec3<f32>) -> vec3<f32> {
    if t == TONEMAPPER_AGX {
        return decode_log2(e, AGX_EV);
    } else if t == TONEMAPPER_BLENDER_FILMIC {
        return decode_log2(e, FILMIC_EV);
    }
    let c = clamp(e, vec3<f32>(0.0), vec3<f32>(INVERSE_MAX_RATIONAL));
    return c / (1.0 - c);
}

// tonemap::log2_encode, clamped to [0, 1].
fn log2_encode(c_in: vec3<f32>, ev: vec2<f32>) -> vec3<f32> {
    var c = max(c_in, vec3<f32>(0.0));
    c = select(c, c + 0.00001525878, c < vec3<f32>(0.00003051757));
    let l = clamp(log2(c / 0.18), vec3<f32>(ev.x), vec3<f32>(ev.y));
    return clamp((l - ev.x) / (ev.y - ev.x), vec3<f32>(0.0), vec3<f32>(1.0));
}

fn tonemap_curve(v: vec3<f32>) -> vec3<f32> {
    return 1.0 - exp(-v);
}

// tonemap::somewhat_boring (Bevy's somewhat_boring_display_transform).
fn somewhat_boring(c: vec3<f32>) -> vec3<f32> {
    let y = dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
    let cb = dot(c, vec3<f32>(-0.1146, -0.3854, 0.5));
    let cr = dot(c, vec3<f32>(0.5, -0.4542, -0.0458));
    let bt = tonemap_curve(vec3<f32>(length(vec2<f32>(cb, cr)) * 2.4)).x;
    let s = max((bt - 0.7) * 0.8, 0.0);
    let desat = s * s;
    let desat_col = mix(c, vec3<f32>(y), desat);
    let tm_luma = tonemap_curve(vec3<f32>(y)).x;
    let tm0 = c * max(tm_luma / max(y, 1e-5), 0.0);
    let tm1 = tonemap_curve(desat_col);
    return mix(tm0, tm1, bt * bt) * 0.97;
}

// refine::shown: what encoded e shows under t (sRGB-encoded, the curve continued past 1).
fn shown(t: u32, lut: ForwardLut, e: vec3<f32>) -> vec3<f32> {
    let c = max(decode(t, e), vec3<f32>(0.0));
    var y: vec3<f32>;
    if t == TONEMAPPER_SOMEWHAT_BORING {
        y = somewhat_boring(c);
    } else if t == TONEMAPPER_AGX {
        y = forward_sample(lut, log2_encode(c * AGX_INSET, AGX_EV));
    } else if t == TONEMAPPER_BLENDER_FILMIC {
        y = forward_sample(lut, log2_encode(c, FILMIC_EV));
    } else {
        y = forward_sample(lut, c / (c + 1.0));
    }
    return linear_to_srgb(max(y, vec3<f32>(0.0)));
}

// refine::step: (JᵀJ + μI) d = Jᵀr, J's columns j0, j1, j2; the inverse by cross products.
fn gauss_newton_step(j0: vec3<f32>, j1: vec3<f32>, j2: vec3<f32>, r: vec3<f32>) -> vec3<f32> {
    let a0 = vec3<f32>(dot(j0, j0) + REFINE_DAMPING, dot(j1, j0), dot(j2, j0));
    let a1 = vec3<f32>(dot(j0, j1), dot(j1, j1) + REFINE_DAMPING, dot(j2, j1));
    let a2 = vec3<f32>(dot(j0, j2), dot(j1, j2), dot(j2, j2) + REFINE_DAMPING);
    let b = vec3<f32>(dot(j0, r), dot(j1, r), dot(j2, r));
    let r0 = cross(a1, a2);
    let det = dot(a0, r0);
    if abs(det) < 1e-30 {
        return vec3<f32>(0.0);
    }
    return vec3<f32>(dot(r0, b), dot(cross(a2, a0), b), dot(cross(a0, a1), b)) / det;
}

// One column of the Jacobian: forward difference, backward at the top of the box.
fn jacobian_column(t: u32, lut: ForwardLut, e: vec3<f32>, f: vec3<f32>, k: u32) -> vec3<f32> {
    var d = vec3<f32>(0.0);
    d[k] = select(-REFINE_JACOBIAN_STEP, REFINE_JACOBIAN_STEP, e[k] + REFINE_JACOBIAN_STEP <= 1.0);
    return (shown(t, lut, e + d) - f) / d[k];
}

// refine::refine: from the table's e0, the encoded stimulus that shows g (sRGB-encoded) under
// t, for table slab `slab`; e0 itself where the slab's forward LUT is not stored.
fn refine(t: u32, slab: u32, g: vec3<f32>, e0: vec3<f32>) -> vec3<f32> {
    let lut = forward_lut(slab);
    if t != TONEMAPPER_SOMEWHAT_BORING && lut.size < 2u {
        return e0;
    }
    var e = e0;
    var f = shown(t, lut, e);
    for (var i = 0u; i < REFINE_STEPS; i++) {
        let r = g - f;
        if max(abs(r.r), max(abs(r.g), abs(r.b))) * 255.0 < REFINED {
            break;
        }
        let d = gauss_newton_step(
            jacobian_column(t, lut, e, f, 0u),
            jacobian_column(t, lut, e, f, 1u),
            jacobian_column(t, lut, e, f, 2u),
            r,
        );
        var scale = 1.0;
        var moved = false;
        for (var h = 0u; h < REFINE_STEP_HALVINGS; h++) {
            let next = clamp(e + d * scale, vec3<f32>(0.0), vec3<f32>(1.0));
            let f_next = shown(t, lut, next);
            let n = g - f_next;
            if dot(n, n) < dot(r, r) {
                e = next;
                f = f_next;
                moved = true;
                break;
            }
            scale *= 0.5;
        }
        if !moved {
            break;
        }
    }
    // Not converged (a colour out of reach): the table's value, blended in continuously.
    let r = abs(g - f);
    let w = 1.0 - smoothstep(REFINE_UNCONVERGED.x, REFINE_UNCONVERGED.y, max(r.r, max(r.g, r.b)) * 255.0);
    return mix(e0, e, w);
}
