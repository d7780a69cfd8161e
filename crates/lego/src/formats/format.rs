//! The plan formats by name and extension, what each keeps of a structure, and the options of
//! reading and writing them.

use std::path::Path;

use super::error::{FormatError, Location};
use crate::{Colour, Orientation, Plate, StepMeta, Structure};

/// The largest stud index or layer any reader accepts: far beyond any plate, small enough that
/// sums of indices and extents cannot overflow.
pub(crate) const MAX_INDEX: u32 = 1 << 20;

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

    /// The format `explicit` names, or else the one `path`'s extension implies.
    pub(super) fn resolve(explicit: Option<Format>, path: &Path) -> Result<Format, FormatError> {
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
