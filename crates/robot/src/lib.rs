//! The robot workcell: the FANUC LR Mate 200iD/7L that assembles a plan from a storage plate and
//! takes it apart again.
//!
//! [`workcell`] reads the plates and storage slots, [`storage`] decides which stored brick each
//! step uses (and lays out storage), [`dh`], [`kinematics`] and [`ik`] map joints to tool poses
//! and back, [`tool`] chooses the edge the tool presses, [`motion`] lays out each step's
//! waypoints, [`cartesian`] follows a straight tool move through the IK, [`trajectory`] times
//! the moves under velocity, acceleration and jerk limits and [`blend`] runs them into each other
//! where the arm need not stop,
//! [`program`] builds the whole assembly and disassembly, [`check`] checks every sample,
//! [`path_error`] measures how far the stream strays from the planned path on a brick,
//! [`export`] writes it for a controller and [`simulate`] runs the written programs in a
//! simulated world; [`build_and_simulate`] does all of that for one plan in memory. [`timeline`]
//! replays a program in time, [`scene`] draws the workcell as a twin scene (the arm as simple
//! links) and [`picture`] renders the stocked storage and frames of the arm at work.
//!
//! `salfd robot PLAN -o DIR [--workcell FILE] [--stock FILE] [--simulate] [--speed-scale X]
//! [--frames DIR]` drives it; `salfd bench ik` times the IK and `salfd bench robot` the programs
//! of many plans (modules `bench` and `bench_programs`, with the `bench` feature).
//!
//! In a release build an IK solve (all branches, nearest chosen) takes a few microseconds and
//! FK∘IK agrees within 5e-12 m. On the default workcell every example builds and simulates back;
//! a brick takes 3.3–3.6 s on average at speed scale 0.5 and 2.5–2.7 s at 1.0 (the paper: within
//! 5 s), the tool within 0.12 mm of its straight path while on a brick.

#[cfg(feature = "bench")]
pub mod bench;
#[cfg(feature = "bench")]
pub mod bench_programs;
pub mod blend;
mod built;
pub mod cartesian;
pub mod check;
pub mod dh;
pub mod error;
pub mod export;
pub mod ik;
pub mod kinematics;
mod layout;
pub mod motion;
pub mod path_error;
pub mod picture;
pub mod program;
pub mod scene;
pub mod simulate;
pub mod storage;
mod timed;
pub mod timeline;
pub mod tool;
pub mod trajectory;
pub mod workcell;

pub use built::{Built, build_and_simulate};

pub use error::RobotError;

/// Plans the unit tests share.
#[cfg(test)]
pub(crate) mod fixtures {
    use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};

    /// One red 2x4 at (20, 20), across the build plate's x.
    pub fn one_brick() -> Structure {
        Structure::new(
            Plate::STANDARD,
            vec![Brick::new(
                BrickKind::B2x4,
                Colour::Red,
                20,
                20,
                1,
                Orientation::AlongX,
            )],
        )
    }
}
