// Mirrors src/keys (sphere.rs: O(1) location; weights.rs: smooth step and renormalisation;
// model/axis.rs: a Depth axis' weights, tensor product with the key directions' weights;
// material/keyed_draws.rs: the keyed entries of per-draw sources, a material's or an entity's own
// keys) and src/model/keys.rs (Eq. 9: keyed parameters blended by the weights, per pixel for the
// per-pixel sources).
#define_import_path bevy_badf::keys

#import bevy_badf::codes::{
    KEY_FIELD_COLOR, KEY_FIELD_CONCAVE, KEY_FIELD_LIGHT, KEY_FIELD_PROFILE, KEY_FIELD_SHAPE,
    KEY_SOURCE_VIEW_IN_OBJECT_PER_PIXEL, KEY_SOURCE_VIEW_IN_WORLD_PER_PIXEL, KEYED_BASE,
    KEYED_ENTRY_TEXELS, KEYED_LAYER_TEXELS, KEYED_TEXELS, KEYED_VIEWS, MAX_KEYS, MAX_LAYERS, PI,
}
#import bevy_badf::frame::safe_normalize
#import bevy_pbr::mesh_functions::get_local_from_world
#import bevy_pbr::mesh_view_bindings::view
#import bevy_badf::bindings::{badf_key_weights, badf_keys}
#import bevy_badf::types::{BadfLayer, KeyedEntry}
#import bevy_badf::profile::profile_constants
#import bevy_badf::scene_table::{draw_row, table_texel}
#import bevy_badf::entity_keys_compiled::ENTITY_KEYS_COMPILED

// The key source's code (KEY_SOURCE_*).
fn key_source() -> u32 {
    return badf_keys.source;
}

// This draw's keyed entry for this view (material::keyed_draws: for a source constant over a draw,
// the keyed layers are blended (Eq. 9) once per view × draw on the CPU, from the entity's own
// BadfKeys or its material's keys): the first texel + 1 of its layers (0 when there is none: the
// base values are drawn) and which values of each layer its keys change (the slot's header). The
// entry is the one whose view rotation is this view's, bit for bit: Bevy's view uniform carries no
// view index, and every such source depends on the view only through its rotation. With one view
// (one active 3D camera, the header says), its entry is the only one and is taken without
// comparing. The same for every vertex of a draw (the vertex stage finds it from the draw's row,
// scene_table::draw_row). A pipeline without per-draw keys of its own reads entries only once some
// entity has keys (material::BadfEntityKeysCompiled).
fn keyed_entry(row: vec3<u32>) -> KeyedEntry {
    var none: KeyedEntry;
#ifndef BADF_KEYS_PER_DRAW
#ifndef BADF_KEYS_DEPTH
    if !ENTITY_KEYS_COMPILED {
        return none;
    }
#endif
#endif
    if row.z == 0u {
        return none;
    }
    let slot = KEYED_BASE + (row.z - 1u) * KEYED_TEXELS;
    // (views + 8 × the fields of layers 0–3, of layers 4–7, 8–11, 12–15): 5 bits a layer.
    let header = vec4<u32>(table_texel(slot));
    let views = header.x & 7u;
    var out = KeyedEntry(0u, vec4<u32>(header.x >> 3u, header.yzw));
    if views == 1u {
        out.at = slot + 4u;
        return out;
    }
    let up = view.world_from_view[1].xyz;
    let back = view.world_from_view[2].xyz;
    for (var e = 0u; e < min(views, KEYED_VIEWS); e += 1u) {
        let at = slot + 1u + e * KEYED_ENTRY_TEXELS;
        let b = table_texel(at);
        if b.w == 1.0 && all(b.xyz == back) && all(table_texel(at + 1u).xyz == up) {
            out.at = at + 3u;
            return out;
        }
    }
    return none;
}

// keyed_entry for the draw `instance_index`, in a stage that has not read the draw's row
// (the fragment of a pipeline on Bevy's vertex stage); reads nothing until some entity has
// keys.
fn draw_keyed_entry(instance_index: u32) -> KeyedEntry {
#ifndef BADF_KEYS_PER_DRAW
#ifndef BADF_KEYS_DEPTH
    if !ENTITY_KEYS_COMPILED {
        var none: KeyedEntry;
        return none;
    }
#endif
#endif
    return keyed_entry(draw_row(instance_index));
}

// Layer `i` of the keyed entry `keyed` (keyed_entry), the base layer's values where its keys
// change none (the header's fields) or without an entry.
fn entry_layer(base: BadfLayer, i: u32, keyed: KeyedEntry) -> BadfLayer {
    let fields = (keyed.fields[i / 4u] >> (5u * (i % 4u))) & 31u;
    if keyed.at == 0u || fields == 0u {
        return base;
    }
    let t = keyed.at - 1u + i * KEYED_LAYER_TEXELS;
    var out = base;
    if (fields & KEY_FIELD_LIGHT) != 0u {
        out.light = table_texel(t);
    }
    if (fields & KEY_FIELD_PROFILE) != 0u {
        let p = table_texel(t + 1u);
        out.profile = vec4<f32>(p.xyz, max(p.w, 0.0));
        out.mode.w = select(0u, 1u, p.w < 0.0);
    }
    if (fields & KEY_FIELD_COLOR) != 0u {
        out.color = table_texel(t + 2u);
    }
    if (fields & KEY_FIELD_CONCAVE) != 0u {
        out.concave = table_texel(t + 3u);
    }
    if (fields & KEY_FIELD_SHAPE) != 0u {
        // Keys move the slope and offset; the light limit (z) is the layer's.
        out.shape = vec4<f32>(table_texel(t + 4u).xy, base.shape.zw);
    }
    return out;
}

// ω of a per-pixel source (ViewInWorldPerPixel, ViewInObjectPerPixel) at the view vector v.
fn pixel_key_direction(v: vec3<f32>, instance_index: u32) -> vec3<f32> {
    if key_source() == KEY_SOURCE_VIEW_IN_OBJECT_PER_PIXEL {
        return object_direction(v, instance_index);
    }
    return v;
}

// A world direction in the object's own space.
fn object_direction(d: vec3<f32>, instance_index: u32) -> vec3<f32> {
    let local_from_world = get_local_from_world(instance_index);
    return safe_normalize((local_from_world * vec4<f32>(d, 0.0)).xyz, d);
}

// Value i of the packed weights.
fn weight_value(i: u32) -> f32 {
    let width = textureDimensions(badf_key_weights).x;
    let t = i / 4u;
    let texel = textureLoad(badf_key_weights, vec2<i32>(i32(t % width), i32(t / width)), 0);
    return texel[i % 4u];
}

// The unit icosahedron of sphere.rs: (±1, ±φ, 0) and its cyclic permutations over √(1 + φ²).
const ICO_A: f32 = 0.5257311121191336;
const ICO_B: f32 = 0.8506508083520399;

fn ico_vertex(i: u32) -> vec3<f32> {
    var v = array<vec3<f32>, 12>(
        vec3(-ICO_A, ICO_B, 0.0), vec3(ICO_A, ICO_B, 0.0), vec3(-ICO_A, -ICO_B, 0.0), vec3(ICO_A, -ICO_B, 0.0),
        vec3(0.0, -ICO_A, ICO_B), vec3(0.0, ICO_A, ICO_B), vec3(0.0, -ICO_A, -ICO_B), vec3(0.0, ICO_A, -ICO_B),
        vec3(ICO_B, 0.0, -ICO_A), vec3(ICO_B, 0.0, ICO_A), vec3(-ICO_B, 0.0, -ICO_A), vec3(-ICO_B, 0.0, ICO_A),
    );
    return v[i];
}

fn ico_face(f: u32) -> vec3<u32> {
    var faces = array<vec3<u32>, 20>(
        vec3(0u, 11u, 5u), vec3(0u, 5u, 1u), vec3(0u, 1u, 7u), vec3(0u, 7u, 10u), vec3(0u, 10u, 11u),
        vec3(1u, 5u, 9u), vec3(5u, 11u, 4u), vec3(11u, 10u, 2u), vec3(10u, 7u, 6u), vec3(7u, 1u, 8u),
        vec3(3u, 9u, 4u), vec3(3u, 4u, 2u), vec3(3u, 2u, 6u), vec3(3u, 6u, 8u), vec3(3u, 8u, 9u),
        vec3(4u, 9u, 5u), vec3(2u, 4u, 11u), vec3(6u, 2u, 10u), vec3(8u, 6u, 7u), vec3(9u, 8u, 1u),
    );
    return faces[f];
}

fn grid_vertex(face: u32, i: u32, j: u32, n: u32, per_face: u32) -> u32 {
    return u32(weight_value(4u + face * per_face + i * (n + 1u) - (i * i - i) / 2u + j));
}

// The key weights w_k(ω), k < count: located in O(1), smooth-stepped, renormalised.
fn key_weights_at(omega_in: vec3<f32>) -> array<f32, MAX_KEYS> {
    var w: array<f32, MAX_KEYS>;
    if badf_keys.count == 0u {
        // The weights are not solved yet (the empty table is bound): the base values are drawn.
        return w;
    }
    let omega = safe_normalize(omega_in, vec3<f32>(0.0, 0.0, 1.0));
    let header = textureLoad(badf_key_weights, vec2<i32>(0, 0), 0);
    let n = u32(header.x);
    let k_count = min(u32(header.y), MAX_KEYS);
    let per_face = u32(header.z);
    // The nearest face centre.
    var face = 0u;
    var best = -4.0;
    for (var f = 0u; f < 20u; f += 1u) {
        let t = ico_face(f);
        let d = dot(ico_vertex(t.x) + ico_vertex(t.y) + ico_vertex(t.z), omega);
        if d > best {
            best = d;
            face = f;
        }
    }
    let t = ico_face(face);
    let a = ico_vertex(t.x);
    let b = ico_vertex(t.y);
    let c = ico_vertex(t.z);
    let normal = cross(b - a, c - a);
    let p = omega * (dot(normal, a) / dot(normal, omega));
    let e1 = b - a;
    let e2 = c - a;
    let r = p - a;
    let d11 = dot(e1, e1);
    let d12 = dot(e1, e2);
    let d22 = dot(e2, e2);
    let r1 = dot(r, e1);
    let r2 = dot(r, e2);
    let det = d11 * d22 - d12 * d12;
    let nf = f32(n);
    let x = clamp((d22 * r1 - d12 * r2) / det * nf, 0.0, nf);
    let y = clamp((d11 * r2 - d12 * r1) / det * nf, 0.0, nf - x);
    let i = min(u32(floor(x)), n - 1u);
    let j = min(u32(floor(y)), n - 1u - i);
    let fx = x - f32(i);
    let fy = y - f32(j);
    var v: vec3<u32>;
    var bary: vec3<f32>;
    if fx + fy > 1.0 && i + j + 1u < n {
        v = vec3(grid_vertex(face, i + 1u, j, n, per_face), grid_vertex(face, i + 1u, j + 1u, n, per_face), grid_vertex(face, i, j + 1u, n, per_face));
        bary = vec3(1.0 - fy, fx + fy - 1.0, 1.0 - fx);
    } else {
        let s = max(fx + fy, 1.0);
        v = vec3(grid_vertex(face, i, j, n, per_face), grid_vertex(face, i + 1u, j, n, per_face), grid_vertex(face, i, j + 1u, n, per_face));
        bary = vec3(1.0 - (fx + fy) / s, fx / s, fy / s);
    }
    bary = max(bary, vec3(0.0));
    bary = bary / (bary.x + bary.y + bary.z);
    let base = 4u + 20u * per_face;
    var sum = 0.0;
    for (var k = 0u; k < k_count; k += 1u) {
        let raw = bary.x * weight_value(base + v.x * k_count + k)
            + bary.y * weight_value(base + v.y * k_count + k)
            + bary.z * weight_value(base + v.z * k_count + k);
        let s = clamp(raw, 0.0, 1.0);
        w[k] = s * s * (3.0 - 2.0 * s);
        sum += w[k];
    }
    for (var k = 0u; k < k_count; k += 1u) {
        if sum > 0.0 {
            w[k] = w[k] / sum;
        } else {
            w[k] = 1.0 / f32(k_count);
        }
    }
    return w;
}

#ifdef BADF_KEYS_DEPTH
// The weights w_m(s) of a Depth axis' keys (model::axis_weights): the smooth step between the
// two keys around s, the end key alone outside them.
fn axis_weights(s: f32) -> array<f32, MAX_KEYS> {
    var w: array<f32, MAX_KEYS>;
    let m = min(badf_keys.axis.y, MAX_KEYS);
    if m == 0u {
        return w;
    }
    if s <= badf_keys.axis_at[0].x {
        w[0] = 1.0;
        return w;
    }
    for (var j = 0u; j + 1u < m; j += 1u) {
        let a = badf_keys.axis_at[j / 4u][j % 4u];
        let b = badf_keys.axis_at[(j + 1u) / 4u][(j + 1u) % 4u];
        if s < b {
            let x = clamp((s - a) / (b - a), 0.0, 1.0);
            let t = x * x * (3.0 - 2.0 * x);
            w[j] = 1.0 - t;
            w[j + 1u] = t;
            return w;
        }
    }
    w[m - 1u] = 1.0;
    return w;
}

// The weights of the key table's entries with a Depth axis: w_k(ω) · w_m(s) at entry m·K + k,
// w = 1 without key directions; w_k(ω) looked up here for a per-pixel key source (ω from the view
// vector v), else read from the draw's keyed entry, where material::keyed_draws wrote them once
// per view × draw (none yet: the base values are drawn); s = log(d / near) / log(far / near)
// clamped to [0, 1], d the point's distance from the camera.
fn depth_key_weights(
    v: vec3<f32>,
    position: vec3<f32>,
    instance_index: u32,
    keyed: KeyedEntry,
) -> array<f32, MAX_KEYS> {
    var out: array<f32, MAX_KEYS>;
    if badf_keys.count == 0u {
        // Not solved yet: the base values are drawn.
        return out;
    }
    var wd: array<f32, MAX_KEYS>;
    wd[0] = 1.0;
    let kd = badf_keys.axis.z;
    let per_pixel = badf_keys.source == KEY_SOURCE_VIEW_IN_WORLD_PER_PIXEL
        || badf_keys.source == KEY_SOURCE_VIEW_IN_OBJECT_PER_PIXEL;
    if kd > 0u && per_pixel {
        wd = key_weights_at(pixel_key_direction(v, instance_index));
    } else if kd > 0u {
        if keyed.at == 0u {
            return out;
        }
        let a = table_texel(keyed.at - 1u);
        let b = table_texel(keyed.at);
        wd = array<f32, MAX_KEYS>(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w);
    }
    let d = max(distance(position, view.world_position), 1e-30);
    let range = badf_keys.axis_range;
    let s = clamp(log(d / range.x) * range.z, 0.0, 1.0);
    let wm = axis_weights(s);
    let k_count = max(kd, 1u);
    for (var e = 0u; e < min(badf_keys.count, MAX_KEYS); e += 1u) {
        out[e] = wd[e % k_count] * wm[e / k_count];
    }
    return out;
}
#endif

// The weights as two vec4s (w_0 … w_3, w_4 … w_7), the form the fragment blends with.
fn weights_as_vec4s(w: array<f32, MAX_KEYS>) -> array<vec4<f32>, 2> {
    return array<vec4<f32>, 2>(vec4<f32>(w[0], w[1], w[2], w[3]), vec4<f32>(w[4], w[5], w[6], w[7]));
}

// Layer `i` at the key weights (wa = w_0 … w_3, wb = w_4 … w_7): its keyed values blended
// (Eq. 9) — only the values some key changes (BadfKeyTable::fields; the others are the base
// layer's, which blending equal values gives), over the table's keys — and the profile
// constants derived from the blended (τ, f, c). Every loop bound and branch here is the same
// for the whole draw.
fn keyed_layer(base: BadfLayer, i: u32, wa: vec4<f32>, wb: vec4<f32>) -> BadfLayer {
    if (badf_keys.keyed_layers & (1u << i)) == 0u {
        return base;
    }
    let fields = badf_keys.fields[i / 4u][i % 4u];
    let count = min(badf_keys.count, MAX_KEYS);
    var light = vec4<f32>(0.0);
    var p = vec4<f32>(0.0);
    var color = vec4<f32>(0.0);
    var concave = vec4<f32>(0.0);
    var shape = vec4<f32>(0.0);
    for (var k = 0u; k < count; k += 1u) {
        let w = select(wb[k & 3u], wa[k & 3u], k < 4u);
        let e = k * MAX_LAYERS + i;
        if (fields & KEY_FIELD_LIGHT) != 0u {
            light += w * badf_keys.layers[e].light;
        }
        if (fields & KEY_FIELD_PROFILE) != 0u {
            p += w * badf_keys.layers[e].profile;
        }
        if (fields & KEY_FIELD_COLOR) != 0u {
            color += w * badf_keys.layers[e].color;
        }
        if (fields & KEY_FIELD_CONCAVE) != 0u {
            concave += w * badf_keys.layers[e].concave;
        }
        if (fields & KEY_FIELD_SHAPE) != 0u {
            shape += w * badf_keys.layers[e].shape;
        }
    }
    var out = base;
    if (fields & KEY_FIELD_LIGHT) != 0u {
        out.light = vec4<f32>(safe_normalize(light.xyz, base.light.xyz), 0.0);
    }
    if (fields & KEY_FIELD_COLOR) != 0u {
        out.color = clamp(color, vec4<f32>(0.0), vec4<f32>(1.0));
    }
    if (fields & KEY_FIELD_CONCAVE) != 0u {
        out.concave = clamp(concave, vec4<f32>(0.0), vec4<f32>(1.0));
    }
    if (fields & KEY_FIELD_SHAPE) != 0u {
        out.shape = vec4<f32>(max(shape.x, 0.0), clamp(shape.y, -PI, PI), base.shape.zw);
    }
    if (fields & KEY_FIELD_PROFILE) != 0u {
        let t = clamp(p.x, 0.0, PI);
        let f = clamp(p.y, t, PI);
        let c = clamp(p.z, f, PI);
        let k = profile_constants(t, f, c);
        out.profile = vec4<f32>(k.x, k.y, max(k.z, 0.0), max(k.w, 0.0));
        out.mode.w = select(0u, 1u, k.w < 0.0);
    }
    return out;
}
