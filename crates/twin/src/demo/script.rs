//! The demonstration's timeline: when the hand comes, where it is, when each brick lands.

use glam::Vec3;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use lego::{Brick, Structure};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::world::Side;

/// What the person is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// No hand: the scene is still.
    Still,
    /// The hand brings the next brick over its place.
    Approach,
    /// The hand lowers the brick onto its place.
    Lower,
    /// The hand presses the brick on.
    Press,
    /// The hand lets go and leaves.
    Retreat,
    /// The hand passes over the plate without placing anything.
    PassOver,
}

/// The scene at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moment {
    /// What the person is doing.
    pub phase: Phase,
    /// Bricks already on the plate (the first `placed` steps of the plan).
    pub placed: usize,
    /// The pinch point of the hand and the half width of what it holds, if a hand is in the
    /// scene.
    pub hand: Option<(Vec3, f32)>,
    /// The step whose brick the hand carries, with the minimum corner of its cell (0, 0).
    pub carried: Option<(usize, Vec3)>,
}

/// How the person behaves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Behaviour {
    /// Mean time per brick, seconds (the paper: about 5 s).
    pub seconds_per_brick: f64,
    /// Still time before the first brick, seconds.
    pub lead_in_s: f64,
    /// Probability that the hand passes over the plate without placing before a step.
    pub pass_over_probability: f64,
}

impl Default for Behaviour {
    fn default() -> Self {
        Behaviour {
            seconds_per_brick: 5.0,
            lead_in_s: 1.5,
            pass_over_probability: 0.1,
        }
    }
}

/// One stretch of the timeline.
#[derive(Clone, Debug, PartialEq)]
enum Segment {
    Still { placed: usize },
    Place(Placement),
    PassOver { placed: usize, path: [Vec3; 3] },
}

/// The hand's path placing one brick, keyframe times relative to the segment start.
#[derive(Clone, Debug, PartialEq)]
struct Placement {
    step: usize,
    /// Entry point, over the place, just above it, on it, after letting go, exit point.
    points: [Vec3; 6],
    /// Times of reaching points 1..6.
    times: [f64; 5],
    /// Minimum corner of the brick's cell (0, 0) minus the pinch point.
    corner_offset: Vec3,
    half_width: f32,
}

/// A demonstration's timeline.
#[derive(Clone, Debug, PartialEq)]
pub struct Script {
    segments: Vec<(f64, f64, Segment)>,
    duration: f64,
}

/// The pinch point holding `brick` in its place: the centre of its body.
fn pinch_at_place(brick: &Brick) -> Vec3 {
    let [x, y, z] = brick.centre_m();
    Vec3::new(x as f32, y as f32, z as f32)
}

fn smooth(s: f64) -> f32 {
    let s = s.clamp(0.0, 1.0);
    (s * s * (3.0 - 2.0 * s)) as f32
}

/// Where a path through `points` reached at `times` (relative, increasing) is at `t`.
fn along(points: &[Vec3], times: &[f64], t: f64) -> (usize, Vec3) {
    let mut prev = 0.0;
    for (k, &end) in times.iter().enumerate() {
        if t <= end {
            let s = (t - prev) / (end - prev).max(1e-9);
            return (k, points[k].lerp(points[k + 1], smooth(s)));
        }
        prev = end;
    }
    (times.len(), points[times.len()])
}

impl Script {
    /// The timeline of a person building `structure` in order, standing on `side` of the plate.
    pub fn plan(
        structure: &Structure,
        behaviour: &Behaviour,
        side: Side,
        rng: &mut ChaCha8Rng,
    ) -> Script {
        let pitch = STUD_PITCH as f32;
        let plate = structure.plate;
        let far = [plate.width as f32 * pitch, plate.depth as f32 * pitch];
        let [out_x, out_y] = side.outward();
        let mut segments = Vec::new();
        let mut t = 0.0;
        let push = |segments: &mut Vec<(f64, f64, Segment)>, t: &mut f64, len: f64, s: Segment| {
            segments.push((*t, *t + len, s));
            *t += len;
        };
        push(
            &mut segments,
            &mut t,
            behaviour.lead_in_s * rng.random_range(0.7..1.3),
            Segment::Still { placed: 0 },
        );
        let scale = behaviour.seconds_per_brick / 5.0;
        for (step, brick) in structure.bricks.iter().enumerate() {
            let target = pinch_at_place(brick);
            // Where the hand comes from and goes to: beyond the person's edge of the plate.
            let side = |rng: &mut ChaCha8Rng, z: f32| {
                let along = rng.random_range(-0.08..0.08);
                let out = 0.12 + rng.random_range(0.0..0.08);
                let beyond = |o: f32, edge: f32| if o < 0.0 { -out } else { edge + out };
                match (out_x != 0.0, out_y != 0.0) {
                    (true, _) => Vec3::new(beyond(out_x, far[0]), target.y + along, z),
                    _ => Vec3::new(target.x + along, beyond(out_y, far[1]), z),
                }
            };
            if rng.random_bool(behaviour.pass_over_probability.clamp(0.0, 1.0)) {
                let over = Vec3::new(
                    target.x + rng.random_range(-0.05..0.05),
                    target.y + rng.random_range(-0.05..0.05),
                    target.z + rng.random_range(0.06..0.14),
                );
                let path = [side(rng, 0.2), over, side(rng, 0.22)];
                let len = scale * rng.random_range(1.8..3.0);
                push(
                    &mut segments,
                    &mut t,
                    len,
                    Segment::PassOver { placed: step, path },
                );
                push(
                    &mut segments,
                    &mut t,
                    scale * rng.random_range(0.3..0.8),
                    Segment::Still { placed: step },
                );
            }
            // The fingers hold the brick's faces across the person's line of sight.
            let held = if out_x != 0.0 {
                brick.extent_y()
            } else {
                brick.extent_x()
            };
            let half_width = (held as f32 * pitch - 0.0002) / 2.0;
            let corner = Vec3::new(
                brick.x as f32 * pitch,
                brick.y as f32 * pitch,
                brick.z.saturating_sub(1) as f32 * BRICK_HEIGHT as f32,
            );
            let (entry_z, exit_z) = (
                0.18 + rng.random_range(0.0..0.06),
                0.2 + rng.random_range(0.0..0.06),
            );
            let points = [
                side(rng, entry_z),
                target
                    + Vec3::new(
                        rng.random_range(-0.01..0.01),
                        rng.random_range(-0.01..0.01),
                        rng.random_range(0.04..0.07),
                    ),
                target + Vec3::new(0.0, 0.0, 0.006),
                target,
                target + Vec3::new(0.01 * out_x, 0.01 * out_y, 0.025),
                side(rng, exit_z),
            ];
            let durations = [
                rng.random_range(1.1..1.7),
                rng.random_range(0.6..1.0),
                rng.random_range(0.35..0.6),
                rng.random_range(0.25..0.4),
                rng.random_range(0.9..1.4),
            ]
            .map(|d: f64| d * scale);
            let mut times = [0.0; 5];
            let mut acc = 0.0;
            for (slot, d) in times.iter_mut().zip(durations) {
                acc += d;
                *slot = acc;
            }
            push(
                &mut segments,
                &mut t,
                acc,
                Segment::Place(Placement {
                    step,
                    points,
                    times,
                    corner_offset: corner - target,
                    half_width,
                }),
            );
            push(
                &mut segments,
                &mut t,
                scale * rng.random_range(0.5..1.4),
                Segment::Still { placed: step + 1 },
            );
        }
        Script {
            segments,
            duration: t,
        }
    }

    /// Length of the timeline, seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The scene at time `t` seconds.
    pub fn at(&self, t: f64) -> Moment {
        let i = self
            .segments
            .partition_point(|(_, end, _)| *end < t)
            .min(self.segments.len().saturating_sub(1));
        let Some((start, _, segment)) = self.segments.get(i) else {
            return Moment {
                phase: Phase::Still,
                placed: 0,
                hand: None,
                carried: None,
            };
        };
        let local = (t - start).max(0.0);
        match segment {
            Segment::Still { placed } => Moment {
                phase: Phase::Still,
                placed: *placed,
                hand: None,
                carried: None,
            },
            Segment::PassOver { placed, path } => {
                let total = self.segments[i].1 - start;
                let (_, p) = along(path, &[total / 2.0, total], local);
                Moment {
                    phase: Phase::PassOver,
                    placed: *placed,
                    hand: Some((p, 0.01)),
                    carried: None,
                }
            }
            Segment::Place(p) => {
                let (k, pinch) = along(&p.points, &p.times, local);
                let phase = [
                    Phase::Approach,
                    Phase::Lower,
                    Phase::Press,
                    Phase::Retreat,
                    Phase::Retreat,
                    Phase::Retreat,
                ][k];
                let holding = k < 3;
                Moment {
                    phase,
                    placed: if holding { p.step } else { p.step + 1 },
                    hand: Some((pinch, p.half_width)),
                    carried: holding.then_some((p.step, pinch + p.corner_offset)),
                }
            }
        }
    }
}
