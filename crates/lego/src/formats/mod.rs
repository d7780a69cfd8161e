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
pub mod ldraw;
pub mod task_json;

use std::path::Path;

pub use error::{FormatError, Location};

/// The largest stud index or layer any reader accepts: far beyond any plate, small enough that
/// sums of indices and extents cannot overflow.
pub(crate) const MAX_INDEX: u32 = 1 << 20;

use crate::{Colour, Orientation, Plate, StepMeta, Structure};

/// A plan file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// The authors' task JSON (`.json`).
    TaskJson,
    /// An LDraw model (`.ldr`).
    Ldraw,
    /// An LDraw multi-part document (`.mpd`): its first model is read; a single-model MPD is
    /// written.
    Mpd,
    /// BrickGPT's text, one `hxw (x,y,z)` line per brick (`.txt`).
    BrickGpt,
}

impl Format {
    /// Every format, for listings.
    pub const ALL: [Format; 4] = [
        Format::TaskJson,
        Format::Ldraw,
        Format::Mpd,
        Format::BrickGpt,
    ];

    /// The format's name as given to `--format`.
    pub const fn name(self) -> &'static str {
        match self {
            Format::TaskJson => "json",
            Format::Ldraw => "ldr",
            Format::Mpd => "mpd",
            Format::BrickGpt => "txt",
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

    /// `structure` as this format holds it: what a round trip through the format gives back.
    /// LDraw drops the task keys ([`crate::StepMeta`]); BrickGPT text also drops colours (read
    /// as [`crate::Colour::default`]) and square bricks' orientation (read as `ori = 0`).
    pub fn kept(self, structure: &Structure) -> Structure {
        let bricks = structure
            .bricks
            .iter()
            .map(|brick| {
                let mut kept = brick.clone();
                if self != Format::TaskJson {
                    kept.meta = StepMeta::default();
                }
                if self == Format::BrickGpt {
                    kept.colour = Colour::default();
                    if kept.kind.is_square() {
                        kept.ori = Orientation::AlongY;
                    }
                }
                kept
            })
            .collect();
        Structure::new(structure.plate, bricks)
    }

    /// What of `structure` this format cannot hold, in words (empty when it holds everything).
    pub fn losses(self, structure: &Structure) -> Vec<&'static str> {
        let kept = self.kept(structure);
        let pairs = || structure.bricks.iter().zip(&kept.bricks);
        let mut lost = Vec::new();
        if pairs().any(|(a, b)| a.meta != b.meta) {
            lost.push("the task keys (brick_seq, press_side and the rest)");
        }
        if pairs().any(|(a, b)| a.colour != b.colour) {
            lost.push("the colours");
        }
        if pairs().any(|(a, b)| a.ori != b.ori) {
            lost.push("the orientation of square bricks");
        }
        lost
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
    /// The layer number a task JSON file gives to bricks resting on the plate: 1 for the
    /// authors' files, 0 for StableLego's. LDraw and BrickGPT text fix their own (see their
    /// modules) and ignore it.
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
    /// The layer number written for bricks resting on the plate (task JSON only; LDraw and
    /// BrickGPT text fix their own).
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
