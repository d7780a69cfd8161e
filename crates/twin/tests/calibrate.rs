//! Calibration from a recording's still frames against the camera that really recorded them,
//! in the default world and in randomized set-ups (any side, tilt, distance, plate and table).

use lego::Plate;
use rgbd::calibrate::{
    CalibrateOptions, Corner, calibrate, misplacement, misplacement_up_to_corner,
};
use rgbd::camera::DEPTH_UNIT_M;
use twin::{DemoOptions, Demonstration, World};

fn calibrated(world: &World, seed: u64, origin: Corner) -> Option<(f64, f64, bool)> {
    let plan = lego::examples::find("spiral").unwrap().structure();
    let demo = Demonstration::new(
        &plan,
        DemoOptions {
            seed,
            world: world.clone(),
            ..DemoOptions::new(Plate::STANDARD)
        },
    );
    let frames: Vec<_> = demo.frames().take(8).map(|f| f.rgbd).collect();
    let options = CalibrateOptions {
        plate: Plate::STANDARD,
        origin,
    };
    let found = calibrate(
        &frames,
        &demo.calibration().intrinsics,
        DEPTH_UNIT_M,
        &options,
    )
    .ok()?;
    let truth = demo.real().camera;
    let (at_origin, _) = misplacement(&found.camera, &truth, Plate::STANDARD);
    let (mm, deg) = misplacement_up_to_corner(&found, &truth, Plate::STANDARD);
    Some((mm, deg, (at_origin - mm).abs() < 1e-6))
}

#[test]
fn the_default_set_up_calibrates_to_its_true_camera_with_the_origin_at_the_top_right() {
    for seed in 0..3 {
        let (mm, deg, origin_right) =
            calibrated(&World::default(), seed, Corner::TopRight).expect("calibrates");
        assert!(mm < 1.0 && deg < 0.2, "seed {seed}: {mm} mm, {deg}°");
        assert!(
            origin_right,
            "seed {seed}: the origin is cell (0, 0)'s corner"
        );
    }
}

#[test]
fn randomized_set_ups_calibrate_within_a_fifth_of_a_millimetre() {
    let world = World::named("randomized").unwrap();
    let results: Vec<_> = (700..708)
        .filter_map(|seed| calibrated(&world, seed, Corner::TopLeft))
        .collect();
    assert!(results.len() >= 7, "{} of 8 calibrated", results.len());
    for (mm, deg, _) in results {
        assert!(mm < 0.2 && deg < 0.05, "{mm} mm, {deg}°");
    }
}

/// Far (0.8–0.9 m) and oblique (45–52°): the studs' phase alone leans towards the camera by
/// up to 2 mm there; compared pixel by pixel with the plate they are within a millimetre.
#[test]
fn heldout_set_ups_calibrate_within_a_millimetre_and_a_fifth_of_a_degree() {
    let world = World::named("heldout").unwrap();
    for seed in 6010..6016 {
        let (mm, deg, _) = calibrated(&world, seed, Corner::TopLeft).expect("calibrates");
        assert!(mm < 1.0 && deg < 0.2, "seed {seed}: {mm} mm, {deg}°");
    }
}

#[test]
fn frames_without_a_plate_are_refused_with_a_reason() {
    let plan = lego::examples::find("spiral").unwrap().structure();
    let demo = Demonstration::new(&plan, DemoOptions::new(Plate::STANDARD));
    let mut frame = demo.frame(0).rgbd;
    // A flat table and nothing on it.
    frame.depth.iter_mut().for_each(|d| *d = 2000);
    let options = CalibrateOptions {
        plate: Plate::STANDARD,
        origin: Corner::TopRight,
    };
    let err = calibrate(
        &[frame],
        &demo.calibration().intrinsics,
        DEPTH_UNIT_M,
        &options,
    )
    .unwrap_err();
    assert!(err.contains("edge"), "{err}");
}
