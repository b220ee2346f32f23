//! The scene-light GPU tests' shared pieces: layers bound to a light, the per-pixel check
//! against `Badf::eval_lit`, the swatch geometry and an occluding plate.

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::headless::{
    Headless, SheetLights, SwatchScene, SwatchSheet, Tolerance, compare_lit, compare_surfaces,
};
use bevy_badf::lights::BadfLightChannel;
use bevy_badf::model::*;

pub const TOL: f64 = 2.0 / 255.0;

/// The side of a permutation swatch, pixels.
pub const PERMUTATION_CELL: u32 = 32;

/// How many captures a test app made.
#[derive(Resource, Default)]
pub struct Captures(u32);

/// A quiet headless app that counts its captures (see [`check`]).
pub fn app() -> Headless {
    let mut app = Headless::quiet();
    app.world_mut().init_resource::<Captures>();
    app
}

/// A Bevy colour as the reference's linear RGB.
pub fn linear(c: Color) -> [f64; 3] {
    let l = c.to_linear();
    [l.red, l.green, l.blue].map(f64::from)
}

/// A diffuse layer of `profile` lit by `source` with the given response.
pub fn lit_layer(source: LightSource, profile: Profile, tint: bool, intensity: bool) -> Layer {
    let mut layer = Layer::new(
        DVec3::Z,
        ShadingType::Diffuse,
        profile,
        Rgba::rgb(0.9, 0.85, 0.8),
        Blend::Add,
    )
    .unwrap();
    layer.scene = SceneLight {
        source,
        tint,
        intensity,
        shadows: true,
    };
    layer
}

/// A BADF of `layer` over a dark background.
pub fn one_layer(layer: Layer) -> Badf {
    Badf::new(Rgba::rgb(0.08, 0.07, 0.1), vec![layer]).unwrap()
}

/// The unit sphere's normal (x, y, z ≥ 0) under pixel (px, py) of its swatch; z = 0 outside
/// the disc.
pub fn swatch_normal(sheet: &SwatchSheet, px: u32, py: u32) -> DVec3 {
    let cell = f64::from(sheet.cell);
    let x = ((px % sheet.cell) as f64 + 0.5) / cell * 2.0 - 1.0;
    let y = 1.0 - ((py % sheet.cell) as f64 + 0.5) / cell * 2.0;
    DVec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt())
}

/// The centre (z = 0) of the swatch in a row of `centres` nearest the world point `p`.
pub fn nearest_centre(centres: &[Vec2], p: DVec3) -> DVec3 {
    let c = centres
        .iter()
        .min_by(|a, b| {
            (f64::from(a.x) - p.x)
                .abs()
                .total_cmp(&(f64::from(b.x) - p.x).abs())
        })
        .expect("a swatch");
    DVec3::new(f64::from(c.x), f64::from(c.y), 0.0)
}

/// Compares every interior pixel of every swatch with a reference (`badfs[i]` lit by
/// `lights`), except where `include` says no; returns the comparison after asserting it.
pub fn check(
    app: &mut Headless,
    scene: &SwatchScene,
    sheet: &SwatchSheet,
    badfs: &[Badf],
    lights: &SheetLights,
    include: impl Fn(u32, u32) -> bool,
    min_pixels: usize,
) -> f64 {
    // The first capture waits for the pipelines (and reports a shader error); later ones take
    // the very next frame.
    let image = if app.world().resource::<Captures>().0 == 0 {
        app.capture(&scene.target).unwrap()
    } else {
        app.capture_next(&scene.target).unwrap()
    };
    app.world_mut().resource_mut::<Captures>().0 += 1;
    let tolerance = Tolerance {
        max_r: 0.95,
        delta: 3e-3,
        color: TOL,
    };
    let cmp = compare_lit(&image, sheet, tolerance, &[], include, Some(lights), |i| {
        badfs
            .get(i as usize)
            .map(|b| (b.clone(), EvalContext::default()))
    })
    .unwrap();
    cmp.assert_clean(min_pixels);
    cmp.max_err
}

/// The reference's directional light for a Bevy sun of `rotation`, `color`, `illuminance`.
pub fn sun_light(rotation: Quat, color: Color, illuminance: f32) -> ModelLight {
    ModelLight {
        kind: LightKind::Directional {
            direction_to_light: (rotation * Vec3::Z).as_dvec3(),
        },
        color: linear(color),
        intensity: f64::from(illuminance),
    }
}

/// A thin plate (`width` × 0.1 × 6, StandardMaterial) at height 3 whose right edge is at
/// x = `edge_x`: it shadows x < `edge_x` of a swatch below from a light straight above the
/// edge, outside the camera's view (the swatches span y ∈ [−1, 1]).
pub fn plate_left_of(world: &mut World, edge_x: f32, width: f32) -> Entity {
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Cuboid::new(width, 0.1, 6.0));
    let material = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(StandardMaterial::default());
    world
        .spawn((
            Mesh3d(mesh),
            MeshMaterial3d(material),
            Transform::from_xyz(edge_x - width / 2.0, 3.0, 0.0),
        ))
        .id()
}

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
        if keys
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
        let cmp = compare_surfaces(
            image,
            &self.sheet,
            tolerance,
            kappa,
            |_, _| true,
            Some(&self.lights),
            |i| self.references.get(i as usize).cloned(),
            |i| self.surfaces[i as usize],
        )
        .unwrap();
        cmp.assert_clean(self.keys.len() * self.sheet.interior_pixels(0.9));
        assert!(cmp.max_err <= 2.0, "max error {}/255", cmp.max_err);
        cmp
    }
}
