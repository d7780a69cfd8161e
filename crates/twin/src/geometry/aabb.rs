//! Axis-aligned boxes: brick bodies, the baseplate, bounds.

use glam::Vec3;

use super::{Hit, Ray};

/// An axis-aligned box `[min, max]`, plate frame, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: Vec3,
    /// Maximum corner.
    pub max: Vec3,
}

impl Aabb {
    /// The box with corners `min` and `max`.
    pub const fn new(min: Vec3, max: Vec3) -> Aabb {
        Aabb { min, max }
    }

    /// The empty box (the identity of [`Aabb::union`]).
    pub const EMPTY: Aabb = Aabb::new(Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));

    /// The smallest box holding both.
    pub fn union(self, other: Aabb) -> Aabb {
        Aabb::new(self.min.min(other.min), self.max.max(other.max))
    }

    /// The smallest box holding `self` and the point.
    pub fn including(self, p: Vec3) -> Aabb {
        Aabb::new(self.min.min(p), self.max.max(p))
    }

    /// The eight corners.
    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            Vec3::new(a.x, a.y, a.z),
            Vec3::new(b.x, a.y, a.z),
            Vec3::new(a.x, b.y, a.z),
            Vec3::new(b.x, b.y, a.z),
            Vec3::new(a.x, a.y, b.z),
            Vec3::new(b.x, a.y, b.z),
            Vec3::new(a.x, b.y, b.z),
            Vec3::new(b.x, b.y, b.z),
        ]
    }

    /// The parameter interval `(entry, exit)` over which the ray is inside the box, clipped to
    /// `(0, t_max)`; `None` when it misses.
    #[inline]
    pub fn span(&self, ray: &Ray, t_max: f32) -> Option<(f32, f32)> {
        let t1 = (self.min - ray.origin) * ray.inv_dir;
        let t2 = (self.max - ray.origin) * ray.inv_dir;
        let near = t1.min(t2).max_element().max(0.0);
        let far = t1.max(t2).min_element().min(t_max);
        (near <= far).then_some((near, far))
    }

    /// The nearest hit on the box's surface from outside.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let t1 = (self.min - ray.origin) * ray.inv_dir;
        let t2 = (self.max - ray.origin) * ray.inv_dir;
        let near3 = t1.min(t2);
        let near = near3.max_element();
        let far = t1.max(t2).min_element();
        if near > far || near <= 0.0 || near >= t_max {
            return None;
        }
        let normal = if near == near3.x {
            Vec3::new(-ray.dir.x.signum(), 0.0, 0.0)
        } else if near == near3.y {
            Vec3::new(0.0, -ray.dir.y.signum(), 0.0)
        } else {
            Vec3::new(0.0, 0.0, -ray.dir.z.signum())
        };
        Some(Hit { t: near, normal })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_the_face_the_ray_enters() {
        let b = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let down = Ray::new(Vec3::new(0.5, 0.5, 3.0), Vec3::new(0.0, 0.0, -1.0));
        let hit = b.intersect(&down, 10.0).unwrap();
        assert!((hit.t - 2.0).abs() < 1e-6);
        assert_eq!(hit.normal, Vec3::Z);
        let side = Ray::new(Vec3::new(-1.0, 0.5, 0.5), Vec3::new(1.0, 0.0, 0.1));
        assert_eq!(b.intersect(&side, 10.0).unwrap().normal, -Vec3::X);
        let miss = Ray::new(Vec3::new(2.0, 2.0, 3.0), Vec3::new(0.0, 0.0, -1.0));
        assert!(b.intersect(&miss, 10.0).is_none());
        assert!(b.intersect(&down, 1.5).is_none());
    }
}
