//! Plan formats: the authors' task JSON, LDraw (`.ldr`, `.mpd`) and BrickGPT text, chosen by file
//! extension or explicitly.
//!
//! What each format keeps of a [`Structure`] (the plate is never written; readers take it from
//! [`ReadOptions::plate`]):
//!
//! | format | kind, x, y, z | `ori` | colour | `brick_seq`, `press_side`, extra keys |
//! |---|---|---|---|---|
//! | task JSON | yes | yes | yes | yes |
//! | LDraw `.ldr`, `.mpd` | yes | yes (square bricks too) | yes | no |
//! | BrickGPT `.txt` | yes | not for square bricks (read as 0) | no (read as default) | no |
//!
//! A round trip through a format gives back exactly what that format keeps.

pub mod brickgpt;
mod error;
mod format;
pub mod ldraw;
pub mod task_json;

use std::path::Path;

pub use error::{FormatError, Location};
pub use format::{Format, ReadOptions, WriteOptions};

use crate::Structure;

/// Parses plan text in `format`; `file` names the source in errors.
pub fn read_str(
    text: &str,
    format: Format,
    file: &str,
    options: &ReadOptions,
) -> Result<Structure, FormatError> {
    match format {
        Format::TaskJson => task_json::read(text, file, options),
        Format::Ldraw | Format::Mpd => ldraw::read(text, file, options),
        Format::BrickGpt => brickgpt::read(text, file, options),
    }
}

/// Writes a structure as text in `format`.
pub fn write_string(structure: &Structure, format: Format, options: &WriteOptions) -> String {
    match format {
        Format::TaskJson => task_json::write(structure, options),
        Format::Ldraw => ldraw::write(structure, options),
        Format::Mpd => ldraw::write_mpd(structure, options),
        Format::BrickGpt => brickgpt::write(structure, options),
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
