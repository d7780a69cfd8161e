//! Oriented ellipsoids (the palm of the hand).

use glam::{Mat3, Vec3};

use super::capsule::sphere_entry;
use super::{Aabb, Hit, Ray};

/// An ellipsoid with semi-axes `radii` along the columns of `rotation`, around `centre`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    /// Centre, metres.
    pub centre: Vec3,
    /// Orthonormal axes (columns) of the ellipsoid in the plate frame.
    pub rotation: Mat3,
    /// Semi-axis lengths along those axes, metres.
    pub radii: Vec3,
}

impl Ellipsoid {
    /// The box holding the ellipsoid.
    pub fn bounds(&self) -> Aabb {
        let m = self.rotation * Mat3::from_diagonal(self.radii);
        let half = Vec3::new(m.row(0).length(), m.row(1).length(), m.row(2).length());
        Aabb::new(self.centre - half, self.centre + half)
    }

    /// The nearest hit from outside.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let to_local = self.rotation.transpose();
        let inv_r = self.radii.recip();
        let local = Ray::new(
            to_local * (ray.origin - self.centre) * inv_r,
            to_local * ray.dir * inv_r,
        );
        let t = sphere_entry(&local, Vec3::ZERO, 1.0)?;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let p = local.at(t);
        let normal = (self.rotation * (p * inv_r)).normalize_or(Vec3::Z);
        Some(Hit { t, normal })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flattened_ellipsoid_is_hit_at_its_short_semi_axis() {
        let e = Ellipsoid {
            centre: Vec3::ZERO,
            rotation: Mat3::IDENTITY,
            radii: Vec3::new(0.04, 0.05, 0.01),
        };
        let hit = e
            .intersect(&Ray::new(Vec3::new(0.0, 0.0, 1.0), -Vec3::Z), 10.0)
            .unwrap();
        assert!((hit.t - 0.99).abs() < 1e-5);
        assert!((hit.normal - Vec3::Z).length() < 1e-5);
        let b = e.bounds();
        assert!((b.max - Vec3::new(0.04, 0.05, 0.01)).length() < 1e-6);
    }
}
