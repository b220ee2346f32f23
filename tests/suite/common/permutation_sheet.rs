//! The permutation tests' fixture on the GPU: each shader permutation's example as a swatch
//! (`permutations::example`), the lit ones under a sun, a channel light, a point and a spot
//! light, rendered in sheets of [`PERMUTATION_BATCH`] and compared with the f64 reference.

use bevy::prelude::*;
use bevy_badf::headless::{
    Headless, SheetLights, SwatchScene, SwatchSheet, Tolerance, compare_surfaces,
    compare_surfaces_with_tangents,
};
use bevy_badf::lights::BadfLightChannel;
use bevy_badf::model::*;

use super::lights::TOL;

/// The side of a permutation swatch, pixels.
pub const PERMUTATION_CELL: u32 = 32;

/// Sectors of the permutation swatches' sphere (half as many stacks). The sheet's default for
/// a 32-pixel cell is 256: 33 000 vertices a swatch, 2.1 million a sheet, which lavapipe's
/// single-threaded vertex stage spends most of this test's time on. At 128 the interpolated
/// normal is within 1.2 × 10⁻³ rad of the analytic one inside the compared radius (0.9), a
/// fifth of the comparison's normal tolerance (`delta`, 6 × 10⁻³), for a quarter of the vertices.
pub const PERMUTATION_SECTORS: u32 = 128;

/// Lights for the permutations with scene lights (the sheet's last swatches): a sun, a point
/// light on channel 0 and a second point light and a spot light over their block (no shadow
/// maps: visibility 1); the same lights for the reference, and the light entities. `None`
/// (and nothing spawned) when no permutation of `keys` is lit.
pub fn light_the_lit_permutations(
    app: &mut Headless,
    sheet: &SwatchSheet,
    keys: &[bevy_badf::material::BadfPipelineKey],
) -> Option<(SheetLights, Vec<Entity>)> {
    let lit: Vec<Vec2> = (0..keys.len() as u32)
        .filter(|&i| {
            use bevy_badf::material::BadfPipelineKey as K;
            keys[i as usize].intersects(K::SUN | K::CHANNELS | K::PER_LIGHT)
        })
        .map(|i| sheet.center(i))
        .collect();
    if lit.is_empty() {
        return None;
    }
    let centre = lit.iter().copied().sum::<Vec2>() / lit.len() as f32;
    let sun_rotation = Quat::from_euler(EulerRot::YXZ, -0.4, 0.5, 0.0);
    let channel = centre.extend(3.0) + Vec3::new(-3.0, 1.0, 0.0);
    let second = centre.extend(2.5) + Vec3::new(4.0, -1.0, 0.0);
    let spot_at = centre.extend(6.0);
    let spot_dir = Vec3::new(0.1, -0.2, -1.0).normalize();
    let world = app.world_mut();
    let entities = vec![
        world
            .spawn((
                DirectionalLight {
                    color: Color::srgb(1.0, 0.9, 0.8),
                    illuminance: 7_000.0,
                    ..default()
                },
                Transform::from_rotation(sun_rotation),
            ))
            .id(),
        world
            .spawn((
                PointLight {
                    color: Color::srgb(1.0, 0.5, 0.2),
                    intensity: 4_000_000.0,
                    range: 30.0,
                    ..default()
                },
                Transform::from_translation(channel),
                BadfLightChannel(0),
            ))
            .id(),
        world
            .spawn((
                PointLight {
                    color: Color::srgb(0.3, 0.6, 1.0),
                    intensity: 3_000_000.0,
                    range: 25.0,
                    ..default()
                },
                Transform::from_translation(second),
            ))
            .id(),
        world
            .spawn((
                SpotLight {
                    intensity: 6_000_000.0,
                    range: 40.0,
                    inner_angle: 0.4,
                    outer_angle: 0.9,
                    ..default()
                },
                Transform::from_translation(spot_at).looking_to(spot_dir, Vec3::Y),
            ))
            .id(),
    ];
    let linear = |c: Color| {
        let l = c.to_linear();
        [l.red, l.green, l.blue].map(f64::from)
    };
    let point = |p: Vec3, c: Color, lm: f64, range: f64| ModelLight {
        kind: LightKind::Point {
            position: p.as_dvec3(),
            range,
        },
        color: linear(c),
        intensity: lm,
    };
    let mut channels = [None; MAX_CHANNELS];
    channels[0] = Some(point(channel, Color::srgb(1.0, 0.5, 0.2), 4e6, 30.0));
    let lights = SheetLights {
        sun: Some(ModelLight {
            kind: LightKind::Directional {
                direction_to_light: (sun_rotation * Vec3::Z).as_dvec3(),
            },
            color: linear(Color::srgb(1.0, 0.9, 0.8)),
            intensity: 7_000.0,
        }),
        channels,
        points: vec![
            channels[0].unwrap(),
            point(second, Color::srgb(0.3, 0.6, 1.0), 3e6, 25.0),
        ],
        spots: vec![ModelLight {
            kind: LightKind::Spot {
                position: spot_at.as_dvec3(),
                direction: spot_dir.as_dvec3(),
                range: 40.0,
                inner_angle: 0.4,
                outer_angle: 0.9,
            },
            color: [1.0; 3],
            intensity: 6e6,
        }],
        ..Default::default()
    };
    Some((lights, entities))
}

/// Permutations per sheet. A frame then carries at most this many new pipelines and draws,
/// so each batch renders in a bounded time on any machine (one sheet of every permutation
/// took minutes on a slow one).
pub const PERMUTATION_BATCH: usize = 64;

/// The permutation tests' sheet: each key's example (`permutations::example`) as a swatch, the
/// lit ones under [`light_the_lit_permutations`], with each swatch's f64 reference.
pub struct PermutationSheet {
    pub keys: Vec<bevy_badf::material::BadfPipelineKey>,
    pub sheet: SwatchSheet,
    pub scene: SwatchScene,
    pub lights: SheetLights,
    /// The light entities (none when no permutation of the sheet is lit).
    pub light_entities: Vec<Entity>,
    pub references: Vec<(Badf, EvalContext)>,
    /// Each swatch's surface (`permutations::with_surface`).
    pub surfaces: Vec<bevy_badf::material::SurfaceSample>,
    /// The sheet's sphere is `meshes::sphere_y`, with tangents (a `WARP` permutation is on
    /// it): the references take its analytic tangent.
    pub warped: bool,
}

/// What [`PermutationSheet::render_in_batches`] compared, over every batch.
#[derive(Debug, Default)]
pub struct Batches {
    /// Permutations rendered and compared.
    pub permutations: usize,
    /// Sheets rendered.
    pub batches: usize,
    /// Pixels compared, all batches.
    pub pixels: usize,
    /// Largest error over every batch, 1/255.
    pub max_err: f64,
}

impl PermutationSheet {
    /// Renders `keys` in sheets of [`PERMUTATION_BATCH`], one after the other in `app`: each
    /// sheet is spawned, captured by `capture` (the image and κ), compared with its
    /// references ([`PermutationSheet::compare`], which asserts its pixel count and error),
    /// and despawned. `inspect` sees each sheet's κ.
    pub fn render_in_batches(
        app: &mut Headless,
        keys: &[bevy_badf::material::BadfPipelineKey],
        mut capture: impl FnMut(&mut Headless, &PermutationSheet) -> (Image, Vec<f32>),
        mut inspect: impl FnMut(&[f32]),
    ) -> Batches {
        let mut total = Batches::default();
        for chunk in keys.chunks(PERMUTATION_BATCH) {
            let p = Self::spawn(app, chunk.to_vec());
            let (image, kappa) = capture(app, &p);
            inspect(&kappa);
            let cmp = p.compare(&image, &kappa);
            total.permutations += chunk.len();
            total.batches += 1;
            total.pixels += cmp.pixels;
            total.max_err = total.max_err.max(cmp.max_err);
            p.despawn(app);
        }
        assert_eq!(total.permutations, keys.len(), "every permutation rendered");
        assert!(
            total.pixels >= keys.len() * Self::swatch_pixels(),
            "compared {} pixels over {} permutations",
            total.pixels,
            keys.len()
        );
        total
    }

    /// The pixels compared per swatch.
    pub fn swatch_pixels() -> usize {
        SwatchSheet::single(PERMUTATION_CELL).interior_pixels(0.9)
    }

    /// Spawns the swatches of `keys` and their lights in `app`.
    pub fn spawn(app: &mut Headless, keys: Vec<bevy_badf::material::BadfPipelineKey>) -> Self {
        let sheet = SwatchSheet::for_count(keys.len(), PERMUTATION_CELL);
        let mut surfaces = Vec::new();
        let (materials, references): (Vec<_>, Vec<_>) = keys
            .iter()
            .map(|key| {
                let (b, f, k) = super::permutations::example(*key);
                let (material, reference) = super::swatch_case(&b, f, &k);
                let mut images = app.world_mut().resource_mut::<Assets<Image>>();
                let (material, surface) =
                    super::permutations::with_surface(*key, material, &mut images);
                surfaces.push(surface);
                (material, reference)
            })
            .unzip();
        let scene = sheet.spawn(app.world_mut(), materials);
        // A sphere of PERMUTATION_SECTORS, not the sheet's finer default.
        *app.world_mut()
            .resource_mut::<Assets<Mesh>>()
            .get_mut(&scene.mesh)
            .expect("the sheet's sphere") =
            bevy_badf::meshes::sphere(PERMUTATION_SECTORS, PERMUTATION_SECTORS / 2);
        let warped = keys
            .iter()
            .any(|k| k.contains(bevy_badf::material::BadfPipelineKey::WARP));
        if warped {
            // The sphere with its poles on ±Y and tangents, whose analytic tangent the
            // references take (the normal-mapped permutations' flat maps do not mind).
            *app.world_mut()
                .resource_mut::<Assets<Mesh>>()
                .get_mut(&scene.mesh)
                .expect("the sheet's sphere") =
                bevy_badf::meshes::sphere_y(PERMUTATION_SECTORS, PERMUTATION_SECTORS / 2);
        } else if keys
            .iter()
            .any(|k| k.contains(bevy_badf::material::BadfPipelineKey::NORMAL_MAP))
        {
            // Tangents, so the normal-mapped permutations run their TBN code.
            let mut meshes = app.world_mut().resource_mut::<Assets<Mesh>>();
            meshes
                .get_mut(&scene.mesh)
                .expect("the sheet's sphere")
                .generate_tangents()
                .expect("the sphere has UVs, normals and indices");
        }
        let (lights, light_entities) =
            light_the_lit_permutations(app, &sheet, &keys).unwrap_or_default();
        Self {
            keys,
            sheet,
            scene,
            lights,
            light_entities,
            references,
            surfaces,
            warped,
        }
    }

    /// Despawns the sheet's swatches, camera and lights, and removes its materials.
    pub fn despawn(self, app: &mut Headless) {
        let world = app.world_mut();
        for e in self
            .scene
            .swatches
            .iter()
            .chain(&self.light_entities)
            .chain([&self.scene.camera])
        {
            world.despawn(*e);
        }
        let mut materials = world.resource_mut::<Assets<bevy_badf::material::BadfMaterial>>();
        for m in &self.scene.materials {
            materials.remove(m);
        }
    }

    /// The curvature pass's settings for the sheet: κ = 2 · rows per viewport height on these
    /// swatches, scaled to ~1, where λ varies.
    pub fn curvature(&self) -> bevy_badf::curvature::CurvatureSettings {
        bevy_badf::curvature::CurvatureSettings {
            scale: 0.5 / self.sheet.rows as f32,
            ..Default::default()
        }
    }

    /// Compares `image` (at the pass's `kappa`) with the references pixel by pixel, asserting
    /// every interior pixel of every swatch was compared and within 2/255.
    pub fn compare(&self, image: &Image, kappa: &[f32]) -> bevy_badf::headless::Comparison {
        let tolerance = Tolerance {
            max_r: 0.9,
            delta: 6e-3,
            color: TOL,
        };
        let reference = |i: u32| self.references.get(i as usize).cloned();
        let surface = |i: u32| self.surfaces[i as usize];
        let lights = Some(&self.lights);
        let cmp = if self.warped {
            let tangent = bevy_badf::meshes::sphere_y_tangent;
            compare_surfaces_with_tangents(
                image,
                &self.sheet,
                tolerance,
                kappa,
                |_, _| true,
                lights,
                tangent,
                reference,
                surface,
            )
        } else {
            compare_surfaces(
                image,
                &self.sheet,
                tolerance,
                kappa,
                |_, _| true,
                lights,
                reference,
                surface,
            )
        }
        .unwrap();
        cmp.assert_clean(self.keys.len() * self.sheet.interior_pixels(0.9));
        assert!(cmp.max_err <= 2.0, "max error {}/255", cmp.max_err);
        cmp
    }
}
