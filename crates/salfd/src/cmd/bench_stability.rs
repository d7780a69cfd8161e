//! `salfd bench stability`: times the stability analysis on generated structures of 50 and 250
//! bricks (one state), on every assembly state of 50-brick plans, and the verdict of plans of
//! 1,000 and 10,000 bricks as `salfd validate` finds it (the first state that falls), against
//! the targets 10 ms, 200 ms, 0.5 s, 1 s and 30 s: the median wall-clock time of repeated runs
//! filling about a second, and, where Linux reports it, the mean CPU time of this thread per run
//! (which other programs sharing the cores inflate far less).
//!
//! The structures, all of 2x4 bricks, one connected component each (the worst case: nothing can
//! be solved separately):
//! - **wall**: a running-bond wall one brick thick, bricks lying along x, each course shifted
//!   2 studs from the one below, 10 bricks per course (5 for the 50-brick wall);
//! - **block**: a solid block 16x16 studs, courses of 32 bricks alternating between lying along
//!   x and along y, so every brick sits on several and touches 2–4 neighbours side to side;
//! - **stairs**: StableLego's 20-step staircase (each 2x4 two studs along from the one below),
//!   whose last state falls: it times the second, least-peak programme (no target);
//! - **slab**: `salfd bench validate`'s wall, 20 x 20 bricks a layer lying along y, alternate
//!   layers shifted two studs (so the last row of every other layer overhangs): 1,000 bricks in
//!   3 layers, 10,000 in 25.

use std::time::{Duration, Instant};

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure, stability};

use super::bench::wall as slab;
use super::timing::median_time;

/// What one case times.
#[derive(Clone, Copy)]
enum Work {
    /// `stability::analyse` of the finished structure.
    Finished,
    /// `stability::analyse_sequence`: every assembly (and so disassembly) state.
    EveryState,
    /// `stability::first_fall`: the verdict of every state, as `salfd validate` finds it.
    Verdict,
}

/// One timed case.
struct Case {
    name: &'static str,
    structure: Structure,
    work: Work,
    target: Option<Duration>,
}

/// Runs `salfd bench stability`, printing one line per case.
pub fn run() -> Result<()> {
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
        case("block", block(1000), Work::Verdict, 1000),
        case("slab", slab(1000), Work::Verdict, 1000),
        case("slab", slab(10_000), Work::Verdict, 30_000),
    ];
    let progress = ProgressBar::new(cases.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases {msg}")
            .expect("valid progress template"),
    );
    let mut lines = Vec::new();
    for case in &cases {
        progress.set_message(format!("{} {}", case.name, case.structure.len()));
        // One run first: it checks the case and says what it found.
        let started = Instant::now();
        let found = run_case(case)?;
        let once = started.elapsed();
        let median = median_time(|| run_case(case));
        let cpu_runs = (Duration::from_secs(1).as_secs_f64() / once.as_secs_f64()).clamp(1.0, 10.0);
        let cpu = mean_cpu_time(|| run_case(case), cpu_runs as u32);
        let within = match case.target {
            None => "-",
            Some(target) if median <= target => "yes",
            Some(_) => "NO",
        };
        lines.push(format!(
            "{:<8} {:>6}  {:<12} {:>10.2} {:>7} {:>9}  {within:<7} {found}",
            case.name,
            case.structure.len(),
            match case.work {
                Work::Finished => "finished",
                Work::EveryState => "every state",
                Work::Verdict => "verdict",
            },
            median.as_secs_f64() * 1e3,
            cpu.map_or("-".to_string(), |t| format!("{:.2}", t.as_secs_f64() * 1e3)),
            case.target
                .map_or("-".to_string(), |t| t.as_millis().to_string()),
        ));
        progress.inc(1);
    }
    progress.finish_and_clear();
    println!(
        "{:<8} {:>6}  {:<12} {:>10} {:>7} {:>9}  {:<7} result",
        "case", "bricks", "work", "median ms", "cpu ms", "target ms", "within"
    );
    for line in lines {
        println!("{line}");
    }
    Ok(())
}

/// The CPU time this thread has run, from Linux's scheduler statistics.
fn thread_cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let nanos: u64 = stat.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(nanos))
}

/// The mean CPU time of `runs` calls of `f`, where the platform reports it.
fn mean_cpu_time<T>(mut f: impl FnMut() -> T, runs: u32) -> Option<Duration> {
    let start = thread_cpu_time()?;
    for _ in 0..runs {
        std::hint::black_box(f());
    }
    Some((thread_cpu_time()? - start) / runs)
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
        Work::Verdict => match stability::first_fall(&case.structure, |_| {})? {
            None => "every state stands".to_string(),
            Some(fall) => format!("falls at step {}", fall.step),
        },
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
