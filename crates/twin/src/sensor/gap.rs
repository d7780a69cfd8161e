//! The sim-to-real gap: the recording camera and the room's light, drawn around the calibration
//! and the nominal light.

use glam::{DVec3, Vec3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::SensorProfile;
use crate::scene::Lighting;
use rgbd::camera::Camera;

/// The real recording set-up of one demonstration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimToReal {
    /// The camera that actually records (the calibration plus its error).
    pub camera: Camera,
    /// The room's light.
    pub lighting: Lighting,
}

/// A direction uniform on the unit sphere.
fn unit_vector(rng: &mut ChaCha8Rng) -> DVec3 {
    loop {
        let v = DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.length();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

impl SimToReal {
    /// Draws the recording camera around `calibration` and the room's light around `nominal`
    /// (the twin's nominal light, or a world's), within the profile's bounds.
    pub fn sample(
        profile: &SensorProfile,
        calibration: &Camera,
        nominal: &Lighting,
        seed: u64,
    ) -> SimToReal {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x51A1_2EA1);
        let mut uniform = |max: f64| max * rng.random_range(-1.0..=1.0);
        let focal = 1.0 + uniform(profile.calibration_focal_fraction);
        let offset_len = uniform(profile.calibration_translation_m).abs();
        let turn_len = uniform(profile.calibration_rotation_deg).abs().to_radians();
        let light_turn = uniform(profile.light_direction_deg).to_radians();
        let sun = 1.0 + uniform(profile.light_intensity_fraction);
        let ambient = 1.0 + uniform(profile.ambient_fraction);
        let tint = [(); 3].map(|_| 1.0 + uniform(profile.light_tint_fraction) as f32);
        let offset = unit_vector(&mut rng) * offset_len;
        let turn = unit_vector(&mut rng) * turn_len;
        let light_axis = unit_vector(&mut rng);

        let mut camera = *calibration;
        camera.intrinsics.fx *= focal;
        camera.intrinsics.fy *= focal;
        camera.pose = calibration.pose.perturbed(offset, turn);

        let mut lighting = *nominal;
        let dir = nominal.sun_direction.as_dvec3();
        let axis = light_axis.cross(dir).normalize_or(DVec3::X);
        let turned = glam::DMat3::from_axis_angle(axis, light_turn) * dir;
        lighting.sun_direction =
            Vec3::new(turned.x as f32, turned.y as f32, (turned.z as f32).max(0.2)).normalize();
        lighting.sun *= sun as f32;
        lighting.ambient *= ambient as f32;
        lighting.tint = nominal.tint * Vec3::from_array(tint);
        SimToReal { camera, lighting }
    }
}
