// Mirrors src/model/warp.rs: a layer's warp of the spherical parametrization around its
// shading direction d, in the surface's tangent frame carried to d (Warp::warped_angle).
#define_import_path bevy_badf::warp

#import bevy_badf::codes::PI
#import bevy_badf::types::BadfLayer

// The surface's tangent frame: t made orthogonal to the shaded normal n, and the handedness
// w of b = w · n × t (b is found where it is needed: carried to d it is w · d × t_d).
struct TangentFrame {
    t: vec3<f32>,
    w: f32,
    // False for a zero tangent or one along n (model::MIN_TANGENT_SQUARED): drawn unwarped.
    valid: bool,
}

// Mirrors model::tangent_frame, for the shaded unit normal `n` and the interpolated world
// tangent (xyz, handedness w).
fn tangent_frame(n: vec3<f32>, tangent: vec4<f32>) -> TangentFrame {
    let t = tangent.xyz - dot(tangent.xyz, n) * n;
    let len2 = dot(t, t);
    var f: TangentFrame;
    f.valid = len2 >= 1e-12;
    f.t = t * inverseSqrt(max(len2, 1e-30));
    f.w = select(1.0, -1.0, tangent.w < 0.0);
    return f;
}

// Mirrors model::carry: x carried from n to d by the shortest rotation (1 + n·d > 1e-6).
fn carry(n: vec3<f32>, d: vec3<f32>, x: vec3<f32>) -> vec3<f32> {
    let c = dot(n, d);
    let k = cross(n, d);
    return c * x + cross(k, x) + k * (dot(k, x) / (1.0 + c));
}

// Mirrors Warp::warp_point: u' ∈ [0, π] for the light's place q on the map around d.
fn warp_point(layer: BadfLayer, q0: vec2<f32>) -> f32 {
    let q1 = q0 + layer.warp_move.xy;
    let c = layer.warp_move.z;
    let s = layer.warp_move.w;
    let q2 = vec2<f32>(c * q1.x + s * q1.y, c * q1.y - s * q1.x);
    let sgn = select(vec2<f32>(1.0), vec2<f32>(-1.0), q2 < vec2<f32>(0.0));
    let q3 = (q2 - layer.warp_shape.xy * sgn) * layer.warp_shape.zw;
    let round = length(q3);
    let square = max(abs(q3.x), abs(q3.y));
    return clamp(round + (square - round) * layer.warp_square.x, 0.0, PI);
}

// Mirrors Warp::warped_angle: u' for unit d and l, the unit normal n and its frame. The carried
// bitangent is w · d × t_d (the rotation keeps the frame right-handed; at d = −n, where t stays,
// it is −b, the half turn about t, as model::carry gives).
fn warped_angle(layer: BadfLayer, d: vec3<f32>, l: vec3<f32>, n: vec3<f32>, f: TangentFrame) -> f32 {
    var t = f.t;
    if 1.0 + dot(n, d) > 1e-6 {
        t = carry(n, d, f.t);
    }
    let b = f.w * cross(d, t);
    let x = dot(l, t);
    let y = dot(l, b);
    let rho = length(vec2<f32>(x, y));
    let u = atan2(rho, dot(l, d));
    var q = vec2<f32>(u, 0.0);
    if rho > 1e-30 {
        q = vec2<f32>(x, y) * (u / rho);
    }
    return warp_point(layer, q);
}
