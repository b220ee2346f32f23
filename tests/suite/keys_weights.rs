//! Biharmonic key weights on the sphere: exact at the keys, a partition of unity in [0, 1],
//! smooth, symmetric, convergent, with clear errors for bad key sets.

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy_badf::keys::*;
use bevy_badf::model::{
    BadfError, DEFAULT_KEY_LEVEL, ErrorKind, KEY_RESOLUTION, MAX_KEY_LEVEL, MAX_KEYS,
};

/// The validation problem of a key error, or a panic for a solver failure.
fn kind(err: KeyError) -> ErrorKind {
    match err {
        KeyError::Invalid(BadfError { kind, .. }) => kind,
        other => panic!("not a validation error: {other}"),
    }
}

fn dir(lon_deg: f64, lat_deg: f64) -> DVec3 {
    let (lon, lat) = (lon_deg.to_radians(), lat_deg.to_radians());
    DVec3::new(lat.cos() * lon.sin(), lat.sin(), lat.cos() * lon.cos())
}

/// Directions on a lon/lat grid (`n` × `n/2`).
fn grid(n: usize) -> Vec<DVec3> {
    let mut out = Vec::new();
    for j in 0..n / 2 {
        for i in 0..n {
            let lon = -180.0 + (i as f64 + 0.5) * 360.0 / n as f64;
            let lat = 90.0 - (j as f64 + 0.5) * 180.0 / (n / 2) as f64;
            out.push(dir(lon, lat));
        }
    }
    out
}

/// Keys off the vertices (generic directions), including one near a face edge.
fn keys() -> Vec<DVec3> {
    vec![
        dir(10.0, 20.0),
        dir(-100.0, 5.0),
        dir(150.0, -40.0),
        dir(60.0, 70.0),
        dir(-30.0, -60.0),
    ]
}

#[test]
fn edge_angle_table_matches_the_spheres() {
    for level in 0..=6 {
        let s = KeySphere::new(level);
        assert!((s.max_edge_angle() - KEY_RESOLUTION[level as usize]).abs() < 1e-12);
    }
}

#[test]
fn location_is_o1_and_correct() {
    let sphere = KeySphere::new(4);
    assert_eq!(sphere.vertices.len(), 10 * 16 * 16 + 2);
    assert_eq!(sphere.triangles.len(), 20 * 16 * 16);
    for d in grid(200) {
        let loc = sphere.locate(d);
        assert_eq!(sphere.triangles[loc.triangle], loc.vertices);
        assert!(loc.bary.iter().all(|b| (0.0..=1.0).contains(b)));
        assert!((loc.bary.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        // d is inside the spherical triangle: on the inner side of its three great circles.
        let v = loc.vertices.map(|i| sphere.vertex(i));
        for k in 0..3 {
            let side = v[k].cross(v[(k + 1) % 3]).dot(d);
            assert!(
                side >= -1e-12,
                "{d} outside triangle {} ({side})",
                loc.triangle
            );
        }
    }
    // At a vertex, the weight of that vertex is 1.
    for (i, v) in sphere.vertices.iter().enumerate().step_by(37) {
        let loc = sphere.locate(*v);
        let b = loc
            .vertices
            .iter()
            .position(|&x| x as usize == i)
            .map(|k| loc.bary[k]);
        assert!(
            b.is_some_and(|b| (b - 1.0).abs() < 1e-9),
            "vertex {i}: {loc:?}"
        );
    }
}

#[test]
fn exact_at_keys_partition_of_unity_in_unit_range() {
    let keys = keys();
    let w = KeyWeights::new(&keys, 5).unwrap();
    for (k, key) in keys.iter().enumerate() {
        for (j, x) in w.eval(*key).iter().enumerate() {
            let want = if j == k { 1.0 } else { 0.0 };
            assert!((x - want).abs() <= 1e-5, "key {k}, weight {j}: {x}");
        }
        for (j, x) in w.eval_raw(*key).iter().enumerate() {
            let want = if j == k { 1.0 } else { 0.0 };
            assert!((x - want).abs() <= 1e-5, "raw key {k}, weight {j}: {x}");
        }
    }
    for d in grid(256) {
        let s = w.eval(d);
        assert!((s.iter().sum::<f64>() - 1.0).abs() <= 1e-5);
        assert!(s.iter().all(|x| (0.0..=1.0).contains(x)));
        let r = w.eval_raw(d);
        assert!(
            (r.iter().sum::<f64>() - 1.0).abs() <= 1e-5,
            "raw sum {}",
            r.iter().sum::<f64>()
        );
    }
}

#[test]
fn weights_are_smooth() {
    // Second differences along great circles through and between the keys, step 0.25°:
    // bounded, i.e. the weights have no kinks beyond the triangles' gentle creases.
    let keys = keys();
    let w = KeyWeights::new(&keys, DEFAULT_KEY_LEVEL).unwrap();
    let h = 0.25f64.to_radians();
    let mut worst = 0.0f64;
    for (a, b) in [(0, 1), (1, 2), (2, 3), (3, 4), (4, 0), (0, 2)] {
        let axis = keys[a].cross(keys[b]).normalize();
        let start = keys[a];
        for step in 1..(2.0 * PI / h) as usize {
            let at = |t: f64| bevy::math::DQuat::from_axis_angle(axis, t) * start;
            let t = step as f64 * h;
            let (w0, w1, w2) = (w.eval(at(t - h)), w.eval(at(t)), w.eval(at(t + h)));
            for k in 0..keys.len() {
                worst = worst.max((w0[k] - 2.0 * w1[k] + w2[k]).abs() / (h * h));
            }
        }
    }
    println!("max |second difference| / h² = {worst:.2}");
    assert!(worst < 60.0, "weights are not smooth: {worst}");
}

#[test]
fn symmetric_key_sets_give_symmetric_weights() {
    // Antipodal keys ±X: w₁(x, y, z) = w₂(−x, y, z), and both are ½ on the plane x = 0.
    let w = KeyWeights::new(&[DVec3::X, -DVec3::X], 5).unwrap();
    for d in grid(90) {
        let m = DVec3::new(-d.x, d.y, d.z);
        let (a, b) = (w.eval(d), w.eval(m));
        assert!((a[0] - b[1]).abs() < 1e-9 && (a[1] - b[0]).abs() < 1e-9);
    }
    for lat in [-60.0, 0.0, 45.0] {
        let d = DVec3::new(
            0.0,
            f64::sin(f64::to_radians(lat)),
            f64::cos(f64::to_radians(lat)),
        );
        assert!((w.eval(d)[0] - 0.5).abs() < 1e-9);
    }
    // Four keys symmetric under x → −x and z → −z.
    let keys = [
        dir(30.0, 20.0),
        dir(-30.0, 20.0),
        dir(150.0, 20.0),
        dir(-150.0, 20.0),
    ];
    let w = KeyWeights::new(&keys, 5).unwrap();
    for d in grid(60) {
        let a = w.eval(d);
        let b = w.eval(DVec3::new(-d.x, d.y, d.z));
        for (i, j) in [(0, 1), (1, 0), (2, 3), (3, 2)] {
            assert!((a[i] - b[j]).abs() < 1e-8, "{d}: {a:?} vs {b:?}");
        }
    }
}

#[test]
fn weights_converge_as_the_sphere_is_refined() {
    let keys = keys();
    let probes = grid(48);
    let reference = KeyWeights::new(&keys, 7).unwrap();
    let want: Vec<Vec<f64>> = probes.iter().map(|d| reference.eval_raw(*d)).collect();
    let mut errors = Vec::new();
    for level in 3..=6 {
        let w = KeyWeights::new(&keys, level).unwrap();
        let err = probes
            .iter()
            .zip(&want)
            .flat_map(|(d, r)| {
                w.eval_raw(*d)
                    .into_iter()
                    .zip(r.clone())
                    .map(|(a, b)| (a - b).abs())
            })
            .fold(0.0, f64::max);
        errors.push(err);
    }
    println!("max error against level 7, levels 3..=6: {errors:?}");
    assert!(errors.windows(2).all(|e| e[1] < e[0]), "{errors:?}");
    assert!(errors[3] < 0.02, "{errors:?}");
}

#[test]
fn edge_cases_have_clear_errors_or_documented_behaviour() {
    // K = 1: constant 1.
    let w = KeyWeights::new(&[DVec3::Y], 4).unwrap();
    for d in grid(20) {
        assert_eq!(w.eval(d), vec![1.0]);
    }
    // Two antipodal keys work.
    assert!(KeyWeights::new(&[DVec3::Z, -DVec3::Z], 4).is_ok());
    // Identical or too close keys name both.
    let err = KeyWeights::new(&[DVec3::X, DVec3::Y, DVec3::X * 2.0], 5).unwrap_err();
    assert!(err.to_string().contains("keys[0] and keys[2]"), "{err}");
    assert!(err.to_string().starts_with("keys[2].direction: "), "{err}");
    assert!(
        matches!(kind(err), ErrorKind::KeysTooClose { a: 0, b: 2, .. }),
        "keys 0 and 2"
    );
    let err = KeyWeights::new(&[DVec3::X, dir(90.0, 0.5)], 5).unwrap_err();
    assert!(matches!(kind(err), ErrorKind::KeysTooClose { .. }));
    // A zero or non-finite direction.
    let err = KeyWeights::new(&[DVec3::X, DVec3::ZERO], 4).unwrap_err();
    assert_eq!(
        err.to_string(),
        "keys[1].direction: (0, 0, 0) has zero length; a direction must be a non-zero vector"
    );
    assert!(KeyWeights::new(&[DVec3::new(f64::NAN, 0.0, 1.0)], 4).is_err());
    // Non-unit directions are normalized.
    let w = KeyWeights::new(&[DVec3::X * 3.0, -DVec3::X * 0.1], 4).unwrap();
    assert!((w.eval(DVec3::X)[0] - 1.0).abs() < 1e-9);
    // Too many keys, bad level, none.
    let many: Vec<DVec3> = (0..MAX_KEYS + 1)
        .map(|i| dir(i as f64 * 40.0 - 170.0, 0.0))
        .collect();
    assert!(matches!(
        kind(KeyWeights::new(&many, 4).unwrap_err()),
        ErrorKind::TooMany {
            count: 9,
            max: 8,
            ..
        }
    ));
    let err = KeyWeights::new(&[DVec3::X], MAX_KEY_LEVEL + 1).unwrap_err();
    assert_eq!(
        err.to_string(),
        "level: 9 is out of range (allowed: 0 ..= 8)"
    );
    assert_eq!(
        kind(KeyWeights::new(&[], 4).unwrap_err()),
        ErrorKind::NoKeys
    );
}
