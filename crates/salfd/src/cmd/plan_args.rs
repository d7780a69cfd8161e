//! The arguments every command that reads a plan takes, and the reading itself.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use lego::Plate;
use lego::formats::{self, Format, ReadOptions};

use super::ranges::parse_z_base;
use super::wxh::{WxhError, parse_wxh};

/// Which plan to read and how.
#[derive(Args, Clone, Debug)]
pub struct PlanArgs {
    /// The plan file (.json task, .ldr/.mpd LDraw, .txt BrickGPT), or the name of a built-in
    /// example (`salfd examples` lists them) where no such file exists.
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
    /// Reads the plan: the file, or the built-in example it names when there is no such file.
    pub fn read(&self) -> Result<lego::Structure> {
        let options = ReadOptions {
            format: self.format,
            z_base: self.z_base,
            plate: self.plate,
        };
        if let Some(example) = lego::examples::named(&self.plan) {
            let name = format!("{} (built-in example)", example.name);
            let options = ReadOptions {
                format: Some(Format::TaskJson),
                ..options
            };
            return formats::read_str(example.text, Format::TaskJson, &name, &options)
                .context("cannot read the plan");
        }
        if !self.plan.exists() {
            bail!(
                "{}: cannot read: no such file, and no built-in example is called that (salfd \
                 examples lists them)",
                self.plan.display()
            );
        }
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

/// The format a plan written to `path` will take, for commands without `--format` to check
/// their output before any work: refuses a directory and a name whose extension no plan format
/// has, saying what to give instead.
pub fn output_format(path: &Path) -> Result<Format> {
    let formats = Format::ALL.map(|f| format!(".{}", f.name())).join(", ");
    let ends_in_separator = path.as_os_str().to_string_lossy().ends_with(['/', '\\']);
    if path.is_dir() || ends_in_separator {
        bail!(
            "{} is a directory; give a plan file inside it, e.g. {}",
            path.display(),
            path.join("plan.json").display()
        );
    }
    Format::from_path(path).with_context(|| {
        format!(
            "{}: a plan's name must end in one of {formats}, e.g. {}",
            path.display(),
            path.with_extension("json").display()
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
