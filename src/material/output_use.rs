//! The material's side of [`crate::output`]: whether some material has the authored output, so
//! the output builds and updates its inverse tables only then (the output reads no material).

use bevy::prelude::*;

use super::BadfMaterial;
use crate::output::{AuthoredOutputInUse, BadfOutput};

/// Sets [`AuthoredOutputInUse`] from the materials, in a frame where they changed (added,
/// edited, removed); other frames cost no work. A
/// [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system in
/// [`BadfOutputSystems::Inputs`](crate::output::BadfOutputSystems::Inputs).
pub fn track_authored_output(
    materials: Res<Assets<BadfMaterial>>,
    mut in_use: ResMut<AuthoredOutputInUse>,
) {
    if !materials.is_changed() {
        return;
    }
    let authored = materials
        .iter()
        .any(|(_, m)| m.output == BadfOutput::Authored);
    in_use.set_if_neq(AuthoredOutputInUse(authored));
}
