//! The sensor model's statistics against its profile.

use glam::DVec3;
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rgbd::camera::DEPTH_UNIT_M;
use rgbd::{Camera, Intrinsics, Pose, RgbdFrame};
use twin::{GBuffer, Scene, SensorModel, SensorProfile, SimToReal, Surface, render};

fn looking_down(height: f64) -> Camera {
    let target = DVec3::new(0.1, 0.1, 0.0);
    Camera {
        intrinsics: Intrinsics::l515(640, 480),
        pose: Pose::look_at(target + DVec3::new(0.0, 0.0, height), target, DVec3::Y),
    }
}

fn recorded(profile: SensorProfile, g: &GBuffer, seed: u64, index: u64) -> RgbdFrame {
    let mut out = RgbdFrame::default();
    SensorModel::new(profile, seed).apply(g, index, 0.0, &mut out, Default::default());
    out
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}

#[test]
fn depth_noise_has_the_profiles_standard_deviation() {
    let mut scene = Scene::empty(Plate::STANDARD);
    scene.baseplate = None;
    let g = render(&scene, &looking_down(0.5));
    let profile = SensorProfile {
        depth_noise_base_m: 0.0005,
        depth_noise_quadratic_per_m: 0.004,
        ..SensorProfile::ideal()
    };
    let frame = recorded(profile.clone(), &g, 3, 0);
    let errors: Vec<f64> = g
        .samples
        .iter()
        .zip(&frame.depth)
        .map(|(s, &d)| f64::from(d) * DEPTH_UNIT_M - f64::from(s.depth))
        .collect();
    let (mean, std) = mean_std(&errors);
    let want = profile.depth_sigma(0.5032);
    assert!(mean.abs() < 2e-5, "mean error {mean}");
    assert!((std / want - 1.0).abs() < 0.03, "std {std} want {want}");
}

fn two_bricks(a: Colour, b: Colour) -> (Scene, Camera) {
    let s = Structure::new(
        Plate::STANDARD,
        vec![
            Brick::new(BrickKind::B2x6, a, 8, 8, 1, Orientation::AlongX),
            Brick::new(BrickKind::B2x6, b, 8, 12, 1, Orientation::AlongX),
        ],
    );
    let camera = looking_down(0.4);
    let mut camera = camera;
    camera.pose = Pose::look_at(
        DVec3::new(0.088, 0.088, 0.4),
        DVec3::new(0.088, 0.088, 0.0),
        DVec3::Y,
    );
    (Scene::of_structure(&s), camera)
}

/// Pixels showing brick `id`, as indices.
fn pixels_of(g: &GBuffer, id: u32) -> Vec<usize> {
    (0..g.samples.len())
        .filter(|&i| g.samples[i].surface() == Surface::Brick(id))
        .collect()
}

#[test]
fn each_brick_reads_its_own_constant_bias() {
    let (scene, camera) = two_bricks(Colour::Red, Colour::Red);
    let g = render(&scene, &camera);
    let profile = SensorProfile {
        brick_bias_max_m: 0.004,
        ..SensorProfile::ideal()
    };
    let model = SensorModel::new(profile.clone(), 11);
    let mut biases = Vec::new();
    for id in 0..2 {
        let pixels = pixels_of(&g, id);
        assert!(pixels.len() > 500);
        for index in [0, 7] {
            let frame = recorded(profile.clone(), &g, 11, index);
            let offsets: Vec<f64> = pixels
                .iter()
                .map(|&i| f64::from(frame.depth[i]) * DEPTH_UNIT_M - f64::from(g.samples[i].depth))
                .collect();
            let (mean, std) = mean_std(&offsets);
            assert!(
                (mean - model.brick_bias(id)).abs() < 2e-4,
                "brick {id}: {mean}"
            );
            assert!(std < 2e-4, "brick {id} spread {std}");
        }
        biases.push(model.brick_bias(id));
    }
    assert!(biases.iter().all(|b| b.abs() <= 0.004));
    assert!((biases[0] - biases[1]).abs() > 1e-5);
}

#[test]
fn black_bricks_lose_depth_returns_and_white_ones_do_not() {
    let (scene, camera) = two_bricks(Colour::Black, Colour::White);
    let g = render(&scene, &camera);
    let profile = SensorProfile {
        dark_reflectance: 0.05,
        dark_dropout_probability: 0.6,
        ..SensorProfile::ideal()
    };
    let frame = recorded(profile.clone(), &g, 5, 0);
    let dropped = |id: u32| {
        let pixels = pixels_of(&g, id);
        pixels.iter().filter(|&&i| frame.depth[i] == 0).count() as f64 / pixels.len() as f64
    };
    let black = g.samples[pixels_of(&g, 0)[0]].reflectance as f64;
    let want = 0.6 * (1.0 - black / 0.05);
    assert!(
        (dropped(0) - want).abs() < 0.04,
        "black {} want {want}",
        dropped(0)
    );
    assert_eq!(dropped(1), 0.0);
}

#[test]
fn colour_noise_has_the_profiles_standard_deviation() {
    let mut scene = Scene::empty(Plate::STANDARD);
    scene.baseplate = None;
    let g = render(&scene, &looking_down(0.5));
    let clean = g.to_rgbd();
    let profile = SensorProfile {
        colour_noise_sigma: 3.0,
        ..SensorProfile::ideal()
    };
    let frame = recorded(profile, &g, 9, 2);
    let diffs: Vec<f64> = frame
        .colour
        .iter()
        .zip(&clean.colour)
        .map(|(&a, &b)| f64::from(a) - f64::from(b))
        .collect();
    let (mean, std) = mean_std(&diffs);
    assert!(mean.abs() < 0.05, "mean {mean}");
    assert!((std - 3.0).abs() < 0.1, "std {std}");
}

#[test]
fn same_seed_same_frame_and_another_seed_another() {
    let (scene, camera) = two_bricks(Colour::Blue, Colour::Yellow);
    let g = render(&scene, &camera);
    let p = SensorProfile::default();
    assert_eq!(recorded(p.clone(), &g, 1, 4), recorded(p.clone(), &g, 1, 4));
    assert_ne!(recorded(p.clone(), &g, 1, 4), recorded(p.clone(), &g, 2, 4));
    assert_ne!(recorded(p.clone(), &g, 1, 4), recorded(p, &g, 1, 5));
}

#[test]
fn the_recording_camera_stays_within_the_calibration_error_bounds() {
    let calibration = Camera::default_for(Plate::STANDARD);
    let nominal = twin::Lighting::nominal();
    let p = SensorProfile::default();
    let mut moved = 0.0f64;
    for seed in 0..200 {
        let real = SimToReal::sample(&p, &calibration, &nominal, seed);
        let offset = (real.camera.pose.translation - calibration.pose.translation).length();
        let angle = real.camera.pose.angle_to(&calibration.pose).to_degrees();
        let focal = real.camera.intrinsics.fx / calibration.intrinsics.fx - 1.0;
        assert!(offset <= 0.003 + 1e-12 && angle <= 0.5 + 1e-9 && focal.abs() <= 0.01 + 1e-12);
        moved = moved.max(offset);
        assert!(
            real.lighting
                .sun_direction
                .angle_between(nominal.sun_direction)
                .to_degrees()
                <= 12.01
        );
    }
    assert!(moved > 0.002, "errors should use their range");
    let ideal = SimToReal::sample(&SensorProfile::ideal(), &calibration, &nominal, 4);
    assert_eq!(ideal.camera, calibration);
}
