//! `salfd bench robot`: the assembly and disassembly programs of random plans (10–19 bricks,
//! storage stocked for each) and of the examples, built, checked and simulated from the written
//! `.LS`: seconds a brick, the slowest step, the largest path error on a brick, where the time
//! goes, and every refusal with its reason.

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use lego::Structure;
use lego::generate::{GenerateOptions, random_plan_between};
use robot::bench_programs::{ProgramsFigures, programs};
use robot::program::Options;
use robot::storage::paper_workcell;

/// Arguments of `salfd bench robot`.
#[derive(clap::Args)]
pub struct Args {
    /// Random plans (10–19 bricks each), besides the examples.
    #[arg(long, default_value_t = 20)]
    plans: u64,
    /// Seed of the first random plan; plan k uses seed + k.
    #[arg(long, default_value_t = 29_000)]
    seed: u64,
    /// Fraction of the robot's maximum joint speeds (0 < X ≤ 1).
    #[arg(long, default_value_t = Options::default().speed_scale)]
    speed_scale: f64,
}

/// Runs the benchmark and prints its figures.
pub fn run(args: Args) -> Result<()> {
    let mut plans: Vec<(String, Structure)> = lego::examples::ALL
        .iter()
        .map(|e| (e.name.to_string(), e.structure()))
        .collect();
    for k in 0..args.plans {
        let seed = args.seed + k;
        let plan = random_plan_between(seed, 10..=19, &GenerateOptions::default())?;
        plans.push((format!("random {seed}"), plan));
    }
    let options = Options {
        speed_scale: args.speed_scale,
    };
    let bar = ProgressBar::new(plans.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} plans {elapsed}")
            .expect("a valid template"),
    );
    let mut figures = ProgramsFigures::default();
    for plan in &plans {
        let one = programs(std::slice::from_ref(plan), &paper_workcell(), &options);
        figures.merge(one);
        bar.inc(1);
    }
    bar.finish_and_clear();
    print(&figures, args.speed_scale);
    Ok(())
}

fn print(figures: &ProgramsFigures, speed_scale: f64) {
    println!("speed scale {speed_scale}");
    for p in &figures.built {
        println!(
            "{:<16} {:>3} bricks  assembly {:.2} s/brick  disassembly {:.2} s/brick  slowest step \
             {:.2} s  path error {:.3} mm {:.3}°{}",
            p.name,
            p.bricks,
            p.assembly_per_brick,
            p.disassembly_per_brick,
            p.slowest_step,
            p.path_error.0,
            p.path_error.1,
            if p.simulated_right {
                ""
            } else {
                "  SIMULATED WRONG"
            }
        );
    }
    for (name, why) in &figures.refused {
        println!("{name:<16} refused: {why}");
    }
    let (assembly, disassembly) = figures.per_brick();
    let slowest = figures
        .built
        .iter()
        .map(|p| p.slowest_step)
        .fold(0.0, f64::max);
    let (mm, deg) = figures.built.iter().fold((0.0f64, 0.0f64), |(a, b), p| {
        (a.max(p.path_error.0), b.max(p.path_error.1))
    });
    println!(
        "{} of {} plans built; {:.2} s a brick assembling, {:.2} s disassembling; slowest step \
         {slowest:.2} s; largest path error on a brick {mm:.3} mm, {deg:.3}°; {} simulated wrong",
        figures.built.len(),
        figures.built.len() + figures.refused.len(),
        assembly,
        disassembly,
        figures.built.iter().filter(|p| !p.simulated_right).count()
    );
    let total: f64 = figures.stage_seconds.values().sum();
    let shares: Vec<String> = figures
        .stage_seconds
        .iter()
        .map(|(stage, s)| {
            format!(
                "{} {:.0} %",
                stage.to_lowercase(),
                100.0 * s / total.max(1e-9)
            )
        })
        .collect();
    println!("time by stage: {}", shares.join(", "));
}
