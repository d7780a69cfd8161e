//! What the keyframe network reads of a frame: its colour under the room's own balance, and how
//! the view moves around it.
//!
//! A still scene and an operating hand differ in two ways a camera sees anywhere: a hand is in
//! view, and the view moves. Colour alone confuses an unfamiliar plate, table or light with a
//! hand, and a hand resting beside the plate with one that operates; motion since a moment ago
//! alone misses a hand slowly pressing a brick home, and still reads "moving" just after the
//! hand has gone. So the input holds ([`KEYFRAME_CHANNELS`] channels at [`KEYFRAME_WIDTH`] x
//! [`KEYFRAME_HEIGHT`], channels first):
//! - 0–2: the frame's colour box-averaged down, each channel divided by its mean over the frame
//!   and halved (grey-world balance: the room's exposure, gain and white balance divide out);
//! - 3: per pixel, the mean absolute difference of those balanced colours from the frame
//!   [`MOTION_LAGS_S`]`[0]` earlier (what moves now);
//! - 4: per pixel, the smaller of its differences from the frames [`MOTION_LAGS_S`]`[1]` before
//!   and after (what is there now and was not, or will not be, a moment away on both sides: a
//!   hand, even pressing; not the place a hand has just left, nor a brick just placed).
//!
//! Both motion channels are measured against the frame's own noise (their median over the
//! view), so a noisier camera, JPEG or a dark table does not read as a hand.
//!
//! So a frame is judged once the frames [`MOTION_LAGS_S`]`[1]` after it have come:
//! [`MotionWindow`] holds the few summaries that needs and gives the inputs out in order. Frames
//! nearer a recording's ends than a lag compare with its first or last frame.

use std::collections::VecDeque;

use rgbd::RgbdFrame;

use crate::statistics::median;

/// Width of the keyframe network's input in pixels.
pub const KEYFRAME_WIDTH: usize = 64;
/// Height of the keyframe network's input in pixels.
pub const KEYFRAME_HEIGHT: usize = 48;
/// Channels of the keyframe network's input: balanced colour (3), motion since a moment ago,
/// and what differs from both sides of a longer moment.
pub const KEYFRAME_CHANNELS: usize = 5;
/// How far the motion channels look, seconds: about a tenth of a second back (a moving hand),
/// and 0.4 s back and ahead (longer than a hand pressing a brick home keeps still).
pub const MOTION_LAGS_S: [f64; 2] = [2.0 / 15.0, 0.4];

const PIXELS: usize = KEYFRAME_WIDTH * KEYFRAME_HEIGHT;

/// A frame's colour box-averaged to the input size under grey-world balance,
/// `[3, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]`: the network's first three channels.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSummary(Vec<f32>);

impl FrameSummary {
    /// The summary of `frame`'s colour.
    pub fn of(frame: &RgbdFrame) -> FrameSummary {
        let mut out = box_average(frame);
        for channel in out.chunks_mut(PIXELS) {
            let mean = channel.iter().sum::<f32>() / PIXELS as f32;
            let scale = 0.5 / mean.max(1.0 / 255.0);
            channel.iter_mut().for_each(|v| *v *= scale);
        }
        FrameSummary(out)
    }

    /// Per pixel, the mean absolute difference of the three channels from `earlier`.
    fn motion_from<'a>(&'a self, earlier: &'a FrameSummary) -> impl Iterator<Item = f32> + 'a {
        (0..PIXELS).map(move |i| {
            (0..3)
                .map(|c| (self.0[c * PIXELS + i] - earlier.0[c * PIXELS + i]).abs())
                .sum::<f32>()
                / 3.0
        })
    }
}

/// The motion channels' lags in frames at `fps` (at least one frame each).
pub fn motion_lags(fps: f64) -> [usize; 2] {
    MOTION_LAGS_S.map(|s| (s * fps).round().max(1.0) as usize)
}

/// The frames frame `index` of a recording of `len` frames is compared with: the short lag back,
/// the long lag back and the long lag ahead (each within the recording).
pub fn compared_frames(index: usize, len: usize, lags: [usize; 2]) -> [usize; 3] {
    let last = len.saturating_sub(1);
    [
        index.saturating_sub(lags[0]),
        index.saturating_sub(lags[1]),
        (index + lags[1]).min(last),
    ]
}

/// The network's input for a frame summarised as `now`, with the summaries of the frames
/// [`compared_frames`] names.
pub fn keyframe_input(now: &FrameSummary, compared: [&FrameSummary; 3]) -> Vec<f32> {
    let [recent, before, after] = compared;
    let mut input = Vec::with_capacity(KEYFRAME_CHANNELS * PIXELS);
    input.extend_from_slice(&now.0);
    input.extend(against_noise(now.motion_from(recent).collect()));
    input.extend(against_noise(
        now.motion_from(before)
            .zip(now.motion_from(after))
            .map(|(b, a)| b.min(a))
            .collect(),
    ));
    input
}

/// The smallest noise level a motion channel is measured against: a quarter of a grey level at
/// the balanced mean (box averaging resolves less than a level; a noiseless render has none).
const MOTION_NOISE_FLOOR: f32 = 0.5 / 255.0 / 4.0;

/// A motion channel in units of its own noise, compressed: `ln(1 + m / noise) / 4`, the noise
/// being the channel's median over the frame (what moves in most of the view is the sensor,
/// JPEG and light, not a hand). So the same hand reads the same under a camera four times as
/// noisy, or a dark table whose balance amplifies noise and hand alike; a hand moving 50 times
/// the noise reads about 1.
fn against_noise(mut motion: Vec<f32>) -> Vec<f32> {
    let noise = median(&mut motion.clone())
        .unwrap_or(0.0)
        .max(MOTION_NOISE_FLOOR);
    motion
        .iter_mut()
        .for_each(|m| *m = (1.0 + *m / noise).ln() / 4.0);
    motion
}

/// A recording's frames, in order, to the network's inputs, each given out once the frames it
/// is compared with have come; holds only the summaries between those.
#[derive(Clone, Debug)]
pub struct MotionWindow {
    lags: [usize; 2],
    /// Summaries of frames `first..seen`.
    summaries: VecDeque<FrameSummary>,
    /// Index of the oldest summary held.
    first: usize,
    /// Frames taken.
    seen: usize,
    /// The next frame whose input is given out.
    next: usize,
}

impl MotionWindow {
    /// An empty window for a recording at `fps` frames per second.
    pub fn new(fps: f64) -> MotionWindow {
        MotionWindow {
            lags: motion_lags(fps),
            summaries: VecDeque::new(),
            first: 0,
            seen: 0,
            next: 0,
        }
    }

    /// Frames a frame waits for before its input is given out.
    pub fn delay(&self) -> usize {
        self.lags[1]
    }

    /// Takes the next frame; gives out the input of the frame [`MotionWindow::delay`] before it,
    /// if there is one.
    pub fn push(&mut self, frame: &RgbdFrame) -> Option<Vec<f32>> {
        self.summaries.push_back(FrameSummary::of(frame));
        self.seen += 1;
        (self.seen > self.next + self.lags[1]).then(|| self.give_out())
    }

    /// The recording has ended: the inputs of the frames not yet given out.
    pub fn finish(&mut self) -> Vec<Vec<f32>> {
        let mut out = Vec::new();
        while self.next < self.seen {
            out.push(self.give_out());
        }
        out
    }

    /// The input of frame `next`, whose compared frames have all come; drops what no later frame
    /// compares with.
    fn give_out(&mut self) -> Vec<f32> {
        let at = |i: usize| &self.summaries[i - self.first];
        let [recent, before, after] = compared_frames(self.next, self.seen, self.lags);
        let input = keyframe_input(at(self.next), [at(recent), at(before), at(after)]);
        self.next += 1;
        let keep_from = self.next.saturating_sub(self.lags[0].max(self.lags[1]));
        while self.first < keep_from {
            self.summaries.pop_front();
            self.first += 1;
        }
        input
    }
}

/// A frame's colour box-averaged to `[3, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]`, values in [0, 1].
fn box_average(frame: &RgbdFrame) -> Vec<f32> {
    let (w, h) = (frame.width as usize, frame.height as usize);
    let span = |o: usize, size: usize, out: usize| {
        let start = o * size / out;
        (start, ((o + 1) * size / out).max(start + 1).min(size))
    };
    let mut out = vec![0.0; 3 * PIXELS];
    for oy in 0..KEYFRAME_HEIGHT {
        let (y0, y1) = span(oy, h, KEYFRAME_HEIGHT);
        for ox in 0..KEYFRAME_WIDTH {
            let (x0, x1) = span(ox, w, KEYFRAME_WIDTH);
            let mut sum = [0u32; 3];
            for y in y0..y1 {
                for x in x0..x1 {
                    let i = 3 * (y * w + x);
                    for (total, &value) in sum.iter_mut().zip(&frame.colour[i..i + 3]) {
                        *total += u32::from(value);
                    }
                }
            }
            let n = ((y1 - y0) * (x1 - x0)).max(1) as f32 * 255.0;
            for c in 0..3 {
                out[c * PIXELS + oy * KEYFRAME_WIDTH + ox] = sum[c] as f32 / n;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame whose left half has colour `left` and right half `right`.
    fn halves(left: [u8; 3], right: [u8; 3]) -> RgbdFrame {
        let mut frame = RgbdFrame::new(640, 480);
        for (pixel, rgb) in frame.colour.chunks_mut(3).enumerate() {
            rgb.copy_from_slice(if pixel % 640 < 320 { &left } else { &right });
        }
        frame
    }

    #[test]
    fn colour_is_averaged_down_and_balanced_by_its_mean() {
        let summary = FrameSummary::of(&halves([200, 0, 0], [100, 0, 0]));
        let input = keyframe_input(&summary, [&summary, &summary, &summary]);
        assert_eq!(input.len(), KEYFRAME_CHANNELS * PIXELS);
        // Red: mean 150/255, so the halves read 0.5·200/150 and 0.5·100/150.
        assert!((input[0] - 2.0 / 3.0).abs() < 1e-5, "{}", input[0]);
        assert!((input[KEYFRAME_WIDTH - 1] - 1.0 / 3.0).abs() < 1e-5);
        // Green is black everywhere: it stays 0 rather than blowing up.
        assert_eq!(input[PIXELS], 0.0);
        // No motion against the same frame.
        assert!(input[3 * PIXELS..].iter().all(|&m| m == 0.0));
    }

    #[test]
    fn the_same_scene_under_another_gain_and_tint_reads_the_same() {
        let warm = FrameSummary::of(&halves([180, 120, 60], [90, 60, 30]));
        let cold = FrameSummary::of(&halves([120, 120, 120], [60, 60, 60]));
        let (a, b) = (&warm.0, &cold.0);
        assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.02));
    }

    fn motion(input: &[f32], channel: usize) -> f32 {
        input[(3 + channel) * PIXELS..(4 + channel) * PIXELS]
            .iter()
            .sum::<f32>()
    }

    #[test]
    fn a_hand_differs_from_both_sides_and_the_place_it_left_does_not() {
        let mut window = MotionWindow::new(30.0);
        assert_eq!((window.lags, window.delay()), ([4, 12], 12));
        let plate = halves([100, 100, 100], [100, 100, 100]);
        let hand = halves([200, 160, 120], [100, 100, 100]);
        // 20 still frames, a hand in view for 20 (not moving), then 20 still again.
        let frames: Vec<&RgbdFrame> = [&plate; 20]
            .into_iter()
            .chain([&hand; 20])
            .chain([&plate; 20])
            .collect();
        let mut inputs: Vec<Vec<f32>> = frames.iter().filter_map(|f| window.push(f)).collect();
        assert_eq!(
            inputs.len(),
            frames.len() - 12,
            "each frame waits for 12 more"
        );
        inputs.extend(window.finish());
        assert_eq!(inputs.len(), frames.len());
        assert!(window.summaries.len() <= 13);
        let now: Vec<f32> = inputs.iter().map(|i| motion(i, 0)).collect();
        let both: Vec<f32> = inputs.iter().map(|i| motion(i, 1)).collect();
        // The hand arrives at 20 and leaves at 40: what moved shows for 4 frames after each.
        assert!((20..24).chain(40..44).all(|i| now[i] > 0.0), "{now:?}");
        assert!((0..20).chain(24..40).chain(44..60).all(|i| now[i] == 0.0));
        // Both sides differ where the hand is now and neither 12 frames before nor after (a hand
        // that keeps still longer than that shows only in colour); the frames beside the
        // hand's visit differ from one side only.
        let differs: Vec<usize> = (0..60).filter(|&i| both[i] > 0.0).collect();
        assert_eq!(differs, (28..32).collect::<Vec<_>>(), "{both:?}");
    }

    #[test]
    fn motion_reads_in_units_of_the_frames_own_noise() {
        // A hand moving 50 times the noise over a tenth of the view, under two noise levels.
        let read = |noise: f32| {
            let motion: Vec<f32> = (0..PIXELS)
                .map(|i| if i < PIXELS / 10 { 50.0 * noise } else { noise })
                .collect();
            against_noise(motion)
        };
        let (quiet, noisy) = (read(0.002), read(0.008));
        assert!((quiet[0] - 51f32.ln() / 4.0).abs() < 1e-5, "{}", quiet[0]);
        assert!(quiet.iter().zip(&noisy).all(|(a, b)| (a - b).abs() < 1e-5));
        // No motion at all stays none.
        assert!(against_noise(vec![0.0; PIXELS]).iter().all(|&m| m == 0.0));
    }

    #[test]
    fn compared_frames_stay_within_the_recording() {
        assert_eq!(compared_frames(16, 100, [4, 12]), [12, 4, 28]);
        assert_eq!(compared_frames(2, 100, [4, 12]), [0, 0, 14]);
        assert_eq!(compared_frames(95, 100, [4, 12]), [91, 83, 99]);
        assert_eq!(compared_frames(0, 1, [1, 4]), [0, 0, 0]);
    }
}
