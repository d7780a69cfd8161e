//! The sensor model: what turns the twin's ideal render into an L515 recording — depth noise,
//! per-brick bias, dropouts, flying pixels, colour noise, exposure and white-balance drift —
//! the sim-to-real gap between the recording camera and room and their calibration, and what
//! a colour camera's optics and pipeline do ([`capture`]).

pub mod capture;
mod gap;
mod noise;
mod profile;

pub use gap::SimToReal;
pub use noise::SensorModel;
pub use profile::SensorProfile;

/// SplitMix64: a counter-based hash, so every pixel's noise depends only on (seed, frame,
/// pixel) and frames can be made in any order or in parallel.
pub(crate) fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
