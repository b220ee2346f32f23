//! Received shadows on the GPU against the f64 reference: analytic occluders (a plate over
//! half a swatch) for the sun's cascades, a point light's cube map and a spot light's map —
//! lit pixels with V = 1, shadowed ones with V = 0, the edges left out by geometry — and no
//! acne at grazing light.

use crate::common;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SheetLights, SwatchSheet};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use common::lights::{
    app, check, lit_layer, nearest_centre, one_layer, plate_left_of, swatch_normal,
};

/// A plate above the left half of a swatch shadows it from a sun straight above: lit pixels
/// match the reference with V = 1, shadowed ones with V = 0 (a hard cartoon step stays a step);
/// a margin at the shadow's edge and the terminator is left out by geometry.
#[test]
fn a_plate_shadows_half_a_swatch() {
    let cartoon = Layer {
        profile: Profile::cartoon(1.0).unwrap(),
        ..lit_layer(LightSource::Sun, Profile::HALF_LAMBERT, false, false)
    };
    let badfs = vec![
        one_layer(lit_layer(
            LightSource::Sun,
            Profile::HALF_LAMBERT,
            false,
            false,
        )),
        one_layer(cartoon),
    ];
    let sheet = SwatchSheet::for_count(2, 96);
    let mut app = app();
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
    // The sun straight above (+Y); a plate above the sheet covers x < 0 of every swatch,
    // outside the camera's view (the swatches span y ∈ [−1, 1]).
    let world = app.world_mut();
    spawn_sun_above(world);
    for i in 0..2 {
        plate_left_of(world, sheet.center(i).x, 1.0);
    }
    let max = compare_halves_under_a_left_plate(&mut app, &scene, &sheet, &badfs);
    println!("shadowed plate: max error {max:.3}/255");
}

/// A shadow-casting sun straight above (+Y).
fn spawn_sun_above(world: &mut World) {
    world.spawn((
        DirectionalLight {
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_rotation(Quat::from_rotation_arc(Vec3::Z, Vec3::Y)),
    ));
}

/// Compares every swatch of `sheet` lit by [`spawn_sun_above`] with something casting a
/// shadow over the left half (x < centre) of each: the half that faces the sun (n·l = n.y >
/// 0.12; the other half is in the sphere's own shadow, which the shadow map's normal bias
/// softens at the terminator), in the shadow (x < −0.06, V = 0) and on the lit side
/// (x > 0.06, V = 1) separately, so each is known to hold ≥ 15 % of the swatches' pixels; 6 %
/// of the swatch around the shadow's edge, where the filter blurs, is left out. Returns the
/// max error (1/255).
fn compare_halves_under_a_left_plate(
    app: &mut Headless,
    scene: &bevy_badf::headless::SwatchScene,
    sheet: &SwatchSheet,
    badfs: &[Badf],
) -> f64 {
    let centres: Vec<Vec2> = (0..badfs.len() as u32).map(|i| sheet.center(i)).collect();
    let lights = SheetLights {
        sun: Some(ModelLight {
            kind: LightKind::Directional {
                direction_to_light: DVec3::Y,
            },
            color: [1.0; 3],
            intensity: 10_000.0,
        }),
        visibility: Some(Box::new(move |_, p: DVec3| {
            // Lit unless under the shadow (x < centre.x of the swatch) or facing away.
            let c = nearest_centre(&centres, p);
            if p.y - c.y < 0.0 || p.x < c.x {
                0.0
            } else {
                1.0
            }
        })),
        ..default()
    };
    let sheet = *sheet;
    let region = move |shadowed: bool| {
        move |px: u32, py: u32| {
            let n = swatch_normal(&sheet, px, py);
            n.y > 0.12 && if shadowed { n.x < -0.06 } else { n.x > 0.06 }
        }
    };
    let min = badfs.len() * sheet.interior_pixels(0.95) * 15 / 100;
    let shadowed = check(app, scene, &sheet, badfs, &lights, region(true), min);
    let lit = check(app, scene, &sheet, badfs, &lights, region(false), min);
    shadowed.max(lit)
}

/// No shadow acne with Bevy's default bias: a sphere lit by a shadow-casting sun at grazing
/// angles, for three sun directions (the sun moved between frames), matches the reference
/// with V = 1 wherever n·l > 0.05 (3° above the terminator) — a cartoon step just below the
/// terminator and a half-Lambert fill, where any false shadow would show — and with V = 0
/// on the far side (n·l < −0.3), where the sphere shadows itself, so the shadows are read.
#[test]
fn no_shadow_acne_at_grazing_angles() {
    let badfs = vec![
        one_layer(lit_layer(
            LightSource::Sun,
            Profile::HALF_LAMBERT,
            false,
            false,
        )),
        one_layer(Layer {
            profile: Profile::cartoon(1.5).unwrap(),
            ..lit_layer(LightSource::Sun, Profile::HALF_LAMBERT, false, false)
        }),
    ];
    // Two swatches side by side; the suns have no x component beyond what keeps one sphere's
    // shadow off the other.
    let sheet = SwatchSheet::for_count(2, 128);
    let mut app = app();
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
    let sun = app
        .world_mut()
        .spawn((
            DirectionalLight {
                shadow_maps_enabled: true,
                ..default()
            },
            Transform::default(),
        ))
        .id();
    let centres: Vec<Vec2> = (0..2).map(|i| sheet.center(i)).collect();
    let mut worst: f64 = 0.0;
    for l in [
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, -0.6),
        DVec3::new(0.25, 1.0, 0.45),
    ] {
        let l = l.normalize();
        app.world_mut()
            .entity_mut(sun)
            .insert(Transform::from_rotation(Quat::from_rotation_arc(
                Vec3::Z,
                l.as_vec3(),
            )));
        let centres = centres.clone();
        let lights = SheetLights {
            sun: Some(ModelLight {
                kind: LightKind::Directional {
                    direction_to_light: l,
                },
                color: [1.0; 3],
                intensity: 10_000.0,
            }),
            visibility: Some(Box::new(move |_, p: DVec3| {
                let n = (p - nearest_centre(&centres, p)).normalize();
                if n.dot(l) > 0.0 { 1.0 } else { 0.0 }
            })),
            ..default()
        };
        // n·l of a pixel, from its place on its swatch's sphere.
        let n_dot_l = move |px: u32, py: u32| swatch_normal(&sheet, px, py).dot(l);
        // At least 90 % of the interior pixels the region holds by geometry are compared.
        let count = |keep: &dyn Fn(f64) -> bool| {
            let (w, h) = sheet.size();
            let inside = |px: u32, py: u32| {
                let n = swatch_normal(&sheet, px, py);
                n.x * n.x + n.y * n.y < 0.95 * 0.95
            };
            (0..h)
                .flat_map(|y| (0..w).map(move |x| (x, y)))
                .filter(|&(x, y)| inside(x, y) && keep(n_dot_l(x, y)))
                .count()
                * 9
                / 10
        };
        let min = count(&|d| d > 0.05);
        let lit = check(
            &mut app,
            &scene,
            &sheet,
            &badfs,
            &lights,
            move |x, y| n_dot_l(x, y) > 0.05,
            min,
        );
        let min = count(&|d| d < -0.3);
        assert!(min > 500, "the far side holds pixels");
        let far = check(
            &mut app,
            &scene,
            &sheet,
            &badfs,
            &lights,
            move |x, y| n_dot_l(x, y) < -0.3,
            min,
        );
        println!("grazing sun {l:?}: lit side {lit:.3}/255, far side {far:.3}/255");
        worst = worst.max(lit).max(far);
    }
    println!("grazing suns: max error {worst:.3}/255");
}

/// Point and spot light shadows (cube map, spot map): a light straight above the edge of a
/// plate shadows the half of the swatch under the plate (the rays through the edge form the
/// plane x = centre), for a per-light layer receiving shadows: lit pixels match the reference
/// with V = 1, shadowed ones with V = 0, the edge's and the terminator's margins left out by
/// geometry.
#[test]
fn point_and_spot_shadows_split_a_swatch() {
    let cartoon = Layer {
        profile: Profile::cartoon(1.3).unwrap(),
        ..lit_layer(LightSource::AllLights, Profile::HALF_LAMBERT, false, false)
    };
    let badf = one_layer(cartoon);
    let sheet = SwatchSheet::for_count(1, 96);
    let mut app = app();
    let scene = sheet.spawn(
        app.world_mut(),
        vec![BadfMaterial::new(badf.clone()).unwrap()],
    );
    let c = sheet.center(0);
    plate_left_of(app.world_mut(), c.x, 2.0);
    let light_at = DVec3::new(f64::from(c.x), 8.0, 0.0);
    let centre = DVec3::new(f64::from(c.x), f64::from(c.y), 0.0);
    // V: 0 under the plate (x < centre) or facing away from the light, else 1.
    let visibility = move |_, p: DVec3| {
        let n = (p - centre).normalize();
        let faces = n.dot((light_at - p).normalize()) > 0.0;
        if p.x < centre.x || !faces { 0.0 } else { 1.0 }
    };
    // Facing the light by more than 7° (n·l > 0.12), and 6 % of the swatch from the edge.
    let region = move |shadowed: bool| {
        move |px: u32, py: u32| {
            let n = swatch_normal(&sheet, px, py);
            let n_dot_l = n.dot((light_at - (centre + n)).normalize());
            n_dot_l > 0.12 && if shadowed { n.x < -0.06 } else { n.x > 0.06 }
        }
    };
    let min = sheet.interior_pixels(0.95) * 15 / 100;
    let point = app
        .world_mut()
        .spawn((
            PointLight {
                shadow_maps_enabled: true,
                range: 30.0,
                ..default()
            },
            Transform::from_translation(light_at.as_vec3()),
        ))
        .id();
    let mut worst: f64 = 0.0;
    let lights = |kind| SheetLights {
        points: match kind {
            k @ LightKind::Point { .. } => vec![ModelLight {
                kind: k,
                color: [1.0; 3],
                intensity: 1_000_000.0,
            }],
            _ => vec![],
        },
        spots: match kind {
            k @ LightKind::Spot { .. } => vec![ModelLight {
                kind: k,
                color: [1.0; 3],
                intensity: 1_000_000.0,
            }],
            _ => vec![],
        },
        visibility: Some(Box::new(visibility)),
        ..default()
    };
    let as_point = lights(LightKind::Point {
        position: light_at,
        range: 30.0,
    });
    let mut compare = |app: &mut Headless, lights: &SheetLights| {
        for shadowed in [true, false] {
            let badfs = std::slice::from_ref(&badf);
            let e = check(app, &scene, &sheet, badfs, lights, region(shadowed), min);
            worst = worst.max(e);
        }
    };
    compare(&mut app, &as_point);
    app.world_mut().despawn(point);
    app.world_mut().spawn((
        SpotLight {
            shadow_maps_enabled: true,
            range: 30.0,
            outer_angle: 0.6,
            inner_angle: 0.5,
            ..default()
        },
        Transform::from_translation(light_at.as_vec3()).looking_to(Vec3::NEG_Y, Vec3::Z),
    ));
    let as_spot = lights(LightKind::Spot {
        position: light_at,
        direction: DVec3::NEG_Y,
        range: 30.0,
        inner_angle: 0.5,
        outer_angle: 0.6,
    });
    compare(&mut app, &as_spot);
    println!("point and spot shadows: max error {worst:.3}/255");
}

/// Masked fragments cast no shadow: a plate above the whole swatch whose base colour texture is
/// opaque over x < centre and cut out (alpha 0 under `AlphaMode::Mask`) over x > centre casts
/// the shadow of its opaque half only — the same as the half plate of
/// `a_plate_shadows_half_a_swatch` — because the shadow pass runs the material's mask.
#[test]
fn a_masked_plate_casts_the_shadow_of_its_opaque_half() {
    use bevy::asset::RenderAssetUsages;
    use bevy::image::ImageSampler;
    use bevy::mesh::VertexAttributeValues;
    use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
    let badfs = vec![one_layer(lit_layer(
        LightSource::Sun,
        Profile::HALF_LAMBERT,
        false,
        false,
    ))];
    let sheet = SwatchSheet::for_count(1, 96);
    let mut app = app();
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
    let world = app.world_mut();
    spawn_sun_above(world);
    // The plate: x ∈ [c − 2, c + 2] at y = 3, its texture's two texels split at x = c.
    let c = sheet.center(0);
    let plane = Mesh::from(Plane3d::new(Vec3::Y, Vec2::new(2.0, 3.0)));
    let u_at_min_x = match (
        plane.attribute(Mesh::ATTRIBUTE_POSITION),
        plane.attribute(Mesh::ATTRIBUTE_UV_0),
    ) {
        (Some(VertexAttributeValues::Float32x3(p)), Some(VertexAttributeValues::Float32x2(uv))) => {
            let i = (0..p.len())
                .min_by(|&a, &b| p[a][0].total_cmp(&p[b][0]))
                .unwrap();
            uv[i][0]
        }
        _ => panic!("a plane has positions and UVs"),
    };
    let (opaque, cut) = ([230u8, 230, 230, 255], [230u8, 230, 230, 0]);
    let texels = if u_at_min_x < 0.5 {
        [opaque, cut]
    } else {
        [cut, opaque]
    };
    let mut texture = Image::new(
        Extent3d {
            width: 2,
            height: 1,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        texels.concat(),
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::default(),
    );
    texture.sampler = ImageSampler::nearest();
    let texture = world.resource_mut::<Assets<Image>>().add(texture);
    let mut plate = BadfMaterial::new(one_layer(Layer::fill(Rgba::WHITE)))
        .unwrap()
        .with_surface(bevy_badf::material::BadfSurface {
            base_color_texture: Some(texture),
            ..default()
        });
    plate.alpha_mode = AlphaMode::Mask(0.5);
    let plate = world.resource_mut::<Assets<BadfMaterial>>().add(plate);
    let plane = world.resource_mut::<Assets<Mesh>>().add(plane);
    world.spawn((
        Mesh3d(plane),
        MeshMaterial3d(plate),
        Transform::from_xyz(c.x, 3.0, 0.0),
    ));
    let max = compare_halves_under_a_left_plate(&mut app, &scene, &sheet, &badfs);
    println!("masked plate: max error {max:.3}/255");
}
