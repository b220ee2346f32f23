// Mirrors src/model/light.rs (what a scene light gives a shading point) and src/lights (how
// the sun and the channels' lights are found among Bevy's lights: by index): the light's
// direction, colour, illuminance with Bevy's own falloff, range and shadow visibility, read from
// Bevy's view bindings.
#define_import_path bevy_badf::scene_lights

#ifdef BADF_LIT
#import bevy_badf::color::linear_to_srgb
#import bevy_badf::bindings::badf_scene_table
#import bevy_badf::codes::{
    BY_DIRECTION, CHANNEL_INDEX_TEXEL, LIGHT_KIND_DIRECTIONAL, LIGHT_KIND_POINT, LIGHT_KIND_SPOT,
    MAX_CHANNELS, SUN_INDEX_TEXEL,
}
#import bevy_pbr::lighting::getDistanceAttenuation
#import bevy_pbr::mesh_view_bindings::{clustered_lights, lights}
#import bevy_pbr::mesh_view_types::POINT_LIGHT_FLAGS_SPOT_LIGHT_Y_NEGATIVE
#ifdef BADF_ANY_SHADOWS
#import bevy_pbr::mesh_view_types::{DIRECTIONAL_LIGHT_FLAGS_SHADOWS_ENABLED_BIT, POINT_LIGHT_FLAGS_SHADOWS_ENABLED_BIT}
#import bevy_pbr::shadows::{fetch_directional_shadow, fetch_point_shadow, fetch_spot_shadow}
#endif

// lights::SceneLightsUniform::texels, row 0 of the scene table: 0 the sun, 1 ..= MAX_CHANNELS
// the channels (xyz a direction (directional) or a position, w the kind), then (E_ref, 0, 0, 0),
// then from CHANNEL_INDEX_TEXEL the channel lights' indices in the view's light arrays, four a
// texel, and at SUN_INDEX_TEXEL (x) the sun's (−1: none; lights::indices).
fn scene_texel(i: u32) -> vec4<f32> {
    return textureLoad(badf_scene_table, vec2<i32>(i32(i), 0), 0);
}

// E_ref, lux (lights::BadfLighting::reference_illuminance).
fn reference_illuminance() -> f32 {
    return scene_texel(MAX_CHANNELS + 1u).x;
}

// The shading point, for a light's direction, falloff and shadow lookup.
struct Surface {
    position: vec4<f32>,
    // The normal facing the viewer (for the shadow lookup's normal bias).
    normal: vec3<f32>,
    // View-space z (negative in front of the camera).
    view_z: f32,
    frag: vec2<f32>,
    // The mesh receives shadows (no NotShadowReceiver).
    receives: bool,
    // E_ref, lux (reference_illuminance(), read once per fragment).
    reference_illuminance: f32,
}

// model::LightSample: direction towards the light (world), tint (its colour as `tint_of`
// gives it), illuminance (lux), inside the range, shadow visibility; `found`: the light
// exists here.
struct LightSample {
    direction: vec3<f32>,
    tint: vec3<f32>,
    illuminance: f32,
    in_range: bool,
    visibility: f32,
    found: bool,
}

// A light's colour (linear, brightest channel 1) as the multiplier of a display-referred
// colour: sRGB-encoded (model::LightSample::tint); found once per light sample, so the sun's
// once per fragment for all its layers.
fn tint_of(linear: vec3<f32>) -> vec3<f32> {
    return linear_to_srgb(clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0)));
}

fn unlit() -> LightSample {
    var s: LightSample;
    s.found = false;
    return s;
}

fn brightest(c: vec3<f32>) -> f32 {
    return max(c.r, max(c.g, c.b));
}

// How much longer the normal offset of a BADF receiver's shadow lookup grows at grazing
// light, over Bevy's (the light's `shadow_normal_bias` × texel size): × (1 + k (1 − n·l)).
// Bevy's constant offset leaves speckles (acne) within ~5° above the terminator, which a
// cartoon step there turns into dark pixels; twice the offset at grazing removes them
// (tests/suite/gpu_shadows.rs, no_shadow_acne_at_grazing_angles).
const SLOPE_NORMAL_BIAS: f32 = 1.0;

// The normal given to Bevy's shadow lookups for a point with normal `n` lit from `l`.
fn receiver_normal(n: vec3<f32>, l: vec3<f32>) -> vec3<f32> {
    return n * (1.0 + SLOPE_NORMAL_BIAS * (1.0 - saturate(dot(n, l))));
}

// Directional light `i` of Bevy's array.
fn directional_sample(i: u32, p: Surface, shadows: bool) -> LightSample {
    let light = &lights.directional_lights[i];
    let e = brightest((*light).color.rgb);
    if !(e > 0.0) {
        return unlit();
    }
    var s: LightSample;
    s.direction = (*light).direction_to_light;
    s.tint = tint_of((*light).color.rgb / e);
    s.illuminance = e;
    s.in_range = true;
    s.visibility = 1.0;
    s.found = true;
#ifdef BADF_SHADOWS
    if shadows && p.receives && ((*light).flags & DIRECTIONAL_LIGHT_FLAGS_SHADOWS_ENABLED_BIT) != 0u {
        s.visibility = fetch_directional_shadow(i, p.position, receiver_normal(p.normal, s.direction), p.view_z, p.frag);
    }
#endif
    return s;
}

// Clustered light `id` (a point light, or a spot light with `spot`): Bevy's distance
// attenuation and cone (model::distance_attenuation, model::spot_attenuation).
fn clustered_sample(id: u32, spot: bool, p: Surface, shadows: bool) -> LightSample {
    let light = &clustered_lights.data[id];
    let m = brightest((*light).color_inverse_square_range.rgb);
    let to_light = (*light).position_radius.xyz - p.position.xyz;
    let d2 = dot(to_light, to_light);
    if !(m > 0.0) || !(d2 > 0.0) {
        return unlit();
    }
    var s: LightSample;
    s.direction = to_light * inverseSqrt(d2);
    s.tint = tint_of((*light).color_inverse_square_range.rgb / m);
    let inv_range2 = (*light).color_inverse_square_range.w;
    var e = m * getDistanceAttenuation(d2, inv_range2);
    var in_cone = true;
    if spot {
        var axis = vec3<f32>((*light).light_custom_data.x, 0.0, (*light).light_custom_data.y);
        axis.y = sqrt(max(0.0, 1.0 - axis.x * axis.x - axis.z * axis.z));
        if ((*light).flags & POINT_LIGHT_FLAGS_SPOT_LIGHT_Y_NEGATIVE) != 0u {
            axis.y = -axis.y;
        }
        let cone = saturate(dot(-axis, s.direction) * (*light).light_custom_data.z + (*light).light_custom_data.w);
        e = e * cone * cone;
        // A spot light holds the points inside its range and its outer cone (model::light):
        // Bevy's clusters hold it only where the cone reaches, so outside the cone the
        // result no longer depends on the clusters.
        in_cone = cone > 0.0;
    }
    s.illuminance = e;
    s.in_range = d2 * inv_range2 < 1.0 && in_cone;
    s.visibility = 1.0;
    s.found = true;
#ifdef BADF_CLUSTERED_SHADOWS
    if shadows && p.receives && ((*light).flags & POINT_LIGHT_FLAGS_SHADOWS_ENABLED_BIT) != 0u {
        if spot {
            s.visibility = fetch_spot_shadow(id, p.position, receiver_normal(p.normal, s.direction), (*light).shadow_map_near_z, p.frag);
        } else {
            s.visibility = fetch_point_shadow(id, p.position, receiver_normal(p.normal, s.direction), p.frag);
        }
    }
#endif
    return s;
}

// The directional light pointing along `direction` (the sun's or a channel's key), if Bevy's
// array has it for this view: the fallback of `directional_at` when the views order Bevy's
// directional lights differently (lights::indices::directional_index, BY_DIRECTION).
fn find_directional(direction: vec3<f32>) -> i32 {
    for (var i = 0u; i < lights.n_directional_lights; i += 1u) {
        if dot(lights.directional_lights[i].direction_to_light, direction) > 0.99999 {
            return i32(i);
        }
    }
    return -1;
}

// The directional light whose index code (lights::indices) is `code`: that index in this
// view's array, or (BY_DIRECTION) the one pointing along `direction`; −1: none.
fn directional_at(code: f32, direction: vec3<f32>) -> i32 {
    if code == BY_DIRECTION {
        return find_directional(direction);
    }
    if !(code >= 0.0) || u32(code) >= lights.n_directional_lights {
        return -1;
    }
    return i32(code);
}

// The sun (lights::SceneLightsUniform::sun), unlit without one: Bevy's directional light at
// the sun's index (lights::indices, found once a frame).
fn sun_sample(p: Surface, shadows: bool) -> LightSample {
    let sun = scene_texel(0u);
    if u32(sun.w) != LIGHT_KIND_DIRECTIONAL {
        return unlit();
    }
    let i = directional_at(scene_texel(SUN_INDEX_TEXEL).x, sun.xyz);
    if i < 0 {
        return unlit();
    }
    return directional_sample(u32(i), p, shadows);
}

// Channel `k`'s light, by its index (lights::indices, found once a frame): among Bevy's
// directional lights for a directional light, among its clustered lights for a point or spot
// light — evaluated here whatever this fragment's cluster holds (range and cone decide:
// clustered_sample).
fn channel_sample(k: u32, p: Surface, shadows: bool) -> LightSample {
    let c = min(k, MAX_CHANNELS - 1u);
    let key = scene_texel(1u + c);
    let kind = u32(key.w);
    let index = scene_texel(CHANNEL_INDEX_TEXEL + c / 4u)[c % 4u];
    if kind == LIGHT_KIND_DIRECTIONAL {
        let i = directional_at(index, key.xyz);
        if i < 0 {
            return unlit();
        }
        return directional_sample(u32(i), p, shadows);
    }
    if (kind != LIGHT_KIND_POINT && kind != LIGHT_KIND_SPOT) || !(index >= 0.0) {
        return unlit();
    }
    return clustered_sample(u32(index), kind == LIGHT_KIND_SPOT, p, shadows);
}
#endif
