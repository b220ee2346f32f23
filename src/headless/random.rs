//! Random valid BADFs biased to the edges of every range — angles at 0, π/2 and π and 1e-7
//! from either end, ties f = τ and f = c, cut-off widths of 1e-7, lights along, against and
//! across the view, every shading type and blend, colour channels at 0 and 1, shape features
//! with zero to huge slopes and ±π offsets, curvatures from 0 to ±1e6: the one generator the
//! GPU sweep, the f32-against-f64 tests and the error report draw from. Deterministic
//! (xorshift64*), so a seed gives the same BADFs on every run.

use core::f64::consts::PI;

use bevy::math::DVec3;

use crate::model::{Badf, Blend, Layer, MAX_SLOPE, Profile, Rgba, ShadingType, Shape};

/// An edge-biased generator of BADF parts; see the module docs.
#[derive(Clone, Debug)]
pub struct EdgeBiased(u64);

impl EdgeBiased {
    /// A generator from `seed` (any value; 0 is replaced by a fixed non-zero state).
    pub fn new(seed: u64) -> Self {
        Self(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `0..n` (`n ≥ 1`).
    pub fn pick(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// An angle in `[0, π]` (rad): one of the edges, or uniform.
    pub fn angle(&mut self) -> f64 {
        [
            0.0,
            PI,
            PI / 2.0,
            1e-7,
            PI - 1e-7,
            PI * self.unit(),
            PI * self.unit(),
        ][self.pick(7)]
    }

    /// A colour channel: 0, 1 or uniform.
    pub fn channel(&mut self) -> f64 {
        [0.0, 1.0, self.unit(), self.unit()][self.pick(4)]
    }

    /// A colour with edge-biased channels (alpha too).
    pub fn color(&mut self) -> Rgba {
        Rgba::new(
            self.channel(),
            self.channel(),
            self.channel(),
            self.channel(),
        )
    }

    /// A light direction (not unit): +Z, −Z, +X, or a random vector longer than 0.05.
    pub fn light(&mut self) -> DVec3 {
        match self.pick(4) {
            0 => DVec3::Z,
            1 => -DVec3::Z,
            2 => DVec3::X,
            _ => loop {
                let v = DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 - 1.0;
                if v.length() > 0.05 {
                    break v;
                }
            },
        }
    }

    /// A uniformly distributed unit vector (rejection sampling in the unit ball).
    pub fn unit_vector(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 - 1.0;
            if (0.05..=1.0).contains(&v.length()) {
                return v.normalize();
            }
        }
    }

    /// A valid profile of edge-biased angles, with ties f = c, f = τ and a 1e-7 cut-off width
    /// among the cases.
    pub fn profile(&mut self) -> Profile {
        let mut v = [self.angle(), self.angle(), self.angle()];
        v.sort_by(f64::total_cmp);
        match self.pick(4) {
            0 => v[2] = v[1],
            1 => v[1] = v[0],
            2 => v[2] = (v[1] + 1e-7).min(PI),
            _ => {}
        }
        Profile::new(v[0], v[1], v[2]).expect("sorted angles are valid")
    }

    /// Shape features: slopes 0, 1e-3, 1, 1e3, [`MAX_SLOPE`] or uniform in `[0, 5]`; offsets
    /// ±π, 0 or uniform.
    pub fn shape(&mut self) -> Shape {
        let slope = [0.0, 1e-3, 1.0, 1e3, MAX_SLOPE, 5.0 * self.unit()][self.pick(6)];
        let offset = [-PI, PI, 0.0, (2.0 * self.unit() - 1.0) * PI][self.pick(4)];
        Shape {
            slope,
            offset,
            convex: self.color(),
            concave: self.color(),
        }
    }

    /// A curvature κ: 0, up to ±1e6, or moderate (±8).
    pub fn kappa(&mut self) -> f64 {
        match self.pick(6) {
            0 => 0.0,
            1 => (2.0 * self.unit() - 1.0) * 1e6,
            _ => (2.0 * self.unit() - 1.0) * 8.0,
        }
    }

    /// A layer without shape features.
    pub fn layer(&mut self) -> Layer {
        Layer {
            light: self.light(),
            shading: ShadingType::ALL[self.pick(3)],
            profile: self.profile(),
            color: self.color(),
            blend: Blend::ALL[self.pick(4)],
            shape: None,
            scene: Default::default(),
            color_source: Default::default(),
            warp: None,
            textures: Default::default(),
        }
    }

    /// A BADF of `layers` layers without shape features.
    pub fn badf(&mut self, layers: usize) -> Badf {
        Badf {
            background: self.color(),
            layers: (0..layers).map(|_| self.layer()).collect(),
        }
    }

    /// A BADF of `layers` layers, about half of them with shape features.
    pub fn shaped_badf(&mut self, layers: usize) -> Badf {
        let mut badf = self.badf(layers);
        for layer in &mut badf.layers {
            if self.pick(2) == 0 {
                layer.shape = Some(self.shape());
            }
        }
        badf
    }
}
