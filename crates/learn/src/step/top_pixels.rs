//! The pixels a brick's top is read from, in the camera's image rather than in a plate view.
//!
//! A plate view keeps one value per 2 mm cell, and a cell holds only what a depth point fell in:
//! under a camera 0.9 m away and tilted 50°, a stud is about four pixels and fewer points than
//! cells fall on a top (about three cells in ten of a small top hold one), so a 1x2's top has
//! too few cells to read. In the image every pixel of the top is a sample: each pixel of the
//! twin's render that shows the top (its point, unprojected through the twin's camera, on the
//! footprint and at the top's height) is looked up in the observation through the camera the
//! observation is read through, and kept where the observed depth there agrees.

use glam::{DVec3, Vec3};
use lego::Brick;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use rgbd::colour::srgb_unit_to_linear;
use rgbd::{Camera, RgbdFrame};
use vision::patch::Crop;

/// Points this close to the footprint's edge (metres) mix the top with what lies beside it
/// (a pixel's footprint on the plate is 1–3 mm), and are left out; the plate is read this far
/// away from it, where the brick's rendered colour (which may be the wrong one) does not reach.
const EDGE_M: f64 = STUD_PITCH / 4.0;

/// How far from the footprint (metres) the plate around the brick is read: the light on the
/// table changes across it (a lamp's falloff, a tall structure's shade), and the plate within
/// four studs has the light the brick has.
const AROUND_M: f64 = 4.0 * STUD_PITCH;

/// A frame as a camera saw it: the part of `camera`'s image at `crop` (the twin renders only
/// the part of the image a window needs).
#[derive(Clone, Copy)]
pub struct Sight<'a> {
    /// The frame.
    pub frame: &'a RgbdFrame,
    /// Where its first pixel lies in the camera's image.
    pub crop: Crop,
    /// The camera it is seen through.
    pub camera: &'a Camera,
}

impl<'a> Sight<'a> {
    /// The whole of `frame`, seen through `camera`.
    pub fn whole(frame: &'a RgbdFrame, camera: &'a Camera) -> Sight<'a> {
        Sight {
            frame,
            crop: Crop::default(),
            camera,
        }
    }

    /// The plate-frame point pixel `(u, v)` shows; `None` without a depth return.
    fn point(&self, u: u32, v: u32) -> Option<DVec3> {
        let depth = self.frame.depth_m(u, v);
        (depth > 0.0).then(|| {
            let [du, dv] = self.crop.offset.map(f64::from);
            self.camera
                .unproject(f64::from(u) + du, f64::from(v) + dv, depth)
        })
    }

    /// The frame's pixel that sees plate point `p`, if inside the frame.
    fn pixel_of(&self, p: DVec3) -> Option<(u32, u32)> {
        let (u, v, _) = self.camera.project(p)?;
        let [du, dv] = self.crop.offset.map(f64::from);
        let (u, v) = ((u - du).round(), (v - dv).round());
        let inside = |x: f64, size: u32| x >= 0.0 && x < f64::from(size);
        (inside(u, self.frame.width) && inside(v, self.frame.height))
            .then_some((u as u32, v as u32))
    }

    /// The linear colour at pixel `(u, v)`.
    fn linear(&self, u: u32, v: u32) -> Vec3 {
        Vec3::from_array(
            self.frame
                .colour_at(u, v)
                .map(|c| srgb_unit_to_linear(f32::from(c) / 255.0)),
        )
    }
}

/// A pixel of the twin's render and what the observation shows of its point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelPair {
    /// The twin's linear colour.
    pub rendered: Vec3,
    /// The observation's linear colour where it sees the same point.
    pub seen: Vec3,
    /// The point's height in the twin's render, layers.
    pub rendered_height: f32,
    /// The height the observation reads there, layers.
    pub seen_height: f32,
}

/// Where a pixel's point lies against `brick`'s footprint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// On the footprint, at least [`EDGE_M`] inside its edge.
    OnTop,
    /// Around it: off the footprint by at least [`EDGE_M`] and at most [`AROUND_M`].
    Around,
}

/// Every pixel of `twin` whose point lies on `brick`'s footprint or around it
/// ([`Place`]; none near its edge), paired with what `observed` shows where it sees that
/// point, where it has a depth return there.
pub fn paired(observed: &Sight, twin: &Sight, brick: &Brick) -> Vec<(Place, PixelPair)> {
    let span = |start: u32, extent: u32| {
        let lo = f64::from(start) * STUD_PITCH;
        (lo, lo + f64::from(extent) * STUD_PITCH)
    };
    let ((x0, x1), (y0, y1)) = (
        span(brick.x, brick.extent_x()),
        span(brick.y, brick.extent_y()),
    );
    let place = |p: DVec3| {
        let inside = |m: f64| p.x > x0 + m && p.x < x1 - m && p.y > y0 + m && p.y < y1 - m;
        if inside(EDGE_M) {
            Some(Place::OnTop)
        } else if !inside(-EDGE_M) && inside(-AROUND_M) {
            Some(Place::Around)
        } else {
            None
        }
    };
    let layers = |p: DVec3| (p.z / BRICK_HEIGHT) as f32;
    let mut pairs = Vec::new();
    for v in 0..twin.frame.height {
        for u in 0..twin.frame.width {
            let Some(p) = twin.point(u, v) else {
                continue;
            };
            let Some(place) = place(p) else {
                continue;
            };
            let Some((uo, vo)) = observed.pixel_of(p) else {
                continue;
            };
            let Some(q) = observed.point(uo, vo) else {
                continue;
            };
            pairs.push((
                place,
                PixelPair {
                    rendered: twin.linear(u, v),
                    seen: observed.linear(uo, vo),
                    rendered_height: layers(p),
                    seen_height: layers(q),
                },
            ));
        }
    }
    pairs
}
