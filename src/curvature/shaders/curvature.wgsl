// The curvature pass (mirrors src/curvature/pass.rs): the view-centred mean curvature of
// Vergne et al. 2009, κ = scale · ½ (∂n̄x/∂x + ∂n̄y/∂y), from the normal prepass. n̄ is the
// view-space unit normal, x and y are pixels (y up); the derivatives are the slopes of a
// least-squares plane fitted to each normal component over a (2·RADIUS + 1)² window, leaving
// out the background and neighbours across a depth discontinuity. Each workgroup converts its
// pixels and their apron once into workgroup memory, and every window is read from there.
// With FRAGMENT (devices without compute shaders, crate::curvature::CurvatureSupport) the same
// fit runs in a fragment shader over the camera's viewport, reading each window from the
// prepass directly, and writes κ as the pass's colour target. It binds the depth prepass as an
// unfilterable float texture, not a depth texture: naga's GLSL back end (wgpu's GL) has no
// textureLoad of a depth texture.

#import bevy_render::view::View

struct CurvatureParams {
    origin: vec2<u32>,
    size: vec2<u32>,
    // settings.scale × viewport height (pixels): κ per viewport height.
    scale: f32,
    depth_threshold: f32,
    max_curvature: f32,
}

// Half-width of the least-squares window, pixels (CurvatureSettings::radius).
const RADIUS: i32 = #{RADIUS};

#ifdef MULTISAMPLED
@group(0) @binding(0) var normal_texture: texture_multisampled_2d<f32>;
#ifdef FRAGMENT
@group(0) @binding(1) var depth_texture: texture_multisampled_2d<f32>;
#else
@group(0) @binding(1) var depth_texture: texture_depth_multisampled_2d;
#endif
#else
@group(0) @binding(0) var normal_texture: texture_2d<f32>;
#ifdef FRAGMENT
@group(0) @binding(1) var depth_texture: texture_2d<f32>;
#else
@group(0) @binding(1) var depth_texture: texture_depth_2d;
#endif
#endif
#ifndef FRAGMENT
@group(0) @binding(2) var curvature_out: texture_storage_2d<r32float, write>;
#endif
@group(0) @binding(3) var<uniform> params: CurvatureParams;
@group(0) @binding(4) var<uniform> view: View;
#ifdef AOV
@group(0) @binding(5) var aov_curvature: texture_storage_2d<r32float, write>;
@group(0) @binding(6) var aov_normal: texture_storage_2d<rgba32float, write>;
#endif

// Reverse-Z depth of pixel p (sample 0 with MSAA); 0 on the background.
fn load_depth(p: vec2<i32>) -> f32 {
#ifdef FRAGMENT
    return textureLoad(depth_texture, p, 0).r;
#else
    return textureLoad(depth_texture, p, 0);
#endif
}

// The view-space unit normal at p (the prepass stores the world normal as n/2 + 1/2).
fn load_normal(p: vec2<i32>) -> vec3<f32> {
    let n = textureLoad(normal_texture, p, 0).xyz * 2.0 - 1.0;
    let v = (view.view_from_world * vec4<f32>(n, 0.0)).xyz;
    let len2 = dot(v, v);
    if len2 > 1e-12 {
        return v * inverseSqrt(len2);
    }
    return vec3<f32>(0.0, 0.0, 1.0);
}

// Distance along the view axis of pixel p at reverse-Z depth d (any projection).
fn view_distance(p: vec2<i32>, d: f32) -> f32 {
    let uv = (vec2<f32>(p) + 0.5 - view.viewport.xy) / view.viewport.zw;
    let ndc = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, d, 1.0);
    let v = view.view_from_clip * ndc;
    return abs(v.z / v.w);
}

#ifndef FRAGMENT
// The workgroup's pixels and their RADIUS-wide apron, converted once: (n̄.x, n̄.y, view
// distance, 1) where there is geometry inside the viewport, 0 elsewhere.
const GROUP: i32 = 8;
const TILE: i32 = GROUP + 2 * RADIUS;
var<workgroup> tile: array<vec4<f32>, TILE * TILE>;
#endif

// The pixel's view-space normal and view distance, or 0 off the viewport or on the background.
fn sample(q: vec2<i32>, lo: vec2<i32>, hi: vec2<i32>) -> vec4<f32> {
    if any(q < lo) || any(q > hi) {
        return vec4<f32>(0.0);
    }
    let d = load_depth(q);
    if d <= 0.0 {
        return vec4<f32>(0.0);
    }
    let n = load_normal(q);
    return vec4<f32>(n.x, n.y, view_distance(q, d), 1.0);
}

// Pixel q = p + d of the window around p (tc: p in the workgroup's tile): from the tile, or
// with FRAGMENT from the prepass.
fn window(tc: vec2<i32>, p: vec2<i32>, d: vec2<i32>, lo: vec2<i32>, hi: vec2<i32>) -> vec4<f32> {
#ifdef FRAGMENT
    return sample(p + d, lo, hi);
#else
    return tile[(tc.y + d.y) * TILE + tc.x + d.x];
#endif
}

// κ at pixel p (window centre `centre`): the least-squares fit over its window.
fn fit(tc: vec2<i32>, p: vec2<i32>, centre: vec4<f32>, lo: vec2<i32>, hi: vec2<i32>) -> f32 {
    var kappa = 0.0;
    if centre.w > 0.0 {
        let z0 = centre.z;
        // Sums of the normal equations: 1, x, y, x², xy, y², and n̄x, n̄y times 1, x, y.
        var s = 0.0;
        var sx = 0.0;
        var sy = 0.0;
        var sxx = 0.0;
        var sxy = 0.0;
        var syy = 0.0;
        var nx = vec3<f32>(0.0);
        var ny = vec3<f32>(0.0);
        for (var j = -RADIUS; j <= RADIUS; j += 1) {
            for (var i = -RADIUS; i <= RADIUS; i += 1) {
                let t = window(tc, p, vec2<i32>(i, j), lo, hi);
                if t.w <= 0.0 {
                    continue;
                }
                let dist = f32(max(abs(i), abs(j)));
                if abs(t.z - z0) > params.depth_threshold * z0 * dist {
                    continue;
                }
                // Pixel rows grow downwards; y grows upwards, as in view space.
                let x = f32(i);
                let y = f32(-j);
                s += 1.0;
                sx += x;
                sy += y;
                sxx += x * x;
                sxy += x * y;
                syy += y * y;
                nx += t.x * vec3<f32>(1.0, x, y);
                ny += t.y * vec3<f32>(1.0, x, y);
            }
        }
        // Cramer's rule on [[s, sx, sy], [sx, sxx, sxy], [sy, sxy, syy]] · (a, b, c) = r:
        // ∂n̄x/∂x is b of the n̄x fit, ∂n̄y/∂y is c of the n̄y fit.
        let m0 = sxx * syy - sxy * sxy;
        let det = s * m0 - sx * (sx * syy - sxy * sy) + sy * (sx * sxy - sxx * sy);
        // A window with too few pixels off one line gives no plane: κ = 0 there.
        if det > 1e-3 * s * max(sxx * syy, 1.0) {
            let b = (s * (nx.y * syy - sxy * nx.z) - nx.x * (sx * syy - sxy * sy)
                + sy * (sx * nx.z - nx.y * sy)) / det;
            let c = (s * (sxx * ny.z - ny.y * sxy) - sx * (sx * ny.z - ny.y * sy)
                + ny.x * (sx * sxy - sxx * sy)) / det;
            kappa = clamp(0.5 * (b + c) * params.scale, -params.max_curvature, params.max_curvature);
        }
    }
    return kappa;
}

#ifndef FRAGMENT
@compute @workgroup_size(8, 8, 1)
fn curvature(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(local_invocation_index) local: u32,
    @builtin(workgroup_id) group: vec3<u32>,
) {
    let lo = vec2<i32>(params.origin);
    let hi = lo + vec2<i32>(params.size) - 1;
    // Fill the tile (every invocation takes part, also those past the viewport's edge).
    let corner = lo + vec2<i32>(group.xy) * GROUP - RADIUS;
    for (var k = i32(local); k < TILE * TILE; k += GROUP * GROUP) {
        tile[k] = sample(corner + vec2<i32>(k % TILE, k / TILE), lo, hi);
    }
    workgroupBarrier();
    if id.x >= params.size.x || id.y >= params.size.y {
        return;
    }
    let p = lo + vec2<i32>(id.xy);
    let tc = vec2<i32>(id.xy % vec2<u32>(u32(GROUP))) + RADIUS;
    let centre = tile[tc.y * TILE + tc.x];
    let kappa = fit(tc, p, centre, lo, hi);
    textureStore(curvature_out, p, vec4<f32>(kappa, 0.0, 0.0, 0.0));
#ifdef AOV
    // The full normal (the tile keeps only x and y), for the debug output only.
    var n0 = vec4<f32>(0.0);
    if centre.w > 0.0 {
        n0 = vec4<f32>(load_normal(p), 1.0);
    }
    textureStore(aov_curvature, p, vec4<f32>(kappa, 0.0, 0.0, 0.0));
    textureStore(aov_normal, p, n0);
#endif
}
#endif

#ifdef FRAGMENT
// The pass as a fragment shader over the camera's viewport (a fullscreen triangle).
@fragment
fn curvature_fragment(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let lo = vec2<i32>(params.origin);
    let hi = lo + vec2<i32>(params.size) - 1;
    let p = vec2<i32>(floor(position.xy));
    let kappa = fit(vec2<i32>(0), p, sample(p, lo, hi), lo, hi);
    return vec4<f32>(kappa, 0.0, 0.0, 0.0);
}
#endif
