//! Studs: vertical cylinders with a flat top, alone or as a grid on a brick or plate top.

use glam::{Vec2, Vec3};
use lego::catalogue::{STUD_DIAMETER, STUD_HEIGHT, STUD_PITCH};

use super::{Aabb, Hit, Ray};

/// Stud radius, metres.
pub const STUD_RADIUS: f32 = (STUD_DIAMETER / 2.0) as f32;
const HEIGHT: f32 = STUD_HEIGHT as f32;
const PITCH: f32 = STUD_PITCH as f32;

/// The nearest hit on one stud: a vertical cylinder of radius 2.4 mm around `centre`
/// (x, y) from `base` to `base + STUD_HEIGHT`, closed at the top.
#[inline]
pub fn stud_hit(ray: &Ray, centre: Vec2, base: f32, t_max: f32) -> Option<Hit> {
    let top = base + HEIGHT;
    let ox = ray.origin.x - centre.x;
    let oy = ray.origin.y - centre.y;
    let r2 = STUD_RADIUS * STUD_RADIUS;
    if ray.dir.z < 0.0 {
        let t = (top - ray.origin.z) * ray.inv_dir.z;
        let (px, py) = (ox + t * ray.dir.x, oy + t * ray.dir.y);
        if px * px + py * py <= r2 {
            return (t > 0.0 && t < t_max).then_some(Hit { t, normal: Vec3::Z });
        }
    }
    let a = ray.dir.x * ray.dir.x + ray.dir.y * ray.dir.y;
    if a < 1e-12 {
        return None;
    }
    let b = ox * ray.dir.x + oy * ray.dir.y;
    let c = ox * ox + oy * oy - r2;
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / a;
    if t <= 0.0 || t >= t_max {
        return None;
    }
    let z = ray.origin.z + t * ray.dir.z;
    if z < base || z > top {
        return None;
    }
    let (px, py) = (ox + t * ray.dir.x, oy + t * ray.dir.y);
    Some(Hit {
        t,
        normal: Vec3::new(px, py, 0.0) / STUD_RADIUS,
    })
}

/// A grid of studs on a horizontal face: `cells` stud cells from `origin` (the minimum corner of
/// cell (0, 0)) at height `base`, one stud centred on each cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StudGrid {
    /// Minimum corner (x, y) of cell (0, 0), metres.
    pub origin: Vec2,
    /// Cells along x and y.
    pub cells: [u32; 2],
    /// Height of the face the studs stand on.
    pub base: f32,
}

impl StudGrid {
    /// The box holding every stud.
    pub fn bounds(&self) -> Aabb {
        let size = Vec2::new(self.cells[0] as f32, self.cells[1] as f32) * PITCH;
        Aabb::new(
            self.origin.extend(self.base),
            (self.origin + size).extend(self.base + HEIGHT),
        )
    }

    /// The nearest hit on any stud: only the cells the ray crosses while inside the studs' layer
    /// are tested.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let (t0, t1) = self.bounds().span(ray, t_max)?;
        let (p0, p1) = (ray.at(t0), ray.at(t1));
        let cell = |p: f32, o: f32, n: u32| (((p - o) * (1.0 / PITCH)).max(0.0) as u32).min(n - 1);
        let (xa, xb) = (
            cell(p0.x.min(p1.x), self.origin.x, self.cells[0]),
            cell(p0.x.max(p1.x), self.origin.x, self.cells[0]),
        );
        let (ya, yb) = (
            cell(p0.y.min(p1.y), self.origin.y, self.cells[1]),
            cell(p0.y.max(p1.y), self.origin.y, self.cells[1]),
        );
        // Start the ray just before the layer: the cylinder quadratic loses precision in f32
        // when the origin is far away.
        let start = (t0 - PITCH).max(0.0);
        let near = Ray {
            origin: ray.at(start),
            ..*ray
        };
        let mut best: Option<Hit> = None;
        let mut limit = t_max - start;
        for iy in ya..=yb {
            for ix in xa..=xb {
                let centre = self.origin + (Vec2::new(ix as f32, iy as f32) + 0.5) * PITCH;
                if let Some(hit) = stud_hit(&near, centre, self.base, limit) {
                    limit = hit.t;
                    best = Some(hit);
                }
            }
        }
        best.map(|hit| Hit {
            t: hit.t + start,
            ..hit
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_down_a_stud_stops_on_its_top_and_one_between_studs_passes() {
        let grid = StudGrid {
            origin: Vec2::ZERO,
            cells: [2, 2],
            base: 0.0,
        };
        let down = Vec3::new(0.0, 0.0, -1.0);
        let on_stud = Ray::new(Vec3::new(0.004, 0.012, 1.0), down);
        let hit = grid.intersect(&on_stud, 10.0).unwrap();
        assert!((hit.t - (1.0 - HEIGHT)).abs() < 1e-6);
        assert_eq!(hit.normal, Vec3::Z);
        let between = Ray::new(Vec3::new(0.008, 0.008, 1.0), down);
        assert!(grid.intersect(&between, 10.0).is_none());
    }

    #[test]
    fn a_level_ray_meets_the_side_of_the_first_stud() {
        let grid = StudGrid {
            origin: Vec2::ZERO,
            cells: [3, 1],
            base: 0.0,
        };
        let ray = Ray::new(Vec3::new(-1.0, 0.004, 0.001), Vec3::X);
        let hit = grid.intersect(&ray, 10.0).unwrap();
        assert!((hit.t - (1.0 + 0.004 - STUD_RADIUS)).abs() < 1e-5);
        assert!((hit.normal - (-Vec3::X)).length() < 1e-3, "{hit:?}");
    }
}
