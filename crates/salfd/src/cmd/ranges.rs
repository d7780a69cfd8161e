//! Parsers of numeric flags that refuse values outside the range a command can work with, so
//! that clap names the flag and the range before anything runs.

use std::str::FromStr;

/// Parses `text` as a number that `accepts` takes; `range` says which in words.
fn number_in<T: FromStr>(
    text: &str,
    accepts: impl Fn(&T) -> bool,
    range: &str,
) -> Result<T, String> {
    match text.trim().parse() {
        Ok(value) if accepts(&value) => Ok(value),
        Ok(_) => Err(format!("{text} is out of range; it must be {range}")),
        Err(_) => Err(format!("'{text}' is not a number; it must be {range}")),
    }
}

/// Parses a layer base (`--z-base`, `--out-z-base`): 0 or 1.
pub fn parse_z_base(text: &str) -> Result<u32, String> {
    number_in(text, |&v: &u32| v <= 1, "0 or 1")
}

/// Parses a similarity threshold (`--delta-s`): in (0, 1].
pub fn parse_delta_s(text: &str) -> Result<f32, String> {
    number_in(text, |&v: &f32| v > 0.0 && v <= 1.0, "in (0, 1]")
}

/// Parses a learning rate: finite, positive and at most 1.
pub fn parse_learning_rate(text: &str) -> Result<f64, String> {
    number_in(text, |&v: &f64| v > 0.0 && v <= 1.0, "in (0, 1]")
}

/// Parses a count that must be at least 1 (samples, epochs, a batch, demonstrations, steps).
pub fn parse_count(text: &str) -> Result<usize, String> {
    number_in(text, |&v: &usize| v >= 1, "at least 1")
}

/// The frame rates a recording is made or read at (`--fps`): what an RGB-D camera records.
pub const FPS: std::ops::RangeInclusive<f64> = 1.0..=120.0;

/// Parses `--fps`: in [`FPS`].
pub fn parse_fps(text: &str) -> Result<f64, String> {
    number_in(
        text,
        |v: &f64| FPS.contains(v),
        &format!(
            "between {} and {} frames per second",
            FPS.start(),
            FPS.end()
        ),
    )
}

/// The range of `salfd demo --seconds-per-brick`: a person takes at least a second per brick,
/// and a minute per brick already makes a recording of thousands of frames per brick.
pub const SECONDS_PER_BRICK: std::ops::RangeInclusive<f64> = 1.0..=60.0;

/// Parses `--seconds-per-brick`: in [`SECONDS_PER_BRICK`].
pub fn parse_seconds_per_brick(text: &str) -> Result<f64, String> {
    number_in(
        text,
        |v: &f64| SECONDS_PER_BRICK.contains(v),
        &format!(
            "from {} to {} seconds",
            SECONDS_PER_BRICK.start(),
            SECONDS_PER_BRICK.end()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_refuse_what_commands_cannot_use() {
        assert_eq!(parse_z_base("0"), Ok(0));
        assert!(parse_z_base("5").unwrap_err().contains("0 or 1"));
        assert_eq!(parse_delta_s("1"), Ok(1.0));
        for bad in ["NaN", "0", "2", "-0.5", "inf"] {
            assert!(parse_delta_s(bad).is_err(), "{bad}");
            assert!(parse_learning_rate(bad).is_err(), "{bad}");
        }
        assert!(parse_learning_rate("1e30").is_err());
        assert_eq!(parse_count("3"), Ok(3));
        assert!(parse_count("0").is_err());
        assert!(
            parse_seconds_per_brick("1e9")
                .unwrap_err()
                .contains("1 to 60 seconds")
        );
    }
}
