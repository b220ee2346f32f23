//! Layer textures in the f64 reference (model::LayerTextures) without a GPU: the ramp's
//! coordinates and axes, the MatCap's view frame, the face shadow's angle and mirroring, what
//! each texture does to ρ and the colour through a texel source, the layers drawn without a
//! texture the source lacks, the CPU sampler (`headless::layer_texels`) against hand-computed
//! texels, and validation.

use core::f64::consts::{FRAC_PI_2, PI};

use bevy::math::{DMat3, DQuat, DVec2, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::layer_texels::{ImageTexels, sample_level0};
use bevy_badf::model::*;

/// A texel source that returns `f(key, uv)` and counts its reads.
struct Fn1<F: Fn(&TextureKey, DVec2) -> [f64; 4]>(F, std::cell::Cell<usize>);

impl<F: Fn(&TextureKey, DVec2) -> [f64; 4]> TexelSource for Fn1<F> {
    fn texel(&self, key: &TextureKey, uv: DVec2) -> Option<[f64; 4]> {
        self.1.set(self.1.get() + 1);
        Some((self.0)(key, uv))
    }
}

fn source<F: Fn(&TextureKey, DVec2) -> [f64; 4]>(f: F) -> Fn1<F> {
    Fn1(f, std::cell::Cell::new(0))
}

fn ctx() -> EvalContext {
    EvalContext {
        frame: IlluminationFrame::WORLD,
        world_from_view: DQuat::IDENTITY,
    }
}

fn one_layer(profile: Profile, textures: LayerTextures) -> Badf {
    let l = Layer::new(
        DVec3::Z,
        ShadingType::Diffuse,
        profile,
        Rgba::WHITE,
        Blend::Alpha,
    )
    .unwrap()
    .with_textures(textures);
    Badf::new(Rgba::BLACK, vec![l]).unwrap()
}

fn ramp(target: RampTarget, axis: RampAxis) -> LayerTextures {
    LayerTextures {
        ramp: Some(Ramp {
            image: "r.png".into(),
            filter: TextureFilter::Linear,
            target,
            axis,
        }),
        ..Default::default()
    }
}

/// The normal at angle `u` from +Z towards +X (the light is +Z: the layer's u is `u`).
fn at(u: f64) -> SurfacePoint {
    SurfacePoint::new(DVec3::new(u.sin(), 0.0, u.cos()), DVec3::Z)
}

#[test]
fn a_profile_ramp_reads_rho_at_u_over_pi_and_a_colour_ramp_multiplies() {
    // ρ = the red channel = x itself: the ramp reads x = u/π.
    let texels = source(|_, uv| [uv.x, 0.25, 0.5, 1.0]);
    let profile_ramp = one_layer(Profile::LAMBERT, ramp(RampTarget::Profile, RampAxis::Flat));
    let colour_ramp = one_layer(Profile::FILL, ramp(RampTarget::Color, RampAxis::Flat));
    for u in [0.0, 0.3, 1.0, FRAC_PI_2, 2.5] {
        let c = profile_ramp.eval_textured(&at(u), &ctx(), &LitPoint::default(), &texels);
        assert!((c[0] - u / PI).abs() < 1e-12, "u {u}: ρ {} ≠ u/π", c[0]);
        let c = colour_ramp.eval_textured(&at(u), &ctx(), &LitPoint::default(), &texels);
        assert!(
            (c[0] - u / PI).abs() < 1e-12 && (c[1] - 0.25).abs() < 1e-12,
            "{c:?}"
        );
    }
    assert_eq!(texels.1.get(), 10, "one read a point");
    // u past π (a shape warp moves it) is clamped to the ramp's end.
    assert_eq!(ramp_uv(4.0, 0.0), DVec2::new(1.0, 0.0));
    assert_eq!(ramp_uv(-1.0, 0.0), DVec2::new(0.0, 0.0));
    assert_eq!(ramp_uv(f64::NAN, 0.5), DVec2::new(0.0, 0.5));
}

#[test]
fn the_ramp_axes_are_x_toons() {
    assert_eq!(RampAxis::Flat.coordinate(5.0, 0.3), 0.0);
    let depth = RampAxis::Depth {
        near: 2.0,
        far: 8.0,
    };
    assert_eq!(depth.coordinate(1.0, 1.0), 0.0);
    assert!(
        (depth.coordinate(4.0, 1.0) - 0.5).abs() < 1e-15,
        "log-mapped"
    );
    assert_eq!(depth.coordinate(100.0, 1.0), 1.0);
    assert_eq!(depth.coordinate(0.0, 1.0), 0.0, "at the camera");
    let o = RampAxis::Orientation { exponent: 2.0 };
    assert!((o.coordinate(1.0, -0.5) - 0.25).abs() < 1e-15, "|n·v|^r");
    assert_eq!(o.coordinate(1.0, 0.0), 0.0, "the silhouette is y = 0");
    // The axis reaches the texel source: y of the read.
    let texels = source(|_, uv| [uv.y, 0.0, 0.0, 1.0]);
    let b = one_layer(Profile::LAMBERT, ramp(RampTarget::Profile, depth));
    let mut p = at(0.2);
    p.distance = 4.0;
    let c = b.eval_textured(&p, &ctx(), &LitPoint::default(), &texels);
    assert!((c[0] - 0.5).abs() < 1e-12, "{c:?}");
}

#[test]
fn the_matcap_frame_is_mtoons() {
    // Facing the viewer: the centre; a normal facing up reads the image's top (v = 0).
    assert_eq!(matcap_uv(DVec3::Z, DVec3::Z), DVec2::new(0.5, 0.5));
    assert_eq!(matcap_uv(DVec3::Y, DVec3::Z), DVec2::new(0.5, 0.0));
    assert_eq!(matcap_uv(DVec3::X, DVec3::Z), DVec2::new(1.0, 0.5));
    // Perspective: the frame turns with the view vector, so the normal facing the eye reads
    // the centre anywhere on screen.
    for v in [DVec3::new(0.4, 0.2, 0.9), DVec3::new(-0.3, -0.5, 0.8)] {
        let m = matcap_uv(v.normalize(), v);
        assert!((m - DVec2::splat(0.5)).length() < 1e-12, "{v}: {m}");
    }
    // v without a horizontal part: x is the view's right.
    assert_eq!(matcap_uv(DVec3::X, DVec3::Y), DVec2::new(1.0, 0.5));
}

#[test]
fn the_face_angle_is_the_lights_around_the_up_axis() {
    let (up, fwd) = (DVec3::Y, DVec3::Z);
    assert_eq!(
        face_angle(DVec3::Z, up, fwd),
        (0.0, false),
        "light in front"
    );
    let (t, _) = face_angle(-DVec3::Z, up, fwd);
    assert!((t - PI).abs() < 1e-15, "behind");
    // The object's right is forward × up = −X: read as painted; from +X, mirrored.
    let (t, mirrored) = face_angle(DVec3::new(-1.0, 0.7, 0.0), up, fwd);
    assert!((t - FRAC_PI_2).abs() < 1e-15 && !mirrored);
    let (t, mirrored) = face_angle(DVec3::new(1.0, -0.3, 1.0), up, fwd);
    assert!((t - PI / 4.0).abs() < 1e-15 && mirrored);
    assert_eq!(
        face_angle(DVec3::Y, up, fwd),
        (FRAC_PI_2, false),
        "straight above"
    );
    assert_eq!(
        face_angle(DVec3::ZERO, up, fwd).0,
        0.0,
        "a zero light is the front"
    );
    // A turned object: its axes turn the angle.
    let q = DQuat::from_rotation_y(0.5);
    let (t, _) = face_angle(q * DVec3::Z, q * up, q * fwd);
    assert!(t.abs() < 1e-12);
}

#[test]
fn a_face_shadow_lights_a_texel_while_the_light_is_within_pi_m_and_mirrors() {
    let face = LayerTextures {
        face_shadow: Some(FaceShadow {
            image: "f.png".into(),
            filter: TextureFilter::Nearest,
        }),
        ..Default::default()
    };
    let light = |l: DVec3| {
        let layer = Layer::new(
            l,
            ShadingType::Diffuse,
            Profile::cartoon(1.0).unwrap(),
            Rgba::WHITE,
            Blend::Alpha,
        )
        .unwrap()
        .with_textures(face.clone());
        Badf::new(Rgba::BLACK, vec![layer]).unwrap()
    };
    // m = u of the UVs: the threshold grows across the face (mirrored: 1 − u).
    let texels = source(|_, uv| [uv.x, 0.0, 0.0, 1.0]);
    let from_right = DVec3::new(-1.0, 0.0, 1.0); // θ = π/4 from the object's right
    for (uv, lit_right, lit_left) in [(0.2, false, true), (0.3, true, true), (0.8, true, false)] {
        let p = SurfacePoint::new(DVec3::Z, DVec3::Z).with_uv(DVec2::new(uv, 0.5));
        let r = light(from_right).eval_textured(&p, &ctx(), &LitPoint::default(), &texels)[0];
        let l = light(from_right * DVec3::new(-1.0, 1.0, 1.0)).eval_textured(
            &p,
            &ctx(),
            &LitPoint::default(),
            &texels,
        )[0];
        assert_eq!(
            (r == 1.0, l == 1.0),
            (lit_right, lit_left),
            "u {uv}: {r} {l}"
        );
    }
    // The object's transform turns the face: turned to face the light, every texel is lit.
    let mut p = SurfacePoint::new(DVec3::Z, DVec3::Z).with_uv(DVec2::new(0.01, 0.5));
    p.object = DMat3::from_quat(DQuat::from_rotation_y(-PI / 4.0)) * 2.0;
    let c = light(from_right).eval_textured(&p, &ctx(), &LitPoint::default(), &texels);
    assert_eq!(c[0], 1.0);
    // Without UVs (or the map) the layer is a plain diffuse one.
    let plain = SurfacePoint::new(DVec3::Z, DVec3::Z);
    let b = light(from_right);
    assert_eq!(
        b.eval_textured(&plain, &ctx(), &LitPoint::default(), &texels),
        b.eval_point(&plain, &ctx(), &LitPoint::default())
    );
}

#[test]
fn maps_shift_u_and_mask_rho_at_the_uvs() {
    let maps = |m: f64| {
        let t = LayerTextures {
            shift_map: Some(ShiftMap {
                image: "s.png".into(),
                filter: TextureFilter::Linear,
                amount: 0.4,
            }),
            mask_map: Some(MaskMap {
                image: "k.png".into(),
                filter: TextureFilter::Linear,
            }),
            ..Default::default()
        };
        let texels = source(move |k, _| {
            if k.image == "s.png" {
                [m, 0.0, 0.0, 1.0]
            } else {
                [0.5, 0.0, 0.0, 1.0]
            }
        });
        let b = one_layer(Profile::LAMBERT, t);
        let p = at(0.9).with_uv(DVec2::new(0.3, 0.3));
        b.eval_textured(&p, &ctx(), &LitPoint::default(), &texels)[0]
    };
    // ρ = ½ α(u − s (2m − 1)).
    for m in [0.0, 0.5, 1.0] {
        let want = 0.5 * Profile::LAMBERT.eval(0.9 - 0.4 * (2.0 * m - 1.0));
        assert!((maps(m) - want).abs() < 1e-12, "m {m}");
    }
    assert!(
        maps(1.0) > maps(0.5) && maps(0.5) > maps(0.0),
        "m = 1 grows the lit side"
    );
}

#[test]
fn a_layer_is_drawn_without_a_texture_the_source_lacks() {
    let b = one_layer(Profile::LAMBERT, ramp(RampTarget::Profile, RampAxis::Flat));
    let p = at(0.7).with_uv(DVec2::ONE);
    let without = b.eval_textured(&p, &ctx(), &LitPoint::default(), &NoTexels);
    assert_eq!(without, b.eval_point(&p, &ctx(), &LitPoint::default()));
    assert!((without[0] - Profile::LAMBERT.eval(0.7)).abs() < 1e-12);
}

fn image(w: u32, h: u32, texels: &[[u8; 4]]) -> Image {
    crate::common::rgba8_image(w, h, |x, y| texels[(y * w + x) as usize])
}

#[test]
fn the_cpu_sampler_reads_as_the_gpus_does() {
    let im = image(
        4,
        1,
        &[
            [0, 0, 0, 255],
            [255, 0, 0, 255],
            [0, 255, 0, 255],
            [0, 0, 255, 255],
        ],
    );
    let (clamp, repeat) = (TextureAddress::ClampToEdge, TextureAddress::Repeat);
    let read = |uv: f64, f, a| sample_level0(&im, DVec2::new(uv, 0.5), f, a).unwrap();
    // Nearest: the texel containing the point; its distance from the edge between texels.
    let (t, edge) = read(0.3, TextureFilter::Nearest, clamp);
    assert_eq!(t, [1.0, 0.0, 0.0, 1.0]);
    assert!((edge - 0.2).abs() < 1e-12, "{edge}");
    // One row: v is never an edge; the image's outer edge under clamping is none either.
    let (_, edge) = read(0.01, TextureFilter::Nearest, clamp);
    assert!((edge - 0.04).abs() > 1.0, "{edge}");
    // Linear: texel centres exactly, halfway between two the mean.
    assert_eq!(
        read(0.375, TextureFilter::Linear, clamp).0,
        [1.0, 0.0, 0.0, 1.0]
    );
    let (t, _) = read(0.5, TextureFilter::Linear, clamp);
    assert_eq!(t, [0.5, 0.5, 0.0, 1.0]);
    // Addressing past the edge: clamped to the last texel, or wrapped to the first.
    let (t, _) = read(0.999, TextureFilter::Linear, clamp);
    assert!((t[2] - 1.0).abs() < 1e-12 && t[0].abs() < 1e-12, "{t:?}");
    let (t, _) = read(1.0, TextureFilter::Linear, repeat);
    assert!(
        (t[0] - 0.0).abs() < 1e-12 && (t[2] - 0.5).abs() < 1e-12,
        "{t:?}"
    );
    // The source keys images by name; an unknown one is absent.
    let texels = ImageTexels::new([("a.png".to_string(), &im)]);
    let key = |image: &str| TextureKey {
        image: image.into(),
        filter: TextureFilter::Nearest,
        address: clamp,
    };
    assert!(texels.texel(&key("a.png"), DVec2::splat(0.6)).is_some());
    assert!(texels.texel(&key("b.png"), DVec2::splat(0.6)).is_none());
    assert!((texels.take_nearest_edge() - 0.4).abs() < 1e-12);
    assert_eq!(texels.take_nearest_edge(), f64::MAX, "reset");
}

#[test]
fn bad_texture_parameters_are_errors_at_their_field() {
    let layer = |t: LayerTextures| {
        Layer::new(
            DVec3::Z,
            ShadingType::Diffuse,
            Profile::LAMBERT,
            Rgba::WHITE,
            Blend::Alpha,
        )
        .unwrap()
        .with_textures(t)
    };
    let cases = [
        (
            ramp(
                RampTarget::Color,
                RampAxis::Depth {
                    near: 0.0,
                    far: 1.0,
                },
            ),
            "ramp.axis.near",
        ),
        (
            ramp(
                RampTarget::Color,
                RampAxis::Depth {
                    near: 1.0,
                    far: 1.0,
                },
            ),
            "ramp.axis.far",
        ),
        (
            ramp(
                RampTarget::Color,
                RampAxis::Depth {
                    near: 1.0,
                    far: f64::NAN,
                },
            ),
            "ramp.axis.far",
        ),
        (
            ramp(RampTarget::Color, RampAxis::Orientation { exponent: 101.0 }),
            "ramp.axis.exponent",
        ),
        (
            LayerTextures {
                shift_map: Some(ShiftMap {
                    image: "s.png".into(),
                    filter: TextureFilter::Linear,
                    amount: -0.1,
                }),
                ..Default::default()
            },
            "shift_map.amount",
        ),
        (
            LayerTextures {
                matcap: Some(MatCap {
                    image: " ".into(),
                    filter: TextureFilter::Linear,
                }),
                ..Default::default()
            },
            "matcap.image",
        ),
    ];
    for (t, path) in cases {
        let err = layer(t).validate().expect_err(path);
        assert_eq!(err.path, path, "{err}");
    }
    let mut screen = layer(LayerTextures {
        face_shadow: Some(FaceShadow {
            image: "f.png".into(),
            filter: TextureFilter::Linear,
        }),
        ..Default::default()
    });
    screen.shading = ShadingType::Screen;
    assert_eq!(screen.validate().unwrap_err().path, "face_shadow");
    // Four distinct keys are fine; the same image under two filters is two keys.
    let keyed = |image: &str, filter| {
        layer(LayerTextures {
            ramp: Some(Ramp {
                image: image.into(),
                filter,
                target: RampTarget::Color,
                axis: RampAxis::Flat,
            }),
            ..Default::default()
        })
    };
    let mut b = Badf::new(
        Rgba::BLACK,
        vec![
            keyed("a", TextureFilter::Linear),
            keyed("a", TextureFilter::Nearest),
            keyed("b", TextureFilter::Linear),
            keyed("c", TextureFilter::Linear),
            keyed("a", TextureFilter::Linear),
        ],
    )
    .unwrap();
    assert_eq!(b.texture_keys().len(), 4);
    b.layers.push(keyed("d", TextureFilter::Linear));
    assert_eq!(b.validate().unwrap_err().path, "layers[5].ramp.image");
}
