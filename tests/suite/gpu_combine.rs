//! How the lights of a per-light layer combine (`LightCombine`: Sum, Max, Dominant) and the
//! per-layer limit on a light's illuminance (`SceneLight::max_intensity`), on the GPU against
//! the f64 reference, with two overlapping point lights and a spot light.

use crate::common;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::headless::{SheetLights, SwatchSheet};
use bevy_badf::model::*;
use common::lights::{app, check, linear, lit_layer, one_layer, sun_light};

/// A per-light layer of `blend` and `profile` over the point lights (all lights with `all`),
/// combined by `combine`.
fn combined(combine: LightCombine, blend: Blend, profile: Profile, intensity: bool) -> Layer {
    let mut layer = lit_layer(LightSource::PointLights, profile, true, intensity);
    layer.blend = blend;
    layer.scene.combine = combine;
    layer
}

/// What the sheet's lights are: two point lights that overlap over every swatch (a warm one
/// above left, a cool one right), a spot light down onto the last swatches and a sun.
struct Rig {
    points: [(Vec3, Color, f32); 2],
    spot: (Vec3, Vec3, Color),
    sun: (Quat, Color, f32),
}

impl Rig {
    fn spawn(&self, world: &mut World) {
        for (pos, color, lm) in self.points {
            world.spawn((
                PointLight {
                    color,
                    intensity: lm,
                    range: 30.0,
                    ..default()
                },
                Transform::from_translation(pos),
            ));
        }
        let (at, dir, color) = self.spot;
        world.spawn((
            SpotLight {
                color,
                intensity: 3_000_000.0,
                range: 30.0,
                inner_angle: 0.3,
                outer_angle: 0.6,
                ..default()
            },
            Transform::from_translation(at).looking_to(dir, Vec3::Y),
        ));
        let (rotation, color, lux) = self.sun;
        world.spawn((
            DirectionalLight {
                color,
                illuminance: lux,
                ..default()
            },
            Transform::from_rotation(rotation),
        ));
    }

    fn model(&self) -> SheetLights {
        let (at, dir, color) = self.spot;
        SheetLights {
            points: self
                .points
                .iter()
                .map(|&(pos, color, lm)| ModelLight {
                    kind: LightKind::Point {
                        position: pos.as_dvec3(),
                        range: 30.0,
                    },
                    color: linear(color),
                    intensity: f64::from(lm),
                })
                .collect(),
            spots: vec![ModelLight {
                kind: LightKind::Spot {
                    position: at.as_dvec3(),
                    direction: dir.as_dvec3(),
                    range: 30.0,
                    inner_angle: 0.3,
                    outer_angle: 0.6,
                },
                color: linear(color),
                intensity: 3_000_000.0,
            }],
            sun: Some(sun_light(self.sun.0, self.sun.1, self.sun.2)),
            ..default()
        }
    }
}

/// Sum, Max and Dominant over two overlapping point lights (and a spot light for `AllLights`),
/// with `Alpha`, `Add` and `Multiply` layers, with and without intensity, and an illuminance
/// limit on a per-light layer and on a sun-bound one: every pixel equals the reference, and
/// the modes differ from each other where it shows (so a shader that ignored the mode fails).
/// Pixels on a Dominant layer's seam (where two lights give the same E to 1 part in 10³, the
/// f32 position deciding which wins) are left out and counted.
#[test]
fn per_light_layers_combine_by_sum_max_or_the_dominant_light() {
    let band = Profile::new(0.0, 0.5, 1.3).unwrap();
    let wide = Profile::new(0.0, 2.9, 3.1).unwrap();
    let dark = Rgba::rgb(0.85, 0.8, 0.75);
    let mut limited = combined(LightCombine::Sum, Blend::Add, Profile::HALF_LAMBERT, true);
    limited.scene.max_intensity = Some(2_500.0);
    let mut sun = lit_layer(LightSource::Sun, Profile::HALF_LAMBERT, true, true);
    sun.scene.max_intensity = Some(4_000.0);
    let mut all_dominant = combined(LightCombine::Dominant, Blend::Alpha, band, false);
    all_dominant.scene.source = LightSource::AllLights;
    // Swatches 4 and 5 (the middle row's centre and right: a 3 × 3 sheet) are Dominant: the
    // point lights' seam crosses both, and the spot light wins the middle of 5.
    let badfs = vec![
        one_layer(combined(
            LightCombine::Sum,
            Blend::Add,
            Profile::HALF_LAMBERT,
            true,
        )),
        one_layer(combined(
            LightCombine::Max,
            Blend::Add,
            Profile::HALF_LAMBERT,
            true,
        )),
        one_layer(combined(LightCombine::Max, Blend::Alpha, band, true)),
        Badf::new(
            dark,
            vec![combined(LightCombine::Max, Blend::Multiply, wide, false)],
        )
        .unwrap(),
        one_layer(combined(
            LightCombine::Dominant,
            Blend::Alpha,
            Profile::HALF_LAMBERT,
            true,
        )),
        one_layer(all_dominant),
        Badf::new(
            dark,
            vec![combined(LightCombine::Sum, Blend::Multiply, wide, false)],
        )
        .unwrap(),
        one_layer(limited),
        one_layer(sun),
    ];
    let sheet = SwatchSheet::for_count(badfs.len(), 48);
    assert_eq!((sheet.cols, sheet.rows), (3, 3));
    let rig = Rig {
        points: [
            (
                Vec3::new(1.0, 1.6, 2.5),
                Color::srgb(1.0, 0.6, 0.3),
                800_000.0,
            ),
            (
                Vec3::new(1.0, -1.6, 2.5),
                Color::srgb(0.3, 0.6, 1.0),
                850_000.0,
            ),
        ],
        spot: (
            Vec3::new(2.0, 0.0, 5.0),
            Vec3::NEG_Z,
            Color::srgb(0.9, 1.0, 0.6),
        ),
        sun: (
            Quat::from_euler(EulerRot::YXZ, -0.4, 0.5, 0.0),
            Color::srgb(1.0, 0.95, 0.9),
            10_000.0,
        ),
    };
    let mut app = app();
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
    rig.spawn(app.world_mut());
    let lights = rig.model();

    // The Dominant swatches (4: point lights; 5: all lights): at each pixel, which light gives
    // the most illuminance, and whether the next one is within 1 part in 10³ (the seam).
    let dominant = [4u32, 5];
    let winner = |px: u32, py: u32| -> Option<(u32, usize, bool)> {
        let (i, n) = sheet.normal_at(px, py, 0.95)?;
        if !dominant.contains(&i) {
            return None;
        }
        let lit = lights.at(sheet.center(i).as_dvec2().extend(0.0) + n);
        let spots = if i == 4 { &[][..] } else { &lit.spots[..] };
        let mut e: Vec<(f64, usize)> = lit
            .points
            .iter()
            .chain(spots)
            .enumerate()
            .map(|(j, s)| (s.illuminance, j))
            .collect();
        e.sort_by(|a, b| b.0.total_cmp(&a.0));
        let seam = e.len() > 1 && e[0].0 - e[1].0 <= 1e-3 * e[0].0;
        Some((i, e[0].1, seam))
    };
    let on_seam = |px, py| winner(px, py).is_some_and(|w| w.2);
    // Pixels each light wins, per Dominant swatch, and pixels on the seam.
    let mut wins = [[0usize; 3]; 2];
    let mut seam = [0usize; 2];
    for py in 0..sheet.rows * sheet.cell {
        for px in 0..sheet.cols * sheet.cell {
            if let Some((i, j, on)) = winner(px, py) {
                let k = usize::from(i == 5);
                wins[k][j] += 1;
                seam[k] += usize::from(on);
            }
        }
    }
    let interior = sheet.interior_pixels(0.95);
    let compared = badfs.len() * interior - seam.iter().sum::<usize>();
    let max = check(
        &mut app,
        &scene,
        &sheet,
        &badfs,
        &lights,
        |px, py| !on_seam(px, py),
        compared,
    );
    println!(
        "combine: {compared} px, max error {max:.3}/255; Dominant swatches: pixels won by \
         each light {wins:?}, {seam:?} px on the seams left out"
    );
    // Each light wins part of each Dominant swatch (a seam crosses it), the spot light too,
    // and the seam left out is a thin line.
    assert!(wins[0][0] > 100 && wins[0][1] > 100, "{wins:?}");
    assert!(wins[1].iter().all(|&n| n > 100), "{wins:?}");
    assert!(seam.iter().all(|&s| s < interior / 50), "{seam:?}");

    // The modes differ where they should: the reference of each swatch against the same
    // layer combined by Sum, pixels apart by more than 8/255.
    let differs = |i: usize, other: LightCombine| {
        let mut alt = badfs[i].clone();
        alt.layers[0].scene.combine = other;
        (0..sheet.rows * sheet.cell)
            .flat_map(|py| (0..sheet.cols * sheet.cell).map(move |px| (px, py)))
            .filter(|&(px, py)| {
                let Some((j, n)) = sheet.normal_at(px, py, 0.95) else {
                    return false;
                };
                if j as usize != i {
                    return false;
                }
                let lit = lights.at(sheet.center(j).as_dvec2().extend(0.0) + n);
                let ctx = EvalContext::default();
                let a = badfs[i].eval_lit(n, DVec3::Z, 0.0, &ctx, &lit);
                let b = alt.eval_lit(n, DVec3::Z, 0.0, &ctx, &lit);
                (0..3).any(|c| (a[c] - b[c]).abs() > 8.0 / 255.0)
            })
            .count()
    };
    for (i, other) in [
        (1, LightCombine::Sum),
        (2, LightCombine::Sum),
        (3, LightCombine::Sum),
        (4, LightCombine::Sum),
        (5, LightCombine::Sum),
    ] {
        let n = differs(i, other);
        println!("swatch {i}: {n} px differ from {other:?}");
        assert!(
            n > interior / 10,
            "swatch {i}: only {n} px differ from {other:?}"
        );
    }
    // The limits bind: without them the swatches would differ.
    for i in [7usize, 8] {
        let mut alt = badfs[i].clone();
        alt.layers[0].scene.max_intensity = None;
        let n = sheet
            .normal_at(sheet.cell / 2, sheet.cell / 2, 0.95)
            .unwrap()
            .1;
        let at = sheet.center(i as u32).as_dvec2().extend(0.0) + n;
        let lit = lights.at(at);
        let ctx = EvalContext::default();
        let a = badfs[i].eval_lit(n, DVec3::Z, 0.0, &ctx, &lit);
        let b = alt.eval_lit(n, DVec3::Z, 0.0, &ctx, &lit);
        assert!(
            (0..3).any(|c| (a[c] - b[c]).abs() > 8.0 / 255.0),
            "swatch {i}: the limit does not bind ({a:?} vs {b:?})"
        );
    }
}
