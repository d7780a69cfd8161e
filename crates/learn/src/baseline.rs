//! The authors' earlier rule-based method, on the colour image only: the difference of two
//! consecutive keyframes gives a mask; its bounding box on the plate gives the position, its size
//! in studs the brick type and its aspect the orientation; the colour is the mask's lit colour.
//! Without depth it cannot tell the layer: it projects the mask onto the top of a first-layer
//! brick and puts the brick on whatever lies under its footprint.
//!
//! It reads through the camera the networks' methods read through and takes colours as SaLfD
//! does, so that the comparison is of the methods and not of their calibration or colour
//! correction: every keyframe's camera registered against the twin's render (the stated
//! calibration refined, a knocked camera followed; the step's camera track), and the brick it
//! took given the colour its top shows against the twin's render of it, under the room's light
//! as its bricks so far show it ([`crate::step`]'s colour stage; its lit colour where the top
//! cannot be read). Registration and the top's reading lay the colour image on the plate
//! through the depth; the step itself is read from colour alone.

use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use lego::{Brick, BrickKind, Colour, Occupancy, Orientation, Structure};
use rgbd::{Camera, RecordingInfo, RgbdFrame};
use twin::Renderer;
use vision::patch::Surroundings;

use crate::change::Change;
use crate::keyframes::Keyframe;
use crate::step::{
    CameraTrack, RoomLight, Sight, StepContext, StepExtractor, StepFinding, top_colour,
};

/// What the baseline read from a change.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxReading {
    /// The footprint's minimum stud corner and its extent along x and y, in studs.
    pub cells: [i64; 4],
    /// The mean colour of the brightest part of the region.
    pub rgb: [u8; 3],
}

/// Pixels whose colour is within this distance (0–255 RGB) of the region's lit colour belong to
/// the brick's top; the rest are its shaded sides, its shadow or the hand's traces.
const TOP_COLOUR_DISTANCE: f32 = 45.0;

/// Reads the footprint and colour of a change: the lit colour is the mean of its brightest third,
/// the footprint the box of the pixels of that colour projected onto the top of a first-layer
/// brick.
pub fn read_box(change: &Change, camera: &Camera) -> Option<BoxReading> {
    let brightness = |c: &[f32; 3]| c[0] + c[1] + c[2];
    let mut lit: Vec<&[f32; 3]> = change.after.iter().collect();
    lit.sort_by(|a, b| brightness(b).total_cmp(&brightness(a)));
    let top = &lit[..lit.len().div_ceil(3)];
    let mut mean = [0.0f32; 3];
    for c in top {
        (0..3).for_each(|k| mean[k] += c[k] / top.len() as f32);
    }
    let mut xs = Vec::with_capacity(change.pixels.len());
    let mut ys = Vec::with_capacity(change.pixels.len());
    for (&(u, v), c) in change.pixels.iter().zip(&change.after) {
        let d2: f32 = (0..3).map(|k| (c[k] - mean[k]).powi(2)).sum();
        if d2 > TOP_COLOUR_DISTANCE * TOP_COLOUR_DISTANCE {
            continue;
        }
        let p = camera.on_plane(u, v, BRICK_HEIGHT)?;
        xs.push(p.x / STUD_PITCH);
        ys.push(p.y / STUD_PITCH);
    }
    if xs.is_empty() {
        return None;
    }
    let span = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let lo = v[v.len() / 50];
        let hi = v[v.len() - 1 - v.len() / 50];
        let start = lo.round();
        (start as i64, ((hi - start).round() as i64).max(1))
    };
    let (x, ex) = span(&mut xs);
    let (y, ey) = span(&mut ys);
    Some(BoxReading {
        cells: [x, y, ex, ey],
        rgb: mean.map(|v| v.round().clamp(0.0, 255.0) as u8),
    })
}

/// The brick kind whose footprint is nearest a `short` x `long` box.
pub fn kind_of_box(short: i64, long: i64) -> BrickKind {
    BrickKind::PAPER
        .into_iter()
        .min_by_key(|k| (i64::from(k.short()) - short).abs() + (i64::from(k.long()) - long).abs())
        .expect("the paper's bricks")
}

/// The brick the baseline reads from a change seen through `camera` on top of `occupancy`, or
/// why it cannot.
pub fn brick_from_change(
    change: &Change,
    camera: &Camera,
    occupancy: &Occupancy,
) -> Result<Brick, String> {
    let reading = read_box(change, camera).ok_or("the change is not on the plate")?;
    let [x, y, ex, ey] = reading.cells;
    let kind = kind_of_box(ex.min(ey), ex.max(ey));
    let ori = if ex > ey && kind.short() != kind.long() {
        Orientation::from_ori(1).expect("1 is an orientation")
    } else {
        Orientation::from_ori(0).expect("0 is an orientation")
    };
    let plate = occupancy.plate();
    let mut brick = Brick::new(
        kind,
        Colour::nearest(reading.rgb),
        x.max(0) as u32,
        y.max(0) as u32,
        1,
        ori,
    );
    if x < 0 || y < 0 || !plate.contains(&brick) {
        return Err(format!(
            "the box at ({x}, {y}) size {ex}x{ey} is off the plate"
        ));
    }
    while !occupancy.collisions(&brick).is_empty() {
        brick.z += 1;
    }
    Ok(brick)
}

/// The baseline as a step extractor, with the camera each keyframe is read through and what its
/// bricks' tops are read against.
#[derive(Default)]
pub struct BaselineSteps {
    track: Option<CameraTrack>,
    tops: TwinTops,
}

/// What a brick's top is read against: the twin, its plate drawn in the colour the recording's
/// first keyframe shows, and the room's light as the tops read so far show it.
#[derive(Default)]
struct TwinTops {
    surroundings: Surroundings,
    light: RoomLight,
    renderer: Renderer,
}

impl TwinTops {
    /// `brick` in the colour its top shows in `frame` seen through `camera` against the twin's
    /// render of `context`'s plan with it; as it is where too little of the top is seen.
    fn recoloured(
        &mut self,
        brick: Brick,
        (frame, camera): (&RgbdFrame, &Camera),
        context: &StepContext,
    ) -> Brick {
        let origin = vision::patch::patch_over(&brick, context.info.plate);
        let mut with_it = context.plan.clone();
        with_it.bricks.push(brick.clone());
        let stated = &context.info.camera;
        let (rendered, crop) = vision::patch::twin_crop(
            &with_it,
            stated,
            &self.surroundings,
            origin,
            &mut self.renderer,
        );
        let twin = Sight {
            frame: &rendered,
            crop,
            camera: stated,
        };
        let seen = Sight::whole(frame, camera);
        let camera_at = stated.pose.translation.as_vec3();
        let room_light = context.options.rules.room_light;
        match top_colour(
            (&seen, &twin),
            &brick,
            camera_at,
            &mut self.light,
            room_light,
        ) {
            Some(colour) => Brick { colour, ..brick },
            None => brick,
        }
    }
}

impl StepExtractor for BaselineSteps {
    fn first_keyframe(&mut self, keyframe: &Keyframe, info: &RecordingInfo, plan: &Structure) {
        let mut track = CameraTrack::start(keyframe, info, plan);
        self.tops.surroundings = track.surroundings(keyframe);
        self.tops
            .light
            .set_plate(self.tops.surroundings.plate_albedo);
        self.track = Some(track);
    }

    /// The baseline sees colour only: keyframes differ when the colour image changed.
    fn extract(
        &mut self,
        _: &Keyframe,
        after: &Keyframe,
        context: &StepContext,
    ) -> Option<StepFinding> {
        let change = context.change?;
        let camera = match self.track.as_mut() {
            Some(track) => track.camera(after),
            None => context.info.camera,
        };
        let brick = brick_from_change(change, &camera, context.occupancy)
            .and_then(|b| {
                if context.occupancy.is_supported(&b) || b.z == 1 {
                    Ok(b)
                } else {
                    Err(format!("{b} would float"))
                }
            })
            .map(|b| {
                if context.options.rules.colour_from_top {
                    self.tops.recoloured(b, (&after.rgbd, &camera), context)
                } else {
                    b
                }
            });
        Some(StepFinding {
            brick,
            candidates: Vec::new(),
            score: None,
            unsure: false,
            twin_view: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_sizes_give_the_nearest_brick() {
        assert_eq!(kind_of_box(2, 4), BrickKind::B2x4);
        assert_eq!(kind_of_box(1, 2), BrickKind::B1x2);
        assert_eq!(kind_of_box(1, 9), BrickKind::B1x8);
        assert_eq!(kind_of_box(2, 2), BrickKind::B2x2);
    }
}
