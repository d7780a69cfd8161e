//! The evaluation behind the paper's tables: for every task and trial a fresh demonstration made
//! by the twin in memory with its own seed (hand paths, timing, skin, calibration error, light,
//! noise), learned by each method and compared with the truth.
//!
//! Table I: the success rate per task and method (a success is a plan identical to the truth step
//! by step, as `lego::compare` decides). Table II: per task the bricks, the demonstration time per
//! brick and each method's compute time per brick.

use std::path::{Path, PathBuf};
use std::time::Instant;

use lego::Structure;
use lego::compare::compare;
use lego::formats::{ReadOptions, read_path};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use rgbd::RecordingInfo;
use rgbd::bag::ColourSensor;
use rgbd::bag::register::register_colour;
use serde::Serialize;
use twin::{
    DemoFrame, DemoOptions, Demonstration, GBuffer, RenderOptions, Renderer, SensorProfile, World,
};

use crate::learner::Learner;
use crate::options::{LearnOptions, Method};
use vision::Networks;

/// A plan to demonstrate.
#[derive(Clone, Debug)]
pub struct Task {
    /// Its name (the file stem).
    pub name: String,
    /// The plan.
    pub structure: Structure,
}

/// The tasks named by `paths`, in order: files as they are, directories by their `.json` files
/// in name order, and a name that is no file but a built-in example's (`temple`) as that example.
pub fn read_tasks(paths: &[PathBuf]) -> Result<Vec<Task>, String> {
    let mut tasks = Vec::new();
    for path in paths {
        if let Some(example) = lego::examples::named(path) {
            tasks.push(Task::example(example));
            continue;
        }
        if !path.exists() {
            return Err(format!(
                "{}: no such file or folder, and no built-in example is called that (salfd \
                 examples lists them)",
                path.display()
            ));
        }
        for file in task_files(path)? {
            let structure = read_path(&file, &ReadOptions::default()).map_err(|e| e.to_string())?;
            tasks.push(Task {
                name: task_name(&file),
                structure,
            });
        }
    }
    Ok(tasks)
}

/// The task files `path` names: itself, or a directory's `.json` files in name order.
fn task_files(path: &Path) -> Result<Vec<PathBuf>, String> {
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let entries = std::fs::read_dir(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut found: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    found.sort();
    if found.is_empty() {
        return Err(format!("{}: holds no .json task files", path.display()));
    }
    Ok(found)
}

impl Task {
    /// A built-in example plan as a task.
    pub fn example(example: lego::examples::Example) -> Task {
        Task {
            name: example.name.to_string(),
            structure: example.structure(),
        }
    }

    /// Every built-in example plan, in name order.
    pub fn examples() -> Vec<Task> {
        lego::examples::ALL.into_iter().map(Task::example).collect()
    }
}

fn task_name(file: &Path) -> String {
    file.file_stem().map_or_else(
        || file.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// How to evaluate.
#[derive(Clone, Debug)]
pub struct EvalOptions {
    /// Trials per task.
    pub trials: usize,
    /// The methods, in table order.
    pub methods: Vec<Method>,
    /// The sensor and room profile of the demonstrations.
    pub profile: SensorProfile,
    /// The world each demonstration's set-up is drawn from.
    pub world: World,
    /// Calibrate each demonstration from its own first frames ([`rgbd::calibrate`]) instead
    /// of using the calibration stated with it.
    pub calibrate: bool,
    /// Record colour with this colour sensor of its own (another resolution, beside the depth
    /// sensor) and register it to depth as a RealSense bag's colour is, instead of the twin's
    /// colour aligned to depth.
    pub colour_sensor: Option<ColourSensor>,
    /// The seed every trial's seed is drawn from.
    pub seed: u64,
    /// Learning options besides the method.
    pub learn: LearnOptions,
}

/// One method on one trial.
#[derive(Clone, Debug, Serialize)]
pub struct MethodResult {
    /// The method's name.
    pub method: &'static str,
    /// The learned plan equals the truth step by step.
    pub success: bool,
    /// Why nothing (or only part) was learned, if so.
    pub error: Option<String>,
    /// Steps learned.
    pub learned_steps: usize,
    /// Steps that differ from the truth.
    pub differing_steps: usize,
    /// The plan loss L(Bᵗ, B): position, type and orientation terms, and colour errors.
    pub loss: [f64; 4],
    /// Steps no candidate passed δ_s for.
    pub unsure_steps: usize,
    /// Seconds spent learning (frames in to plan out; rendering the demonstration excluded).
    pub compute_s: f64,
    /// The plan learned (task JSON), when learning finished.
    pub plan: Option<serde_json::Value>,
    /// Each learned step's verification score (SaLfD), in order.
    pub step_scores: Vec<Option<f32>>,
}

/// One trial of one task.
#[derive(Clone, Debug, Serialize)]
pub struct Trial {
    /// The task.
    pub task: String,
    /// The trial number.
    pub trial: usize,
    /// The demonstration's seed.
    pub seed: u64,
    /// Bricks in the plan.
    pub bricks: usize,
    /// Frames in the demonstration.
    pub frames: usize,
    /// The demonstration's length, seconds.
    pub demo_s: f64,
    /// Every method's result.
    pub methods: Vec<MethodResult>,
}

/// The seed of trial `trial` of task number `task` in the evaluation of seed `seed`: the task
/// and trial key the generator, the evaluation's seed picks its stream, so that evaluations of
/// different seeds share no demonstration (with the seed in the key beside the trial, two seeds
/// would make the same demonstrations in another order). Stream 0 is the generator's own.
pub fn trial_seed(seed: u64, task: usize, trial: usize) -> u64 {
    let mut rng = ChaCha8Rng::seed_from_u64(((task as u64) << 32) ^ trial as u64);
    rng.set_stream(seed);
    rng.random()
}

/// Runs one trial: the demonstration is rendered once, frame by frame, and every method's
/// learner takes each frame as it comes.
pub fn run_trial(
    task: &Task,
    task_index: usize,
    trial: usize,
    options: &EvalOptions,
    nets: Option<&Networks>,
) -> Trial {
    let seed = trial_seed(options.seed, task_index, trial);
    let plate = task.structure.plate;
    let demo = Demonstration::new(
        &task.structure,
        DemoOptions {
            seed,
            profile: options.profile.clone(),
            world: options.world.clone(),
            ..DemoOptions::new(plate)
        },
    );
    let stated = demo.calibration().intrinsics;
    let camera = match options.calibrate {
        true => self_calibrated(&demo, recorded_frames(&demo, options.colour_sensor, stated)),
        false => Ok(*demo.calibration()),
    };
    // Registered through the depth intrinsics as calibrated, as a bag's colour is read.
    let depth_k = camera.as_ref().map_or(stated, |camera| camera.intrinsics);
    let frames = recorded_frames(&demo, options.colour_sensor, depth_k);
    let mut learners: Vec<(Method, Result<Learner, String>, f64)> = options
        .methods
        .iter()
        .map(|&method| {
            let learn = LearnOptions {
                method,
                ..options.learn
            };
            let learner = camera.clone().and_then(|camera| {
                let info = RecordingInfo {
                    colour_sensor: options.colour_sensor,
                    ..RecordingInfo::new(camera, demo.options().fps, demo.len(), plate)
                };
                match (method.uses_networks(), nets) {
                    (false, _) => Learner::baseline(&info, learn).map_err(|e| e.to_string()),
                    (true, Some(nets)) => {
                        Learner::for_method(&info, learn, nets).map_err(|e| e.to_string())
                    }
                    (true, None) => Err("no network weights".to_string()),
                }
            });
            (method, learner, 0.0)
        })
        .collect();
    for frame in frames {
        for (_, learner, seconds) in &mut learners {
            if let Ok(l) = learner {
                let start = Instant::now();
                if let Err(e) = l.push(frame.label.index, frame.rgbd.clone()) {
                    *learner = Err(e.to_string());
                }
                *seconds += start.elapsed().as_secs_f64();
            }
        }
    }
    let methods = learners
        .into_iter()
        .map(|(method, learner, mut seconds)| {
            let start = Instant::now();
            let learned = learner.and_then(|l| l.finish().map_err(|e| e.to_string()));
            seconds += start.elapsed().as_secs_f64();
            let mut result = MethodResult {
                method: method.name(),
                success: false,
                error: None,
                learned_steps: 0,
                differing_steps: task.structure.len(),
                loss: [0.0; 4],
                unsure_steps: 0,
                compute_s: seconds,
                plan: None,
                step_scores: Vec::new(),
            };
            match learned {
                Ok(learned) => {
                    let comparison = compare(&learned.structure, &task.structure);
                    let loss = comparison.loss;
                    result.success = comparison.identical() && learned.unlearned.is_empty();
                    result.error = learned.plan().err().map(|e| e.to_string());
                    result.learned_steps = learned.structure.len();
                    result.differing_steps = comparison.differences.len();
                    result.loss = [loss.position, loss.kind, loss.orientation, loss.colour];
                    result.unsure_steps = learned.steps.iter().filter(|s| s.unsure).count();
                    result.step_scores = learned.steps.iter().map(|s| s.score).collect();
                    result.plan = serde_json::from_str(&lego::formats::task_json::write(
                        &learned.structure,
                        &lego::formats::WriteOptions::default(),
                    ))
                    .ok();
                }
                Err(e) => result.error = Some(e),
            }
            result
        })
        .collect();
    Trial {
        task: task.name.clone(),
        trial,
        seed,
        bricks: task.structure.len(),
        frames: demo.len(),
        demo_s: demo.len() as f64 / demo.options().fps,
        methods,
    }
}

/// The demonstration's frames as its recording holds them: the twin's colour aligned to depth,
/// or with `sensor`, colour from that sensor registered to each frame's depth through the
/// depth intrinsics `depth_k` (as a RealSense bag's colour is read).
fn recorded_frames(
    demo: &Demonstration,
    sensor: Option<ColourSensor>,
    depth_k: rgbd::Intrinsics,
) -> Box<dyn Iterator<Item = DemoFrame> + '_> {
    let Some(sensor) = sensor else {
        return Box::new(demo.frames());
    };
    let (mut renderer, mut g) = (Renderer::new(), GBuffer::default());
    Box::new(demo.frames().map(move |mut frame| {
        let index = frame.label.index;
        let options = RenderOptions::default();
        let colour = demo.colour_with(index, &sensor, &mut renderer, &mut g, options);
        frame.rgbd.colour = register_colour(&colour, &sensor, &frame.rgbd.depth, &depth_k);
        frame
    }))
}

/// The camera found from the demonstration's first frames alone ([`rgbd::calibrate`]), with
/// the stated intrinsics as the only prior; its origin is the corner nearest the stated
/// calibration's (a square plate looks the same from four corners: the user names the corner).
fn self_calibrated(
    demo: &Demonstration,
    frames: impl Iterator<Item = DemoFrame>,
) -> Result<rgbd::Camera, String> {
    let stated = demo.calibration();
    let plate = demo.structure().plate;
    let frames: Vec<_> = frames
        .take(rgbd::calibrate::STILL_FRAMES)
        .map(|f| f.rgbd)
        .collect();
    let options = rgbd::calibrate::CalibrateOptions {
        plate,
        origin: rgbd::calibrate::Corner::TopRight,
    };
    let found = rgbd::calibrate::calibrate(
        &frames,
        &stated.intrinsics,
        rgbd::camera::DEPTH_UNIT_M,
        &options,
    )
    .map_err(|e| format!("cannot calibrate: {e}"))?;
    let distance = |pose: &rgbd::Pose| {
        (pose.translation - stated.pose.translation).length() + pose.angle_to(&stated.pose)
    };
    let pose = rgbd::calibrate::corner_poses(&found, plate)
        .into_iter()
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        .expect("four corners");
    Ok(rgbd::Camera {
        pose,
        ..found.camera
    })
}

/// Every trial of every task, in parallel; `progress` hears of each finished trial.
pub fn evaluate(
    tasks: &[Task],
    options: &EvalOptions,
    nets: Option<&Networks>,
    progress: impl Fn(&Trial) + Sync,
) -> Vec<Trial> {
    let jobs: Vec<(usize, usize)> = (0..tasks.len())
        .flat_map(|t| (0..options.trials).map(move |k| (t, k)))
        .collect();
    jobs.par_iter()
        .map(|&(t, k)| {
            let trial = run_trial(&tasks[t], t, k, options, nets);
            progress(&trial);
            trial
        })
        .collect()
}

/// One row of the tables.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// The task.
    pub task: String,
    /// Bricks in it.
    pub bricks: usize,
    /// Trials run.
    pub trials: usize,
    /// Mean demonstration time per brick, seconds.
    pub demo_s_per_brick: f64,
    /// Per method (in the options' order): its name, success rate in [0, 1] and mean compute
    /// time per brick in seconds.
    pub methods: Vec<(String, f64, f64)>,
}

/// The rows of Tables I and II, one per task, in task order.
pub fn summarise(tasks: &[Task], trials: &[Trial], methods: &[Method]) -> Vec<Row> {
    tasks
        .iter()
        .map(|task| {
            let of_task: Vec<&Trial> = trials.iter().filter(|t| t.task == task.name).collect();
            let n = of_task.len().max(1) as f64;
            let bricks = task.structure.len();
            let per_brick = |s: f64| s / n / bricks as f64;
            Row {
                task: task.name.clone(),
                bricks,
                trials: of_task.len(),
                demo_s_per_brick: per_brick(of_task.iter().map(|t| t.demo_s).sum()),
                methods: methods
                    .iter()
                    .map(|m| {
                        let results: Vec<&MethodResult> = of_task
                            .iter()
                            .flat_map(|t| t.methods.iter().filter(|r| r.method == m.name()))
                            .collect();
                        let successes = results.iter().filter(|r| r.success).count() as f64;
                        let compute: f64 = results.iter().map(|r| r.compute_s).sum();
                        (m.name().to_string(), successes / n, per_brick(compute))
                    })
                    .collect(),
            }
        })
        .collect()
}

/// A results page (`docs/results/examples.md`): what produced it — `command`, run as written — then
/// Tables I and II ([`markdown`]).
pub fn page(rows: &[Row], trials: &[Trial], methods: &[Method], command: &str) -> String {
    let summary = overall(trials, methods);
    let trials = trials.len();
    format!(
        "# Results\n\nGenerated by\n\n```sh\n{command}\n```\n\n(release build; {trials} trials \
         over {} tasks). Each trial is a fresh demonstration by the twin; a trial succeeds when \
         every step's position, type, orientation and colour is right. Compute is the time a \
         method spends learning, frames in to plan out, on the machine that ran the command. Do \
         not edit this page: run the command again.\n\n{summary}\n{}",
        rows.len(),
        markdown(rows, methods)
    )
}

/// Every trial together, per method: exact plans, and the steps that came out wrong, unsure
/// (no candidate passed δ_s) or not at all, as markdown.
pub fn overall(trials: &[Trial], methods: &[Method]) -> String {
    let steps: usize = trials.iter().map(|t| t.bricks).sum();
    let mut out = format!(
        "Overall: {} trials, {steps} steps\n\n| method | exact plans | wrong steps | unsure steps | \
         unlearned steps |\n|---|---|---|---|---|\n",
        trials.len()
    );
    let share = |k: usize, of: usize| format!("{k} ({:.1}%)", 100.0 * k as f64 / of.max(1) as f64);
    for m in methods {
        let results: Vec<(&Trial, &MethodResult)> = trials
            .iter()
            .flat_map(|t| {
                t.methods
                    .iter()
                    .filter(|r| r.method == m.name())
                    .map(move |r| (t, r))
            })
            .collect();
        let exact = results.iter().filter(|(_, r)| r.success).count();
        let wrong: usize = results.iter().map(|(_, r)| r.differing_steps).sum();
        let unsure: usize = results.iter().map(|(_, r)| r.unsure_steps).sum();
        let unlearned: usize = results
            .iter()
            .map(|(t, r)| t.bricks.saturating_sub(r.learned_steps))
            .sum();
        out += &format!(
            "| {} | {} | {} | {} | {} |\n",
            m.name(),
            share(exact, results.len()),
            share(wrong, steps),
            share(unsure, steps),
            share(unlearned, steps)
        );
    }
    out
}

/// Tables I and II as markdown.
pub fn markdown(rows: &[Row], methods: &[Method]) -> String {
    let mut out = String::from("Table I: learning success rate\n\n| task (bricks) | trials |");
    for m in methods {
        out += &format!(" {} |", m.name());
    }
    out += "\n|---|---|";
    out += &"---|".repeat(methods.len());
    out += "\n";
    for row in rows {
        out += &format!("| {} ({}) | {} |", row.task, row.bricks, row.trials);
        for (_, rate, _) in &row.methods {
            out += &format!(" {:.1}% |", rate * 100.0);
        }
        out += "\n";
    }
    out += "\nTable II: time per brick\n\n| task | bricks | demonstration s/brick |";
    for m in methods {
        out += &format!(" {} compute s/brick |", m.name());
    }
    out += "\n|---|---|---|";
    out += &"---|".repeat(methods.len());
    out += "\n";
    for row in rows {
        out += &format!(
            "| {} | {} | {:.2} |",
            row.task, row.bricks, row.demo_s_per_brick
        );
        for (_, _, seconds) in &row.methods {
            out += &format!(" {seconds:.3} |");
        }
        out += "\n";
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn evaluations_of_different_seeds_share_no_demonstration() {
        let trials = |seed| -> HashSet<u64> {
            (0..11)
                .flat_map(|task| (0..20).map(move |trial| trial_seed(seed, task, trial)))
                .collect()
        };
        let seeds: Vec<HashSet<u64>> = (0..5).map(trials).collect();
        for (a, first) in seeds.iter().enumerate() {
            assert_eq!(first.len(), 220, "seed {a} repeats a trial");
            for (b, second) in seeds.iter().enumerate().skip(a + 1) {
                assert!(first.is_disjoint(second), "seeds {a} and {b} share trials");
            }
        }
    }

    #[test]
    fn seed_zero_keeps_its_trials() {
        // Trial 17 of the bridge (the examples' second task) in the README's evaluation.
        assert_eq!(trial_seed(0, 1, 17), 557_049_719_092_584_527);
    }
}
