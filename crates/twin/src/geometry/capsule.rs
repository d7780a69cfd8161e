//! Capsules: a segment swept by a sphere (fingers, forearm, robot links).

use glam::Vec3;

use super::{Aabb, Hit, Ray};

/// The points within `radius` of the segment from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// One end of the axis.
    pub a: Vec3,
    /// The other end of the axis.
    pub b: Vec3,
    /// Radius, metres.
    pub radius: f32,
}

impl Capsule {
    /// The box holding the capsule.
    pub fn bounds(&self) -> Aabb {
        let r = Vec3::splat(self.radius);
        Aabb::new(self.a.min(self.b) - r, self.a.max(self.b) + r)
    }

    /// The nearest hit from outside.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let ba = self.b - self.a;
        let oa = ray.origin - self.a;
        let baba = ba.dot(ba);
        let bard = ba.dot(ray.dir);
        let baoa = ba.dot(oa);
        let rdoa = ray.dir.dot(oa);
        let oaoa = oa.dot(oa);
        let rdrd = ray.dir.dot(ray.dir);
        let r2 = self.radius * self.radius;
        let a = baba * rdrd - bard * bard;
        let b = baba * rdoa - baoa * bard;
        let c = baba * oaoa - baoa * baoa - r2 * baba;
        let mut t = f32::INFINITY;
        if a > 1e-20 {
            let h = b * b - a * c;
            if h >= 0.0 {
                let side = (-b - h.sqrt()) / a;
                let y = baoa + side * bard;
                if y > 0.0 && y < baba {
                    t = side;
                }
            }
        }
        if !t.is_finite() {
            // The ray misses the cylindrical part: try the end cap the ray would meet first.
            for centre in [self.a, self.b] {
                if let Some(s) = sphere_entry(ray, centre, r2) {
                    t = t.min(s);
                }
            }
        }
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let p = ray.at(t);
        let along = ((p - self.a).dot(ba) / baba).clamp(0.0, 1.0);
        let normal = (p - (self.a + ba * along)).normalize_or(Vec3::Z);
        Some(Hit { t, normal })
    }
}

/// The entry parameter of a ray into the sphere of squared radius `r2` around `centre`.
pub(super) fn sphere_entry(ray: &Ray, centre: Vec3, r2: f32) -> Option<f32> {
    let oc = ray.origin - centre;
    let a = ray.dir.dot(ray.dir);
    let b = oc.dot(ray.dir);
    let c = oc.dot(oc) - r2;
    let h = b * b - a * c;
    (h >= 0.0).then(|| (-b - h.sqrt()) / a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_the_side_and_the_rounded_end() {
        let c = Capsule {
            a: Vec3::ZERO,
            b: Vec3::new(1.0, 0.0, 0.0),
            radius: 0.1,
        };
        let down = Vec3::new(0.0, 0.0, -1.0);
        let side = c.intersect(&Ray::new(Vec3::new(0.5, 0.0, 1.0), down), 10.0);
        assert!((side.unwrap().t - 0.9).abs() < 1e-5);
        let end = c
            .intersect(&Ray::new(Vec3::new(1.05, 0.0, 1.0), down), 10.0)
            .unwrap();
        let expected = 1.0 - (0.01_f32 - 0.0025).sqrt();
        assert!((end.t - expected).abs() < 1e-5);
        assert!(
            c.intersect(&Ray::new(Vec3::new(1.2, 0.0, 1.0), down), 10.0)
                .is_none()
        );
    }
}
