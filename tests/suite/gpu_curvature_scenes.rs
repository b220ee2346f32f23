//! The curvature pass in scenes: it runs only for cameras that need it, MSAA and HDR cameras,
//! the debug view, asking for its output, and invalid settings.

use crate::common;

use bevy::camera::RenderTarget;
use bevy::core_pipeline::prepass::NormalPrepass;
use bevy::prelude::*;
use bevy_badf::curvature::{CURVATURE_TEXTURE, CurvatureAov, CurvaturePass, CurvatureSettings};
use bevy_badf::material::BadfMaterial;
use bevy_badf::meshes;
use common::curvature::*;

#[test]
fn only_cameras_that_see_shape_features_run_the_pass() {
    let plain = BadfMaterial::new(common::base()).unwrap();
    let mut s = scene(vec![(sphere_mesh(), Transform::default())], plain, |t| {
        ortho_camera(t)
    });
    // Asking for the pass's output would run it regardless: not here.
    s.h.world_mut()
        .entity_mut(s.camera)
        .remove::<CurvatureAov>();
    s.h.settle(4).unwrap();
    let has = |s: &mut Scene| {
        let w = s.h.world_mut();
        let e = w.entity(s.camera);
        (
            e.contains::<CurvaturePass>(),
            e.contains::<NormalPrepass>(),
            w.resource::<Assets<Image>>().contains(&CURVATURE_TEXTURE),
        )
    };
    assert_eq!(
        has(&mut s),
        (false, false, false),
        "no shape: no pass, prepass or texture"
    );
    // Give the material shape features: the pass, its prepass and the texture appear.
    let id =
        s.h.world_mut()
            .query::<&MeshMaterial3d<BadfMaterial>>()
            .single(s.h.world_mut())
            .unwrap()
            .0
            .clone();
    s.h.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&id)
        .unwrap()
        .badf = shaped();
    s.h.settle(4).unwrap();
    assert_eq!(has(&mut s), (true, true, true));
    s.h.world_mut().entity_mut(s.camera).insert(s.aov.clone());
    s.h.settle(4).unwrap();
    let k = s.h.read_f32(&s.aov.curvature.clone()).unwrap();
    assert_close("after enabling", &k, 2.0, 0.5, 0.05);
    s.h.world_mut()
        .entity_mut(s.camera)
        .remove::<CurvatureAov>();
    // And back.
    s.h.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&id)
        .unwrap()
        .badf = common::base();
    s.h.settle(4).unwrap();
    assert_eq!(
        has(&mut s),
        (false, false, false),
        "the plugin removes what it added"
    );
    // A camera that has its own normal prepass keeps it.
    s.h.world_mut().entity_mut(s.camera).insert(NormalPrepass);
    s.h.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&id)
        .unwrap()
        .badf = shaped();
    s.h.settle(4).unwrap();
    s.h.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&id)
        .unwrap()
        .badf = common::base();
    s.h.settle(4).unwrap();
    assert_eq!(has(&mut s), (false, true, false));
}

#[test]
fn msaa_and_hdr_cameras_measure_the_same_kappa() {
    for (name, msaa, hdr) in [
        ("msaa 4", Msaa::Sample4, false),
        ("hdr", Msaa::Off, true),
        ("msaa 4 + hdr", Msaa::Sample4, true),
    ] {
        let mut s = make(vec![(sphere_mesh(), Transform::default())]);
        let mut e = s.h.world_mut().entity_mut(s.camera);
        e.insert(msaa);
        if hdr {
            e.insert(bevy::camera::Hdr);
        }
        let k = kappa(&mut s);
        assert_close(name, &k, 2.0, 0.9, 0.05);
    }
}

#[test]
fn asking_for_the_output_runs_the_pass() {
    let plain = BadfMaterial::new(common::base()).unwrap();
    let mut s = scene(vec![(sphere_mesh(), Transform::default())], plain, |t| {
        ortho_camera(t)
    });
    let k = kappa(&mut s);
    assert!(s.h.world_mut().entity(s.camera).contains::<CurvaturePass>());
    assert_close("plain material, κ requested", &k, 2.0, 0.9, 0.05);
}

#[test]
fn the_debug_view_shows_kappa_as_a_diverging_colour_map() {
    let material = BadfMaterial::new(common::base())
        .unwrap()
        .with_debug_view(bevy_badf::material::BadfDebugView::Curvature);
    let mut s = scene(
        vec![
            (
                sphere_mesh(),
                Transform::from_xyz(-0.5, 0.0, 0.0).with_scale(Vec3::splat(0.45)),
            ),
            (
                meshes::bowl(512, 256),
                Transform::from_xyz(0.5, 0.0, 0.0).with_scale(Vec3::splat(0.45)),
            ),
        ],
        material,
        ortho_camera,
    );
    s.h.settle(4).unwrap();
    let target =
        s.h.world_mut()
            .query::<&RenderTarget>()
            .single(s.h.world_mut())
            .unwrap()
            .as_image()
            .unwrap()
            .clone();
    let image = s.h.capture(&target).unwrap();
    let k = s.h.read_f32(&s.aov.curvature.clone()).unwrap();
    let data = image.data.as_ref().unwrap();
    let (mut checked, mut max_err, mut convex, mut concave) = (0, 0.0f64, 0, 0);
    for (i, &kappa) in k.iter().enumerate() {
        if kappa == 0.0 {
            continue; // background
        }
        let want = bevy_badf::curvature::debug_color(kappa as f64);
        for c in 0..3 {
            let got = data[4 * i + c] as f64 / 255.0;
            max_err = max_err.max((got - want[c]).abs() * 255.0);
        }
        checked += 1;
        convex += (kappa > 3.0) as usize;
        concave += (kappa < -3.0) as usize;
    }
    println!("debug view: {checked} pixels, max error {max_err:.3}/255");
    assert!(checked > 10_000 && convex > 5_000 && concave > 5_000);
    assert!(max_err <= 2.0, "{max_err}/255");
}

#[test]
fn invalid_settings_keep_the_last_valid_ones() {
    let mut s = make(vec![(sphere_mesh(), Transform::default())]);
    let good = CurvatureSettings {
        scale: 0.5,
        ..default()
    };
    s.h.world_mut().entity_mut(s.camera).insert(good);
    s.h.settle(4).unwrap();
    for bad in [
        CurvatureSettings { radius: 0, ..good },
        CurvatureSettings { radius: 9, ..good },
        CurvatureSettings {
            scale: f32::NAN,
            ..good
        },
        CurvatureSettings {
            depth_threshold: 0.0,
            ..good
        },
    ] {
        assert!(bad.validate().is_err());
        s.h.world_mut().entity_mut(s.camera).insert(bad);
        s.h.settle(4).unwrap();
        let pass =
            *s.h.world_mut()
                .entity(s.camera)
                .get::<CurvaturePass>()
                .unwrap();
        assert_eq!(pass.settings, good, "{bad:?} was applied");
    }
    let k = kappa(&mut s);
    assert_close("after invalid edits", &k, 1.0, 0.9, 0.05);
    let e = CurvatureSettings { radius: 0, ..good }
        .validate()
        .unwrap_err();
    assert_eq!(e.path, "radius");
    assert!(e.to_string().contains("1 ..= 8"), "{e}");
}
