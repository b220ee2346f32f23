// Mirrors src/material/fog.rs: Bevy's distance fog on a BADF surface, as
// bevy_pbr::pbr_functions::apply_fog applies it to a StandardMaterial (whose module cannot be
// imported here: it binds the StandardMaterial's resources), with Bevy's own fall-off formulas.
#define_import_path bevy_badf::fog

#import bevy_pbr::fog::{atmospheric_fog, exponential_fog, exponential_squared_fog, linear_fog}
#import bevy_pbr::mesh_view_bindings as view_bindings
#import bevy_pbr::mesh_view_types::{
    DIRECTIONAL_LIGHT_FLAGS_SHADOWS_ENABLED_BIT, FOG_MODE_ATMOSPHERIC, FOG_MODE_EXPONENTIAL,
    FOG_MODE_EXPONENTIAL_SQUARED, FOG_MODE_LINEAR,
}
#import bevy_pbr::shadows::fetch_directional_shadow
#import bevy_pbr::view_transformations::position_world_to_view

// `color` (linear) seen through the view's fog from the camera to `world_position`.
fn apply_fog(color: vec4<f32>, world_position: vec3<f32>, frag_coord_xy: vec2<f32>) -> vec4<f32> {
    let fog_params = view_bindings::fog;
    let view_to_world = world_position - view_bindings::view.world_position;
    let distance = length(view_to_world);
    var scattering = vec3<f32>(0.0);
    if fog_params.directional_light_color.a > 0.0 {
        let view_z = position_world_to_view(world_position).z;
        let view_direction_normal = normalize(-view_to_world);
        let direction = view_to_world / distance;
        for (var i = 0u; i < view_bindings::lights.n_directional_lights; i += 1u) {
            let light = view_bindings::lights.directional_lights[i];
            let contribution = pow(max(dot(direction, light.direction_to_light), 0.0),
                fog_params.directional_light_exponent) * light.color.rgb * view_bindings::view.exposure;
            var shadow = 1.0;
            if (light.flags & DIRECTIONAL_LIGHT_FLAGS_SHADOWS_ENABLED_BIT) != 0u {
                shadow = fetch_directional_shadow(i, vec4<f32>(world_position, 1.0),
                    view_direction_normal, view_z, frag_coord_xy);
            }
            scattering += contribution * shadow;
        }
    }
    if fog_params.mode == FOG_MODE_LINEAR {
        return linear_fog(fog_params, color, distance, scattering);
    } else if fog_params.mode == FOG_MODE_EXPONENTIAL {
        return exponential_fog(fog_params, color, distance, scattering);
    } else if fog_params.mode == FOG_MODE_EXPONENTIAL_SQUARED {
        return exponential_squared_fog(fog_params, color, distance, scattering);
    } else if fog_params.mode == FOG_MODE_ATMOSPHERIC {
        return atmospheric_fog(fog_params, color, distance, scattering);
    }
    return color;
}
