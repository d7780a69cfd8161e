//! Where the brick went: the patch origin around what changed between two keyframes.

use lego::{Brick, Plate};
use rgbd::{Camera, RgbdFrame};

use super::{PATCH_STUDS, PlateView};
use crate::statistics::median;

/// Pixels per stud of the whole-plate views [`changed_cells`] compares.
const CHANGE_PIXELS_PER_STUD: usize = 2;

/// What changed between two keyframes: where to cut the patch, and how big the change is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChangedCells {
    /// The origin of the patch around the change.
    pub origin: [u32; 2],
    /// The stud cells in the heaviest group of changed cells.
    pub cells: usize,
}

/// A changed cell the camera saw in both keyframes whose top rose by more than this many
/// layers ([`PlateView::seen_cells`]) counts [`RISEN_WEIGHT`] times in its group's weight.
const RISEN: f32 = 0.5;
/// See [`RISEN`]: beside a tall structure the camera sees little of the plate, its cells take
/// their neighbours' heights, and a group of them changes between still keyframes by depth
/// noise alone (six cells beside the human outweighed the two of a 1x2 pressed onto his
/// yellow hand, which changed in height only); a brick's top rises where it is seen.
const RISEN_WEIGHT: usize = 4;

/// What changed between two keyframes, each unprojected through its own camera of `cameras`
/// (a camera knocked between them is registered again), or `None` when nothing did.
///
/// Both keyframes are rectified over the whole plate at 2 pixels per stud and averaged per stud
/// cell; a cell changed when its mean height moved by more than [`MIN_HEIGHT_MOVE`] or its mean
/// colour by more than [`MIN_COLOUR_MOVE`] (summed over the channels, the room's gain between
/// the keyframes taken out: [`colour_gain`]), each limit raised to the keyframes' own noise
/// where they are noisier ([`above_noise`]). Noise leaves scattered changed cells; the brick
/// is the heaviest 8-connected group of them (a cell weighs one, a cell whose seen top rose
/// [`RISEN_WEIGHT`], a cell the camera saw in neither keyframe nothing; of groups as heavy, the
/// one of more cells), and the patch is centred on that group's centroid and kept on the plate.
/// A cell hidden in both keyframes takes its neighbours' heights and colours, which move with
/// the depth noise: behind the bridge's pier eight hidden cells changed between two keyframes
/// as much as the eight of a red 2x4 pressed onto the black deck beside it, which rose by only
/// 0.2 to 0.5 layer (each brick reads with its own depth offset), and would take the patch if
/// they weighed as much.
pub fn changed_cells(
    before: &RgbdFrame,
    after: &RgbdFrame,
    cameras: [&Camera; 2],
    plate: Plate,
) -> Option<ChangedCells> {
    let studs = plate.width.max(plate.depth) as usize;
    let view = |frame: &RgbdFrame, camera: &Camera| {
        let view = PlateView::of(frame, camera, [0, 0], studs, CHANGE_PIXELS_PER_STUD);
        (view.cell_means(), view.seen_cells())
    };
    let ((a, seen_a), (b, seen_b)) = (view(before, cameras[0]), view(after, cameras[1]));
    let gain = colour_gain(&a, &b);
    let colour_moves: Vec<f32> = a
        .iter()
        .zip(&b)
        .map(|(a, b)| (0..3).map(|c| (a[c] * gain[c] - b[c]).abs()).sum())
        .collect();
    let height_moves: Vec<f32> = a.iter().zip(&b).map(|(a, b)| (a[3] - b[3]).abs()).collect();
    let (colour_limit, height_limit) = (
        above_noise(&colour_moves, MIN_COLOUR_MOVE),
        above_noise(&height_moves, MIN_HEIGHT_MOVE),
    );
    let changed: Vec<bool> = colour_moves
        .iter()
        .zip(&height_moves)
        .map(|(&colour, &height)| height > height_limit || colour > colour_limit)
        .collect();
    let weight = |i: usize| match (seen_a[i], seen_b[i]) {
        (Some(a), Some(b)) if b[3] - a[3] > RISEN => RISEN_WEIGHT,
        (None, None) => 0,
        _ => 1,
    };
    centred(heaviest_group(&changed, studs, weight), studs, plate)
}

/// A cell's mean height changed when it moved by more than this many layers, or by more than
/// the keyframes' own noise allows ([`above_noise`]).
const MIN_HEIGHT_MOVE: f32 = 0.5;
/// A cell's mean colour changed when it moved by more than this (summed over the channels, the
/// room's gain between the keyframes taken out), or by more than their noise allows.
const MIN_COLOUR_MOVE: f32 = 0.3;
/// Robust standard deviations above the median move a change must lie: a placed brick changes
/// a few of the plate's 2,304 cells, so the median and the median absolute deviation of the
/// moves over the plate are the noise's, and at 4 σ a cell of Gaussian noise passes 3 times in
/// 100,000.
const NOISE_SIGMAS: f32 = 4.0;

/// The move `moves` (one per cell) must exceed to be a change: `floor`, or the median move
/// plus [`NOISE_SIGMAS`] robust standard deviations (1.4826 times the median absolute
/// deviation) where the keyframes are noisier than that (a camera far off and tilted reads
/// depth with more noise than the default mount).
fn above_noise(moves: &[f32], floor: f32) -> f32 {
    let Some(centre) = median(&mut moves.to_vec()) else {
        return floor;
    };
    let mut deviations: Vec<f32> = moves.iter().map(|m| (m - centre).abs()).collect();
    let sigma = 1.4826 * median(&mut deviations).unwrap_or(0.0);
    floor.max(centre + NOISE_SIGMAS * sigma)
}

/// The per-channel gain from `before`'s cell colours to `after`'s: the median ratio over the
/// cells, most of which a step leaves as they were, so that the camera's exposure and white
/// balance moving between two keyframes does not read as a change everywhere.
fn colour_gain(before: &[[f32; 4]], after: &[[f32; 4]]) -> [f32; 3] {
    std::array::from_fn(|c| {
        let mut ratios: Vec<f32> = before
            .iter()
            .zip(after)
            .filter(|(a, b)| a[c] > 0.02 && b[c] > 0.02)
            .map(|(a, b)| b[c] / a[c])
            .collect();
        median(&mut ratios).unwrap_or(1.0)
    })
}

/// The heaviest 8-connected group of stud cells the camera saw in both keyframes whose top rose
/// by more than `by` layers ([`PlateView::seen_cells`], on the whole-plate views of
/// [`changed_cells`]), as [`changed_cells`] gives it, or `None` when none rose. For a step
/// [`changed_cells`] finds nothing in though the colour image changed: the sensor reads each
/// brick with its own depth offset (up to 0.42 layer), so a brick pressed onto one of its own
/// colour and size may rise by little more than a third of a layer (the yellow 1x6 tower's
/// fourth brick, 3.6 to 3.95), under the half layer a cell's mean must move.
pub fn risen_cells(
    before: &RgbdFrame,
    after: &RgbdFrame,
    cameras: [&Camera; 2],
    plate: Plate,
    by: f32,
) -> Option<ChangedCells> {
    let studs = plate.width.max(plate.depth) as usize;
    let seen = |frame: &RgbdFrame, camera: &Camera| {
        PlateView::of(frame, camera, [0, 0], studs, CHANGE_PIXELS_PER_STUD).seen_cells()
    };
    let risen: Vec<bool> = seen(before, cameras[0])
        .iter()
        .zip(&seen(after, cameras[1]))
        .map(|(a, b)| a.zip(*b).is_some_and(|(a, b)| b[3] - a[3] > by))
        .collect();
    centred(heaviest_group(&risen, studs, |_| 1), studs, plate)
}

/// The patch around `group` (cells of a `studs`-wide grid over `plate`): centred on its
/// centroid and kept on the plate; `None` for an empty group.
fn centred(group: Vec<usize>, studs: usize, plate: Plate) -> Option<ChangedCells> {
    if group.is_empty() {
        return None;
    }
    let centroid = |axis: &dyn Fn(usize) -> usize| {
        group.iter().map(|&i| axis(i) as f64 + 0.5).sum::<f64>() / group.len() as f64
    };
    Some(ChangedCells {
        origin: origin_centred_at([centroid(&|i| i % studs), centroid(&|i| i / studs)], plate),
        cells: group.len(),
    })
}

/// The origin of the patch centred on `brick`'s footprint, kept on the plate.
pub fn patch_over(brick: &Brick, plate: Plate) -> [u32; 2] {
    let middle = |start: u32, extent: u32| f64::from(start) + f64::from(extent) / 2.0;
    origin_centred_at(
        [
            middle(brick.x, brick.extent_x()),
            middle(brick.y, brick.extent_y()),
        ],
        plate,
    )
}

/// The origin of the patch centred at plate point `[cx, cy]` (studs), kept on the plate.
fn origin_centred_at([cx, cy]: [f64; 2], plate: Plate) -> [u32; 2] {
    let half = PATCH_STUDS as f64 / 2.0;
    let clamp = |centre: f64, size: u32| {
        let last = f64::from(size.saturating_sub(PATCH_STUDS as u32));
        (centre - half).round().clamp(0.0, last) as u32
    };
    [clamp(cx, plate.width), clamp(cy, plate.depth)]
}

/// The cells of the 8-connected group of `set` cells in a `side` x `side` grid whose cells'
/// `weight`s sum highest; of groups as heavy, the one of more cells.
fn heaviest_group(set: &[bool], side: usize, weight: impl Fn(usize) -> usize) -> Vec<usize> {
    let mut seen = vec![false; set.len()];
    let (mut best, mut heaviest) = (Vec::new(), (0, 0));
    for start in 0..set.len() {
        if !set[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        let mut group = vec![start];
        let mut next = 0;
        while next < group.len() {
            let (x, y) = ((group[next] % side) as i64, (group[next] / side) as i64);
            next += 1;
            for (dx, dy) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= side as i64 || ny >= side as i64 {
                    continue;
                }
                let j = ny as usize * side + nx as usize;
                if set[j] && !seen[j] {
                    seen[j] = true;
                    group.push(j);
                }
            }
        }
        let weight = (group.iter().map(|&i| weight(i)).sum::<usize>(), group.len());
        if weight > heaviest {
            (best, heaviest) = (group, weight);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::patch::{Surroundings, render_twin};
    use lego::{Brick, BrickKind, Colour, Orientation, Structure};
    use twin::Renderer;

    /// The twin's clean render of `structure` through `camera`.
    fn clean(structure: &Structure, camera: &Camera) -> RgbdFrame {
        render_twin(
            structure,
            camera,
            &Surroundings::default(),
            &mut Renderer::new(),
        )
    }

    #[test]
    fn two_cells_whose_seen_tops_rose_outweigh_six_that_only_changed() {
        // A 10 x 10 grid: six changed cells in a row at y = 1 (noise beside a tall structure),
        // two at y = 8 whose seen tops rose (a 1x2 pressed onto a brick of its own colour).
        let side = 10;
        let mut set = vec![false; side * side];
        (2..8).for_each(|x| set[side + x] = true);
        let rose = [8 * side + 4, 8 * side + 5];
        rose.iter().for_each(|&i| set[i] = true);
        let weight = |i: usize| if rose.contains(&i) { RISEN_WEIGHT } else { 1 };
        assert_eq!(heaviest_group(&set, side, weight), rose.to_vec());
        // By count alone the six win.
        assert_eq!(heaviest_group(&set, side, |_| 1).len(), 6);
    }

    #[test]
    fn cells_hidden_in_both_keyframes_weigh_nothing() {
        // Eight hidden cells at y = 1 (behind a pier, taking their neighbours' heights) found
        // first, eight seen at y = 8 (a brick whose top rose too little to count more).
        let side = 10;
        let mut set = vec![false; side * side];
        let hidden: Vec<usize> = (1..9).map(|x| side + x).collect();
        let seen: Vec<usize> = (1..9).map(|x| 8 * side + x).collect();
        hidden.iter().chain(&seen).for_each(|&i| set[i] = true);
        let weight = |i: usize| usize::from(!hidden.contains(&i));
        assert_eq!(heaviest_group(&set, side, weight), seen);
        // By count alone, the first found; of groups as heavy, the one of more cells (when
        // every changed cell was hidden, the biggest group still gives the patch).
        assert_eq!(heaviest_group(&set, side, |_| 1), hidden);
        set[8 * side + 9] = true;
        assert_eq!(heaviest_group(&set, side, |_| 0).len(), 9);
    }

    #[test]
    fn the_change_between_keyframes_centres_the_patch_on_the_new_brick() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let first = Brick::new(
            BrickKind::B2x4,
            Colour::Blue,
            10,
            10,
            1,
            Orientation::AlongY,
        );
        let second = Brick::new(
            BrickKind::B1x4,
            Colour::Yellow,
            30,
            25,
            1,
            Orientation::AlongX,
        );
        let before = Structure::new(plate, vec![first.clone()]);
        let after = Structure::new(plate, vec![first, second]);
        let (b, a) = (clean(&before, &camera), clean(&after, &camera));
        // The 1x4 covers x 30..34, y 25..26: centre (32, 25.5), patch origin 8 studs less (give
        // or take a stud: cells the brick hides from the camera change too).
        let origin = changed_cells(&b, &a, [&camera; 2], plate)
            .expect("a change")
            .origin;
        assert!(
            origin[0].abs_diff(24) <= 1 && origin[1].abs_diff(18) <= 1,
            "{origin:?}"
        );
        assert_eq!(changed_cells(&b, &b, [&camera; 2], plate), None);
    }

    #[test]
    fn an_exposure_step_between_keyframes_leaves_the_patch_on_the_new_brick() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let brick = Brick::new(
            BrickKind::B1x4,
            Colour::Yellow,
            30,
            25,
            1,
            Orientation::AlongX,
        );
        let before = clean(&Structure::new(plate, Vec::new()), &camera);
        let mut after = clean(&Structure::new(plate, vec![brick]), &camera);
        // The camera's auto-exposure opens by a third between the two keyframes: every cell's
        // colour moves by more than 0.3 over the channels.
        after
            .colour
            .iter_mut()
            .for_each(|v| *v = (f32::from(*v) * 1.33).min(255.0) as u8);
        let origin = changed_cells(&before, &after, [&camera; 2], plate)
            .expect("a change")
            .origin;
        assert!(
            origin[0].abs_diff(24) <= 1 && origin[1].abs_diff(18) <= 1,
            "{origin:?}"
        );
    }

    #[test]
    fn cells_whose_top_rose_a_third_of_a_layer_centre_the_patch() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let brick = Brick::new(
            BrickKind::B1x6,
            Colour::Yellow,
            23,
            21,
            1,
            Orientation::AlongY,
        );
        let empty = clean(&Structure::new(plate, Vec::new()), &camera);
        let before = clean(&Structure::new(plate, vec![brick]), &camera);
        // The same tower read 0.4 layer nearer after (a brick pressed onto it reading low, on
        // one that read high): less than the half layer a cell's mean must move for
        // [`changed_cells`].
        let nearer =
            (0.4 * lego::catalogue::BRICK_HEIGHT / rgbd::camera::DEPTH_UNIT_M).round() as u16;
        let mut after = before.clone();
        for (depth, plate_depth) in after.depth.iter_mut().zip(&empty.depth) {
            if *depth > 0 && *depth + 2 * nearer < *plate_depth {
                *depth -= nearer;
            }
        }
        let risen = risen_cells(&before, &after, [&camera; 2], plate, 0.3).expect("a rise");
        let origin = risen.origin;
        assert!(risen.cells >= 4, "{risen:?}");
        // The 1x6 covers x 23, y 21..27: centre (23.5, 24), patch origin 8 studs less.
        assert!(
            origin[0].abs_diff(15) <= 1 && origin[1].abs_diff(16) <= 1,
            "{origin:?}"
        );
        assert_eq!(
            risen_cells(&before, &before, [&camera; 2], plate, 0.3),
            None
        );
    }
}
