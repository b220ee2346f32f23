//! The warp of a layer's parametrization (model::Warp): what each step does to u, its limits
//! (zero scale, full split, a quarter and a half turn, the grazing view, a degenerate tangent),
//! its f32 mirror's precision against the f64 reference, and validation.

use core::f64::consts::{FRAC_PI_2, PI};

use bevy::math::{DQuat, DVec2, DVec3, DVec4};
use bevy_badf::material::{BadfMaterial, warped_angle as warped_angle_f32};
use bevy_badf::model::*;

/// A small deterministic generator of unit vectors and numbers.
struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn dir(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 - 1.0;
            if (0.01..1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }
}

/// A unit normal, a unit tangent frame at it, and a light: random, `count` of them.
fn points(count: usize) -> Vec<(DVec3, (DVec3, DVec3), DVec3)> {
    let mut r = Lcg(7);
    (0..count)
        .map(|_| {
            let n = r.dir();
            let frame = tangent_frame(n, r.dir().extend(-1.0)).expect("not along n");
            (n, frame, r.dir())
        })
        .collect()
}

fn warp(f: impl FnOnce(&mut Warp)) -> Warp {
    let mut w = Warp::IDENTITY;
    f(&mut w);
    w
}

#[test]
fn the_identity_warp_is_the_unwarped_parameter() {
    let pts = points(2000);
    let mut worst: f64 = 0.0;
    for (n, frame, l) in &pts {
        let u = angle_between(*n, *l);
        worst = worst.max((Warp::IDENTITY.warped_angle(*n, *l, *n, *frame) - u).abs());
    }
    assert_eq!(pts.len(), 2000);
    assert!(worst < 1e-12, "identity warp moves u by {worst:e} rad");
}

#[test]
fn each_step_moves_the_shape_as_documented() {
    // A diffuse layer lit from +Z, on the point of normal n turned by a from +Z along the
    // tangent t = +X (b = n × t: +Y at the top of the sphere's front).
    let at = |a: DVec2| {
        let n = DQuat::from_rotation_y(a.x) * DQuat::from_rotation_x(-a.y) * DVec3::Z;
        let frame = tangent_frame(n, DVec4::new(1.0, 0.0, 0.0, 1.0)).unwrap();
        (n, frame)
    };
    let u = |w: &Warp, a: DVec2| {
        let (n, frame) = at(a);
        w.warped_angle(n, DVec3::Z, n, frame)
    };
    // Translation: the centre (u' = 0) is where d is turned by it along t.
    let moved = warp(|w| w.translation = DVec2::new(0.3, 0.0));
    assert!(u(&moved, DVec2::new(0.3, 0.0)) < 1e-9);
    assert!((u(&moved, DVec2::ZERO) - 0.3).abs() < 1e-9);
    // Scale: 2 along t halves the shape along t: u' = 2u there, u along b.
    let squeezed = warp(|w| w.scale = DVec2::new(2.0, 1.0));
    assert!((u(&squeezed, DVec2::new(0.2, 0.0)) - 0.4).abs() < 1e-9);
    assert!((u(&squeezed, DVec2::new(0.0, 0.2)) - 0.2).abs() < 1e-9);
    // Split along t: two centres at ±s, the edge between them at s from each.
    let split = warp(|w| w.split = DVec2::new(0.25, 0.0));
    assert!(u(&split, DVec2::new(0.25, 0.0)) < 1e-9);
    assert!(u(&split, DVec2::new(-0.25, 0.0)) < 1e-9);
    assert!((u(&split, DVec2::new(1e-9, 0.0)) - 0.25).abs() < 1e-6);
    // Squareness 1: the isocurve u' = r is a square of half-width r, the diagonal included.
    let square = warp(|w| w.squareness = 1.0);
    // (The point turned by 0.2 about Y, then X sits within 0.01 rad of q = (0.2, 0.2); round,
    // it would be at 0.28.)
    let diagonal = u(&square, DVec2::new(0.2, 0.2));
    assert!((diagonal - 0.2).abs() < 0.01, "{diagonal}");
    assert!((u(&Warp::IDENTITY, DVec2::new(0.2, 0.2)) - 0.2 * 2f64.sqrt()).abs() < 0.01);
    assert!((u(&square, DVec2::new(0.2, 0.0)) - 0.2).abs() < 1e-9);
}

#[test]
fn the_limits_are_defined_and_as_documented() {
    let pts = points(2000);
    let zero = warp(|w| w.scale = DVec2::ZERO);
    let band = warp(|w| w.scale = DVec2::new(0.0, 1.0));
    let quarter_band = warp(|w| {
        w.rotation = FRAC_PI_2;
        w.scale = DVec2::new(1.0, 0.0);
    });
    let half_turn = warp(|w| {
        w.rotation = PI;
        w.scale = DVec2::new(0.3, 2.0);
        w.split = DVec2::new(0.2, 0.1);
        w.squareness = 0.6;
    });
    let no_turn = warp(|w| {
        w.scale = DVec2::new(0.3, 2.0);
        w.split = DVec2::new(0.2, 0.1);
        w.squareness = 0.6;
    });
    let full_split = warp(|w| w.split = DVec2::new(PI, PI));
    let extreme = warp(|w| {
        w.translation = DVec2::new(PI, -PI);
        w.scale = DVec2::splat(MAX_WARP_SCALE);
        w.squareness = 1.0;
    });
    for (n, frame, l) in &pts {
        let at = |w: &Warp| w.warped_angle(*n, *l, *n, *frame);
        // Zero scale on both axes: u' = 0 everywhere (the profile's value at its offset).
        assert_eq!(at(&zero), 0.0);
        // Zero scale along t: a band along t, u' = |q_y| (≤ u).
        let (x, y, z) = (l.dot(frame.0), l.dot(frame.1), l.dot(*n));
        let u = x.hypot(y).atan2(z);
        let qy = if x.hypot(y) > 0.0 {
            y * u / x.hypot(y)
        } else {
            0.0
        };
        assert!((at(&band) - qy.abs()).abs() < 1e-9);
        // A quarter turn swaps t and b; a half turn changes nothing.
        assert!((at(&quarter_band) - at(&band)).abs() < 1e-9);
        assert!((at(&half_turn) - at(&no_turn)).abs() < 1e-9);
        for w in [&full_split, &extreme] {
            let v = at(w);
            assert!((0.0..=PI).contains(&v), "{v}");
        }
    }
    // The full split moves both halves to the far side: u' = π − |q| on the axis, so the
    // point facing the light is at the layer's far end.
    let n = DVec3::Z;
    let frame = (DVec3::X, DVec3::Y);
    let far = warp(|w| w.split = DVec2::new(PI, 0.0));
    assert!((far.warped_angle(n, n, n, frame) - PI).abs() < 1e-12);
}

#[test]
fn the_grazing_view_and_a_degenerate_tangent_stay_defined() {
    let w = warp(|w| {
        w.rotation = 0.7;
        w.scale = DVec2::new(0.0, 3.0);
        w.split = DVec2::new(0.3, 0.0);
        w.squareness = 0.5;
    });
    let n = DVec3::Z;
    let frame = (DVec3::X, DVec3::Y);
    let mut checked = 0;
    for k in 0..=1000 {
        // The view from the normal down to the surface's plane, and just past it.
        let a = FRAC_PI_2 * 1.001 * f64::from(k) / 1000.0;
        let v = DVec3::new(a.sin(), 0.2 * a.cos(), a.cos()).normalize();
        let r = 2.0 * n.dot(v) * n - v;
        for l in [DVec3::Z, DVec3::X, DVec3::new(0.3, -0.5, 0.8).normalize()] {
            let u = w.warped_angle(r, l, n, frame);
            assert!((0.0..=PI).contains(&u), "u' = {u} at view angle {a}");
            checked += 1;
        }
    }
    // d = −n (the reflected view into the surface): the half turn about t.
    let u = w.warped_angle(-n, DVec3::X, n, frame);
    assert!((0.0..=PI).contains(&u));
    assert_eq!(checked, 3003);
    // A tangent along the normal, a zero one or NaN: no frame (the layer is drawn unwarped).
    assert!(tangent_frame(n, DVec4::new(0.0, 0.0, 2.0, 1.0)).is_none());
    assert!(tangent_frame(n, DVec4::ZERO).is_none());
    assert!(tangent_frame(n, DVec4::splat(f64::NAN)).is_none());
    // The reference draws such a point unwarped.
    let layer = Layer::new(
        DVec3::Z,
        ShadingType::Diffuse,
        Profile::LAMBERT,
        Rgba::WHITE,
        Blend::Add,
    )
    .unwrap();
    let plain = Badf::new(Rgba::BLACK, vec![layer.clone()]).unwrap();
    let warped = Badf::new(Rgba::BLACK, vec![layer.with_warp(w)]).unwrap();
    let nt = DVec3::new(0.3, 0.1, 0.9);
    let p = SurfacePoint::new(nt, DVec3::Z).with_tangent(nt.extend(1.0));
    let ctx = EvalContext::default();
    assert_eq!(
        warped.eval_point(&p, &ctx, &LitPoint::default()),
        plain.eval_point(&p, &ctx, &LitPoint::default())
    );
}

/// The shader's f32 arithmetic (material::warped_angle mirrors warp.wgsl) against the f64
/// reference over random points and every limit, diffuse and specular (grazing included).
#[test]
fn the_f32_warp_follows_the_f64_reference() {
    let warps = [
        Warp::IDENTITY,
        warp(|w| w.squareness = 1.0),
        warp(|w| w.scale = DVec2::new(0.0, 4.0)),
        warp(|w| w.scale = DVec2::ZERO),
        warp(|w| w.scale = DVec2::splat(MAX_WARP_SCALE)),
        warp(|w| {
            w.translation = DVec2::new(0.4, -0.2);
            w.rotation = FRAC_PI_2;
            w.split = DVec2::new(0.2, 0.0);
            w.scale = DVec2::new(1.5, 0.6);
            w.squareness = 0.4;
        }),
        warp(|w| w.split = DVec2::new(PI, PI)),
        warp(|w| w.translation = DVec2::new(PI, -PI)),
    ];
    let mut r = Lcg(11);
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    for w in &warps {
        let layer = Layer::fill(Rgba::WHITE).with_warp(*w);
        let m = BadfMaterial::new(Badf::new(Rgba::BLACK, vec![layer]).unwrap()).unwrap();
        let prepared = bevy_badf::material::prepare(&m.badf, &m.frame);
        let gpu = &prepared.layers[0];
        for _ in 0..3000 {
            let n = r.dir();
            let tangent = r.dir().extend(if r.unit() < 0.5 { -1.0 } else { 1.0 });
            let Some(frame) = tangent_frame(n, tangent) else {
                continue;
            };
            let l = r.dir();
            let v = r.dir();
            let v = if v.dot(n) < 0.0 { -v } else { v };
            for d in [n, 2.0 * n.dot(v) * n - v] {
                let want = w.warped_angle(d, l, n, frame);
                let f = |x: DVec3| x.as_vec3();
                let got = warped_angle_f32(gpu, f(d), f(l), f(n), tangent.as_vec4())
                    .expect("a warped layer with a tangent");
                // Where a split's edge (u' jumps) is within f32 rounding of the point, either
                // side is right: compare where the reference is continuous within 1e-5 rad.
                let spread = [
                    DVec3::X,
                    DVec3::Y,
                    DVec3::Z,
                    -DVec3::X,
                    -DVec3::Y,
                    -DVec3::Z,
                ]
                .map(|e| (w.warped_angle(d, (l + 1e-5 * e).normalize(), n, frame) - want).abs())
                .into_iter()
                .fold(0.0, f64::max);
                if spread < 1e-2 {
                    worst = worst.max((f64::from(got) - want).abs());
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 40_000, "compared {compared}");
    println!("warp f32 vs f64: {compared} points, max |Δu'| = {worst:.2e} rad");
    assert!(worst < 2e-4, "f32 warp off by {worst:e} rad");
}

#[test]
fn bad_warp_parameters_are_named_with_their_range() {
    let layer = |w: Warp| {
        Badf::new(Rgba::BLACK, vec![Layer::fill(Rgba::WHITE).with_warp(w)])
            .unwrap_err()
            .to_string()
    };
    let e = layer(warp(|w| w.scale = DVec2::new(1.0, 101.0)));
    assert!(e.contains("layers[0].warp.scale.y: 101"), "{e}");
    assert!(e.contains("100"), "{e}");
    let e = layer(warp(|w| w.split.x = -0.1));
    assert!(e.contains("layers[0].warp.split.x"), "{e}");
    let e = layer(warp(|w| w.rotation = f64::NAN));
    assert!(
        e.contains("layers[0].warp.rotation: NaN is not a finite number"),
        "{e}"
    );
    let e = layer(warp(|w| w.squareness = 1.5));
    assert!(
        e.contains("layers[0].warp.squareness: 1.5 is out of range"),
        "{e}"
    );
    let e = layer(warp(|w| w.translation.x = 4.0));
    assert!(e.contains("layers[0].warp.translation.x"), "{e}");
}
