//! Rendering benchmarks (run them in release builds): frames per second of RGB-D frames of a
//! 50-brick scene with the hand moving through it, as a demonstration makes them.

use std::collections::HashSet;
use std::time::Instant;

use glam::Vec3;
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rayon::prelude::*;

use crate::demo::Hand;
use crate::render::{GBuffer, RenderOptions, Renderer};
use crate::scene::{Scene, Surface};
use crate::sensor::{SensorModel, SensorProfile};
use rgbd::camera::{Camera, Intrinsics};
use rgbd::frame::RgbdFrame;

/// Fifty bricks of every paper kind and palette colour, in a 5 x 10 grid over the plate's
/// middle, every other brick with a second brick on top.
pub fn fifty_bricks() -> Structure {
    let mut bricks = Vec::new();
    for i in 0..40u32 {
        let kind = BrickKind::PAPER[(i % 7) as usize];
        let (col, row) = (i % 5, i / 5);
        bricks.push(Brick::new(
            kind,
            Colour::ALL[(i % 11) as usize],
            4 + col * 8,
            4 + row * 5,
            1,
            Orientation::AlongX,
        ));
    }
    for i in 0..10u32 {
        let below = bricks[(i * 4) as usize].clone();
        bricks.push(Brick {
            z: 2,
            kind: BrickKind::B1x2,
            colour: Colour::ALL[((i + 5) % 11) as usize],
            meta: Default::default(),
            ..below
        });
    }
    Structure::new(Plate::STANDARD, bricks)
}

/// What one benchmark run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderBench {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Frames made.
    pub frames: usize,
    /// Wall-clock seconds for all of them.
    pub seconds: f64,
    /// CPU seconds this process spent meanwhile (all threads), where the system tells
    /// (Linux): on a shared machine, frames per CPU second is the steadier figure.
    pub cpu_seconds: Option<f64>,
    /// Bricks whose every corner projects into the image.
    pub bricks_in_view: usize,
    /// Distinct bricks with at least one pixel in the first frame (the others are hidden behind
    /// bricks or the hand).
    pub bricks_visible: usize,
    /// Whether the sensor model was applied.
    pub sensor: bool,
    /// Whether frames were made in parallel (one per thread) rather than each frame's tiles.
    pub frame_parallel: bool,
}

impl RenderBench {
    /// Frames per second.
    pub fn fps(&self) -> f64 {
        self.frames as f64 / self.seconds
    }

    /// Frames per CPU second.
    pub fn fps_per_cpu(&self) -> Option<f64> {
        self.cpu_seconds.map(|cpu| self.frames as f64 / cpu)
    }
}

/// CPU time of this process so far (user + system), from `/proc/self/stat`.
fn cpu_time() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after_name = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    // Fields 14 and 15 of the line (utime, stime), counted after the name from field 3.
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// The scene of frame `i`: the fifty bricks and the hand sweeping across the plate.
fn scene_of(structure: &Structure, hand: &Hand, i: usize) -> Scene {
    let mut scene = Scene::of_structure(structure);
    let s = (i as f32 * 0.05).sin();
    let pinch = Vec3::new(0.19 + 0.1 * s, 0.12 + 0.05 * (i as f32 * 0.031).cos(), 0.05);
    scene.hand = hand.primitives(pinch, 0.008);
    scene
}

/// Renders `frames` RGB-D frames of [`fifty_bricks`] with a moving hand at `width` x `height`
/// from the default camera set-up (L515 field of view), clean or through the default sensor
/// profile. With `frame_parallel`, each thread renders whole frames on its own (the way
/// training data is made); otherwise each frame's tiles are shared among the threads.
pub fn bench_render(
    width: u32,
    height: u32,
    frames: usize,
    sensor: bool,
    frame_parallel: bool,
) -> RenderBench {
    let structure = fifty_bricks();
    let hand = Hand::with_tone(0.3);
    let mut camera = Camera::default_for(structure.plate);
    camera.intrinsics = Intrinsics::l515(640, 480).scaled(width, height);
    let model = SensorModel::new(SensorProfile::default(), 1);
    let one = |i: usize,
               renderer: &mut Renderer,
               g: &mut GBuffer,
               out: &mut RgbdFrame,
               parallel: bool| {
        let scene = scene_of(&structure, &hand, i);
        let options = RenderOptions { parallel };
        if sensor {
            renderer.render_into(&scene, &camera, g, options);
            model.apply(g, i as u64, i as f64 / 30.0, out, options);
        } else {
            renderer.render_clean(&scene, &camera, g, out, options);
        }
    };
    let (mut renderer, mut g, mut out) =
        (Renderer::new(), GBuffer::default(), RgbdFrame::default());
    one(0, &mut renderer, &mut g, &mut out, true);
    let bricks_in_view = Scene::of_structure(&structure)
        .bricks
        .iter()
        .filter(|b| {
            b.bounds().corners().iter().all(|c| {
                camera.project(c.as_dvec3()).is_some_and(|(u, v, _)| {
                    (0.0..f64::from(width)).contains(&u) && (0.0..f64::from(height)).contains(&v)
                })
            })
        })
        .count();
    let bricks_visible = g
        .samples
        .iter()
        .filter_map(|s| match s.surface() {
            Surface::Brick(id) => Some(id),
            _ => None,
        })
        .collect::<HashSet<_>>()
        .len();
    let cpu_start = cpu_time();
    let start = Instant::now();
    if frame_parallel {
        let threads = rayon::current_num_threads().max(1);
        (0..threads).into_par_iter().for_each(|t| {
            let (mut renderer, mut g, mut out) =
                (Renderer::new(), GBuffer::default(), RgbdFrame::default());
            for i in (t..frames).step_by(threads) {
                one(i, &mut renderer, &mut g, &mut out, false);
            }
        });
    } else {
        for i in 0..frames {
            one(i, &mut renderer, &mut g, &mut out, true);
        }
    }
    RenderBench {
        width,
        height,
        frames,
        seconds: start.elapsed().as_secs_f64(),
        cpu_seconds: cpu_time().zip(cpu_start).map(|(end, start)| end - start),
        bricks_in_view,
        bricks_visible,
        sensor,
        frame_parallel,
    }
}

/// Frames per second of whole demonstration frames of [`fifty_bricks`] at 640x480 in `world`
/// (scene, render, capture effects, sensor model), `frames` of them from the recording's
/// middle, where the hand is at work.
pub fn bench_world(world: &crate::World, frames: usize) -> f64 {
    let structure = fifty_bricks();
    let demo = crate::Demonstration::new(
        &structure,
        crate::DemoOptions {
            seed: 3,
            fps: 30.0,
            world: world.clone(),
            ..crate::DemoOptions::new(structure.plate)
        },
    );
    let (mut renderer, mut g) = (Renderer::new(), GBuffer::default());
    let first = demo.len() / 2;
    let options = RenderOptions { parallel: true };
    demo.frame_with(first, &mut renderer, &mut g, options);
    let start = Instant::now();
    for i in first..(first + frames).min(demo.len()) {
        demo.frame_with(i, &mut renderer, &mut g, options);
    }
    frames.min(demo.len() - first) as f64 / start.elapsed().as_secs_f64()
}
