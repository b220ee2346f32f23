//! Shared by the editor tests.

use bevy::math::DVec3;
use bevy_badf::model::*;

/// A fresh temporary folder for one test.
pub fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("bevy_badf_editor_{tag}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A specular highlight layer to add.
pub fn highlight() -> Layer {
    Layer {
        light: DVec3::new(0.0, 0.5, 1.0),
        shading: ShadingType::Specular,
        profile: Profile {
            offset: 0.0,
            fall_off: 0.2,
            cut_off: 0.5,
        },
        color: Rgba::new(1.0, 1.0, 1.0, 1.0),
        blend: Blend::Add,
        shape: None,
        scene: Default::default(),
        color_source: Default::default(),
        warp: None,
        textures: Default::default(),
    }
}
