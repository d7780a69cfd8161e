//! Synthetic demonstrations: order, labels, hand, reproducibility.

use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rgbd::Camera;
use twin::demo::Phase;
use twin::{DemoOptions, Demonstration};

fn plan() -> Structure {
    Structure::new(
        Plate::STANDARD,
        vec![
            Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongY),
            Brick::new(
                BrickKind::B2x2,
                Colour::Yellow,
                20,
                21,
                2,
                Orientation::AlongY,
            ),
            Brick::new(
                BrickKind::B1x4,
                Colour::Blue,
                24,
                18,
                1,
                Orientation::AlongX,
            ),
        ],
    )
}

fn options(seed: u64) -> DemoOptions {
    DemoOptions {
        seed,
        fps: 5.0,
        calibration: Camera::overhead(Plate::STANDARD, 96, 72),
        ..DemoOptions::new(Plate::STANDARD)
    }
}

#[test]
fn the_person_places_every_brick_in_order_about_five_seconds_each() {
    let demo = Demonstration::new(&plan(), options(1));
    let seconds = demo.len() as f64 / 5.0;
    assert!((10.0..=25.0).contains(&seconds), "{seconds} s for 3 bricks");
    let labels: Vec<_> = demo.frames().map(|f| f.label).collect();
    assert_eq!(labels[0].step, 0);
    assert_eq!(labels[0].phase, Phase::Still);
    assert!(!labels[0].hand_visible);
    assert!(
        labels
            .windows(2)
            .all(|w| w[1].step == w[0].step || w[1].step == w[0].step + 1)
    );
    let last = labels.last().unwrap();
    assert_eq!(
        (last.step, last.phase, last.hand_visible),
        (3, Phase::Still, false)
    );
    for step in 0..3 {
        let carrying: Vec<_> = labels.iter().filter(|l| l.carrying == Some(step)).collect();
        assert!(!carrying.is_empty(), "brick {step} is never carried");
        assert!(carrying.iter().all(|l| l.step == step));
        assert!(carrying.iter().any(|l| l.hand_visible));
    }
}

#[test]
fn the_carried_brick_is_in_the_scene_above_its_place() {
    let demo = Demonstration::new(&plan(), options(2));
    let i = (0..demo.len())
        .find(|&i| demo.moment(i).phase == Phase::Lower)
        .unwrap();
    let scene = demo.scene(i);
    let carried = scene.bricks.last().unwrap();
    assert_eq!(scene.bricks.len(), demo.moment(i).placed + 1);
    assert!(carried.body.min.z >= 0.0 && !scene.hand.is_empty());
}

#[test]
fn same_seed_same_frames_other_seed_other_frames() {
    let a = Demonstration::new(&plan(), options(7));
    let b = Demonstration::new(&plan(), options(7));
    let c = Demonstration::new(&plan(), options(8));
    assert_eq!(a.len(), b.len());
    for i in [0, a.len() / 3, a.len() / 2] {
        assert_eq!(a.frame(i), b.frame(i));
    }
    let streamed: Vec<_> = a.frames().take(3).collect();
    assert_eq!(streamed[2], a.frame(2));
    let (mut renderer, mut g) = (twin::Renderer::new(), twin::GBuffer::default());
    let serial = twin::RenderOptions { parallel: false };
    assert_eq!(a.frame_with(2, &mut renderer, &mut g, serial), a.frame(2));
    assert_ne!(a.frame(0).rgbd, c.frame(0).rgbd);
}
