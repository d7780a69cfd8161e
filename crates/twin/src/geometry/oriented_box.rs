//! Oriented boxes (robot links, tilted parts).

use glam::{Mat3, Vec3};

use super::{Aabb, Hit, Ray};

/// A box with half-extents `half` along the columns of `rotation`, around `centre`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientedBox {
    /// Centre, metres.
    pub centre: Vec3,
    /// Orthonormal axes (columns) of the box in the plate frame.
    pub rotation: Mat3,
    /// Half-extents along those axes, metres.
    pub half: Vec3,
}

impl OrientedBox {
    /// The box holding it.
    pub fn bounds(&self) -> Aabb {
        let m = self.rotation * Mat3::from_diagonal(self.half);
        let half = Vec3::new(
            m.row(0).abs().element_sum(),
            m.row(1).abs().element_sum(),
            m.row(2).abs().element_sum(),
        );
        Aabb::new(self.centre - half, self.centre + half)
    }

    /// The nearest hit from outside.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let to_local = self.rotation.transpose();
        let local = Ray::new(to_local * (ray.origin - self.centre), to_local * ray.dir);
        let hit = Aabb::new(-self.half, self.half).intersect(&local, t_max)?;
        Some(Hit {
            t: hit.t,
            normal: self.rotation * hit.normal,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_turned_45_degrees_is_hit_on_its_edge() {
        let b = OrientedBox {
            centre: Vec3::ZERO,
            rotation: Mat3::from_rotation_z(std::f32::consts::FRAC_PI_4),
            half: Vec3::splat(0.5),
        };
        let hit = b
            .intersect(&Ray::new(Vec3::new(-2.0, 0.0, 0.0), Vec3::X), 10.0)
            .unwrap();
        assert!((hit.t - (2.0 - 0.5 * 2f32.sqrt())).abs() < 1e-5);
        assert!((b.bounds().max.x - 0.5 * 2f32.sqrt()).abs() < 1e-5);
    }
}
