//! Tracing one pixel: the nearest hit among the tile's items, the baseplate and the table, then
//! shading with ambient and directional light and the shadow test.

use glam::Vec3;

use super::gbuffer::Sample;
use super::ground::{GroundHit, ground_hit};
use super::items::Items;
use super::shadow::ShadowGrid;
use crate::geometry::{Hit, Ray};
use crate::scene::{Scene, Surface};
use rgbd::colour::LUMA;

const TABLE: u32 = Surface::Table.code();

/// The glossy highlight of a surface with `normal` seen along `view` under a light towards
/// `to_light` (Blinn–Phong, plastic's sharp lobe).
#[inline]
fn highlight(normal: Vec3, view: Vec3, to_light: Vec3) -> f32 {
    let half = (to_light - view.normalize()).normalize_or_zero();
    normal.dot(half).max(0.0).powi(48)
}

pub(super) struct Tracer<'a> {
    pub(super) scene: &'a Scene,
    pub(super) items: &'a Items,
    pub(super) shadows: Option<&'a ShadowGrid>,
}

impl Tracer<'_> {
    /// The shaded sample of the ray from `origin` along `dir`, testing the items in `list`.
    #[inline]
    pub(super) fn sample(
        &self,
        origin: Vec3,
        dir: Vec3,
        list: &[u32],
        ground: &GroundHit,
    ) -> Sample {
        let nearest = if list.is_empty() {
            self.ground_only(ground)
        } else {
            self.nearest_with_albedo(&Ray::new(origin, dir), list, ground)
        };
        let Some((hit, albedo, surface)) = nearest else {
            return Sample {
                colour: (self.scene.background * self.scene.lighting.tint).to_array(),
                ..Sample::default()
            };
        };
        let p = origin + dir * hit.t;
        let scene = self.scene;
        let light = &scene.lighting;
        let albedo = if surface == TABLE && !scene.table_pattern.is_plain() {
            albedo * scene.table_pattern.factor(p.x, p.y)
        } else {
            albedo
        };
        let lambert = hit.normal.dot(light.sun_direction).max(0.0);
        let lit = lambert > 0.0
            && !self
                .shadows
                .is_some_and(|grid| grid.occluded(self.items, p, hit.normal));
        let irradiance = light.ambient + if lit { light.sun * lambert } else { 0.0 };
        let facing = -hit.normal.dot(dir) / dir.length();
        let mut colour = albedo * light.tint * irradiance;
        for fill in light.fills.iter().filter(|f| f.is_on()) {
            colour += albedo * fill.irradiance * hit.normal.dot(fill.direction).max(0.0);
        }
        if lit
            && scene.brick_gloss > 0.0
            && matches!(Surface::from_code(surface), Surface::Brick(_))
        {
            colour += light.tint
                * (light.sun * scene.brick_gloss * highlight(hit.normal, dir, light.sun_direction));
        }
        Sample {
            colour: colour.to_array(),
            depth: hit.t,
            surface,
            facing,
            reflectance: albedo.dot(LUMA),
        }
    }

    /// The nearest hit among the listed items, the baseplate and the table, with what was hit.
    pub(super) fn nearest(&self, ray: &Ray, list: &[u32]) -> Option<(Hit, Surface)> {
        let ground = ground_hit(self.scene, ray);
        self.nearest_with_albedo(ray, list, &ground)
            .map(|(hit, _, surface)| (hit, Surface::from_code(surface)))
    }

    #[inline]
    fn nearest_with_albedo(
        &self,
        ray: &Ray,
        list: &[u32],
        ground: &GroundHit,
    ) -> Option<(Hit, Vec3, u32)> {
        let mut best: Option<(Hit, Vec3, u32)> = None;
        let mut limit = ground.hit.t;
        for &i in list {
            let item = &self.items.list[i as usize];
            if let Some(hit) = item.intersect(ray, limit) {
                limit = hit.t;
                best = Some((hit, item.albedo(), item.surface()));
            }
        }
        best.or_else(|| self.ground_only(ground))
    }

    /// The ground hit with its albedo, if the ray meets the ground.
    #[inline]
    fn ground_only(&self, ground: &GroundHit) -> Option<(Hit, Vec3, u32)> {
        ground.hit.t.is_finite().then(|| {
            let albedo = match Surface::from_code(ground.surface) {
                Surface::Plate => self.scene.baseplate.map_or(Vec3::ZERO, |p| p.albedo),
                Surface::Storage => self.scene.storage.map_or(Vec3::ZERO, |p| p.albedo),
                _ => self.scene.table_albedo,
            };
            (ground.hit, albedo, ground.surface)
        })
    }
}
