//! Any free-standing primitive: the hand's parts and the extra shapes callers add.

use super::{Aabb, Capsule, Ellipsoid, Hit, OrientedBox, Ray};

/// A primitive shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// An oriented box.
    Box(OrientedBox),
    /// A capsule.
    Capsule(Capsule),
    /// An ellipsoid.
    Ellipsoid(Ellipsoid),
}

impl Shape {
    /// The axis-aligned box holding the shape.
    pub fn bounds(&self) -> Aabb {
        match self {
            Shape::Box(s) => s.bounds(),
            Shape::Capsule(s) => s.bounds(),
            Shape::Ellipsoid(s) => s.bounds(),
        }
    }

    /// The nearest hit from outside.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        match self {
            Shape::Box(s) => s.intersect(ray, t_max),
            Shape::Capsule(s) => s.intersect(ray, t_max),
            Shape::Ellipsoid(s) => s.intersect(ray, t_max),
        }
    }
}
