// Mirrors src/model/badf.rs: the layered composite of Eq. 2 over the background, with layers
// lit by the illumination frame or by scene lights (Badf::eval_lit).
#define_import_path bevy_badf::badf

#import bevy_badf::codes::MAX_LAYERS
#ifdef BADF_BASE_COLOR
#import bevy_badf::codes::COLOR_SOURCE_TIMES_BASE
#endif
#import bevy_badf::bindings::badf
#import bevy_badf::types::BadfLayer
#import bevy_badf::layer::{Geometry, layer_angle, blend, shape_at}
#import bevy_badf::profile::profile
#import bevy_badf::overrides::{override_multiplier, override_shifts, overridden}
#import bevy_badf::overrides_compiled::OVERRIDES_COMPILED
#import bevy_badf::keys::entry_layer
#import bevy_badf::entity_keys_compiled::ENTITY_KEYS_COMPILED
#ifdef BADF_LAYER_TEXTURES
#import bevy_badf::layer_textures::{layer_texel, ramp_uv}
#endif
#ifdef BADF_RAMP
#import bevy_badf::codes::{RAMP_TARGET_PROFILE, RAMP_TARGET_SHIFT}
#endif
#ifdef BADF_KEYS
#import bevy_badf::keys::keyed_layer
#endif
#ifdef BADF_LIT
#import bevy_badf::codes::{
    COMBINE_DOMINANT, COMBINE_MAX, LIGHT_SOURCE_CHANNEL, LIGHT_SOURCE_FRAME,
    LIGHT_SOURCE_POINT_LIGHTS, LIGHT_SOURCE_SPOT_LIGHTS, LIGHT_SOURCE_SUN, PI,
    SCENE_COMBINE_SHIFT, SCENE_INTENSITY, SCENE_SHADOWS, SCENE_TINT,
}
#import bevy_badf::layer::layer_angle_to
#import bevy_badf::scene_lights::{
    LightSample, channel_sample, clustered_sample,
}
#import bevy_pbr::clustered_forward::get_clusterable_object_id
#endif

// A layer's look before its light (model::point's Look): the colour c(κ) (the plain colour
// without shape features), × the base colour for a TimesBase layer, × a MatCap's texel; the
// warp T(κ) + s (2m − 1) of a shift map (rad); the mask (× ρ).
struct Look {
    color: vec4<f32>,
    warp: f32,
    mask: f32,
}

fn look(layer: BadfLayer, g: Geometry) -> Look {
    var out: Look;
#ifdef BADF_SHAPE
    let shape = shape_at(layer, g.kappa);
    out.color = shape.color;
    out.warp = shape.warp;
#else
    out.color = layer.color;
    out.warp = 0.0;
#endif
#ifdef BADF_BASE_COLOR
    if layer.scene.w == COLOR_SOURCE_TIMES_BASE {
        out.color = vec4<f32>(out.color.rgb * g.base.rgb, out.color.a);
    }
#endif
    out.mask = 1.0;
#ifdef BADF_MATCAP
    if layer.textures.y != 0u {
        out.color = out.color * layer_texel(layer.textures.y, g.textures.matcap_uv);
    }
#endif
#ifdef BADF_PARAMETER_MAPS
    if g.textures.has_uv {
        if layer.textures.z != 0u {
            let m = layer_texel(layer.textures.z, g.textures.uv).r;
            out.warp = out.warp + layer.texture_params.w * (2.0 * m - 1.0);
        }
        if layer.textures.w != 0u {
            out.mask = layer_texel(layer.textures.w, g.textures.uv).r;
        }
    }
#endif
    return out;
}

// ρ and the colour of a layer at parametrization u (model::point's Geometry::shade).
struct Shaded {
    rho: f32,
    color: vec4<f32>,
}

// The profile at u − warp (or a Profile ramp's red channel there), × the mask; the colour × a
// Color ramp's texel.
fn shade(layer: BadfLayer, g: Geometry, lk: Look, u: f32) -> Shaded {
    let x = u - lk.warp;
    var out: Shaded;
    out.color = lk.color;
#ifdef BADF_RAMP
    let slot = layer.textures.x & 15u;
    if slot != 0u {
        let t = layer_texel(slot, ramp_uv(x, layer, g.textures));
        if ((layer.textures.x >> RAMP_TARGET_SHIFT) & 1u) == RAMP_TARGET_PROFILE {
            out.rho = t.r * lk.mask;
            return out;
        }
        out.color = out.color * t;
    }
#endif
    out.rho = profile(x, layer.profile, layer.mode.w) * lk.mask;
    return out;
}

#ifdef BADF_LIT
// C with `layer` applied under the scene light `s` (ρ = 0 when the light is absent):
// u moved towards π by 1 − V, α scaled by clamp(min(E, E_max) / E_ref, 0, 1) (E_max the
// layer's max_intensity, shape.z), the colour tinted.
// `lk` is the layer's look at this fragment (light-independent, so a per-light layer finds it
// once).
fn apply_sample(c: vec4<f32>, layer: BadfLayer, g: Geometry, lk: Look, s: LightSample) -> vec4<f32> {
    if !s.found {
        return blend(c, lk.color, layer.mode.y, 0.0);
    }
    var u = layer_angle_to(layer, g, s.direction);
    if (layer.scene.z & SCENE_SHADOWS) != 0u {
        u = u + (1.0 - s.visibility) * (PI - u);
    }
    var k = select(0.0, 1.0, s.in_range);
    if (layer.scene.z & SCENE_INTENSITY) != 0u && s.in_range {
        let e = min(s.illuminance, layer.shape.z);
        k = clamp(e / max(g.surface.reference_illuminance, 1e-30), 0.0, 1.0);
    }
    let shaded = shade(layer, g, lk, u);
    let rho = shaded.rho * k;
    var color = shaded.color;
    if (layer.scene.z & SCENE_TINT) != 0u {
        color = vec4<f32>(color.rgb * s.tint, color.a);
    }
    return blend(c, color, layer.mode.y, rho);
}

// C with a layer bound to a scene light applied: once for the sun or a channel; for a
// per-light layer, once per point or spot light of the fragment's cluster that holds the
// fragment, combined as the layer's LightCombine says (model::LightCombine).
fn apply_lit(c: vec4<f32>, layer: BadfLayer, g: Geometry) -> vec4<f32> {
    let source = layer.scene.x;
    let shadows = (layer.scene.z & SCENE_SHADOWS) != 0u;
    let lk = look(layer, g);
#ifdef BADF_SUN
    if source == LIGHT_SOURCE_SUN {
        return apply_sample(c, layer, g, lk, g.sun);
    }
#endif
#ifdef BADF_CHANNELS
    if source == LIGHT_SOURCE_CHANNEL {
        return apply_sample(c, layer, g, lk, channel_sample(layer.scene.y, g.surface, shadows));
    }
#endif
#ifdef BADF_PER_LIGHT
    let first_spot = g.ranges.first_spot_light_index_offset;
    let start = select(g.ranges.first_point_light_index_offset, first_spot, source == LIGHT_SOURCE_SPOT_LIGHTS);
    let end = select(g.ranges.first_reflection_probe_index_offset, first_spot, source == LIGHT_SOURCE_POINT_LIGHTS);
    let combine = (layer.scene.z >> SCENE_COMBINE_SHIFT) & 3u;
    if combine == COMBINE_DOMINANT {
        // The light of largest E (before shadows; the first of equals), then the layer
        // applied once, for it alone: its shadow looked up for that light only.
        var best = end;
        var best_s: LightSample;
        for (var i = start; i < end; i += 1u) {
            let s = clustered_sample(get_clusterable_object_id(i), i >= first_spot, g.surface, false);
            if s.found && s.in_range && (best == end || s.illuminance > best_s.illuminance) {
                best = i;
                best_s = s;
            }
        }
        if best == end {
            return c;
        }
        if shadows {
            best_s = clustered_sample(get_clusterable_object_id(best), best >= first_spot, g.surface, true);
        }
        return apply_sample(c, layer, g, lk, best_s);
    }
    // Sum: the changes each light makes over c, added; Max: per channel the change of
    // largest magnitude (the larger of two equal ones). Neither depends on the clusters'
    // order of the lights.
    var change = vec4<f32>(0.0);
    for (var i = start; i < end; i += 1u) {
        let s = clustered_sample(get_clusterable_object_id(i), i >= first_spot, g.surface, shadows);
        if s.found && s.in_range {
            let d = apply_sample(c, layer, g, lk, s) - c;
            if combine == COMBINE_MAX {
                let larger = abs(d) > abs(change) | (abs(d) == abs(change) & d > change);
                change = select(change, d, larger);
            } else {
                change += d;
            }
        }
    }
    return saturate(c + change);
#else
    return c;
#endif
}
#endif

// ρ_A(n, v, κ) = C_L: display-referred sRGB, straight alpha (× the base alpha on a surface).
fn composite(g: Geometry) -> vec4<f32> {
    var c = badf.background;
#ifdef BADF_HAS_LAYERS
    let count = min(badf.layer_count, MAX_LAYERS);
    var shifts = vec4<f32>(0.0);
    for (var i = 0u; i < count; i += 1u) {
#ifdef BADF_KEYS_PER_DRAW
        var layer = entry_layer(badf.layers[i], i, g.keyed);
#else
#ifdef BADF_KEYS
        var layer = keyed_layer(badf.layers[i], i, g.key_weights_a, g.key_weights_b);
#else
        var layer = badf.layers[i];
#endif
        // An entity's own keys (BadfKeys) replace its material's; compiled out until some
        // entity has them (material::BadfEntityKeysCompiled). Not with a Depth axis, whose
        // entries hold the key directions' weights (and which entity keys cannot replace).
#ifndef BADF_KEYS_DEPTH
        if ENTITY_KEYS_COMPILED && g.keyed.at != 0u {
            layer = entry_layer(badf.layers[i], i, g.keyed);
        }
#endif
#endif
        // The entity's overrides of the layer (after keys, before shape and scene lights);
        // compiled out until some entity has overrides.
        if OVERRIDES_COMPILED && g.overrides != 0u {
            if (i & 3u) == 0u {
                shifts = override_shifts(g.overrides, i);
            }
            layer = overridden(layer, override_multiplier(g.overrides, i), shifts[i & 3u]);
        }
#ifdef BADF_LIT
        if layer.scene.x != LIGHT_SOURCE_FRAME {
            c = apply_lit(c, layer, g);
            continue;
        }
#endif
        let shaded = shade(layer, g, look(layer, g), layer_angle(layer, g));
        c = blend(c, shaded.color, layer.mode.y, shaded.rho);
    }
#endif
#ifdef BADF_BASE_COLOR
    c.a = c.a * g.base.a;
#endif
    return c;
}
