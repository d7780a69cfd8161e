//! The scene flattened into one list of things a ray can hit, each with its bounds and material.

use glam::Vec3;

use crate::geometry::{Aabb, Hit, Ray, Shape, StudGrid};
use crate::scene::{BrickInstance, Scene, Surface};

/// Something a ray can hit.
#[derive(Clone, Copy, Debug)]
pub(super) enum Item {
    /// A brick body with its studs and the box holding both.
    Brick(BrickInstance, StudGrid, Aabb),
    /// A free shape.
    Shape {
        shape: Shape,
        albedo: Vec3,
        surface: u32,
    },
}

impl Item {
    #[inline]
    pub(super) fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        match self {
            Item::Brick(b, studs, bounds) => {
                bounds.span(ray, t_max)?;
                b.intersect_with_studs(studs, ray, t_max)
            }
            Item::Shape { shape, .. } => shape.intersect(ray, t_max),
        }
    }

    /// True when the ray meets the item anywhere along it (shadow rays: the first hit does not
    /// matter, so a brick body hit spares the stud test).
    #[inline]
    pub(super) fn occludes(&self, ray: &Ray) -> bool {
        match self {
            Item::Brick(b, studs, bounds) => {
                bounds.span(ray, f32::INFINITY).is_some()
                    && (b.body.span(ray, f32::INFINITY).is_some()
                        || studs.intersect(ray, f32::INFINITY).is_some())
            }
            Item::Shape { shape, .. } => shape.intersect(ray, f32::INFINITY).is_some(),
        }
    }

    pub(super) fn albedo(&self) -> Vec3 {
        match self {
            Item::Brick(b, ..) => b.albedo,
            Item::Shape { albedo, .. } => *albedo,
        }
    }

    pub(super) fn surface(&self) -> u32 {
        match self {
            Item::Brick(b, ..) => Surface::Brick(b.id).code(),
            Item::Shape { surface, .. } => *surface,
        }
    }
}

/// Every brick, hand part and extra shape of a scene with its bounds.
pub(super) struct Items {
    pub(super) list: Vec<Item>,
    pub(super) bounds: Vec<Aabb>,
}

impl Items {
    pub(super) fn of(scene: &Scene) -> Items {
        let bricks = scene
            .bricks
            .iter()
            .map(|b| Item::Brick(*b, b.studs(), b.bounds()));
        let hand = scene.hand.iter().map(|p| Item::Shape {
            shape: p.shape,
            albedo: p.albedo,
            surface: Surface::Hand.code(),
        });
        let extras = scene.extras.iter().enumerate().map(|(i, p)| Item::Shape {
            shape: p.shape,
            albedo: p.albedo,
            surface: Surface::Extra(i as u32).code(),
        });
        let list: Vec<Item> = bricks.chain(hand).chain(extras).collect();
        let bounds = list
            .iter()
            .map(|item| match item {
                Item::Brick(_, _, bounds) => *bounds,
                Item::Shape { shape, .. } => shape.bounds(),
            })
            .collect();
        Items { list, bounds }
    }
}
