//! The scene lights a lit comparison evaluates the reference with: the lights of a test scene
//! in the model's terms ([`ModelLight`]), the shadow visibility of each at a world point (known
//! from the scene's geometry), and what they give one shading point ([`SheetLights::at`]).

use bevy::math::DVec3;

use crate::model::{LitPoint, MAX_CHANNELS, ModelLight};

/// Which light of a [`SheetLights`] a visibility is asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightRef {
    /// The sun.
    Sun,
    /// Channel n's light.
    Channel(usize),
    /// Point light i (in the order Bevy's clusters list them).
    Point(usize),
    /// Spot light i.
    Spot(usize),
}

/// Shadow visibility V ∈ [0, 1] of a light at a world point.
pub type Visibility = Box<dyn Fn(LightRef, DVec3) -> f64>;

/// The lights of a scene for the reference.
pub struct SheetLights {
    /// The sun.
    pub sun: Option<ModelLight>,
    /// Each channel's light.
    pub channels: [Option<ModelLight>; MAX_CHANNELS],
    /// Point lights (in any order: a per-light layer adds their changes).
    pub points: Vec<ModelLight>,
    /// Spot lights (in any order).
    pub spots: Vec<ModelLight>,
    /// E_ref, lux (`BadfLighting::reference_illuminance`).
    pub reference_illuminance: f64,
    /// Shadow visibility; every point lit when not given.
    pub visibility: Option<Visibility>,
}

impl Default for SheetLights {
    fn default() -> Self {
        Self {
            sun: None,
            channels: [None; MAX_CHANNELS],
            points: Vec::new(),
            spots: Vec::new(),
            reference_illuminance: crate::model::DEFAULT_REFERENCE_ILLUMINANCE,
            visibility: None,
        }
    }
}

impl SheetLights {
    /// What the lights give the world point `at`. Point and spot lights that do not hold it
    /// (out of range; a spot light also outside its outer cone) are left out (they may not
    /// be in the point's cluster); their samples keep `in_range` otherwise.
    pub fn at(&self, at: DVec3) -> LitPoint {
        let v = |r: LightRef| self.visibility.as_ref().map_or(1.0, |f| f(r, at));
        let sample = |l: &ModelLight, r: LightRef| l.sample(at, v(r));
        let listed = |lights: &[ModelLight], make: fn(usize) -> LightRef| {
            lights
                .iter()
                .enumerate()
                .filter_map(|(i, l)| sample(l, make(i)))
                .filter(|s| s.in_range)
                .collect()
        };
        LitPoint {
            sun: self.sun.as_ref().and_then(|l| sample(l, LightRef::Sun)),
            channels: core::array::from_fn(|k| {
                self.channels[k]
                    .as_ref()
                    .and_then(|l| sample(l, LightRef::Channel(k)))
            }),
            points: listed(&self.points, LightRef::Point),
            spots: listed(&self.spots, LightRef::Spot),
            reference_illuminance: self.reference_illuminance,
        }
    }
}
