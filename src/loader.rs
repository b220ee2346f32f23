//! Presets as Bevy assets: the loader of `*.badf.ron` files, which turns each into a
//! [`BadfPreset`] with a ready [`BadfMaterial`]. It sits above both the file format
//! ([`crate::preset`], which knows nothing of Bevy's renderer) and the material.

use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::prelude::*;

use crate::material::BadfMaterial;
use crate::preset::{Preset, PresetError, PresetProblem, parse_preset};

/// Adds the [`BadfPreset`] asset and its loader; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct BadfPresetPlugin;

impl Plugin for BadfPresetPlugin {
    fn build(&self, app: &mut App) {
        app.init_asset::<BadfPreset>()
            .init_asset_loader::<BadfPresetLoader>();
    }
}

/// A loaded preset: its model values and a ready material (also the labelled asset
/// `"FILE.badf.ron#material"`, which can be loaded directly as a `Handle<BadfMaterial>`).
#[derive(Asset, TypePath, Debug, Clone)]
pub struct BadfPreset {
    /// The preset.
    pub preset: Preset,
    /// Its material (frame and keys as the preset gives them).
    pub material: Handle<BadfMaterial>,
}

/// Loads `*.badf.ron` files into [`BadfPreset`]s. A broken file fails to load with a
/// [`PresetError`]; on a hot reload Bevy then keeps the last good asset.
#[derive(Default, TypePath)]
pub struct BadfPresetLoader;

impl AssetLoader for BadfPresetLoader {
    type Asset = BadfPreset;
    type Settings = ();
    type Error = PresetError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<BadfPreset, PresetError> {
        let file = load_context.path().to_string();
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .await
            .map_err(|e| io_error(&file, e.to_string()))?;
        let text = String::from_utf8(bytes).map_err(|e| io_error(&file, e.to_string()))?;
        let preset = parse_preset(&text, &file)?;
        let mut material = BadfMaterial::from(preset.badf.clone()).with_frame(preset.frame);
        material.keys = preset.keys.clone();
        material.load_layer_images(|path, settings| {
            load_context
                .load_builder()
                .with_settings(settings)
                .load(path)
        });
        let material = load_context.add_labeled_asset("material".to_string(), material);
        Ok(BadfPreset { preset, material })
    }

    fn extensions(&self) -> &[&str] {
        &["badf.ron"]
    }
}

fn io_error(file: &str, message: String) -> PresetError {
    PresetError {
        file: file.to_string(),
        line: 1,
        col: 1,
        path: String::new(),
        problem: PresetProblem::Io(message),
    }
}
