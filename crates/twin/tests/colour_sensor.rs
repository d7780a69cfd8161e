//! A demonstration seen by a colour sensor of its own, registered to depth through the
//! sensor's stated geometry, shows what the aligned colour shows: the twin's colour camera and
//! the bag reader's registration agree on where the sensor is.

use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rgbd::bag::register::register_colour;
use twin::recording::offset_colour_sensor;
use twin::{DemoOptions, Demonstration, GBuffer, RenderOptions, Renderer};

#[test]
fn registered_colour_from_an_offset_sensor_matches_the_aligned_colour() {
    let plan = Structure::new(
        Plate::STANDARD,
        vec![
            Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongY),
            Brick::new(
                BrickKind::B2x2,
                Colour::Blue,
                26,
                22,
                1,
                Orientation::AlongX,
            ),
        ],
    );
    let mut options = DemoOptions::new(Plate::STANDARD);
    options.calibration = rgbd::Camera::overhead(Plate::STANDARD, 160, 120);
    options.seed = 4;
    let demo = Demonstration::new(&plan, options);
    let last = demo.len() - 1;
    let aligned = demo.frame(last).rgbd;
    let sensor = offset_colour_sensor(320, 180);
    let (mut renderer, mut g) = (Renderer::new(), GBuffer::default());
    let colour = demo.colour_with(
        last,
        &sensor,
        &mut renderer,
        &mut g,
        RenderOptions::default(),
    );
    assert_eq!(colour.len(), 3 * 320 * 180);
    let depth_k = demo.calibration().intrinsics;
    let difference = |sensor_stated: &rgbd::bag::ColourSensor| {
        let registered = register_colour(&colour, sensor_stated, &aligned.depth, &depth_k);
        // Inside the colour sensor's narrower view.
        let (mut sum, mut n) = (0.0, 0.0);
        for v in 30..90u32 {
            for u in 10..150u32 {
                let i = 3 * (v * 160 + u) as usize;
                for c in 0..3 {
                    sum += (f64::from(registered[i + c]) - f64::from(aligned.colour[i + c])).abs();
                    n += 1.0;
                }
            }
        }
        sum / n
    };
    let right = difference(&sensor);
    // Noise, the calibration error and resampling remain.
    assert!(right < 6.0, "mean absolute colour difference {right:.1}");
    let mut misplaced = sensor;
    misplaced.translation.x -= 0.01;
    let wrong = difference(&misplaced);
    assert!(
        wrong > right + 1.0,
        "a sensor stated 1 cm off: {wrong:.1} vs {right:.1}"
    );
}
