//! How well a candidate's render agrees with the observation in height, pixel by pixel, where
//! either shows something the plan so far does not.
//!
//! The rise ([`crate::explain`]) reads stud cells and cannot judge one it did not see: the
//! second row of a 2x2 over a 1x2 placed lies where the 1x2 hides the plate, and the 2x2 fits
//! as well. The twin knows what the camera would see: the render of the plan with the 2x2 shows
//! its second row's top where the observation shows the plate.

use vision::patch::PlateView;

/// Heights (layers) further apart than this differ: more than a brick's own depth offset (up to
/// 0.4 layer) and the depth noise.
const DIFFER: f32 = 0.5;
/// An observed pixel agrees with the candidate's render when a render pixel within this many
/// pixels of it has its height within [`DIFFER`]: a top is read up to 3 mm (one and a half
/// pixels) off along the slanted rays by its depth offset.
const SHIFT: i64 = 1;

/// The fraction of the pixels where the observation or the render `with` of the plan with a
/// candidate differs in height from `plan`, the render of the plan so far, at which the
/// observation agrees with `with` ([`SHIFT`]); pixels the camera did not see are left out.
/// `None` where neither differs anywhere.
pub fn agreement(observed: &PlateView, plan: &PlateView, with: &PlateView) -> Option<f32> {
    let n = (observed.studs * observed.pixels_per_stud) as i64;
    let (mut differing, mut agreeing) = (0usize, 0usize);
    for i in 0..(n * n) as usize {
        if observed.top[i].is_none() {
            continue;
        }
        let seen = observed.height[i];
        let candidate_differs = (with.height[i] - plan.height[i]).abs() > DIFFER;
        if !candidate_differs && (seen - plan.height[i]).abs() <= DIFFER {
            continue;
        }
        differing += 1;
        let (x, y) = (i as i64 % n, i as i64 / n);
        let near = (y - SHIFT..=y + SHIFT)
            .flat_map(|v| (x - SHIFT..=x + SHIFT).map(move |u| (u, v)))
            .filter(|&(u, v)| (0..n).contains(&u) && (0..n).contains(&v))
            .any(|(u, v)| (with.height[(v * n + u) as usize] - seen).abs() <= DIFFER);
        agreeing += usize::from(near);
    }
    (differing > 0).then(|| agreeing as f32 / differing as f32)
}
