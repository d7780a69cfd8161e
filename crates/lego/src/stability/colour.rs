//! The colour ramp for pictures of the scores: green (relaxed) through yellow to red (at
//! capacity), as in the StableLego figures.

/// Ramp stops: score and sRGB colour.
const STOPS: [(f64, [f64; 3]); 3] = [
    (0.0, [40.0, 170.0, 60.0]),
    (0.5, [245.0, 210.0, 40.0]),
    (1.0, [215.0, 30.0, 30.0]),
];

/// The colour of a brick with stability `score`: green at 0, yellow at ½, red at 1, linear in
/// between. Scores outside [0, 1] take the nearer end; NaN is red.
pub fn score_colour(score: f64) -> [u8; 3] {
    let s = if score.is_nan() {
        1.0
    } else {
        score.clamp(0.0, 1.0)
    };
    let upper = STOPS
        .iter()
        .position(|&(at, _)| at >= s)
        .unwrap_or(2)
        .max(1);
    let (a, ca) = STOPS[upper - 1];
    let (b, cb) = STOPS[upper];
    let f = (s - a) / (b - a);
    std::array::from_fn(|i| (ca[i] + f * (cb[i] - ca[i])).round() as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_runs_green_yellow_red() {
        assert_eq!(score_colour(0.0), [40, 170, 60]);
        assert_eq!(score_colour(0.5), [245, 210, 40]);
        assert_eq!(score_colour(1.0), [215, 30, 30]);
        assert_eq!(score_colour(2.0), score_colour(1.0));
        assert_eq!(score_colour(-1.0), score_colour(0.0));
        assert_eq!(score_colour(f64::NAN), score_colour(1.0));
        let quarter = score_colour(0.25);
        assert!(quarter[0] > 40 && quarter[0] < 245);
    }

    #[test]
    fn red_rises_then_green_falls() {
        let ramp: Vec<[u8; 3]> = (0..=20)
            .map(|i| score_colour(f64::from(i) / 20.0))
            .collect();
        let red: Vec<u8> = ramp.iter().map(|c| c[0]).collect();
        let green: Vec<u8> = ramp.iter().map(|c| c[1]).collect();
        assert!(red[..=10].windows(2).all(|w| w[0] <= w[1]));
        assert!(green[10..].windows(2).all(|w| w[0] >= w[1]));
    }
}
