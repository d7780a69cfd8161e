//! `salfd bench render`: RGB-D frames per second of a 50-brick scene with a moving hand, at
//! 640x480 and 96x96, clean and through the sensor model.

use twin::World;
use twin::bench::{RenderBench, bench_render, bench_world};
use twin::world::WORLD_NAMES;

/// Runs the render benchmark for about `frames` frames at 640x480 (twenty times as many at
/// 96x96) and prints one line per configuration.
pub fn run(frames: usize) {
    let runs = [
        bench_render(640, 480, frames, false, false),
        bench_render(640, 480, frames, true, false),
        bench_render(640, 480, frames, false, true),
        bench_render(96, 96, frames * 20, false, true),
        bench_render(96, 96, frames * 20, true, true),
        bench_render(96, 96, frames * 20, false, false),
    ];
    println!(
        "render: {} rayon threads, fifty-brick scene with a moving hand",
        rayon::current_num_threads()
    );
    for run in &runs {
        print_run(run);
    }
    println!("demonstration frames (scene, render, capture, sensor), 640x480, tile-parallel:");
    for name in WORLD_NAMES {
        let world = World::named(name).expect("a named world");
        println!("  {name:>10}: {:7.1} frames/s", bench_world(&world, frames));
    }
}

fn print_run(run: &RenderBench) {
    println!(
        "  {:>3}x{:<3} {:5} {:>14}: {:7.1} frames/s ({:.2} ms/frame), {:7.1} frames per CPU second ({} frames, {} bricks in view, {} visible)",
        run.width,
        run.height,
        if run.sensor { "noisy" } else { "clean" },
        if run.frame_parallel {
            "frame-parallel"
        } else {
            "tile-parallel"
        },
        run.fps(),
        1e3 / run.fps(),
        run.fps_per_cpu().unwrap_or(f64::NAN),
        run.frames,
        run.bricks_in_view,
        run.bricks_visible
    );
}
