//! Stage 3's check between rivals in shape: two candidates' renders differ only where one puts
//! a brick's top and the other does not (the second row of a 2x2 over a 1x2, the last two
//! studs of a 1x8 over a 1x6, a stud's offset), and the observed depth on exactly those pixels
//! says which of the two was placed. What the renders share — the plan so far, and with it
//! every brick's own depth offset and what the calibration's error leaves — cancels, where a
//! score of each candidate against the whole observation counts it against both alike; and
//! each render's prediction is made in the sensor's terms: the brick under it as the camera
//! read it before, the new brick's top with the offset the camera reads it with.

use glam::DVec3;
use lego::Brick;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use vision::patch::PlateView;
use vision::statistics::median;

/// Pixels where two renders' tops differ by more than this many layers are where the rivals
/// disagree: a brick's top is a layer over what it covers, the twin's studs 0.17 over its top.
const DIFFER: f32 = 0.5;
/// Pixels this close to either footprint's edge (studs) vote for neither: a brick's top reads
/// its wall and what lies beside it on its outermost pixels. Nor do pixels this close to where the
/// footprint both rivals cover spills: the sensor reads each brick with its own depth offset
/// along the camera's rays, which moves its top toward the camera when it reads high (a 1x2 on
/// the human's hand, nine layers up and read 0.6 layers high, spilled over half of the stud
/// cell in front of it) and away when it reads low; on the side it does not spill to, the
/// pixels beside it do vote (a 2x4's back row, away from the camera, was one pixel row without
/// this, its far edge's, where calibration error lets the camera see past its top).
const EDGE: f64 = 0.25;
/// The new brick's offset is measured over at least this many pixels, else taken as none.
const MIN_OFFSET_PIXELS: usize = 4;
/// ... that read its top within this many layers of the renders': a brick's own offset (up to
/// 0.42 layers), what the calibration's error leaves and the twin's studs, together. A pixel
/// further off saw something else where the top should be: the back rows of a 1x2 on the
/// human's hand, nine layers up, lost to the flying pixels on its edge, read the plate under
/// the hand, and with them in the median a top read eight layers low looked like the 1x2.
const MAX_OFFSET: f32 = 1.0;

/// Which of two renders the observed change is nearer to, pixel by pixel, where they differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Votes {
    /// Pixels nearer to the first render.
    pub first: usize,
    /// Pixels nearer to the second render.
    pub second: usize,
}

/// What a duel compares: the window before and after the step (observed) and the twin's render
/// of the plan so far, all of the same window (the renders may have fewer pixels to a stud than
/// the observed views: each is read under the centre of the observed one's pixels), and
/// whether the camera, in the frame after, saw past a plate-frame point (metres): [`super::rise::saw_past`]; and where
/// the camera is.
pub struct Scene<'a> {
    /// The observed view before the step.
    pub before: &'a PlateView,
    /// The observed view after it.
    pub after: &'a PlateView,
    /// The twin's view of the plan so far.
    pub plan: &'a PlateView,
    /// Whether the camera saw past a point in the frame after.
    pub sees_past: &'a dyn Fn(DVec3) -> bool,
    /// The camera's centre in the plate frame (metres), as calibrated.
    pub eye: DVec3,
}

/// A rectangle of a window: min x, max x, min y, max y (studs from its corner).
type Rect = [f64; 4];

/// `brick`'s footprint in `view`'s window (studs from its corner).
fn footprint(brick: &Brick, view: &PlateView) -> Rect {
    let at = |cell: u32, origin: u32| f64::from(cell) - f64::from(origin);
    [
        at(brick.x, view.origin[0]),
        at(brick.x_end(), view.origin[0]),
        at(brick.y, view.origin[1]),
        at(brick.y_end(), view.origin[1]),
    ]
}

/// `rect` stretched to cover itself moved by `(dx, dy)` too.
fn swept(rect: &Rect, (dx, dy): (f64, f64)) -> Rect {
    [
        rect[0] + dx.min(0.0),
        rect[1] + dx.max(0.0),
        rect[2] + dy.min(0.0),
        rect[3] + dy.max(0.0),
    ]
}

/// How far the point `(x, y)` lies outside `rect` (Chebyshev distance; 0 inside).
fn outside(rect: &Rect, (x, y): (f64, f64)) -> f64 {
    let gap = |p: f64, lo: f64, hi: f64| (lo - p).max(p - hi).max(0.0);
    gap(x, rect[0], rect[1]).max(gap(y, rect[2], rect[3]))
}

/// Whether the point `(x, y)` lies within `margin` of `rect`'s edge, inside or out.
fn on_edge(rect: &Rect, (x, y): (f64, f64), margin: f64) -> bool {
    let grown = [
        rect[0] - margin,
        rect[1] + margin,
        rect[2] - margin,
        rect[3] + margin,
    ];
    let shrunk = [
        rect[0] + margin,
        rect[1] - margin,
        rect[2] + margin,
        rect[3] - margin,
    ];
    outside(&grown, (x, y)) == 0.0
        && (shrunk[0] >= shrunk[1] || shrunk[2] >= shrunk[3] || outside(&shrunk, (x, y)) > 0.0)
}

impl Votes {
    /// The votes between the renders `first` and `second` of the plan with one brick added
    /// (each with its brick). Each render predicts what the camera reads: where it leaves the
    /// plan's top, what the camera read there before (the brick under it with its own depth
    /// offset); where it puts the new brick's top, that top shifted by the offset the camera
    /// reads the new brick with (measured where both renders put it and the camera read it
    /// within [`MAX_OFFSET`]). Over the pixels where
    /// the renders' tops differ by more than [`DIFFER`], not within [`EDGE`] of the
    /// footprint both bricks cover swept by where that offset moves it (toward the camera or
    /// away) nor of either footprint's edge:
    /// - where both show a top and the camera saw one within [`DIFFER`] of either prediction,
    ///   the render whose prediction it is nearer to — unless one leaves the plan's top there
    ///   and the camera read, before, more than [`MAX_OFFSET`] off it (it did not see that top);
    /// - where one shows the new brick's top and the other none (its brick hides the pixel):
    ///   the other when the camera saw past that top, the one when it read it (within
    ///   [`DIFFER`] of the prediction). A pixel the camera read no depth for says nothing (dark
    ///   bricks lose most of their returns), nor one where a render shows the plan's own top
    ///   that the other's brick hides: where a brick's shadow ends depends on where the camera
    ///   really is, which the calibration knows only to its error.
    pub fn cast(scene: &Scene, first: (&PlateView, &Brick), second: (&PlateView, &Brick)) -> Votes {
        let after = scene.after;
        let (n, k) = (after.size(), after.pixels_per_stud as f64);
        let (fa, fb) = (footprint(first.1, after), footprint(second.1, after));
        let shared = [
            fa[0].max(fb[0]),
            fa[1].min(fb[1]),
            fa[2].max(fb[2]),
            fa[3].min(fb[3]),
        ];
        let any_shared = shared[0] < shared[1] && shared[2] < shared[3];
        let centre = |i: usize| (((i % n) as f64 + 0.5) / k, ((i / n) as f64 + 0.5) / k);
        // Each view's top under the centre of the observed view's pixel `i`.
        let top = |view: &PlateView, i: usize| {
            let (x, y) = centre(i);
            let (m, kv) = (view.size(), view.pixels_per_stud as f64);
            let cell = |studs: f64| ((studs * kv) as usize).min(m - 1);
            view.top[cell(y) * m + cell(x)]
        };
        let differs_from_plan = |i: usize, shown: f32| {
            top(scene.plan, i).is_none_or(|plan| (shown - plan).abs() > DIFFER)
        };
        // The offset the camera reads the new brick's top with, over the footprint both cover.
        let mut offsets: Vec<f32> = (0..n * n)
            .filter(|&i| any_shared && outside(&shared, centre(i)) == 0.0)
            .filter(|&i| !on_edge(&shared, centre(i), EDGE))
            .filter_map(|i| {
                let (seen, a, b) = (after.top[i]?, top(first.0, i)?, top(second.0, i)?);
                ((a - b).abs() <= DIFFER
                    && differs_from_plan(i, a)
                    && (seen - a).abs() <= MAX_OFFSET)
                    .then_some(seen - a)
            })
            .collect();
        let offset = if offsets.len() < MIN_OFFSET_PIXELS {
            0.0
        } else {
            median(&mut offsets).unwrap_or(0.0)
        };
        // Where a top read `offset` layers high appears moved to, in studs: toward the camera
        // along the ground by the rise times the tangent of the ray's angle from the vertical.
        let plate_point = |(x, y): (f64, f64), layers: f64| {
            DVec3::new(
                (f64::from(after.origin[0]) + x) * STUD_PITCH,
                (f64::from(after.origin[1]) + y) * STUD_PITCH,
                layers * BRICK_HEIGHT,
            )
        };
        let spill = {
            let middle = ((shared[0] + shared[1]) / 2.0, (shared[2] + shared[3]) / 2.0);
            let layers = f64::from(first.1.z.max(second.1.z));
            let ray = scene.eye - plate_point(middle, layers);
            let along = f64::from(offset) * BRICK_HEIGHT / ray.z.max(BRICK_HEIGHT) / STUD_PITCH;
            swept(&shared, (ray.x * along, ray.y * along))
        };
        // Where a render leaves the plan's top and the camera read it, before, further off
        // than a brick's offset, the camera did not see that top there, and what it reads after
        // says nothing of whether a new top covers the pixel (no prediction): the far edge of a
        // 1x2 on the human's hand, nine layers up, read the plate seen under the hand before
        // and after the 1x2 was pressed on, and voted for the 1x1 beside it that leaves the
        // hand's top there.
        let predicted = |i: usize, shown: f32| {
            if differs_from_plan(i, shown) {
                return Some(shown + offset);
            }
            match (top(scene.before, i), top(scene.plan, i)) {
                (Some(before), Some(plan)) if (before - plan).abs() > MAX_OFFSET => None,
                (before, _) => Some(before.unwrap_or(shown)),
            }
        };
        let point = |i: usize, shown: f32| plate_point(centre(i), f64::from(shown));
        let mut votes = Votes {
            first: 0,
            second: 0,
        };
        for i in 0..n * n {
            let at = centre(i);
            if (any_shared && outside(&spill, at) < EDGE)
                || on_edge(&fa, at, EDGE)
                || on_edge(&fb, at, EDGE)
            {
                continue;
            }
            let (seen, a, b) = (after.top[i], top(first.0, i), top(second.0, i));
            let for_first = match (a, b) {
                (Some(a), Some(b)) if (a - b).abs() > DIFFER => {
                    let (Some(seen), Some(for_a), Some(for_b)) =
                        (seen, predicted(i, a), predicted(i, b))
                    else {
                        continue;
                    };
                    let (to_a, to_b) = ((seen - for_a).abs(), (seen - for_b).abs());
                    if to_a.min(to_b) > DIFFER {
                        // Neither: the camera saw something else there.
                        continue;
                    }
                    to_a < to_b
                }
                (Some(shown), None) | (None, Some(shown)) if differs_from_plan(i, shown) => {
                    if (scene.sees_past)(point(i, shown)) {
                        b.is_some()
                    } else if seen
                        .zip(predicted(i, shown))
                        .is_some_and(|(seen, predicted)| (seen - predicted).abs() <= DIFFER)
                    {
                        a.is_some()
                    } else {
                        continue;
                    }
                }
                _ => continue,
            };
            if for_first {
                votes.first += 1;
            } else {
                votes.second += 1;
            }
        }
        votes
    }

    /// Whether the second render wins clearly: more than [`WIN_RATIO`] times the first's votes
    /// and at least [`MIN_LEAD`] more.
    pub fn second_wins(&self) -> bool {
        self.second as f32 > WIN_RATIO * self.first as f32 && self.second >= self.first + MIN_LEAD
    }
}

/// See [`Votes::second_wins`].
const WIN_RATIO: f32 = 1.5;
/// See [`Votes::second_wins`]: a sixteenth of a stud cell at the eight pixels a stud a duel
/// votes on ([`super::rivals`]), a quarter at four.
const MIN_LEAD: usize = 4;

#[cfg(test)]
mod tests {
    use super::*;
    use lego::{BrickKind, Colour, Orientation};

    /// Stud cells on a side of the test window (at plate cell (10, 10)), and pixels to a stud.
    const STUDS: usize = 6;
    const PPS: usize = 4;

    /// A view of the test window whose pixel tops `top(x, y)` gives (pixels from its corner).
    fn view(top: impl Fn(usize, usize) -> Option<f32>) -> PlateView {
        let n = STUDS * PPS;
        let top: Vec<Option<f32>> = (0..n * n).map(|i| top(i % n, i / n)).collect();
        PlateView {
            origin: [10, 10],
            studs: STUDS,
            pixels_per_stud: PPS,
            colour: vec![0.5; 3 * n * n],
            height: top.iter().map(|t| t.unwrap_or(0.0)).collect(),
            top,
        }
    }

    /// Whether pixel (x, y) of the test window lies on `brick`'s footprint.
    fn on(brick: &Brick, x: usize, y: usize) -> bool {
        let cell = ((x / PPS) as u32 + 10, (y / PPS) as u32 + 10);
        brick.cells().any(|c| c == cell)
    }

    /// The twin's view of the empty plate with `brick` on it (layer 1, its top read 1.1).
    fn render(brick: &Brick) -> PlateView {
        view(|x, y| Some(if on(brick, x, y) { 1.1 } else { 0.0 }))
    }

    fn brick(kind: BrickKind, x: u32, y: u32, ori: Orientation) -> Brick {
        Brick::new(kind, Colour::Red, x, y, 1, ori)
    }

    /// Votes of `first` and `second`.
    fn cast(first: usize, second: usize) -> Votes {
        Votes { first, second }
    }

    fn saw_past_nothing(_: DVec3) -> bool {
        false
    }

    /// A camera straight over the test window's middle, half a metre up.
    const OVERHEAD: DVec3 = DVec3::new(0.104, 0.104, 0.5);
    /// A camera in front of the test window (toward +y), its rays there 35 degrees from the
    /// vertical.
    const IN_FRONT: DVec3 = DVec3::new(0.104, 0.45, 0.51);

    /// The duel's scene of `after` against `before` and the twin's `plan`, the camera at `eye`
    /// having seen past nothing.
    fn scene_of<'a>(
        before: &'a PlateView,
        after: &'a PlateView,
        plan: &'a PlateView,
        eye: DVec3,
    ) -> Scene<'a> {
        Scene {
            before,
            after,
            plan,
            sees_past: &saw_past_nothing,
            eye,
        }
    }

    #[test]
    fn the_observation_sides_with_the_rival_it_is_nearer_to_where_they_differ() {
        let one_by_two = brick(BrickKind::B1x2, 12, 12, Orientation::AlongX);
        let two_by_two = brick(BrickKind::B2x2, 12, 12, Orientation::AlongY);
        let plan = view(|_, _| Some(0.0));
        // The 1x2 was placed and read 0.3 layers high by the camera in front of it: its top spills over the first pixel row of
        // the cells in front of it.
        let after = view(|x, y| {
            let spill = on(&two_by_two, x, y) && y == 3 * PPS;
            Some(if on(&one_by_two, x, y) || spill {
                1.4
            } else {
                0.0
            })
        });
        let scene = scene_of(&plan, &after, &plan, IN_FRONT);
        let (small, big) = (render(&one_by_two), render(&two_by_two));
        // Six pixels vote: the second row's third pixel row (the first is where the top read
        // high appears moved to, the second the margin beside it, the last the 2x2's edge), its
        // end pixels left out as the footprints' edges.
        let votes = Votes::cast(&scene, (&big, &two_by_two), (&small, &one_by_two));
        assert_eq!(votes, cast(0, 6));
        assert!(votes.second_wins());
        let reversed = Votes::cast(&scene, (&small, &one_by_two), (&big, &two_by_two));
        assert_eq!(reversed, cast(6, 0));
        assert!(!reversed.second_wins());
    }

    #[test]
    fn a_top_read_high_spills_toward_the_camera_not_away_from_it() {
        // The 2x2 was placed and read 0.3 layers high by the camera in front of it; its rival is the 1x2 on its front row. The back row, away from the camera, votes on
        // all but its far edge and the pixel row beside the front row (the edge margin): the
        // top's spill went the other way.
        let placed = brick(BrickKind::B2x2, 12, 12, Orientation::AlongY);
        let front = brick(BrickKind::B1x2, 12, 13, Orientation::AlongX);
        let plan = view(|_, _| Some(0.0));
        let after = view(|x, y| Some(if on(&placed, x, y) { 1.4 } else { 0.0 }));
        let scene = scene_of(&plan, &after, &plan, IN_FRONT);
        let votes = Votes::cast(
            &scene,
            (&render(&placed), &placed),
            (&render(&front), &front),
        );
        assert_eq!(votes, cast(12, 0));
    }

    #[test]
    fn where_the_observation_did_not_change_the_rival_that_leaves_the_plan_wins() {
        // The camera read a cell 0.9 layers high before and after, where the twin sees the
        // plate and the longer rival would put its top: that says nothing of this step's brick
        // (nearer to the longer rival's 1.1 than to the plate, it would otherwise vote for it).
        let placed = brick(BrickKind::B1x1, 12, 12, Orientation::AlongY);
        let longer = brick(BrickKind::B1x2, 12, 12, Orientation::AlongY);
        let plan = view(|_, _| Some(0.0));
        let stale = |x: usize, y: usize| on(&longer, x, y) && !on(&placed, x, y);
        let before = view(|x, y| Some(if stale(x, y) { 0.9 } else { 0.0 }));
        let after = view(|x, y| {
            Some(match (on(&placed, x, y), stale(x, y)) {
                (true, _) => 1.1,
                (_, true) => 0.9,
                _ => 0.0,
            })
        });
        let scene = scene_of(&before, &after, &plan, OVERHEAD);
        let votes = Votes::cast(
            &scene,
            (&render(&placed), &placed),
            (&render(&longer), &longer),
        );
        // Its second stud's two middle pixel rows vote, two pixels each (the first row is the
        // margin beside the footprint both cover, the last the longer one's edge).
        assert_eq!(votes, cast(4, 0));
    }

    #[test]
    fn where_the_camera_did_not_see_the_plans_top_before_no_pixel_votes_for_leaving_it() {
        // A 1x2 pressed onto a 1x2 (its top 2.1, the one under 1.1); its rival, the 1x1 on its
        // first stud. The back half of the second stud read the plate (0.0) before and after:
        // the camera saw past the old top's far edge there, and past the new one's.
        let under = brick(BrickKind::B1x2, 12, 12, Orientation::AlongX);
        let placed = Brick {
            z: 2,
            ..brick(BrickKind::B1x2, 12, 12, Orientation::AlongX)
        };
        let rival = Brick {
            z: 2,
            ..brick(BrickKind::B1x1, 12, 12, Orientation::AlongY)
        };
        let hole = |x: usize, y: usize| x >= 3 * PPS && y < 2 * PPS + PPS / 2;
        let tops = |top: &Brick, hole_reads: Option<f32>| {
            view(
                |x, y| match hole_reads.filter(|_| on(&under, x, y) && hole(x, y)) {
                    Some(reading) => Some(reading),
                    None if on(top, x, y) => Some(2.1),
                    None if on(&under, x, y) => Some(1.1),
                    None => Some(0.0),
                },
            )
        };
        let plan = render(&under);
        let before = view(|x, y| {
            Some(if on(&under, x, y) && !hole(x, y) {
                1.1
            } else {
                0.0
            })
        });
        let after = tops(&placed, Some(0.0));
        let scene = scene_of(&before, &after, &plan, OVERHEAD);
        let votes = Votes::cast(
            &scene,
            (&tops(&rival, None), &rival),
            (&tops(&placed, None), &placed),
        );
        // The second stud's two middle columns vote on its two middle pixel rows (the others
        // are the footprints' edges); the one in the hole votes for neither.
        assert_eq!(votes, cast(0, 2));
    }

    #[test]
    fn a_pixel_that_reads_neither_rival_votes_for_neither() {
        // A 1x2 pressed onto another (its top 2.1, the one under 1.1); its rival, the 1x1 on
        // its second stud. The back half of the 1x2's first stud lost its top to the flying
        // pixels on its edge and read the plate under it (0.0): nearer the 1x1's 1.1 than the
        // 1x2's 2.1, but neither; only the pixel row that read the top votes.
        let under = brick(BrickKind::B1x2, 12, 12, Orientation::AlongX);
        let placed = Brick {
            z: 2,
            ..under.clone()
        };
        let second_stud = Brick {
            kind: BrickKind::B1x1,
            x: 13,
            ..placed.clone()
        };
        let tops = |on_top: &Brick| {
            view(|x, y| {
                Some(if on(on_top, x, y) {
                    2.1
                } else if on(&under, x, y) {
                    1.1
                } else {
                    0.0
                })
            })
        };
        let plan = render(&under);
        let back_half =
            |x: usize, y: usize| on(&under, x, y) && !on(&second_stud, x, y) && y % PPS < 2;
        let after = view(|x, y| {
            Some(if back_half(x, y) {
                0.0
            } else if on(&placed, x, y) {
                2.1
            } else {
                0.0
            })
        });
        let scene = scene_of(&plan, &after, &plan, IN_FRONT);
        let votes = Votes::cast(
            &scene,
            (&tops(&second_stud), &second_stud),
            (&tops(&placed), &placed),
        );
        assert_eq!(votes, cast(0, 2));
    }

    #[test]
    fn a_top_the_camera_saw_past_votes_against_the_rival_that_puts_it_there() {
        // The rival puts its top on the row the placed 1x2 hides (behind it): the camera saw
        // past that top to farther down. Had it read no depth there at all (a dark brick),
        // nothing would vote.
        let placed = brick(BrickKind::B1x2, 12, 13, Orientation::AlongX);
        let deeper = brick(BrickKind::B2x2, 12, 12, Orientation::AlongY);
        let hidden = |x: usize, y: usize| on(&deeper, x, y) && !on(&placed, x, y);
        let plan = view(|_, _| Some(0.0));
        let after =
            view(|x, y| (!hidden(x, y)).then_some(if on(&placed, x, y) { 1.1 } else { 0.0 }));
        let mut small = render(&placed);
        for (i, top) in small.top.iter_mut().enumerate() {
            if hidden(i % (STUDS * PPS), i / (STUDS * PPS)) {
                *top = None;
            }
        }
        let big = render(&deeper);
        let mut scene = scene_of(&plan, &after, &plan, OVERHEAD);
        scene.sees_past = &|_| true;
        let votes = Votes::cast(&scene, (&big, &deeper), (&small, &placed));
        assert_eq!(votes, cast(0, 12));
        assert!(votes.second_wins());
        scene.sees_past = &saw_past_nothing;
        let blind = Votes::cast(&scene, (&big, &deeper), (&small, &placed));
        assert_eq!(blind, cast(0, 0));
    }
}
