//! `salfd bench-stability`: times the stability analysis on generated structures of 50 and 250
//! bricks (one state) and on every assembly state of 50-brick plans, against the targets
//! 10 ms, 200 ms and 0.5 s.
//!
//! The structures, all of 2x4 bricks, one connected component each (the worst case: nothing can
//! be solved separately):
//! - **wall**: a running-bond wall one brick thick, bricks lying along x, each course shifted
//!   2 studs from the one below, 10 bricks per course (5 for the 50-brick wall);
//! - **block**: a solid block 16x16 studs, courses of 32 bricks alternating between lying along
//!   x and along y, so every brick sits on several and touches 2–4 neighbours side to side;
//! - **stairs**: StableLego's 20-step staircase (each 2x4 two studs along from the one below),
//!   whose last state falls: it times the second, least-peak programme (no target).

use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Result, ensure};
use indicatif::{ProgressBar, ProgressStyle};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure, stability};

/// Arguments of `salfd bench-stability`.
#[derive(clap::Args)]
pub struct Args {
    /// Timed runs per case (the median is reported).
    #[arg(long, default_value_t = 15)]
    repeat: usize,
}

/// What one case times.
#[derive(Clone, Copy)]
enum Work {
    /// `stability::analyse` of the finished structure.
    Finished,
    /// `stability::analyse_sequence`: every assembly (and so disassembly) state.
    EveryState,
}

/// One timed case.
struct Case {
    name: &'static str,
    structure: Structure,
    work: Work,
    target: Option<Duration>,
}

/// Runs `salfd bench-stability`.
pub fn run(args: Args) -> Result<ExitCode> {
    ensure!(args.repeat > 0, "--repeat must be at least 1");
    let cases = [
        case("wall", wall(50, 5), Work::Finished, 10),
        case("block", block(50), Work::Finished, 10),
        case("wall", wall(250, 10), Work::Finished, 200),
        case("block", block(250), Work::Finished, 200),
        case("wall", wall(50, 5), Work::EveryState, 500),
        case("block", block(50), Work::EveryState, 500),
        Case {
            name: "stairs",
            structure: stairs(20),
            work: Work::EveryState,
            target: None,
        },
    ];
    let progress = ProgressBar::new((cases.len() * (args.repeat + 1)) as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs {msg}")
            .expect("valid progress template"),
    );
    let mut rows = Vec::new();
    for case in &cases {
        progress.set_message(format!("{} {}", case.name, case.structure.len()));
        // One untimed run first: it checks the case and warms caches.
        let verdict = run_case(case)?;
        progress.inc(1);
        let mut times = Vec::with_capacity(args.repeat);
        for _ in 0..args.repeat {
            let start = Instant::now();
            run_case(case)?;
            times.push(start.elapsed());
            progress.inc(1);
        }
        times.sort();
        rows.push((case, verdict, times[times.len() / 2], times[0]));
    }
    progress.finish_and_clear();

    println!(
        "{:<8} {:>6}  {:<12} {:>10} {:>10} {:>9}  {:<7} result",
        "case", "bricks", "work", "median ms", "min ms", "target ms", "within"
    );
    let mut all_within = true;
    for (case, verdict, median, min) in rows {
        let within = case.target.is_none_or(|target| median <= target);
        all_within &= within;
        println!(
            "{:<8} {:>6}  {:<12} {:>10.2} {:>10.2} {:>9}  {:<7} {verdict}",
            case.name,
            case.structure.len(),
            match case.work {
                Work::Finished => "finished",
                Work::EveryState => "every state",
            },
            median.as_secs_f64() * 1e3,
            min.as_secs_f64() * 1e3,
            case.target
                .map_or("-".to_string(), |t| t.as_millis().to_string()),
            match (case.target, within) {
                (None, _) => "-",
                (Some(_), true) => "yes",
                (Some(_), false) => "NO",
            },
        );
    }
    Ok(if all_within {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn case(name: &'static str, structure: Structure, work: Work, target_ms: u64) -> Case {
    Case {
        name,
        structure,
        work,
        target: Some(Duration::from_millis(target_ms)),
    }
}

/// Runs a case once; what it found, in words.
fn run_case(case: &Case) -> Result<String> {
    Ok(match case.work {
        Work::Finished => {
            let analysis = stability::analyse(&case.structure)?;
            format!(
                "{:?}, peak utilisation {:.3}",
                analysis.verdict(),
                analysis.peak_utilisation
            )
        }
        Work::EveryState => {
            let sequence = stability::analyse_sequence(&case.structure)?;
            let standing = sequence.states.iter().filter(|s| s.stands()).count();
            format!("{standing}/{} states stand", sequence.states.len())
        }
    })
}

fn brick(x: u32, y: u32, z: u32, ori: Orientation) -> Brick {
    Brick::new(BrickKind::B2x4, Colour::Red, x, y, z, ori)
}

/// A running-bond wall of `count` 2x4 bricks, `per_course` to a course, built course by course.
fn wall(count: usize, per_course: u32) -> Structure {
    let bricks = (0..count as u32)
        .map(|i| {
            let (course, k) = (i / per_course, i % per_course);
            brick(
                4 * k + 2 * (course % 2),
                20,
                course + 1,
                Orientation::AlongX,
            )
        })
        .collect();
    Structure::new(Plate::STANDARD, bricks)
}

/// A solid 16x16-stud block of `count` 2x4 bricks, courses alternating along x and along y,
/// built course by course.
fn block(count: usize) -> Structure {
    let bricks = (0..count as u32)
        .map(|i| {
            let (course, k) = (i / 32, i % 32);
            let (a, b) = (k % 4, k / 4);
            if course % 2 == 0 {
                brick(16 + 4 * a, 16 + 2 * b, course + 1, Orientation::AlongX)
            } else {
                brick(16 + 2 * b, 16 + 4 * a, course + 1, Orientation::AlongY)
            }
        })
        .collect();
    Structure::new(Plate::STANDARD, bricks)
}

/// A staircase of `levels` 2x4 bricks lying along x, each 2 studs along from the one below.
fn stairs(levels: u32) -> Structure {
    let bricks = (1..=levels)
        .map(|z| brick(2 * (z - 1), 20, z, Orientation::AlongX))
        .collect();
    Structure::new(Plate::STANDARD, bricks)
}
