// Mirrors src/model/profile.rs (via model::eval_prepared): the profile α(u) of Eq. 5 from the
// per-layer constants computed on the CPU (offset τ, cut-off width C, 1/sin²(C/2), γ).
#define_import_path bevy_badf::profile

// α(u) ∈ [0, 1] for u ∈ [0, π]. `p` = (τ, C, 1/sin²(C/2), γ); `step` ≠ 0 for the hard-step
// limit (C or the fall-off width below STEP_WIDTH).
fn profile(u: f32, p: vec4<f32>, step: u32) -> f32 {
    let x = u - p.x;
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
