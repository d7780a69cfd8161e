//! `salfd bench calibrate`: calibration from the still frames of twin demonstrations, against
//! the camera that really recorded them.

use anyhow::Result;
use rgbd::calibrate::{
    CalibrateOptions, Corner, STILL_FRAMES, calibrate, misplacement_up_to_corner,
};
use rgbd::camera::DEPTH_UNIT_M;
use twin::{DemoOptions, Demonstration};

use super::world_arg::read_world;

/// Arguments of `salfd bench calibrate`.
#[derive(clap::Args)]
pub struct Args {
    /// The world the demonstrations' set-ups are drawn from.
    #[arg(long, default_value = "randomized")]
    world: String,
    /// How many demonstrations (seeds S, S + 1, ...).
    #[arg(long, default_value_t = 50)]
    count: u64,
    /// The first demonstration's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Still frames calibrated from.
    #[arg(long, default_value_t = STILL_FRAMES)]
    frames: usize,
}

/// Runs the benchmark and prints the error distribution.
pub fn run(args: Args) -> Result<()> {
    let world = read_world(&args.world)?;
    let plan = lego::examples::find("spiral")
        .expect("the spiral is built in")
        .structure();
    let options = CalibrateOptions {
        plate: plan.plate,
        origin: Corner::TopRight,
    };
    let (mut mm, mut deg, mut failed) = (Vec::new(), Vec::new(), Vec::new());
    for seed in args.seed..args.seed + args.count {
        let demo = Demonstration::new(
            &plan,
            DemoOptions {
                seed,
                world: world.clone(),
                ..DemoOptions::new(plan.plate)
            },
        );
        let frames: Vec<_> = demo.frames().take(args.frames).map(|f| f.rgbd).collect();
        let truth = demo.real().camera;
        match calibrate(
            &frames,
            &demo.calibration().intrinsics,
            DEPTH_UNIT_M,
            &options,
        ) {
            Ok(found) => {
                let (e_mm, e_deg) = misplacement_up_to_corner(&found, &truth, plan.plate);
                println!(
                    "seed {seed}: {e_mm:.2} mm, {e_deg:.3}° (edges {}, contrast {:.2}, lattice rms {:.2} mm, plane rms {:.2} mm, focal {:+.2} % found, {:+.2} % true)",
                    found.edges_seen,
                    found.lattice_contrast,
                    found.lattice_rms_mm,
                    found.plane_rms_mm,
                    (found.focal_scale - 1.0) * 100.0,
                    (demo.real().camera.intrinsics.fx / demo.calibration().intrinsics.fx - 1.0)
                        * 100.0
                );
                mm.push(e_mm);
                deg.push(e_deg);
            }
            Err(e) => {
                println!("seed {seed}: refused: {e}");
                failed.push(seed);
            }
        }
    }
    let quantiles = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let q = |f: f64| {
            v.get(((v.len().max(1) - 1) as f64 * f) as usize)
                .copied()
                .unwrap_or(f64::NAN)
        };
        format!(
            "median {:.2}, 90 % {:.2}, max {:.2}",
            q(0.5),
            q(0.9),
            q(1.0)
        )
    };
    println!(
        "calibrate, world {}: {} of {} calibrated; plate displacement mm: {}; rotation °: {}",
        world.name,
        mm.len(),
        args.count,
        quantiles(&mut mm),
        quantiles(&mut deg)
    );
    Ok(())
}
