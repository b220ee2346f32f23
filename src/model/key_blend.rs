//! The keyed BADF at given weights: Eq. 9 over the key directions, and its tensor product with
//! a scalar key axis, p(ω, s) = Σ_k Σ_m w_k(ω) w_m(s) p^{k,m}.

use bevy::math::DVec3;

use super::badf::Badf;
use super::color::Rgba;
use super::keys::Keys;
use super::layer::Layer;

impl Keys {
    /// How many entries the tensor product of key directions and axis keys has (key
    /// directions, at least 1, × axis keys, at least 1).
    pub fn grid_len(&self) -> usize {
        let m = self.axis.as_ref().map_or(1, |a| a.keys.len());
        self.keys.len().max(1) * m
    }

    /// Layer `i` at key direction `k` and axis key `m` (entry `m · K + k` of the grid, K the
    /// number of key directions, at least 1): the axis key's values over the key direction's
    /// over `base`.
    pub fn grid_layer(&self, k: usize, m: usize, i: usize, base: &Layer) -> Layer {
        let at_k = match self.keys.get(k) {
            Some(key) => key.layer(i, base),
            None => base.clone(),
        };
        match self.axis.as_ref().and_then(|a| a.keys.get(m)) {
            Some(key) => key.layer(i, &at_k),
            None => at_k,
        }
    }

    /// The BADF at weights `w` (one per key, summing to 1), ignoring any axis: every keyed
    /// parameter is `Σ_k w_k p^k` (Eq. 9); light directions are blended as unit vectors and
    /// renormalised (the base light if the blend cancels out). With no keys, `badf` itself.
    pub fn interpolate(&self, badf: &Badf, w: &[f64]) -> Badf {
        self.blend(badf, w, &[])
    }

    /// The BADF at key direction weights `w` (one per key direction, summing to 1; `[1]`
    /// without key directions) and axis weights `a` ([`KeyAxis::weights`]; empty: the axis is
    /// ignored): the tensor product `Σ_k Σ_m w_k a_m p^{k,m}` over [`Keys::grid_layer`], light
    /// directions blended as unit vectors and renormalised. Without an axis this is Eq. 9.
    pub fn blend(&self, badf: &Badf, w: &[f64], a: &[f64]) -> Badf {
        let axis_keys = if a.is_empty() {
            0
        } else {
            self.axis.as_ref().map_or(0, |x| x.keys.len())
        };
        if self.keys.is_empty() && axis_keys == 0 {
            return badf.clone();
        }
        let (kn, mn) = (self.keys.len().max(1), axis_keys.max(1));
        let grid: Vec<(usize, usize, f64)> = (0..mn)
            .flat_map(|m| (0..kn).map(move |k| (k, m)))
            .map(|(k, m)| {
                let wk = w.get(k).copied().unwrap_or(0.0);
                let am = if axis_keys == 0 {
                    1.0
                } else {
                    a.get(m).copied().unwrap_or(0.0)
                };
                (k, if axis_keys == 0 { usize::MAX } else { m }, wk * am)
            })
            .collect();
        let mut out = badf.clone();
        for (i, (layer, base)) in out.layers.iter_mut().zip(&badf.layers).enumerate() {
            let (mut light, mut t, mut f, mut c, mut color) =
                (DVec3::ZERO, 0.0, 0.0, 0.0, [0.0; 4]);
            let (mut slope, mut shape_offset, mut convex, mut concave) =
                (0.0, 0.0, [0.0; 4], [0.0; 4]);
            let mut shaped = false;
            for &(k, m, wk) in &grid {
                let at = self.grid_layer(k, m, i, base);
                light += wk * at.light_dir();
                t += wk * at.profile.offset;
                f += wk * at.profile.fall_off;
                c += wk * at.profile.cut_off;
                add(&mut color, wk, at.color);
                let s = at.effective_shape();
                shaped |= at.shape.is_some();
                slope += wk * s.slope;
                shape_offset += wk * s.offset;
                add(&mut convex, wk, s.convex);
                add(&mut concave, wk, s.concave);
            }
            let rgba = |c: [f64; 4]| Rgba::new(c[0], c[1], c[2], c[3]).map(|x| x.clamp(0.0, 1.0));
            layer.shape = shaped.then(|| super::Shape {
                slope: slope.clamp(0.0, super::MAX_SLOPE),
                offset: shape_offset.clamp(-core::f64::consts::PI, core::f64::consts::PI),
                convex: rgba(convex),
                concave: rgba(concave),
            });
            layer.light = light.normalize_or(base.light_dir());
            // Convex combinations keep 0 ≤ τ ≤ f ≤ c ≤ π up to round-off; clamp that away.
            layer.profile.offset = t.clamp(0.0, core::f64::consts::PI);
            layer.profile.fall_off = f.clamp(layer.profile.offset, core::f64::consts::PI);
            layer.profile.cut_off = c.clamp(layer.profile.fall_off, core::f64::consts::PI);
            layer.color = rgba(color);
        }
        out
    }
}

/// `acc += w · c`, per channel.
fn add(acc: &mut [f64; 4], w: f64, c: Rgba) {
    for (o, x) in acc.iter_mut().zip(c.to_array()) {
        *o += w * x;
    }
}
