//! Stage 1, streaming: frames in, keyframes out, in bounded memory.
//!
//! Each frame gets a probability that a person is operating ([`OperatingScore`]; the keyframe
//! network judges a frame once it has seen 0.4 s past it); the [`KeyframeStream`] applies
//! vision's [`SlidingFilter`] rule (a majority vote over a centred window, then still stretches
//! of at least `min_still` frames, each represented by its middle frame or one at most
//! `max_offset` frames into it) as frames arrive. It holds only the frames the judge has not yet
//! judged, the window's frames and at most `max_offset + 1` frames of the still stretch in
//! progress, and gives out a keyframe as soon as its
//! stretch has ended. Its keyframes equal [`SlidingFilter::keyframes`] on the whole recording
//! (tested).

use std::collections::VecDeque;
use std::ops::Range;

use rgbd::RgbdFrame;
use vision::KeyframeNet;
use vision::keyframe::MotionWindow;
use vision::sliding::SlidingFilter;

use crate::thumbnail::Thumbnail;

/// A judge of a recording's frames, in order: how likely a person is operating at each. It may
/// judge a frame only once it has seen some of the frames after it.
pub trait OperatingScore {
    /// Takes the next frame; returns the probabilities in [0, 1] of the frames it judges now, the
    /// oldest first (every frame is judged once, in order).
    fn push(&mut self, frame: &RgbdFrame) -> Vec<f32>;
    /// The recording has ended: the probabilities of the frames not yet judged.
    fn finish(&mut self) -> Vec<f32>;
}

impl<T: OperatingScore + ?Sized> OperatingScore for Box<T> {
    fn push(&mut self, frame: &RgbdFrame) -> Vec<f32> {
        (**self).push(frame)
    }

    fn finish(&mut self) -> Vec<f32> {
        (**self).finish()
    }
}

/// The rule-based judge of the authors' earlier method, on colour only: a frame is operating
/// when it moved within the last tenth of a second, or when it differs from the last still frame
/// over more area than a brick covers (a hand, a forearm or their shadow in view). A scene that
/// has not moved for [`ChangeScore::settle`] frames is still whatever it differs by (so one
/// large change cannot keep the judge from ever seeing a still scene again).
#[derive(Clone, Debug)]
pub struct ChangeScore {
    /// Pixels are averaged over blocks of this many pixels on a side first.
    pub factor: usize,
    /// A pixel changed when a channel differs by more than this (0–255).
    pub pixel_threshold: f32,
    /// Moving: at least this fraction of pixels changed since [`ChangeScore::lag`] frames ago.
    pub motion_fraction: f32,
    /// Something large in view: at least this fraction differs from the last still frame.
    pub change_fraction: f32,
    /// Motion is measured against the frame this many frames back (a tenth of a second).
    pub lag: usize,
    /// Frames without motion after which the scene is still in any case (1.5 s).
    pub settle: usize,
    history: VecDeque<Thumbnail>,
    reference: Option<Thumbnail>,
    quiet: usize,
}

impl ChangeScore {
    /// The judge for a recording at `fps` frames per second: 4x4 blocks, 12 levels, 0.05 %
    /// moving (sensor noise moves none), 1 % changed (a 2x4 brick changes about 0.2 % of the
    /// default view, a hand or its shadow several per cent).
    pub fn for_fps(fps: f64) -> ChangeScore {
        ChangeScore {
            factor: 4,
            pixel_threshold: 12.0,
            motion_fraction: 0.0005,
            change_fraction: 0.01,
            lag: (fps / 10.0).round().max(1.0) as usize,
            settle: (fps * 1.5).round().max(1.0) as usize,
            history: VecDeque::new(),
            reference: None,
            quiet: 0,
        }
    }

    /// Judges the next frame at once (1 operating, 0 still).
    pub fn operating(&mut self, frame: &RgbdFrame) -> f32 {
        let small = Thumbnail::of(frame, self.factor);
        let moving = self.history.front().is_some_and(|p| {
            small.changed_fraction(p, self.pixel_threshold) >= self.motion_fraction
        });
        self.quiet = if moving { 0 } else { self.quiet + 1 };
        let covered = self.reference.as_ref().is_some_and(|r| {
            small.changed_fraction(r, self.pixel_threshold) >= self.change_fraction
        });
        let operating = moving || (covered && self.quiet < self.settle);
        if !operating {
            self.reference = Some(small.clone());
        }
        self.history.push_back(small);
        if self.history.len() > self.lag {
            self.history.pop_front();
        }
        if operating { 1.0 } else { 0.0 }
    }
}

impl OperatingScore for ChangeScore {
    fn push(&mut self, frame: &RgbdFrame) -> Vec<f32> {
        vec![self.operating(frame)]
    }

    fn finish(&mut self) -> Vec<f32> {
        Vec::new()
    }
}

/// The keyframe network as a judge, on each frame's colour and the view's motion around it (so
/// it judges a frame 0.4 s of frames after it has come).
pub struct NetScore {
    net: KeyframeNet,
    window: MotionWindow,
}

impl NetScore {
    /// Judges a recording at `fps` frames per second with `net`.
    pub fn new(net: KeyframeNet, fps: f64) -> NetScore {
        NetScore {
            net,
            window: MotionWindow::new(fps),
        }
    }
}

impl OperatingScore for NetScore {
    fn push(&mut self, frame: &RgbdFrame) -> Vec<f32> {
        match self.window.push(frame) {
            Some(input) => self.net.operating(&[input]),
            None => Vec::new(),
        }
    }

    fn finish(&mut self) -> Vec<f32> {
        let inputs = self.window.finish();
        if inputs.is_empty() {
            return Vec::new();
        }
        self.net.operating(&inputs)
    }
}

/// A keyframe with its frame.
#[derive(Clone, Debug)]
pub struct Keyframe {
    /// Index of the chosen frame.
    pub frame: usize,
    /// The still stretch it represents.
    pub stretch: Range<usize>,
    /// How sure the judge is that it is still: 1 − its probability of operating.
    pub confidence: f32,
    /// The frame itself.
    pub rgbd: RgbdFrame,
}

/// The sliding filter applied as frames arrive.
pub struct KeyframeStream<S> {
    filter: SlidingFilter,
    score: S,
    /// Frames the judge has not judged yet.
    waiting: VecDeque<RgbdFrame>,
    /// Frames not yet labelled, with their probability and raw label (at most half a window).
    pending: VecDeque<(usize, f32, RgbdFrame)>,
    /// Raw labels of the last `window` frames, the newest last, with their indices.
    raw: VecDeque<(usize, bool)>,
    /// The still stretch in progress: its start and its best frame so far.
    stretch: Option<Stretch>,
    next: usize,
    operating_frames: usize,
}

impl<S: OperatingScore> KeyframeStream<S> {
    /// A stream judging frames with `score` and filtering with `filter`.
    pub fn new(filter: SlidingFilter, score: S) -> KeyframeStream<S> {
        KeyframeStream {
            filter,
            score,
            waiting: VecDeque::new(),
            pending: VecDeque::new(),
            raw: VecDeque::new(),
            stretch: None,
            next: 0,
            operating_frames: 0,
        }
    }

    /// The filter's parameters.
    pub fn filter(&self) -> &SlidingFilter {
        &self.filter
    }

    /// Frames judged operating after smoothing, so far.
    pub fn operating_frames(&self) -> usize {
        self.operating_frames
    }

    /// Takes the next frame; returns the keyframes whose still stretches the frames judged now
    /// ended.
    pub fn push(&mut self, frame: RgbdFrame) -> Vec<Keyframe> {
        let judged = self.score.push(&frame);
        self.waiting.push_back(frame);
        judged.into_iter().filter_map(|p| self.judged(p)).collect()
    }

    /// Ends the stream: judges and labels the last frames and gives out the keyframes still open
    /// (the stream is then empty, as if new).
    pub fn finish(&mut self) -> Vec<Keyframe> {
        let mut out: Vec<Keyframe> = self
            .score
            .finish()
            .into_iter()
            .filter_map(|p| self.judged(p))
            .collect();
        while !self.pending.is_empty() {
            out.extend(self.label_oldest());
        }
        out.extend(self.close());
        out
    }

    /// The oldest waiting frame has probability `p`: queues it for labelling; returns the
    /// keyframe whose stretch the frame labelled now ended, if any.
    fn judged(&mut self, p: f32) -> Option<Keyframe> {
        let frame = self
            .waiting
            .pop_front()
            .expect("a judge judges only frames it was given");
        let index = self.next;
        self.next += 1;
        self.raw.push_back((index, p >= self.filter.threshold));
        self.pending.push_back((index, p, frame));
        let half = self.filter.window / 2;
        if self.pending.len() > half {
            return self.label_oldest();
        }
        None
    }

    /// Labels the oldest pending frame: the majority of the raw labels within half a window of it
    /// (of those that exist).
    fn label_oldest(&mut self) -> Option<Keyframe> {
        let (index, p, frame) = self.pending.pop_front().expect("a pending frame");
        let half = self.filter.window / 2;
        let (mut votes, mut operating) = (0, 0);
        for &(i, label) in &self.raw {
            if i + half >= index && i <= index + half {
                votes += 1;
                operating += usize::from(label);
            }
        }
        while self.raw.front().is_some_and(|&(i, _)| i + half <= index) {
            self.raw.pop_front();
        }
        if 2 * operating > votes {
            self.operating_frames += 1;
            return self.close();
        }
        let stretch = self.stretch.get_or_insert_with(|| Stretch {
            start: index,
            last: index,
            held: VecDeque::new(),
        });
        stretch.last = index;
        stretch.held.push_back((index, p, frame));
        stretch.keep_candidates(&self.filter);
        None
    }

    /// Closes the still stretch in progress: its keyframe when it is long enough.
    fn close(&mut self) -> Option<Keyframe> {
        let mut s = self.stretch.take()?;
        if s.last + 1 - s.start < self.filter.min_still.max(1) {
            return None;
        }
        let chosen = self.filter.choice(s.held.iter().map(|c| c.1));
        let (frame, p, rgbd) = s.held.swap_remove_back(chosen)?;
        Some(Keyframe {
            frame,
            stretch: s.start..s.last + 1,
            confidence: 1.0 - p,
            rgbd,
        })
    }
}

/// A still stretch in progress.
struct Stretch {
    start: usize,
    last: usize,
    /// The frames that may yet be its keyframe ([`SlidingFilter::keyframes`]' choice: the
    /// first frame from its offset into the stretch on with a still probability, else the frame
    /// at that offset), in order, with their probabilities.
    held: VecDeque<(usize, f32, RgbdFrame)>,
}

impl Stretch {
    /// Lets go of the frames that can no longer be the keyframe, whatever frames come next.
    fn keep_candidates(&mut self, filter: &SlidingFilter) {
        let offset = filter.offset_into(self.last + 1 - self.start);
        while self.held.front().is_some_and(|c| c.0 < self.start + offset) {
            self.held.pop_front();
        }
        if offset < filter.max_offset {
            return;
        }
        // The offset moves no further: the first still frame from it on is the keyframe, or,
        // until one comes, the frame at the offset.
        let keep = filter.choice(self.held.iter().map(|c| c.1));
        self.held.drain(..keep);
        self.held.truncate(1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Replays fixed probabilities `delay` frames late, as the network does (at once with no
    /// delay).
    struct Late<I> {
        p: I,
        delay: usize,
        seen: usize,
    }

    impl<I: Iterator<Item = f32>> OperatingScore for Late<I> {
        fn push(&mut self, _: &RgbdFrame) -> Vec<f32> {
            self.seen += 1;
            if self.seen > self.delay {
                vec![self.p.next().expect("one probability per frame")]
            } else {
                Vec::new()
            }
        }

        fn finish(&mut self) -> Vec<f32> {
            self.p.by_ref().collect()
        }
    }

    fn late(p: &[f32], delay: usize) -> Late<impl Iterator<Item = f32> + '_> {
        Late {
            p: p.iter().copied(),
            delay,
            seen: 0,
        }
    }

    fn streamed(filter: SlidingFilter, p: &[f32]) -> Vec<(usize, Range<usize>)> {
        streamed_by(filter, p.len(), late(p, 0))
    }

    fn streamed_by(
        filter: SlidingFilter,
        frames: usize,
        score: impl OperatingScore,
    ) -> Vec<(usize, Range<usize>)> {
        let mut stream = KeyframeStream::new(filter, score);
        let mut out = Vec::new();
        for _ in 0..frames {
            out.extend(stream.push(RgbdFrame::new(1, 1)));
        }
        out.extend(stream.finish());
        out.into_iter().map(|k| (k.frame, k.stretch)).collect()
    }

    #[test]
    fn streaming_gives_the_sliding_filters_keyframes() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for case in 0..300 {
            let n = case % 90;
            let p: Vec<f32> = (0..n)
                .map(|i| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    let phase = ((i / (3 + case % 19)) % 2) as f32;
                    (phase * 0.7 + (state % 1000) as f32 / 1000.0 * 0.5).min(1.0)
                })
                .collect();
            let filter = SlidingFilter {
                threshold: 0.5,
                window: 1 + 2 * (case % 4),
                min_still: 1 + case % 6,
                max_offset: case % 7,
            };
            let whole: Vec<(usize, Range<usize>)> = filter
                .keyframes(&p)
                .into_iter()
                .map(|k| (k.frame, k.stretch))
                .collect();
            assert_eq!(streamed(filter, &p), whole, "case {case}: {p:?}");
            assert_eq!(
                streamed_by(filter, p.len(), late(&p, case % 13)),
                whole,
                "late, case {case}"
            );
        }
    }

    #[test]
    fn a_keyframe_comes_out_as_soon_as_its_stretch_has_ended() {
        let filter = SlidingFilter::default();
        let p: Vec<f32> = [0.1; 10].into_iter().chain([0.9; 10]).collect();
        let mut stream = KeyframeStream::new(filter, late(&p, 0));
        let out: Vec<Option<usize>> = p
            .iter()
            .map(|_| stream.push(RgbdFrame::new(1, 1)).first().map(|k| k.frame))
            .collect();
        let first = out.iter().position(Option::is_some).expect("a keyframe");
        assert!(first <= 10 + filter.window / 2 + 1, "{out:?}");
    }

    #[test]
    fn the_change_judge_sees_a_hand_but_not_a_brick() {
        let mut judge = ChangeScore::for_fps(10.0);
        let plate = RgbdFrame::new(160, 120);
        assert_eq!(judge.operating(&plate), 0.0);
        assert_eq!(judge.operating(&plate), 0.0);
        let mut with_hand = plate.clone();
        for y in 0..40 {
            for x in 0..60 {
                let i = 3 * (y * 160 + x);
                with_hand.colour[i..i + 3].copy_from_slice(&[200, 150, 120]);
            }
        }
        assert_eq!(judge.operating(&with_hand), 1.0, "a large change");
        assert_eq!(
            judge.operating(&with_hand),
            1.0,
            "still there, not yet gone"
        );
        let mut with_brick = plate.clone();
        for y in 50..54 {
            for x in 80..88 {
                let i = 3 * (y * 160 + x);
                with_brick.colour[i..i + 3].copy_from_slice(&[200, 0, 0]);
            }
        }
        assert_eq!(
            judge.operating(&with_brick),
            1.0,
            "it moved since the last frame"
        );
        assert_eq!(
            judge.operating(&with_brick),
            0.0,
            "a brick's worth of change"
        );
    }
}
