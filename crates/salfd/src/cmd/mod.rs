//! One module per subcommand; each has `Args` (clap) and `run(args) -> anyhow::Result<ExitCode>`.

pub mod bench;
pub mod compare;
pub mod convert;
pub mod disassemble;
pub mod info;
mod plan_args;
pub mod validate;
