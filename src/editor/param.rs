//! The profile parameters as the editor moves them: offset, fall-off and cut-off, each a value
//! of u and an isocurve on the surface.

use crate::model::Profile;

/// One of the three profile parameters of Eq. 5, each a value of u (rad) and each drawn on the
/// surface as an isocurve (Figure 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ProfileParam {
    /// Offset τ: where the profile starts falling (ρ = 1 for u ≤ τ).
    Offset,
    /// Fall-off f: where the profile has its inflection point.
    FallOff,
    /// Cut-off c: where the profile reaches 0.
    CutOff,
}

impl ProfileParam {
    /// All three, in the order offset ≤ fall-off ≤ cut-off.
    pub const ALL: [ProfileParam; 3] = [Self::Offset, Self::FallOff, Self::CutOff];

    /// The parameter's value in `profile` (rad).
    pub fn get(self, profile: &Profile) -> f64 {
        match self {
            Self::Offset => profile.offset,
            Self::FallOff => profile.fall_off,
            Self::CutOff => profile.cut_off,
        }
    }

    /// The parameter's name as the preset file spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Offset => "offset",
            Self::FallOff => "fall_off",
            Self::CutOff => "cut_off",
        }
    }

    /// `profile` with this parameter set to `value` (rad, clamped to [0, π]); the other two
    /// are pushed along so that offset ≤ fall-off ≤ cut-off still holds, as dragging one
    /// isocurve across another pushes it.
    pub fn set(self, profile: Profile, value: f64) -> Profile {
        let v = if value.is_finite() {
            value.clamp(0.0, core::f64::consts::PI)
        } else {
            self.get(&profile)
        };
        let mut p = profile;
        match self {
            Self::Offset => {
                p.offset = v;
                p.fall_off = p.fall_off.max(v);
                p.cut_off = p.cut_off.max(v);
            }
            Self::FallOff => {
                p.fall_off = v;
                p.offset = p.offset.min(v);
                p.cut_off = p.cut_off.max(v);
            }
            Self::CutOff => {
                p.cut_off = v;
                p.fall_off = p.fall_off.min(v);
                p.offset = p.offset.min(v);
            }
        }
        p
    }
}
