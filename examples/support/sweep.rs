//! The edge-biased BADF generator the error report's parts (a) and (d) share: angles at 0, π/2,
//! π and 1e-7 from either end, ties f = τ and f = c, cut-off widths of 1e-7, lights along,
//! against and across the view, every shading type and blend, colours with 0/1 channels.

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy_badf::model::*;

/// A small deterministic generator (xorshift64*), so the sweep is the same every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn pick(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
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
    pub fn channel(&mut self) -> f64 {
        [0.0, 1.0, self.unit(), self.unit()][self.pick(4)]
    }
    pub fn color(&mut self) -> Rgba {
        Rgba::new(
            self.channel(),
            self.channel(),
            self.channel(),
            self.channel(),
        )
    }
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
    pub fn layer(&mut self) -> Layer {
        Layer {
            light: self.light(),
            shading: ShadingType::ALL[self.pick(3)],
            profile: self.profile(),
            color: self.color(),
            blend: Blend::ALL[self.pick(4)],
            shape: None,
        }
    }
    pub fn badf(&mut self, layers: usize) -> Badf {
        Badf {
            background: self.color(),
            layers: (0..layers).map(|_| self.layer()).collect(),
        }
    }
}
