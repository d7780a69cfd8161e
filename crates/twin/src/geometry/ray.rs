//! Rays and hits.

use glam::Vec3;

/// A ray `origin + t · dir`, with the reciprocal direction cached for slab tests.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Start point, plate frame, metres.
    pub origin: Vec3,
    /// Direction (not necessarily unit length).
    pub dir: Vec3,
    /// Component-wise reciprocal of `dir`, with zero components replaced by a huge finite value.
    pub inv_dir: Vec3,
}

impl Ray {
    /// The ray from `origin` along `dir`.
    pub fn new(origin: Vec3, dir: Vec3) -> Ray {
        let safe = |d: f32| {
            if d.abs() < 1e-20 {
                1e20_f32.copysign(d)
            } else {
                1.0 / d
            }
        };
        Ray {
            origin,
            dir,
            inv_dir: Vec3::new(safe(dir.x), safe(dir.y), safe(dir.z)),
        }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}

/// Where a ray meets a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// Outward unit surface normal at the hit.
    pub normal: Vec3,
}

impl Hit {
    /// The nearer of two optional hits.
    pub fn nearer(a: Option<Hit>, b: Option<Hit>) -> Option<Hit> {
        match (a, b) {
            (Some(a), Some(b)) => Some(if b.t < a.t { b } else { a }),
            (a, None) => a,
            (None, b) => b,
        }
    }
}
