//! The sliding filter: per-frame "operating" probabilities to keyframes.
//!
//! 1. Each frame is labelled operating when its probability reaches
//!    [`SlidingFilter::threshold`].
//! 2. The labels are smoothed by a majority vote over a window of [`SlidingFilter::window`]
//!    frames centred on each frame (shrunk at the ends of the recording), which removes isolated
//!    misclassified frames.
//! 3. Every maximal run of still (not operating) frames at least [`SlidingFilter::min_still`]
//!    long is a still stretch: the scene between two operations. Its keyframe is its middle
//!    frame, or in a stretch longer than twice [`SlidingFilter::max_offset`] the frame that far
//!    into it (the first frame from there on labelled still before smoothing, if any): the frame
//!    farthest from both operations within a bounded wait, since a hand's shadow goes before it
//!    into the view and lingers after it has left.
//!
//! The keyframes are the states before and after each operation: the first is the scene before
//! anything is placed, the last the finished scene.

use std::ops::Range;

/// Parameters of the sliding filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingFilter {
    /// A frame is labelled operating when its probability is at least this.
    pub threshold: f32,
    /// Frames in the majority-vote window (an odd number centres it).
    pub window: usize,
    /// Shortest run of still frames that makes a still stretch.
    pub min_still: usize,
    /// How far into a still stretch its keyframe lies at most, frames (so how many frames a
    /// streaming filter holds).
    pub max_offset: usize,
}

impl Default for SlidingFilter {
    /// Threshold 0.5, a 5-frame window (1/6 s at 30 fps), still stretches of at least 4
    /// frames and keyframes at most 15 frames into them (0.5 s at 30 fps).
    fn default() -> Self {
        SlidingFilter {
            threshold: 0.5,
            window: 5,
            min_still: 4,
            max_offset: 15,
        }
    }
}

/// One keyframe chosen by the sliding filter.
#[derive(Debug, Clone, PartialEq)]
pub struct Keyframe {
    /// Index of the chosen frame.
    pub frame: usize,
    /// The still stretch it was chosen from (frame indices).
    pub stretch: Range<usize>,
    /// How sure the network is that the frame is still: 1 − its probability of operating.
    pub confidence: f32,
}

impl SlidingFilter {
    /// How far into a still stretch of `len` frames its keyframe lies: the middle, at most
    /// [`SlidingFilter::max_offset`] frames.
    pub fn offset_into(&self, len: usize) -> usize {
        (len.saturating_sub(1) / 2).min(self.max_offset)
    }

    /// Of the frames of a still stretch from its offset ([`SlidingFilter::offset_into`]) on,
    /// given by their probabilities in order, the index of its keyframe: the first the network
    /// called still before smoothing, else the first.
    pub fn choice(&self, probabilities: impl IntoIterator<Item = f32>) -> usize {
        probabilities
            .into_iter()
            .position(|p| p < self.threshold)
            .unwrap_or(0)
    }

    /// The smoothed operating label of every frame.
    pub fn labels(&self, probabilities: &[f32]) -> Vec<bool> {
        let raw: Vec<bool> = probabilities.iter().map(|&p| p >= self.threshold).collect();
        let half = self.window / 2;
        (0..raw.len())
            .map(|i| {
                let votes = &raw[i.saturating_sub(half)..(i + half + 1).min(raw.len())];
                let operating = votes.iter().filter(|&&l| l).count();
                2 * operating > votes.len()
            })
            .collect()
    }

    /// The keyframes of a recording, in time order, from each frame's probability of operating.
    pub fn keyframes(&self, probabilities: &[f32]) -> Vec<Keyframe> {
        let labels = self.labels(probabilities);
        let mut keyframes = Vec::new();
        let mut start = 0;
        while start < labels.len() {
            if labels[start] {
                start += 1;
                continue;
            }
            let end = labels[start..]
                .iter()
                .position(|&operating| operating)
                .map_or(labels.len(), |n| start + n);
            if end - start >= self.min_still.max(1) {
                let target = start + self.offset_into(end - start);
                let frame = target + self.choice(probabilities[target..end].iter().copied());
                keyframes.push(Keyframe {
                    frame,
                    stretch: start..end,
                    confidence: 1.0 - probabilities[frame],
                });
            }
            start = end;
        }
        keyframes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(runs: &[(f32, usize)]) -> Vec<f32> {
        runs.iter()
            .flat_map(|&(p, n)| std::iter::repeat_n(p, n))
            .collect()
    }

    #[test]
    fn one_keyframe_per_still_stretch_at_its_middle() {
        let mut p = frames(&[(0.1, 10), (0.9, 8), (0.2, 10), (0.8, 6), (0.3, 10)]);
        p[4] = 0.01;
        p[25] = 0.05;
        let keyframes = SlidingFilter::default().keyframes(&p);
        let chosen: Vec<usize> = keyframes.iter().map(|k| k.frame).collect();
        assert_eq!(chosen, vec![4, 22, 38]);
        assert_eq!(keyframes[0].stretch, 0..10);
        assert_eq!(keyframes[1].stretch, 18..28);
        assert_eq!(keyframes[2].stretch, 34..44);
        assert!((keyframes[0].confidence - 0.99).abs() < 1e-6);
    }

    #[test]
    fn isolated_misclassified_frames_do_not_split_or_create_stretches() {
        // A single "still" frame in the middle of an operation, and a single "operating" frame
        // in the middle of a still stretch.
        let mut p = frames(&[(0.1, 12), (0.9, 12), (0.1, 12)]);
        p[17] = 0.0;
        p[5] = 0.95;
        let keyframes = SlidingFilter::default().keyframes(&p);
        assert_eq!(keyframes.len(), 2, "{keyframes:?}");
        assert!(keyframes[0].stretch.contains(&5));
        assert_ne!(keyframes[0].frame, 5);
        assert!(keyframes.iter().all(|k| k.frame != 17));
    }

    #[test]
    fn a_long_stretchs_keyframe_lies_a_bounded_wait_into_it() {
        let mut p = frames(&[(0.9, 10), (0.1, 100), (0.9, 10)]);
        let filter = SlidingFilter::default();
        assert_eq!(filter.keyframes(&p)[0].frame, 10 + filter.max_offset);
        p[10 + filter.max_offset] = 0.6;
        assert_eq!(filter.keyframes(&p)[0].frame, 11 + filter.max_offset);
    }

    #[test]
    fn short_still_runs_are_not_keyframes() {
        let p = frames(&[(0.9, 10), (0.1, 3), (0.9, 10)]);
        assert!(SlidingFilter::default().keyframes(&p).is_empty());
        let lenient = SlidingFilter {
            min_still: 2,
            window: 1,
            ..SlidingFilter::default()
        };
        assert_eq!(lenient.keyframes(&p).len(), 1);
    }

    #[test]
    fn empty_and_all_operating_recordings_have_no_keyframes() {
        assert!(SlidingFilter::default().keyframes(&[]).is_empty());
        assert!(SlidingFilter::default().keyframes(&[0.7; 50]).is_empty());
    }
}
