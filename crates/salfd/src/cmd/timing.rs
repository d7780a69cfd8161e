//! Timing for `salfd bench`: the median of repeated runs.

use std::hint::black_box;
use std::time::{Duration, Instant};

/// Times `f` over enough repetitions to fill about a second; returns the median duration.
pub fn median_time<T>(mut f: impl FnMut() -> T) -> Duration {
    let start = Instant::now();
    black_box(f());
    let once = start.elapsed().max(Duration::from_micros(1));
    let reps =
        (Duration::from_secs(1).as_secs_f64() / once.as_secs_f64()).clamp(3.0, 1000.0) as usize;
    let mut times: Vec<Duration> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed()
        })
        .collect();
    times.sort();
    times[times.len() / 2]
}
