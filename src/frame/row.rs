//! An entity frame's texels in the scene table: the rotation that carries the material
//! frame's space into the entity frame's, and the entity frame's space.

use bevy::math::{Mat3, Vec4};

use crate::model::IlluminationFrame;

/// The [`ENTITY_FRAME_TEXELS`](crate::scene_table::ENTITY_FRAME_TEXELS) texels of an entity
/// drawn with `entity`'s frame on a material whose uniform holds its lights in `material`'s:
/// the columns of M = R_entity · R_material⁻¹ (a layer light l in the material frame's space
/// is M l in the entity frame's), with w = the entity frame's space code, 1 (a written row),
/// 0. The shader carries the fragment's normal and view vector the other way (Mᵀ), so every
/// layer keeps its prepared light.
pub fn entity_frame_row(material: &IlluminationFrame, entity: &IlluminationFrame) -> [Vec4; 3] {
    let m = Mat3::from_quat(
        (entity.rotation.normalize() * material.rotation.normalize().inverse()).as_quat(),
    );
    [
        m.x_axis.extend(entity.space as u32 as f32),
        m.y_axis.extend(1.0),
        m.z_axis.extend(0.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::math::{DQuat, DVec3, Vec3};

    /// M carries the material frame's lights to where the entity's frame puts them.
    #[test]
    fn the_row_carries_material_lights_to_the_entity_frame() {
        let material = IlluminationFrame::world(DQuat::from_rotation_y(0.7));
        let entity =
            IlluminationFrame::view(DQuat::from_euler(bevy::math::EulerRot::YXZ, -0.4, 1.1, 0.2));
        let row = entity_frame_row(&material, &entity);
        let m = Mat3::from_cols(row[0].truncate(), row[1].truncate(), row[2].truncate());
        let l = DVec3::new(0.3, -0.5, 0.8).normalize();
        let got = m * material.to_space(l).as_vec3();
        let want = entity.to_space(l).as_vec3();
        assert!(got.distance(want) < 1e-6, "{got} vs {want}");
        assert_eq!(row[0].w, 1.0, "the entity frame is in view space");
        assert_eq!(row[1].w, 1.0);
        let world = entity_frame_row(&material, &IlluminationFrame::world(DQuat::IDENTITY));
        assert_eq!(world[0].w, 0.0);
        assert!(
            (Mat3::from_cols(
                world[0].truncate(),
                world[1].truncate(),
                world[2].truncate()
            ) * Vec3::Z)
                .is_finite()
        );
    }
}
