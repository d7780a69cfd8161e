//! Plan formats: the authors' task JSON, LDraw (`.ldr`, `.mpd`) and BrickGPT text, chosen by file
//! extension or explicitly.

mod error;
pub mod task_json;

use std::path::Path;

pub use error::{FormatError, Location};

use crate::{Plate, Structure};

/// A plan file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// The authors' task JSON (`.json`).
    TaskJson,
}

impl Format {
    /// Every format, for listings.
    pub const ALL: [Format; 1] = [Format::TaskJson];

    /// The format's name as given to `--format`.
    pub const fn name(self) -> &'static str {
        match self {
            Format::TaskJson => "json",
        }
    }

    /// The format named `name` (as `--format` takes it).
    pub fn from_name(name: &str) -> Option<Format> {
        Format::ALL
            .into_iter()
            .find(|f| f.name().eq_ignore_ascii_case(name))
    }

    /// The format a file's extension implies.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?;
        Format::from_name(ext)
    }

    fn resolve(explicit: Option<Format>, path: &Path) -> Result<Format, FormatError> {
        explicit.or_else(|| Format::from_path(path)).ok_or_else(|| {
            FormatError::new(
                &path.display().to_string(),
                Location::File,
                format!(
                    "cannot tell the format from the extension; use --format with one of: {}",
                    Format::ALL.map(Format::name).join(", ")
                ),
            )
        })
    }
}

/// How to read a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReadOptions {
    /// The format, or `None` to go by the file extension.
    pub format: Option<Format>,
    /// The layer number a file gives to bricks resting on the plate: 1 for the authors' files,
    /// 0 for StableLego's.
    pub z_base: u32,
    /// The plate the plan is built on (task JSON does not record it).
    pub plate: Plate,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            format: None,
            z_base: 1,
            plate: Plate::STANDARD,
        }
    }
}

/// How to write a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WriteOptions {
    /// The format, or `None` to go by the file extension.
    pub format: Option<Format>,
    /// The layer number written for bricks resting on the plate (task JSON).
    pub z_base: u32,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            format: None,
            z_base: 1,
        }
    }
}

/// Parses plan text in `format`; `file` names the source in errors.
pub fn read_str(
    text: &str,
    format: Format,
    file: &str,
    options: &ReadOptions,
) -> Result<Structure, FormatError> {
    match format {
        Format::TaskJson => task_json::read(text, file, options),
    }
}

/// Writes a structure as text in `format`.
pub fn write_string(structure: &Structure, format: Format, options: &WriteOptions) -> String {
    match format {
        Format::TaskJson => task_json::write(structure, options),
    }
}

/// Reads a plan file, its format given by `options` or its extension.
pub fn read_path(path: &Path, options: &ReadOptions) -> Result<Structure, FormatError> {
    let format = Format::resolve(options.format, path)?;
    let name = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| FormatError::new(&name, Location::File, format!("cannot read: {e}")))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| FormatError::new(&name, Location::File, format!("not UTF-8 text: {e}")))?;
    read_str(&text, format, &name, options)
}

/// Writes a plan file atomically (a temporary file beside it, then a rename), its format given
/// by `options` or its extension.
pub fn write_path(
    structure: &Structure,
    path: &Path,
    options: &WriteOptions,
) -> Result<(), FormatError> {
    let format = Format::resolve(options.format, path)?;
    let text = write_string(structure, format, options);
    crate::atomic::write(path, text.as_bytes()).map_err(|e| {
        FormatError::new(
            &path.display().to_string(),
            Location::File,
            format!("cannot write: {e}"),
        )
    })
}
