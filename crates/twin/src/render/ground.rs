//! The ground: the baseplate (studs, top face, sides) and the table plane under it, intersected
//! analytically per pixel. For a fixed camera the ground never changes, so its hits are kept
//! between frames.

use glam::Vec3;

use crate::geometry::{Hit, Ray};
use crate::scene::{Baseplate, Scene, Surface};

/// The first ground hit of one pixel's ray (`t` infinite where the ray misses the ground).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct GroundHit {
    pub(super) hit: Hit,
    pub(super) surface: u32,
}

impl GroundHit {
    pub(super) const MISS: GroundHit = GroundHit {
        hit: Hit {
            t: f32::INFINITY,
            normal: Vec3::Z,
        },
        surface: 0,
    };
}

/// What the ground looks like to the camera: everything its hits depend on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct GroundKey {
    pub(super) camera: rgbd::camera::Camera,
    pub(super) baseplate: Option<(lego::Plate, glam::Vec2)>,
    pub(super) storage: Option<(lego::Plate, glam::Vec2)>,
    pub(super) table_height: f32,
}

impl GroundKey {
    pub(super) fn of(scene: &Scene, camera: &rgbd::camera::Camera) -> GroundKey {
        GroundKey {
            camera: *camera,
            baseplate: scene.baseplate.map(|b| (b.plate, b.origin)),
            storage: scene.storage.map(|b| (b.plate, b.origin)),
            table_height: scene.table_height(),
        }
    }
}

/// The nearest hit of a ray on the plates or the table.
#[inline]
pub(super) fn ground_hit(scene: &Scene, ray: &Ray) -> GroundHit {
    let plates = [
        (scene.baseplate.as_ref(), Surface::Plate),
        (scene.storage.as_ref(), Surface::Storage),
    ];
    let mut best = GroundHit::MISS;
    for (plate, surface) in plates {
        if let Some(hit) = plate.and_then(|p| plate_hit(p, ray, best.hit.t)) {
            best = GroundHit {
                hit,
                surface: surface.code(),
            };
        }
    }
    if best.hit.t.is_finite() {
        return best;
    }
    if ray.dir.z < 0.0 {
        let t = (scene.table_height() - ray.origin.z) * ray.inv_dir.z;
        if t > 0.0 {
            return GroundHit {
                hit: Hit { t, normal: Vec3::Z },
                surface: Surface::Table.code(),
            };
        }
    }
    GroundHit::MISS
}

fn plate_hit(plate: &Baseplate, ray: &Ray, t_max: f32) -> Option<Hit> {
    plate
        .studs()
        .intersect(ray, t_max)
        .or_else(|| plate.body().intersect(ray, t_max))
}
