//! Preparing a material again without writing it: when something the render world binds for a
//! material changes outside the asset (its key weights are solved, the κ texture is re-created,
//! a failed texture loads), the plugin sends the asset's `Modified` event itself, which is what
//! makes Bevy's render world extract and prepare it again (`extract_render_asset`). The asset
//! keeps what the artist authored; no system writes it for the plugin's bookkeeping.

use bevy::platform::collections::HashSet;
use bevy::prelude::*;

use super::BadfMaterial;

/// Materials to prepare again this frame (a resource; any plugin system may add to it).
#[derive(Resource, Default, Debug)]
pub struct PrepareAgain(HashSet<AssetId<BadfMaterial>>);

impl PrepareAgain {
    /// Asks for the material `id` to be prepared again (its bind group rebuilt).
    pub fn request(&mut self, id: AssetId<BadfMaterial>) {
        self.0.insert(id);
    }

    /// Whether nothing is asked for.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Sends one `AssetEvent::Modified` for each material asked for (the last of the material's
/// maintenance systems, before the render world extracts). A frame with no request costs no
/// work.
pub fn send_prepare_again(
    mut again: ResMut<PrepareAgain>,
    materials: Res<Assets<BadfMaterial>>,
    mut events: MessageWriter<AssetEvent<BadfMaterial>>,
) {
    if again.is_empty() {
        return;
    }
    for id in again.0.drain() {
        if materials.contains(id) {
            events.write(AssetEvent::Modified { id });
        }
    }
}
