//! The sensor profile: how the "real" camera and room differ from the twin's ideal render.
//!
//! A profile is a flat TOML table; every key is optional (missing keys keep their default).
//! [`SensorProfile::documented_toml`] prints every key with its documentation, which is what
//! `salfd demo --print-profile` shows.

use std::path::Path;

use serde::{Deserialize, Serialize};

use rgbd::RgbdError;

macro_rules! profile {
    ($( $(#[doc = $doc:literal])+ $field:ident = $default:expr; )+) => {
        /// The sensor profile (every field in SI units unless its name says otherwise).
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct SensorProfile {
            $( $(#[doc = $doc])+ pub $field: f64, )+
        }

        impl Default for SensorProfile {
            fn default() -> Self {
                SensorProfile { $( $field: $default, )+ }
            }
        }

        impl SensorProfile {
            /// Every field's name and documentation, in declaration order.
            pub const FIELDS: &[(&str, &str)] = &[ $( (stringify!($field), concat!($($doc, "\n"),+)), )+ ];
        }
    };
}

profile! {
    /// Standard deviation of depth noise at zero range, metres.
    depth_noise_base_m = 0.0005;
    /// Growth of the depth noise standard deviation with the square of the range, metres per
    /// square metre: sigma(z) = depth_noise_base_m + depth_noise_quadratic_per_m * z^2
    /// (1.5 mm at 0.5 m by default).
    depth_noise_quadratic_per_m = 0.004;
    /// Largest constant depth offset of one brick, metres: each brick reads its own offset,
    /// uniform in [-max, +max], the same in every frame (identical bricks read differently).
    brick_bias_max_m = 0.004;
    /// Nearest range with a depth return, metres (the L515 sees from 0.25 m).
    min_range_m = 0.25;
    /// Farthest range with a depth return, metres.
    max_range_m = 9.0;
    /// Albedo luminance (linear, 0..1) below which a surface starts losing depth returns.
    dark_reflectance = 0.05;
    /// Dropout probability of a perfectly black surface; it falls linearly to 0 at
    /// dark_reflectance.
    dark_dropout_probability = 0.6;
    /// Cosine between surface normal and view ray below which returns start dropping
    /// (glancing surfaces).
    glancing_cos = 0.25;
    /// Dropout probability of a surface seen exactly edge-on; it falls linearly to 0 at
    /// glancing_cos.
    glancing_dropout_probability = 0.8;
    /// Dropout probability of any pixel.
    random_dropout_probability = 0.002;
    /// Depth jump to a neighbouring pixel that makes a pixel an edge, metres.
    edge_jump_m = 0.004;
    /// Probability that an edge pixel is a flying pixel: its depth lands anywhere between the
    /// two sides of the edge.
    flying_pixel_probability = 0.5;
    /// Standard deviation of colour noise per channel, in 8-bit sRGB steps.
    colour_noise_sigma = 2.0;
    /// Amplitude of the slow auto-exposure drift, as a fraction of the exposure.
    exposure_drift = 0.05;
    /// Period of the exposure drift, seconds.
    exposure_period_s = 20.0;
    /// Amplitude of the white-balance drift per channel, as a fraction of the gain.
    white_balance_drift = 0.03;
    /// Period of the white-balance drift, seconds.
    white_balance_period_s = 30.0;
    /// Largest distance between the recording camera and the calibration written with it,
    /// metres.
    calibration_translation_m = 0.003;
    /// Largest rotation between the recording camera and its calibration, degrees.
    calibration_rotation_deg = 0.5;
    /// Largest relative error of the calibrated focal length.
    calibration_focal_fraction = 0.01;
    /// Largest angle between the room's directional light and the twin's nominal one, degrees.
    light_direction_deg = 12.0;
    /// Largest relative change of the directional light's intensity.
    light_intensity_fraction = 0.2;
    /// Largest relative change of the ambient light.
    ambient_fraction = 0.2;
    /// Largest relative change of the light's colour per channel.
    light_tint_fraction = 0.04;
}

impl SensorProfile {
    /// A profile with every effect off: the recording camera is the calibration, the room's
    /// light is nominal and frames are the clean render (up to depth quantisation and range).
    pub fn ideal() -> SensorProfile {
        SensorProfile {
            depth_noise_base_m: 0.0,
            depth_noise_quadratic_per_m: 0.0,
            brick_bias_max_m: 0.0,
            dark_dropout_probability: 0.0,
            glancing_dropout_probability: 0.0,
            random_dropout_probability: 0.0,
            flying_pixel_probability: 0.0,
            colour_noise_sigma: 0.0,
            exposure_drift: 0.0,
            white_balance_drift: 0.0,
            calibration_translation_m: 0.0,
            calibration_rotation_deg: 0.0,
            calibration_focal_fraction: 0.0,
            light_direction_deg: 0.0,
            light_intensity_fraction: 0.0,
            ambient_fraction: 0.0,
            light_tint_fraction: 0.0,
            ..SensorProfile::default()
        }
    }

    /// Standard deviation of the depth noise at range `z` metres.
    pub fn depth_sigma(&self, z: f64) -> f64 {
        self.depth_noise_base_m + self.depth_noise_quadratic_per_m * z * z
    }

    /// Reads a TOML profile; missing keys keep their defaults, unknown keys are errors.
    pub fn read(path: &Path) -> Result<SensorProfile, RgbdError> {
        let text = std::fs::read_to_string(path).map_err(|e| RgbdError::io(path, e))?;
        let profile: SensorProfile =
            toml::from_str(&text).map_err(|e| RgbdError::malformed(path, e.to_string()))?;
        profile
            .validate()
            .map_err(|message| RgbdError::malformed(path, message))?;
        Ok(profile)
    }

    /// Checks that every value is finite and in range.
    pub fn validate(&self) -> Result<(), String> {
        let value = toml::Value::try_from(self).map_err(|e| e.to_string())?;
        let table = value.as_table().ok_or("profile is not a table")?;
        for (key, v) in table {
            let x = v.as_float().unwrap_or(f64::NAN);
            if !x.is_finite() || x < 0.0 {
                return Err(format!("`{key}` must be a finite number ≥ 0, got {v}"));
            }
            if key.ends_with("probability") && x > 1.0 {
                return Err(format!("`{key}` is a probability, got {x}"));
            }
        }
        if self.min_range_m >= self.max_range_m {
            return Err("`min_range_m` must be below `max_range_m`".into());
        }
        Ok(())
    }

    /// The profile as TOML with each key's documentation as comments above it.
    pub fn documented_toml(&self) -> String {
        let value = toml::Value::try_from(self).expect("a profile serialises");
        let table = value.as_table().expect("a profile is a table");
        let mut out = String::from(
            "# salfd sensor profile: how the recording camera and room differ from the twin.\n\
             # Every key is optional; missing keys keep the defaults shown here.\n",
        );
        for (name, doc) in SensorProfile::FIELDS {
            out.push('\n');
            for line in doc.lines() {
                out.push_str(&format!("#{line}\n"));
            }
            out.push_str(&format!("{name} = {}\n", table[*name]));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_documented_profile_reads_back_as_the_default() {
        let text = SensorProfile::default().documented_toml();
        assert!(text.contains("# Standard deviation of depth noise at zero range"));
        let back: SensorProfile = toml::from_str(&text).unwrap();
        assert_eq!(back, SensorProfile::default());
        let keys = text
            .lines()
            .filter(|l| !l.starts_with('#') && l.contains(" = "));
        assert_eq!(SensorProfile::FIELDS.len(), keys.count());
    }

    #[test]
    fn bad_profiles_are_reported_with_the_file_and_key() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.toml");
        std::fs::write(&path, "depth_noise_base_m = 0.001\nfocal = 3\n").unwrap();
        let err = SensorProfile::read(&path).unwrap_err().to_string();
        assert!(err.contains("p.toml") && err.contains("focal"), "{err}");
        std::fs::write(&path, "flying_pixel_probability = 1.5\n").unwrap();
        let err = SensorProfile::read(&path).unwrap_err().to_string();
        assert!(err.contains("flying_pixel_probability"), "{err}");
        std::fs::write(&path, "min_range_m = 0.3\n").unwrap();
        assert_eq!(SensorProfile::read(&path).unwrap().min_range_m, 0.3);
    }

    #[test]
    fn noise_is_1_to_2_mm_at_half_a_metre() {
        let s = SensorProfile::default().depth_sigma(0.5);
        assert!((0.001..=0.002).contains(&s));
    }
}
