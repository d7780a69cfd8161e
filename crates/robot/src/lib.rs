//! The robot workcell (see issue 7): the FANUC LR Mate 200iD/7L that assembles a plan from a
//! storage plate and takes it apart again.
//!
//! [`workcell`] reads the plates and storage slots, [`storage`] decides which stored brick each
//! step uses, [`kinematics`] and [`ik`] map joints to tool poses and back, [`tool`] chooses the
//! edge the tool presses, [`motion`] lays out each step's waypoints, [`trajectory`] times them
//! under velocity, acceleration and jerk limits, [`program`] builds and checks the whole
//! assembly and disassembly, [`export`] writes it for a controller and [`simulate`] runs it in a
//! simulated world.

pub mod bench;
pub mod dh;
pub mod error;
pub mod export;
pub mod ik;
pub mod kinematics;
pub mod motion;
pub mod program;
pub mod simulate;
pub mod storage;
pub mod tool;
pub mod trajectory;
pub mod workcell;

pub use error::RobotError;
