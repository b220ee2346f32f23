//! CPU benchmarks: profile evaluation (f64 reference and the f32 shader mirror), layer
//! preparation, the biharmonic factor + solve per sphere level, key-weight lookup and Eq. 9
//! interpolation per keyed material, the plugin's main-world frame with a moving sun (frame
//! source against sun-bound layers), and preset parsing.
//!
//! `cargo bench --all-features --bench cpu` measures; `cargo test --release --all-features` runs each once.

use std::hint::black_box;

use bevy::math::{DVec3, Quat, Vec3};
use bevy_badf::keys::KeyWeights;
use bevy_badf::material::{eval_prepared, prepare};
use bevy_badf::model::*;
use bevy_badf::preset::parse_preset;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn badf(layers: usize) -> Badf {
    Badf::new(
        Rgba::rgb(0.1, 0.1, 0.1),
        (0..layers)
            .map(|i| {
                Layer::new(
                    DVec3::new((i as f64).cos(), 0.5, (i as f64).sin()),
                    ShadingType::ALL[i % 3],
                    Profile::new(0.02 * i as f64, 0.3 + 0.05 * i as f64, 1.0 + 0.1 * i as f64)
                        .unwrap(),
                    Rgba::new(0.5, 0.4, 0.3, 0.8),
                    Blend::ALL[i % 4],
                )
                .unwrap()
            })
            .collect(),
    )
    .unwrap()
}

fn keys8() -> Vec<DVec3> {
    (0..8)
        .map(|k| {
            let a = k as f64 * 0.785;
            DVec3::new(a.cos(), 0.4 * (k as f64 - 3.5) / 3.5, a.sin())
        })
        .collect()
}

fn profiles(c: &mut Criterion) {
    let p = Profile::new(0.2, 0.7, 1.6).unwrap();
    c.bench_function("profile f64, 1000 u", |b| {
        b.iter(|| {
            (0..1000)
                .map(|i| p.eval(black_box(i as f64 * 0.00314)))
                .sum::<f64>()
        })
    });
    let four = badf(4);
    let prepared = prepare(&four, &IlluminationFrame::WORLD);
    let n = Vec3::new(0.3, 0.4, 0.866);
    c.bench_function("BADF f64 eval, 4 layers", |b| {
        b.iter(|| four.eval(black_box(n.as_dvec3()), DVec3::Z, &EvalContext::default()))
    });
    c.bench_function("BADF f32 mirror eval, 4 layers", |b| {
        b.iter(|| eval_prepared(&prepared, black_box(n), Vec3::Z, Quat::IDENTITY))
    });
    let sixteen = badf(16);
    c.bench_function("prepare 16 layers", |b| {
        b.iter(|| prepare(black_box(&sixteen), &IlluminationFrame::WORLD))
    });
}

fn biharmonic(c: &mut Criterion) {
    let keys = keys8();
    let mut group = c.benchmark_group("biharmonic factor + solve, 8 keys");
    group.sample_size(10);
    for level in [3, 4, 5] {
        group.bench_with_input(BenchmarkId::from_parameter(level), &level, |b, &level| {
            b.iter(|| KeyWeights::new(black_box(&keys), level).unwrap())
        });
    }
    group.finish();
}

fn key_interpolation(c: &mut Criterion) {
    let base = badf(4);
    let dirs = keys8();
    let keys = Keys {
        keys: dirs
            .iter()
            .enumerate()
            .map(|(k, d)| Key {
                direction: *d,
                layers: vec![
                    LayerKey {
                        cut_off: Some(1.2 + 0.1 * k as f64),
                        color: Some(Rgba::rgb(0.1 * k as f64, 0.5, 0.5)),
                        ..Default::default()
                    };
                    4
                ],
            })
            .collect(),
        ..Default::default()
    };
    let weights = KeyWeights::new(&dirs, 5).unwrap();
    let mut group = c.benchmark_group("weights + Eq. 9 per keyed material");
    for count in [1usize, 100, 10_000] {
        group.bench_with_input(BenchmarkId::from_parameter(count), &count, |b, &count| {
            let mut w = vec![0.0; dirs.len()];
            b.iter(|| {
                for i in 0..count {
                    let omega = DVec3::new((i as f64 * 0.37).cos(), 0.2, (i as f64 * 0.37).sin());
                    weights.eval_into(omega, &mut w);
                    black_box(keys.interpolate(&base, &w));
                }
            })
        });
    }
    group.finish();
}

/// The key systems of a frame in a scene with no keys: 10 000 entities with unkeyed
/// materials, steady state (after the materials' `Added` events were handled), against an
/// empty schedule: the difference is what the key systems cost.
fn key_systems_without_keys(c: &mut Criterion) {
    use bevy::asset::AssetEvent;
    use bevy::ecs::message::Messages;
    use bevy::ecs::schedule::Schedule;
    use bevy::prelude::*;
    use bevy_badf::material::{
        BadfEntityKeysCompiled, BadfMaterial, EntityKeySets, KeyWeightCache, KeyWeightImages,
        KeyedSlots, PerDrawKeyedMaterials, PrepareAgain, SolvedKeyWeights, check_entity_keys,
        publish_keyed_draws, update_key_weights,
    };
    use bevy_badf::scene_table::{DrawSlots, EntityFrameTexels, KeyedDrawTexels};

    let mut world = World::new();
    world.init_resource::<Assets<BadfMaterial>>();
    world.init_resource::<Assets<Image>>();
    world.init_resource::<KeyWeightCache>();
    world.init_resource::<KeyWeightImages>();
    world.init_resource::<SolvedKeyWeights>();
    world.init_resource::<PerDrawKeyedMaterials>();
    world.init_resource::<KeyedSlots>();
    world.init_resource::<EntityKeySets>();
    world.init_resource::<BadfEntityKeysCompiled>();
    world.init_resource::<DrawSlots>();
    world.init_resource::<EntityFrameTexels>();
    world.init_resource::<KeyedDrawTexels>();
    world.init_resource::<PrepareAgain>();
    world.init_resource::<Messages<AssetEvent<BadfMaterial>>>();
    for _ in 0..10_000 {
        let m = world
            .resource_mut::<Assets<BadfMaterial>>()
            .add(BadfMaterial::from(badf(4)));
        world.spawn(MeshMaterial3d(m));
    }
    let mut keys = Schedule::default();
    keys.add_systems((check_entity_keys, update_key_weights, publish_keyed_draws).chain());
    // The first frame sees every entity and material as new; later frames see nothing.
    keys.run(&mut world);
    world
        .resource_mut::<Messages<AssetEvent<BadfMaterial>>>()
        .update();
    world
        .resource_mut::<Messages<AssetEvent<BadfMaterial>>>()
        .update();
    world.clear_trackers();
    keys.run(&mut world);
    let mut empty = Schedule::default();
    empty.add_systems(|| {});
    empty.run(&mut world);
    let mut group = c.benchmark_group("key systems per frame, 10 000 unkeyed materials");
    group.bench_function("empty schedule (baseline)", |b| {
        b.iter(|| {
            empty.run(&mut world);
            world.clear_trackers();
        })
    });
    group.bench_function(
        "check_entity_keys + update_key_weights + publish_keyed_draws",
        |b| {
            b.iter(|| {
                keys.run(&mut world);
                world.clear_trackers();
            })
        },
    );
    group.finish();
}

/// A sun turning every frame over 1 000 entities sharing 100 (or each with its own of 1 000)
/// materials, whole main-world
/// frames (`App::update`) of a bare app with the plugin's main-world systems: with no BADF
/// systems (the baseline: transforms, assets), with `IlluminationFrameSource::Light` on every
/// entity (each frame publishes every entity's frame to the scene table, no material) and with
/// the layers bound to the sun
/// (`source: Sun`: the frame writes the scene-lights buffer, no material). The plugin's cost
/// is the difference to the baseline; Bevy's own `MaterialPlugin` systems for the material
/// (run by either) are shown apart.
fn moving_sun(c: &mut Criterion) {
    use bevy::prelude::*;
    use bevy_badf::frame::{IlluminationFramePlugin, IlluminationFrameSource};
    use bevy_badf::material::{BadfMaterial, BadfMaterialPlugin};

    #[derive(Clone, Copy)]
    enum Variant {
        Baseline,
        BevyMaterial,
        FrameSource,
        SunBound,
    }
    fn app(variant: Variant, count: usize) -> App {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, AssetPlugin::default(), TransformPlugin))
            .init_asset::<Mesh>()
            .init_asset::<Image>()
            .init_asset::<Shader>()
            .init_asset::<bevy::render::storage::ShaderBuffer>();
        match variant {
            Variant::Baseline => {
                app.init_asset::<BadfMaterial>();
            }
            Variant::BevyMaterial => {
                app.add_plugins(MaterialPlugin::<BadfMaterial>::default());
            }
            _ => {
                app.add_plugins((BadfMaterialPlugin, IlluminationFramePlugin));
            }
        }
        let sun = app
            .world_mut()
            .spawn((DirectionalLight::default(), Transform::default()))
            .id();
        let materials: Vec<Handle<BadfMaterial>> = (0..count)
            .map(|i| {
                let mut b = badf(4);
                b.layers[0].color = Rgba::rgb(i as f64 / count as f64, 0.5, 0.5);
                if let Variant::SunBound = variant {
                    b.layers[0] = b.layers[0].clone().lit_by(LightSource::Sun);
                    b.layers[1] = b.layers[1].clone().lit_by(LightSource::Sun);
                }
                app.world_mut()
                    .resource_mut::<Assets<BadfMaterial>>()
                    .add(BadfMaterial::from(b))
            })
            .collect();
        for i in 0..1000 {
            let mut e = app.world_mut().spawn((
                MeshMaterial3d(materials[i % count].clone()),
                Transform::from_xyz(i as f32, 0.0, 0.0),
            ));
            if let Variant::FrameSource = variant {
                e.insert(IlluminationFrameSource::light(sun));
            }
        }
        app.insert_resource(TurningSun(sun));
        app.add_systems(Update, turn_sun);
        for _ in 0..3 {
            app.update();
        }
        app
    }
    #[derive(Resource)]
    struct TurningSun(Entity);
    fn turn_sun(sun: Res<TurningSun>, mut transforms: Query<&mut Transform>) {
        if let Ok(mut t) = transforms.get_mut(sun.0) {
            t.rotate_y(0.01);
        }
    }
    let mut group = c.benchmark_group("moving sun per frame, 1 000 entities");
    for count in [100, 1000] {
        for (name, variant) in [
            ("no BADF systems (baseline)", Variant::Baseline),
            ("Bevy's MaterialPlugin only", Variant::BevyMaterial),
            (
                "IlluminationFrameSource::Light (per entity)",
                Variant::FrameSource,
            ),
            ("layers bound to the sun (after)", Variant::SunBound),
        ] {
            let mut app = app(variant, count);
            let id = BenchmarkId::new(name, format!("{count} materials"));
            group.bench_function(id, |b| b.iter(|| app.update()));
        }
    }
    group.finish();
}

fn presets(c: &mut Criterion) {
    let text = std::fs::read_to_string("assets/presets/figure1.badf.ron").unwrap();
    c.bench_function("parse + validate figure1.badf.ron", |b| {
        b.iter(|| parse_preset(black_box(&text), "figure1.badf.ron").unwrap())
    });
}

criterion_group!(
    benches,
    profiles,
    biharmonic,
    key_interpolation,
    key_systems_without_keys,
    moving_sun,
    presets
);
criterion_main!(benches);
