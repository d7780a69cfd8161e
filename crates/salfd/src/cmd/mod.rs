//! One module per subcommand; each has `Args` (clap) and `run(args) -> anyhow::Result<ExitCode>`.

pub mod bench;
pub mod bench_calibrate;
pub mod bench_learn;
pub mod bench_render;
mod bench_stability;
pub mod card;
pub mod compare;
pub mod convert;
pub mod demo;
pub mod disassemble;
pub mod eval;
pub mod examples;
pub mod generate;
pub mod info;
pub mod learn;
mod outputs;
mod plan_args;
mod ranges;
pub mod render;
pub mod robot;
pub mod stability;
mod timing;
pub mod train;
pub mod validate;
mod verdict;
mod world_arg;
mod wxh;
