// Mirrors src/model/profile.rs (via material::eval_prepared): the profile α(u) of Eq. 5 from the
// per-layer constants computed on the CPU (offset τ, cut-off width C, 1/sin²(C/2), γ).
#define_import_path bevy_badf::profile

#import bevy_badf::codes::{MAX_EXPONENT, PI, STEP_WIDTH}

// α(u) ∈ [0, 1]; u is clamped to [0, π], the profile's domain (a shape warp can move it out).
// `p` = (τ, C, 1/sin²(C/2), γ); `step` ≠ 0 for the hard-step limit (C or the fall-off width
// below STEP_WIDTH).
fn profile(u: f32, p: vec4<f32>, step: u32) -> f32 {
    let x = clamp(u, 0.0, PI) - p.x;
    if x <= 0.0 {
        return 1.0;
    }
    if x >= p.y || step != 0u {
        return 0.0;
    }
    // β + (1 − β) cos x, in product form: exact for small widths.
    let base = sin((p.y + x) * 0.5) * sin((p.y - x) * 0.5) * p.z;
    if base <= 0.0 {
        return 0.0;
    }
    // base ∈ (0, 1] and γ ≤ 1e30, so the product is finite: no ∞ · 0.
    return exp2(p.w * log2(min(base, 1.0)));
}

// The per-layer constants (τ, C, 1/sin²(C/2), γ) and the step flag from offset, fall-off and
// cut-off (rad, 0 ≤ τ ≤ f ≤ c ≤ π): what material::prepare computes on the CPU, here for keyed
// layers whose (τ, f, c) are blended per draw (Eq. 9 blends the parameters, not β and γ).
fn profile_constants(t: f32, f: f32, c: f32) -> vec4<f32> {
    let cut = clamp(c - t, 0.0, PI);
    let fall = clamp(f - t, 0.0, cut);
    if cut < STEP_WIDTH || fall < STEP_WIDTH {
        return vec4<f32>(t, cut, 0.0, -1.0);
    }
    let h = sin(cut * 0.5);
    var gamma: f32;
    if PI - fall < STEP_WIDTH {
        // F = C = π: the limit along c = π, 1/(2 sin²(F/2)).
        let s = sin(fall * 0.5);
        gamma = 1.0 / (2.0 * s * s);
    } else {
        let a = sin((cut - fall) * 0.5);
        let b = sin((cut + fall) * 0.5);
        let s = sin(fall);
        gamma = (a * a + b * b) / (s * s);
    }
    return vec4<f32>(t, cut, 1.0 / (h * h), min(gamma, MAX_EXPONENT));
}
