//! The rivals in shape a chosen candidate duels ([`super::duel`]) and the rounds of duels that
//! may replace it: the placements that explain the rise about as well, those covering it (the
//! rise misses cells of a brick pressed onto one of its colour), and, where the verifier
//! accepted the one taken, only rivals it finds plausible too.

use std::collections::HashSet;

use lego::Brick;
use rgbd::{Camera, RgbdFrame};
use vision::patch::{PATCH_STUDS, PlateView};

use super::context::StepContext;
use super::duel::{Scene, Votes};
use super::propose::{every_shape, placement_problem, shape_of};
use super::rise::{Rise, saw_past};
use super::verify::{FIT_MARGIN, Observed, Scored, TwinVerifier, VERIFY_BATCH, scored};
use crate::learned::{CandidateRecord, Skip};

/// Pixels per stud of the observed views a duel votes on: the twin's views stay at
/// [`vision::patch::PIXELS_PER_STUD`] (a top is flat over a stud), the camera's pixel (about a
/// millimetre on the plate at half a metre) is finer than theirs, and a one-stud difference
/// between rivals had two to six pixels to vote at four a stud.
const DUEL_PIXELS_PER_STUD: usize = 8;
/// Rounds of duels a step holds at most ([`won`]).
const DUEL_ROUNDS: usize = 3;
/// Rivals in shape a chosen candidate duels ([`super::duel`]), at most: the placeable
/// placements (type, orientation, position; colour aside) that explain the rise best ...
const RIVALS: usize = 10;
/// ... of those explaining it at least this fraction as well as the best one, or covering
/// part of the chosen one's footprint; when the chosen one scored above δ_s, only those
/// scoring above this.
const RIVAL_FIT: f32 = 0.5;
/// See [`RIVAL_FIT`].
const RIVAL_SCORE: f32 = 0.5;

/// The candidate `chosen` replaced by the one the duels ([`duelled`]) take, and its
/// verification score, when they take another: a winner duels again, with the bricks covering
/// it, up to [`DUEL_ROUNDS`] rounds (a 1x4 taken where the red tower's 2x6 went, a 2x4 won,
/// and the 2x6 covers the 2x4).
pub(crate) fn won(
    verifier: &mut TwinVerifier,
    candidates: &mut Vec<CandidateRecord>,
    chosen: usize,
    (context, rise): (&StepContext, &Rise),
    (observed, plan_view): (&Observed, &PlateView),
    ((before_frame, after_frame), [camera_before, camera_after]): (
        (&RgbdFrame, &RgbdFrame),
        &[Camera; 2],
    ),
) -> Option<Scored> {
    let sees_past = |p| saw_past(after_frame, camera_after, p);
    let view = |frame, camera| {
        PlateView::of(
            frame,
            camera,
            observed.origin(),
            PATCH_STUDS,
            DUEL_PIXELS_PER_STUD,
        )
    };
    // The plan so far and the observation stay as they are from one round to the next.
    let scene = Scene {
        before: &view(before_frame, camera_before),
        after: &view(after_frame, camera_after),
        plan: plan_view,
        sees_past: &sees_past,
        eye: camera_after.pose.translation,
    };
    let mut taken = None;
    for _ in 0..DUEL_ROUNDS {
        let challenged = taken.map_or(chosen, |(i, _)| i);
        match duelled(
            verifier,
            candidates,
            challenged,
            (context, rise),
            observed,
            &scene,
        ) {
            Some(winner) => taken = Some(winner),
            None => break,
        }
    }
    taken
}

/// The candidate `chosen` replaced by the rival in shape the observed depth prefers, in the
/// chosen one's colour, and its verification score, when a rival wins. The chosen one and its
/// rivals — up to [`RIVALS`] placements that explain the rise best ([`RIVAL_FIT`]) and the
/// bricks covering it ([`covering`]); only those the verifier scores above [`RIVAL_SCORE`] when
/// it accepted the chosen one ([`heard`]) — duel each
/// other ([`Votes`]); of the rivals beating the chosen one clearly in theirs
/// ([`Votes::second_wins`]), the one with the most votes over all its duels wins, if it has
/// more than the chosen one. All against all, not one after the
/// other: which rival a one-stud brick meets first must not decide (its top loses its edge
/// rows to depth edges, and a duel over a stud cell may have two pixels to go on).
fn duelled(
    verifier: &mut TwinVerifier,
    candidates: &mut Vec<CandidateRecord>,
    chosen: usize,
    (context, rise): (&StepContext, &Rise),
    observed: &Observed,
    scene: &Scene,
) -> Option<Scored> {
    let fit = |c: &CandidateRecord| c.fit.unwrap_or(0.0);
    let accepted = |c: &CandidateRecord| c.score.is_some_and(|s| s > context.options.delta_s);
    let covering: Vec<usize> = covering(&candidates[chosen].brick, context)
        .into_iter()
        .map(|brick| admitted(candidates, brick, chosen, rise))
        .collect();
    if accepted(&candidates[chosen]) {
        heard(verifier, candidates, chosen, &covering, context, observed);
    }
    // When the verifier accepted the chosen one, only a rival it finds plausible too may win.
    let plausible = |c: &CandidateRecord| {
        !accepted(&candidates[chosen]) || c.score.is_some_and(|s| s > RIVAL_SCORE)
    };
    let eligible = |c: &CandidateRecord| in_play(c) && plausible(c);
    let best = candidates
        .iter()
        .filter(|c| eligible(c))
        .map(fit)
        .fold(0.0, f32::max);
    let mut rivals: Vec<usize> = (0..candidates.len())
        .filter(|&i| {
            let c = &candidates[i];
            eligible(c)
                && (fit(c) >= RIVAL_FIT * best
                    || c.brick.overlaps_footprint(&candidates[chosen].brick))
        })
        .collect();
    rivals.sort_by(|&a, &b| {
        let (a, b) = (&candidates[a], &candidates[b]);
        fit(b)
            .total_cmp(&fit(a))
            .then(b.confidence.total_cmp(&a.confidence))
    });
    // The first RIVALS distinct placements, and only theirs in the set: the bricks covering
    // the chosen one duel whether or not they explain the rise among the best (a 1x2 covering
    // the 1x1 taken can be the eleventh placement by fit).
    let mut placements = HashSet::from([placement_of(&candidates[chosen].brick)]);
    rivals.retain(|&i| {
        placements.len() <= RIVALS && placements.insert(placement_of(&candidates[i].brick))
    });
    rivals.extend(covering.into_iter().filter(|&i| {
        eligible(&candidates[i]) && placements.insert(placement_of(&candidates[i].brick))
    }));
    if rivals.is_empty() {
        return None;
    }
    let entrants: Vec<usize> = std::iter::once(chosen).chain(rivals).collect();
    let views: Vec<PlateView> = entrants
        .iter()
        .map(|&i| verifier.patch(context.plan, &candidates[i].brick, observed.origin()))
        .collect();
    let entrant = |k: usize| (&views[k], &candidates[entrants[k]].brick);
    let mut net = vec![0i64; entrants.len()];
    let mut against_chosen = vec![None; entrants.len()];
    for a in 0..entrants.len() {
        for b in a + 1..entrants.len() {
            let votes = Votes::cast(scene, entrant(a), entrant(b));
            let lead = votes.first as i64 - votes.second as i64;
            net[a] += lead;
            net[b] -= lead;
            if a == 0 {
                against_chosen[b] = Some(votes);
            }
        }
    }
    // The rival with the most votes over all its duels among those beating the chosen one
    // clearly in theirs: a brick covered by both (a 1x1 under a 1x2 and the 2x2 taken) may
    // gather more, by agreeing with each where the other differs, and beat neither clearly.
    let winner = (1..entrants.len())
        .filter(|&k| net[k] > net[0] && against_chosen[k].is_some_and(|v| v.second_wins()))
        .max_by_key(|&k| net[k])?;
    let champion = entrants[winner];
    let brick = Brick {
        colour: candidates[chosen].brick.colour,
        ..candidates[champion].brick.clone()
    };
    let in_chosen_colour = scored(verifier, candidates, brick, champion, context, observed);
    Some(best_coloured(candidates, in_chosen_colour))
}

/// `taken`, or the verified candidate of its placement in another colour that scores higher: a
/// duel decides the shape by the depth, the verifier the colour. The chosen one's colour came
/// with the shape it lost: a 2x2 in the wrong colour taken over a 1x2 (the rise explaining the
/// 2x2 twice as well) hands the 1x2 that wrong colour when the 1x2 wins its duel.
fn best_coloured(candidates: &[CandidateRecord], taken: Scored) -> Scored {
    let placement = placement_of(&candidates[taken.0].brick);
    candidates
        .iter()
        .enumerate()
        .filter(|(_, c)| placement_of(&c.brick) == placement)
        .filter_map(|(i, c)| Some((i, c.score?)))
        .fold(
            taken,
            |best, other| if other.1 > best.1 { other } else { best },
        )
}

/// The bricks of other shapes in `chosen`'s colour, at its layer, whose footprint covers its
/// own and at most twice its area, that can be placed: where a brick is pressed onto one of its
/// colour, the camera reads part of its top with the old one's depth offset and the rise misses
/// those cells (a dark grey 2x2 on dark grey rose on one of its cells), so a brick covering the
/// one taken may not explain the rise as well as it, and yet be the one the depth shows.
fn covering(chosen: &Brick, context: &StepContext) -> Vec<Brick> {
    let (w, d) = (chosen.extent_x(), chosen.extent_y());
    let mut found = Vec::new();
    for (kind, ori) in every_shape() {
        let probe = Brick::new(kind, chosen.colour, 0, 0, chosen.z, ori);
        let (pw, pd) = (probe.extent_x(), probe.extent_y());
        if pw < w || pd < d || (pw, pd) == (w, d) || pw * pd > 2 * w * d {
            continue;
        }
        for y in (chosen.y + d).saturating_sub(pd)..=chosen.y {
            for x in (chosen.x + w).saturating_sub(pw)..=chosen.x {
                let brick = Brick {
                    x,
                    y,
                    ..probe.clone()
                };
                if context.info.plate.contains(&brick)
                    && placement_problem(&brick, context).is_none()
                {
                    found.push(brick);
                }
            }
        }
    }
    found
}

/// The index among `candidates` of `brick` — kept in play if it was skipped only for explaining
/// the rise less well or ranking after the verified ones — or of it added (like `like`, with its
/// fit and not verified).
fn admitted(
    candidates: &mut Vec<CandidateRecord>,
    brick: Brick,
    like: usize,
    rise: &Rise,
) -> usize {
    if let Some(i) = candidates.iter().position(|c| c.brick == brick) {
        if candidates[i]
            .skipped
            .is_some_and(|why| matches!(why, Skip::RankedAfter | Skip::ExplainsLess))
        {
            candidates[i].skipped = None;
        }
        return i;
    }
    candidates.push(CandidateRecord {
        fit: Some(rise.fit(&brick)),
        brick,
        skipped: None,
        score: None,
        ..candidates[like].clone()
    });
    candidates.len() - 1
}

/// Verifies, in the colour of the candidate `chosen`, the never verified `covering` ones and up
/// to [`VERIFY_BATCH`] placements that explain the rise better than it (verification stops at
/// the first one above δ_s unless a later one explains the rise by more than [`FIT_MARGIN`]
/// better) or, never verified, lie inside its footprint and explain the rise about as well
/// (within [`FIT_MARGIN`]): a rival of a chosen one the verifier accepted is heard in its duels
/// only if the verifier finds it plausible too, and a 1x4 can be accepted at 0.996 where a 2x4
/// went that explains the rise better, or a 2x2 at 0.95 over the 1x2 placed inside it, before
/// either was verified).
fn heard(
    verifier: &mut TwinVerifier,
    candidates: &mut Vec<CandidateRecord>,
    chosen: usize,
    covering: &[usize],
    context: &StepContext,
    observed: &Observed,
) {
    let fit = |c: &CandidateRecord| c.fit.unwrap_or(0.0);
    let taken = candidates[chosen].clone();
    let mut better: Vec<usize> = (0..candidates.len())
        .filter(|&i| {
            let c = &candidates[i];
            in_play(c) && (fit(c) > fit(&taken) || covered_by(c, &taken))
        })
        .collect();
    better.sort_by(|&a, &b| fit(&candidates[b]).total_cmp(&fit(&candidates[a])));
    let mut placements = HashSet::from([placement_of(&taken.brick)]);
    better.retain(|&i| placements.insert(placement_of(&candidates[i].brick)));
    better.truncate(VERIFY_BATCH);
    let unverified: Vec<usize> = covering
        .iter()
        .copied()
        .filter(|&i| candidates[i].score.is_none())
        .collect();
    for i in better.into_iter().chain(unverified) {
        let brick = Brick {
            colour: taken.brick.colour,
            ..candidates[i].brick.clone()
        };
        scored(verifier, candidates, brick, i, context, observed);
    }
}

/// Whether `candidate`, never verified, lies inside the footprint of `taken` at its layer and
/// explains the rise about as well as it (its fit less [`FIT_MARGIN`] or more).
fn covered_by(candidate: &CandidateRecord, taken: &CandidateRecord) -> bool {
    let (c, t) = (&candidate.brick, &taken.brick);
    let inside = t.x <= c.x && c.x_end() <= t.x_end() && t.y <= c.y && c.y_end() <= t.y_end();
    candidate.score.is_none()
        && c.z == t.z
        && c != t
        && inside
        && candidate.fit.unwrap_or(0.0) >= taken.fit.unwrap_or(0.0) - FIT_MARGIN
}

/// Whether a candidate can still be taken: not skipped, or skipped only for ranking after the
/// verified ones.
fn in_play(candidate: &CandidateRecord) -> bool {
    candidate.skipped.is_none() || candidate.skipped == Some(Skip::RankedAfter)
}

/// A brick's placement, its colour aside: shape and position.
fn placement_of(brick: &Brick) -> ((usize, u8), u32, u32, u32) {
    (shape_of(brick), brick.x, brick.y, brick.z)
}
