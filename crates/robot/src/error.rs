//! Why a plan is refused or a workcell cannot be read.

use std::path::PathBuf;

/// Every way the robot crate refuses its input.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// A file could not be read or written.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's reason, part of the message (not a separate cause, so it prints once).
        error: std::io::Error,
    },
    /// A workcell or DH file is malformed.
    #[error("{source_name}: {reason}")]
    Parse {
        /// The file or text the problem is in.
        source_name: String,
        /// What is wrong, with the line or key.
        reason: String,
    },
    /// The storage holds no free brick of the kind and colour a step needs.
    #[error("step {step}: the storage has no free {colour} {kind} brick ({reason})")]
    MissingBrick {
        /// 1-based plan step.
        step: usize,
        /// The brick type needed.
        kind: lego::BrickKind,
        /// The colour needed.
        colour: lego::Colour,
        /// Why none is free.
        reason: String,
    },
    /// No joint configuration within the limits reaches a pose the step needs.
    #[error("step {step}: out of the robot's reach: {what}")]
    Unreachable {
        /// 1-based plan step.
        step: usize,
        /// The brick and, per press side tried, the pose no configuration reaches.
        what: String,
    },
    /// The tool cannot engage the brick without hitting bricks already built.
    #[error("step {step}: {reason}")]
    Blocked {
        /// 1-based plan step.
        step: usize,
        /// Which neighbours are in the way.
        reason: String,
    },
    /// A sampled trajectory point breaks a limit or collides.
    #[error("step {step}, t = {time:.3} s: {reason}")]
    UnsafeSample {
        /// 1-based plan step.
        step: usize,
        /// Time from the start of the program, seconds.
        time: f64,
        /// The limit or the collision.
        reason: String,
    },
    /// The plan is not buildable (from `lego::buildability`).
    #[error("not buildable: {reason}")]
    NotBuildable {
        /// 1-based plan step.
        step: usize,
        /// The finding, with its step.
        reason: String,
    },
    /// A state of building the plan would fall (from `lego::stability`).
    #[error("unstable: {reason}")]
    Unstable {
        /// 1-based plan step whose state falls.
        step: usize,
        /// Which state falls and why.
        reason: String,
    },
    /// The twin cannot draw the workcell, or a picture cannot be made.
    #[error("cannot draw the workcell: {reason}")]
    Picture {
        /// Why.
        reason: String,
    },
    /// Simulated execution went wrong.
    #[error("simulation, step {step}: {reason}")]
    Simulation {
        /// 1-based plan step.
        step: usize,
        /// What happened.
        reason: String,
    },
}
