//! Rays and exact ray–primitive intersection: axis-aligned boxes, stud cylinders, capsules,
//! ellipsoids and oriented boxes.
//!
//! Every test returns the nearest hit with a parameter `t` in `(0, t_max)` and the outward unit
//! normal there. A ray's direction need not be unit length: the camera's rays have a unit
//! optical-axis component, so `t` is the depth along the optical axis.

mod aabb;
mod capsule;
mod ellipsoid;
mod oriented_box;
mod ray;
mod shape;
mod stud;

pub use aabb::Aabb;
pub use capsule::Capsule;
pub use ellipsoid::Ellipsoid;
pub use oriented_box::OrientedBox;
pub use ray::{Hit, Ray};
pub use shape::Shape;
pub use stud::{StudGrid, stud_hit};
