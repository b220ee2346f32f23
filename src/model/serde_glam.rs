//! Serde helpers: glam vectors and quaternions as RON tuples `(x, y, z)` / `(x, y, z, w)`.

/// `DVec3` as `(x, y, z)`.
pub mod serde_vec3 {
    use bevy::math::DVec3;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Serializes as a tuple.
    pub fn serialize<S: Serializer>(v: &DVec3, s: S) -> Result<S::Ok, S::Error> {
        (v.x, v.y, v.z).serialize(s)
    }

    /// Deserializes from a tuple.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<DVec3, D::Error> {
        let (x, y, z) = <(f64, f64, f64)>::deserialize(d)?;
        Ok(DVec3::new(x, y, z))
    }
}

/// `DQuat` as `(x, y, z, w)`.
pub mod serde_quat {
    use bevy::math::DQuat;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Serializes as a tuple.
    pub fn serialize<S: Serializer>(q: &DQuat, s: S) -> Result<S::Ok, S::Error> {
        (q.x, q.y, q.z, q.w).serialize(s)
    }

    /// Deserializes from a tuple.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<DQuat, D::Error> {
        let (x, y, z, w) = <(f64, f64, f64, f64)>::deserialize(d)?;
        Ok(DQuat::from_xyzw(x, y, z, w))
    }
}
