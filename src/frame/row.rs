//! An entity frame's texels in the scene table: the entity frame's rotation and its space. The
//! vertex stage composes it with the material frame's rotation (in the material's uniform), so
//! one slot serves every entity with the same source, whatever its material.

use bevy::math::Vec4;

use crate::scene_table::ENTITY_FRAME_TEXELS;

use crate::model::IlluminationFrame;

/// The [`ENTITY_FRAME_TEXELS`] texels of a slot holding `entity`'s frame: the unit quaternion
/// (xyzw, w ≥ 0) of its rotation R_entity, then (its space code, 1 (a written row), 0, 0). A
/// draw on a material whose uniform holds its lights under R_material carries the fragment's
/// normal and view vector by Mᵀ = R_material · R_entity⁻¹ (`entity_frame.wgsl`), so every layer
/// keeps its prepared light.
pub fn entity_frame_row(entity: &IlluminationFrame) -> [Vec4; ENTITY_FRAME_TEXELS] {
    let q = entity.rotation.normalize().as_quat();
    let q = if q.w < 0.0 { -q } else { q };
    [
        Vec4::from(q),
        Vec4::new(entity.space as u32 as f32, 1.0, 0.0, 0.0),
    ]
}

/// Mᵀ = R_material · R_entity⁻¹ from a row's quaternion and the material frame's (xyzw), as
/// the vertex stage composes it (`entity_frame.wgsl`, `frame_to_material`): a unit quaternion
/// with w ≥ 0.
pub fn compose_to_material(material: Vec4, entity: Vec4) -> Vec4 {
    let q = bevy::math::Quat::from_vec4(material) * bevy::math::Quat::from_vec4(entity).conjugate();
    let q = Vec4::from(q);
    if q.w < 0.0 { -q } else { q }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::math::{DQuat, DVec3, Quat};

    /// Mᵀ (the material's rotation composed with the row's) carries the material frame's
    /// lights back to where the entity's frame puts them.
    #[test]
    fn the_row_carries_material_lights_to_the_entity_frame() {
        let material = IlluminationFrame::world(DQuat::from_rotation_y(0.7));
        let entity =
            IlluminationFrame::view(DQuat::from_euler(bevy::math::EulerRot::YXZ, -0.4, 1.1, 0.2));
        let row = entity_frame_row(&entity);
        assert!(row[0].w >= 0.0 && (row[0].length() - 1.0).abs() < 1e-6);
        let m = Vec4::from(material.rotation.as_quat());
        let back = Quat::from_vec4(compose_to_material(m, row[0]));
        assert!(back.w >= 0.0 && (back.length() - 1.0).abs() < 1e-6);
        let l = DVec3::new(0.3, -0.5, 0.8).normalize();
        let got = back.inverse() * material.to_space(l).as_vec3();
        let want = entity.to_space(l).as_vec3();
        assert!(got.distance(want) < 1e-6, "{got} vs {want}");
        assert_eq!(row[1], Vec4::new(1.0, 1.0, 0.0, 0.0), "view space, written");
        let world = entity_frame_row(&IlluminationFrame::world(DQuat::IDENTITY));
        assert_eq!(world[1].x, 0.0);
        assert_eq!(world[0], Vec4::new(0.0, 0.0, 0.0, 1.0));
    }
}
