//! A step's proposals: the candidates it considers. The extractor's heads ranked into
//! candidates by vision's ranking ([`from_extractor`]), joined by every brick resting where the
//! depth rose ([`from_depth`]), ordered by how well each explains the rise and how confident the
//! heads are; those that cannot be placed are skipped with the reason.

use std::collections::{HashMap, HashSet};

use lego::{Brick, BrickKind, Colour, Orientation};
use vision::HeadOutputs;
use vision::ranking::Candidate;

use super::context::StepContext;
use super::rise::Rise;
use crate::learned::{CandidateRecord, Skip};

/// Which candidates a step considers, in the ranking's order: only those that can be placed
/// (neither collide, float nor go under a brick: skipped before counting, so that a wrong layer
/// guess cannot crowd out every feasible one), of the extractor's [`SHAPES`] most likely shapes
/// (type and orientation) and [`COLOURS`] most likely colours, at most [`POSITIONS`] positions of
/// each shape and colour. A confident head otherwise fills the whole list with positions of its
/// one guess, and when that guess is wrong the truth is never verified.
const SHAPES: usize = 4;
/// See [`SHAPES`].
const COLOURS: usize = 3;
/// See [`SHAPES`].
const POSITIONS: usize = 6;
/// Candidates that could not be placed kept for the report, at most.
const SKIPPED_KEPT: usize = 20;
/// Candidates that explain where the depth rose less than this fraction as well as the best
/// one are skipped ([`Rise::fit`]).
const FIT_KEPT: f32 = 0.5;
/// Candidates verified at most, in order.
const MAX_VERIFIED: usize = 72;
/// Added to a candidate's fit in the order: the ranking's candidates stay in play where the
/// depth barely shows the brick (a black brick loses most of its depth returns).
const FIT_FLOOR: f32 = 0.1;
/// The power of the fit in a candidate's weight ([`fit_weight`]): high enough that the heads'
/// class confidences, which fall apart on thin arms eight layers up (a 2x2 whose top is the
/// only one to rise can rank twentieth by them), order mainly candidates that explain the
/// rise about as well.
const FIT_POWER: i32 = 4;
/// Palette colours nearest to what the risen cells show that the added candidates also take.
const SEEN_COLOURS: usize = 3;

/// The `shapes` most likely shapes (type index and task JSON `ori`) and the `colours` most likely
/// colours (palette index) of `heads`.
fn likely(heads: &HeadOutputs, shapes: usize, colours: usize) -> (Vec<(usize, u8)>, Vec<usize>) {
    let mut by_shape: Vec<((usize, u8), f32)> = Vec::new();
    for (k, &kind) in BrickKind::ALL.iter().enumerate() {
        if kind.is_square() {
            by_shape.push(((k, 0), heads.kind[k]));
        } else {
            by_shape.push(((k, 0), heads.kind[k] * heads.ori[0]));
            by_shape.push(((k, 1), heads.kind[k] * heads.ori[1]));
        }
    }
    by_shape.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut by_colour: Vec<usize> = (0..heads.colour.len()).collect();
    by_colour.sort_by(|&a, &b| heads.colour[b].total_cmp(&heads.colour[a]));
    (
        by_shape.into_iter().take(shapes).map(|(s, _)| s).collect(),
        by_colour.into_iter().take(colours).collect(),
    )
}

/// Why a candidate cannot be placed on the plan so far, if it cannot: it would collide, float,
/// or go under a brick already above its footprint (it could not be pressed down).
pub(crate) fn placement_problem(brick: &Brick, context: &StepContext) -> Option<Skip> {
    let top = context.plan.top_layer();
    if !context.occupancy.collisions(brick).is_empty() {
        Some(Skip::Collides)
    } else if brick.z > 1 && !context.occupancy.is_supported(brick) {
        Some(Skip::Floats)
    } else if (brick.z + 1..=top).any(|z| !context.occupancy.in_footprint(brick, z).is_empty()) {
        Some(Skip::UnderABrick)
    } else {
        None
    }
}

/// The candidates a step considers (see [`SHAPES`]), in ranking order, with why each one that
/// cannot be placed is skipped.
pub(crate) fn from_extractor(
    heads: &HeadOutputs,
    ranked: Vec<Candidate>,
    context: &StepContext,
) -> Vec<CandidateRecord> {
    let (shapes, colours) = likely(heads, SHAPES, COLOURS);
    let mut per_look = HashMap::new();
    let mut candidates = Vec::new();
    let mut skipped_kept = 0;
    for c in ranked {
        let b = &c.brick;
        let shape = shape_of(b);
        if !shapes.contains(&shape) || !colours.contains(&b.colour.index()) {
            continue;
        }
        let seen = per_look.entry((shape, b.colour.index())).or_insert(0usize);
        if *seen == POSITIONS {
            continue;
        }
        let skipped = placement_problem(b, context);
        if skipped.is_none() {
            *seen += 1;
        } else if skipped_kept == SKIPPED_KEPT {
            continue;
        } else {
            skipped_kept += 1;
        }
        candidates.push(CandidateRecord {
            skipped,
            brick: c.brick,
            confidence: c.confidence,
            fit: None,
            score: None,
        });
    }
    candidates
}

/// The heads' confidence in `brick`'s type, orientation and colour (its position aside).
fn class_confidence(heads: &HeadOutputs, brick: &Brick) -> f32 {
    let kind = heads.kind[brick.kind.index()];
    let ori = if brick.kind.is_square() {
        1.0
    } else {
        heads.ori[usize::from(brick.ori.ori())]
    };
    kind * ori * heads.colour[brick.colour.index()]
}

/// Adds to the ranked `candidates` every shape resting where the depth rose ([`Rise`]), in the
/// [`COLOURS`] most likely colours and the [`SEEN_COLOURS`] the risen cells show nearest (the
/// best-fitting placements in every colour: a colour the heads and the mean colour both miss
/// is still verified), then orders the placeable ones by how well they explain the rise and how
/// confident the heads are ([`fit_weight`] times the class confidence, which becomes each
/// candidate's confidence), skipping those (the heads' own among them) that explain it less
/// than [`FIT_KEPT`] as well as the best one and those beyond the first [`MAX_VERIFIED`]; of
/// the skipped, the first [`SKIPPED_KEPT`] are kept for the report. Without a rise (a change
/// in colour alone) the ranking's order stands.
pub(crate) fn from_depth(
    candidates: &mut Vec<CandidateRecord>,
    heads: &HeadOutputs,
    rise: &Rise,
    context: &StepContext,
) {
    if rise.is_empty() {
        return;
    }
    let (_, mut colours) = likely(heads, 0, COLOURS);
    for seen in rise.colours(SEEN_COLOURS) {
        if !colours.contains(&seen.index()) {
            colours.push(seen.index());
        }
    }
    let placements: Vec<(Brick, f32)> = every_shape()
        .flat_map(|shape| rise.placements(shape, context.occupancy))
        .collect();
    let best_placed = placements.iter().map(|(_, fit)| *fit).fold(0.0, f32::max);
    let every_colour: Vec<usize> = (0..Colour::ALL.len()).collect();
    let mut known: HashSet<PlacementKey> = candidates.iter().map(|c| key_of(&c.brick)).collect();
    let mut added = Vec::new();
    for (placed, fit) in placements {
        let palette = if fit >= best_placed {
            &every_colour
        } else {
            &colours
        };
        for &c in palette {
            let brick = Brick {
                colour: Colour::ALL[c],
                ..placed.clone()
            };
            if known.insert(key_of(&brick)) {
                added.push(CandidateRecord {
                    skipped: placement_problem(&brick, context)
                        .or_else(|| rise.seen_through(&brick).then_some(Skip::SeenThrough)),
                    confidence: class_confidence(heads, &brick),
                    brick,
                    fit: Some(fit),
                    score: None,
                });
            }
        }
    }
    for candidate in candidates.iter_mut() {
        candidate.fit = Some(rise.fit(&candidate.brick));
        if candidate.skipped.is_none() && rise.seen_through(&candidate.brick) {
            candidate.skipped = Some(Skip::SeenThrough);
        }
    }
    candidates.append(&mut added);
    let best = candidates
        .iter()
        .filter(|c| c.skipped.is_none())
        .filter_map(|c| c.fit)
        .fold(0.0, f32::max);
    for candidate in candidates.iter_mut() {
        if candidate.skipped.is_none() && candidate.fit.unwrap_or(0.0) < FIT_KEPT * best {
            candidate.skipped = Some(Skip::ExplainsLess);
        }
    }
    for candidate in candidates.iter_mut().filter(|c| c.skipped.is_none()) {
        candidate.confidence = fit_weight(candidate) * class_confidence(heads, &candidate.brick);
    }
    let order = |c: &CandidateRecord| match c.skipped {
        None => c.confidence,
        Some(_) => -1.0,
    };
    candidates.sort_by(|a, b| order(b).total_cmp(&order(a)));
    let mut placeable = 0;
    for candidate in candidates.iter_mut().filter(|c| c.skipped.is_none()) {
        if placeable == MAX_VERIFIED {
            candidate.skipped = Some(Skip::RankedAfter);
        } else {
            placeable += 1;
        }
    }
    let mut skipped_kept = 0;
    candidates.retain(|c| {
        c.skipped.is_none() || {
            skipped_kept += 1;
            skipped_kept <= SKIPPED_KEPT
        }
    });
}

/// How much a candidate's explaining the rise counts, in its confidence and in the choice when
/// no candidate passes δ_s: (fit + [`FIT_FLOOR`])^[`FIT_POWER`]; 1 where the depth did not rise
/// (a change in colour alone).
pub(crate) fn fit_weight(candidate: &CandidateRecord) -> f32 {
    candidate
        .fit
        .map_or(1.0, |fit| (FIT_FLOOR + fit).powi(FIT_POWER))
}

/// Every shape a brick can take: each type in both orientations, a square one in one.
pub(crate) fn every_shape() -> impl Iterator<Item = (BrickKind, Orientation)> {
    BrickKind::ALL.iter().flat_map(|&kind| {
        let orientations: &'static [Orientation] = if kind.is_square() {
            &[Orientation::AlongY]
        } else {
            &[Orientation::AlongY, Orientation::AlongX]
        };
        orientations.iter().map(move |&ori| (kind, ori))
    })
}

/// A brick's shape: its type index and task JSON `ori` (0 for square bricks, whose orientation
/// changes nothing).
pub(crate) fn shape_of(brick: &Brick) -> (usize, u8) {
    let ori = if brick.kind.is_square() {
        0
    } else {
        brick.ori.ori()
    };
    (brick.kind.index(), ori)
}

/// What makes two candidates the same placement (see [`Brick::same_placement`]).
type PlacementKey = ((usize, u8), usize, u32, u32, u32);

/// The [`PlacementKey`] of `brick`.
fn key_of(brick: &Brick) -> PlacementKey {
    (
        shape_of(brick),
        brick.colour.index(),
        brick.x,
        brick.y,
        brick.z,
    )
}
