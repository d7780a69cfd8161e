//! The arguments every command that reads a plan takes, and the reading itself.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use lego::Plate;
use lego::formats::{self, Format, ReadOptions};

use super::ranges::parse_z_base;
use super::wxh::{WxhError, parse_wxh};

/// Which plan to read and how.
#[derive(Args, Clone, Debug)]
pub struct PlanArgs {
    /// The plan file (.json task, .ldr/.mpd LDraw, .txt BrickGPT).
    pub plan: PathBuf,
    /// The plan's format, when its extension does not say.
    #[arg(long, value_parser = parse_format)]
    pub format: Option<Format>,
    /// The layer number of bricks resting on the plate in the file: 1 (the authors') or 0
    /// (StableLego's).
    #[arg(long, default_value_t = 1, value_parser = parse_z_base)]
    pub z_base: u32,
    /// The plate size in studs, WxD.
    #[arg(long, default_value = "48x48", value_parser = parse_plate)]
    pub plate: Plate,
}

impl PlanArgs {
    /// Reads the plan.
    pub fn read(&self) -> Result<lego::Structure> {
        let options = ReadOptions {
            format: self.format,
            z_base: self.z_base,
            plate: self.plate,
        };
        formats::read_path(&self.plan, &options).context("cannot read the plan")
    }
}

/// Parses a `--format` value.
pub fn parse_format(name: &str) -> Result<Format, String> {
    Format::from_name(name).ok_or_else(|| {
        format!(
            "unknown format '{name}'; one of: {}",
            Format::ALL.map(Format::name).join(", ")
        )
    })
}

/// Parses a plate size such as `48x48`.
pub fn parse_plate(text: &str) -> Result<Plate, String> {
    match parse_wxh(text, 1..=4096) {
        Ok((width, depth)) => Ok(Plate { width, depth }),
        Err(WxhError::Malformed) => Err(format!("'{text}' is not a plate size such as 48x48")),
        Err(WxhError::OutOfRange) => Err(format!("plate {text} must be 1 to 4096 studs each way")),
    }
}
