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

use std::io::Read;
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

/// The largest plan file [`read_path`] reads, in bytes: 64 MiB, six times a task JSON plan of
/// 100,000 bricks (about 10 MiB), so that no real plan comes near it and a file that never ends
/// (`/dev/zero`) is refused instead of filling the memory.
pub const MAX_PLAN_BYTES: u64 = 64 << 20;

/// About how many MiB a pretty-printed task JSON plan of 100,000 bricks takes, for the words of
/// the size limit.
const MIB_PER_100K_BRICKS: u64 = 10;

/// Reads a plan file, its format given by `options` or its extension. A file larger than
/// [`MAX_PLAN_BYTES`] is refused, and so is a plan with no bricks, in every format.
pub fn read_path(path: &Path, options: &ReadOptions) -> Result<Structure, FormatError> {
    let format = Format::resolve(options.format, path)?;
    let name = path.display().to_string();
    let whole = |message: String| FormatError::new(&name, Location::File, message);
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|file| file.take(MAX_PLAN_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| whole(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_PLAN_BYTES {
        return Err(whole(format!(
            "larger than {} MiB; a plan of 100,000 bricks takes about {MIB_PER_100K_BRICKS} MiB",
            MAX_PLAN_BYTES >> 20
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| whole(format!("not UTF-8 text: {e}")))?;
    let structure = read_str(&text, format, &name, options)?;
    if structure.is_empty() {
        return Err(whole("the plan has no bricks".into()));
    }
    Ok(structure)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Brick, BrickKind, Colour, Orientation, Plate};

    #[test]
    fn the_size_limit_says_what_a_large_plan_takes() {
        let brick = Brick::new(
            BrickKind::B2x4,
            Colour::default(),
            10,
            20,
            3,
            Orientation::AlongY,
        );
        let plan = Structure::new(Plate::STANDARD, vec![brick; 100_000]);
        let text = write_string(&plan, Format::TaskJson, &WriteOptions::default());
        let mib = text.len() as f64 / f64::from(1 << 20);
        assert!(
            (mib - MIB_PER_100K_BRICKS as f64).abs() < 2.0,
            "{mib:.1} MiB"
        );
    }
}
