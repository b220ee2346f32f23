//! An entity frame's texels in the scene table: the rotation that carries the material
//! frame's space into the entity frame's, and the entity frame's space.

use bevy::math::Vec4;

use crate::scene_table::ENTITY_FRAME_TEXELS;

use crate::model::IlluminationFrame;

/// The [`ENTITY_FRAME_TEXELS`] texels of an entity drawn with `entity`'s frame on a material
/// whose uniform holds its lights in `material`'s: the unit quaternion (xyzw, w ≥ 0) of
/// Mᵀ = R_material · R_entity⁻¹, which carries a vector of the entity frame's space into the
/// material frame's (a layer light l there is M l in the entity frame's), then (the entity
/// frame's space code, 1 (a written row), 0, 0). The shader carries the fragment's normal and
/// view vector by Mᵀ, so every layer keeps its prepared light.
pub fn entity_frame_row(
    material: &IlluminationFrame,
    entity: &IlluminationFrame,
) -> [Vec4; ENTITY_FRAME_TEXELS] {
    let q = (material.rotation.normalize() * entity.rotation.normalize().inverse())
        .normalize()
        .as_quat();
    let q = if q.w < 0.0 { -q } else { q };
    [
        Vec4::from(q),
        Vec4::new(entity.space as u32 as f32, 1.0, 0.0, 0.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::math::{DQuat, DVec3, Quat};

    /// Mᵀ's inverse carries the material frame's lights to where the entity's frame puts them.
    #[test]
    fn the_row_carries_material_lights_to_the_entity_frame() {
        let material = IlluminationFrame::world(DQuat::from_rotation_y(0.7));
        let entity =
            IlluminationFrame::view(DQuat::from_euler(bevy::math::EulerRot::YXZ, -0.4, 1.1, 0.2));
        let row = entity_frame_row(&material, &entity);
        let back = Quat::from_vec4(row[0]);
        assert!(back.w >= 0.0 && (back.length() - 1.0).abs() < 1e-6);
        let l = DVec3::new(0.3, -0.5, 0.8).normalize();
        let got = back.inverse() * material.to_space(l).as_vec3();
        let want = entity.to_space(l).as_vec3();
        assert!(got.distance(want) < 1e-6, "{got} vs {want}");
        assert_eq!(row[1], Vec4::new(1.0, 1.0, 0.0, 0.0), "view space, written");
        let world = entity_frame_row(&material, &IlluminationFrame::world(DQuat::IDENTITY));
        assert_eq!(world[1].x, 0.0);
        assert!(world[0].is_finite());
    }
}
