//! The profile α(u): the special cases of Section 3.2 and the stiff limits of the model.

use core::f64::consts::PI;

use bevy_badf::model::{Profile, exponent};

fn grid(n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |i| PI * i as f64 / n as f64)
}

#[test]
fn lambert_is_clamped_cosine() {
    for u in grid(1000) {
        let want = u.cos().max(0.0);
        assert!((Profile::LAMBERT.eval(u) - want).abs() <= 1e-6, "u = {u}");
    }
}

#[test]
fn half_lambert_is_half_plus_half_cosine() {
    for u in grid(1000) {
        let want = 0.5 + 0.5 * u.cos();
        assert!(
            (Profile::HALF_LAMBERT.eval(u) - want).abs() <= 1e-6,
            "u = {u}"
        );
    }
}

#[test]
fn phong_specular_has_exponent_one_over_sin2_f() {
    for f in [0.05, 0.2, 0.5, 1.0, 1.4, PI / 2.0] {
        let p = Profile::phong(f).unwrap();
        let gamma = 1.0 / (f.sin() * f.sin());
        assert!((p.constants().exponent - gamma).abs() <= 1e-9 * gamma);
        for u in grid(1000) {
            let want = u.cos().max(0.0).powf(gamma);
            assert!((p.eval(u) - want).abs() <= 1e-6, "f = {f}, u = {u}");
        }
    }
}

#[test]
fn cartoon_is_a_hard_step_at_the_offset() {
    for t in [0.0, 0.3, 1.0, PI / 2.0, 2.5, PI] {
        let p = Profile::cartoon(t).unwrap();
        for u in grid(1000) {
            let want = if u <= t { 1.0 } else { 0.0 };
            assert_eq!(p.eval(u), want, "τ = {t}, u = {u}");
        }
        // Exactly at the offset the profile is 1 (ζ clamps u − τ = 0 to the lit side).
        assert_eq!(p.eval(t), 1.0);
    }
}

#[test]
fn ambient_fill_is_one_everywhere() {
    for u in grid(1000) {
        assert_eq!(Profile::FILL.eval(u), 1.0);
    }
}

#[test]
fn profile_is_one_before_offset_and_zero_after_cut_off() {
    let p = Profile::new(0.4, 0.9, 1.7).unwrap();
    for u in grid(2000) {
        let a = p.eval(u);
        assert!((0.0..=1.0).contains(&a));
        if u <= 0.4 {
            assert_eq!(a, 1.0);
        }
        if u >= 1.7 {
            assert_eq!(a, 0.0);
        }
    }
    // Monotonically non-increasing.
    let values: Vec<f64> = grid(2000).map(|u| p.eval(u)).collect();
    assert!(values.windows(2).all(|w| w[1] <= w[0] + 1e-15));
}

#[test]
fn inflection_sits_at_the_fall_off() {
    // η''(F) = 0 (Appendix A): the numerical second derivative changes sign at f.
    for (t, f, c) in [(0.0, 0.6, 1.2), (0.3, 0.8, 2.0), (0.0, 1.0, PI)] {
        let p = Profile::new(t, f, c).unwrap();
        let h = 1e-4;
        let d2 = |u: f64| (p.eval(u + h) - 2.0 * p.eval(u) + p.eval(u - h)) / (h * h);
        assert!(d2(f - 0.01) * d2(f + 0.01) < 0.0, "τ={t} f={f} c={c}");
    }
}

#[test]
fn stiff_limits_are_finite_and_continuous() {
    // Fall-off width → 0 (γ → ∞): values converge to the step, never NaN.
    for eps in [1e-1, 1e-3, 1e-6, 1e-9, 1e-12, 1e-300, 0.0] {
        let p = Profile::new(0.5, 0.5 + eps, 1.5).unwrap();
        for u in grid(500) {
            let a = p.eval(u);
            assert!(a.is_finite() && (0.0..=1.0).contains(&a), "eps={eps} u={u}");
        }
        if eps <= 1e-6 {
            assert!(p.eval(0.52) < 1e-6, "eps={eps}");
        }
    }
    // Cut-off width → 0: a hard step, continuous in the limit away from the step.
    for eps in [1e-3, 1e-9, 1e-15, 0.0] {
        let p = Profile::new(1.0, 1.0 + eps / 2.0, 1.0 + eps).unwrap();
        assert_eq!(p.eval(0.99), 1.0);
        assert_eq!(p.eval(1.0 + 2.0 * eps + 1e-12), 0.0);
        for u in grid(500) {
            assert!(p.eval(u).is_finite());
        }
    }
    // f = c for several c; c = π; τ = π; f = c = π (the 0/0 corner).
    for (t, f, c) in [
        (0.0, 1.0, 1.0),
        (0.0, PI, PI),
        (0.2, PI, PI),
        (PI, PI, PI),
        (0.0, 0.0, PI),
        (0.0, PI - 1e-12, PI),
    ] {
        let p = Profile::new(t, f, c).unwrap();
        let g = p.constants().exponent;
        assert!(g >= 0.5 && !g.is_nan(), "γ({t},{f},{c}) = {g}");
        for u in grid(500).chain([t, f, c]) {
            let a = p.eval(u);
            assert!(
                a.is_finite() && (0.0..=1.0).contains(&a),
                "({t},{f},{c}) u={u}"
            );
        }
    }
    // γ along c = π is continuous into the corner.
    let near = exponent(PI - 1e-6, PI);
    assert!((near - 0.5).abs() < 1e-6, "{near}");
    // u exactly at τ, f and c.
    let p = Profile::new(0.3, 0.7, 1.1).unwrap();
    assert_eq!(p.eval(0.3), 1.0);
    assert!(p.eval(0.7) > 0.0 && p.eval(0.7) < 1.0);
    assert_eq!(p.eval(1.1), 0.0);
    // Continuity around f and c.
    for x in [0.3, 0.7, 1.1] {
        assert!((p.eval(x - 1e-9) - p.eval(x + 1e-9)).abs() < 1e-6);
    }
    // Out-of-domain u is clamped, NaN u gives a defined value.
    assert_eq!(p.eval(-1.0), 1.0);
    assert_eq!(p.eval(10.0), 0.0);
    assert!(p.eval(f64::NAN).is_finite());
}

#[test]
fn small_widths_keep_precision() {
    // 1 − cos c would lose every digit here; the product form does not.
    let w = 1e-5;
    let p = Profile::new(0.0, w / 2.0, w).unwrap();
    let a = p.eval(w / 2.0);
    assert!(a > 0.1 && a < 0.9, "{a}");
}
