//! LDraw models: `.ldr` (read and write) and `.mpd` (read the first model; write a single-model
//! MPD), so that LeoCAD or LDView show a plan and BrickGPT's `.ldr` files read as plans.
//!
//! # Coordinates
//! 1 LDU = 0.4 mm: a stud is 20 LDU, a brick layer 24 LDU, and −Y is up. A brick part's origin is
//! the centre of its top face (its body runs to +Y) and a brick's long side lies along the part's
//! own X axis. Like BrickGPT, salfd puts the plate's stud-cell corner at the origin, plate x along
//! LDraw X and plate y along LDraw Z, and the top of the first layer at Y = 0, so a brick whose
//! footprint covers `extent_x × extent_y` studs from corner `(x, y)` in layer `z` (1-based) stands at
//!
//! `X = (x + extent_x / 2)·20`, `Y = −24·(z − 1)`, `Z = (y + extent_y / 2)·20`.
//!
//! Its rotation is a multiple of 90° about the vertical: the reader accepts any of the four and
//! tells the orientation from where the part's long axis points (LDraw X: [`Orientation::AlongX`],
//! LDraw Z: [`Orientation::AlongY`]; a 180° turn gives the same footprint). The writer uses the
//! identity for bricks along x and BrickGPT's 90° turn `0 0 1 0 1 0 -1 0 0` for bricks along y, so
//! even a square brick's `ori` survives a round trip.
//!
//! # What the reader accepts
//! - Type 1 lines whose part is a brick of the catalogue (`3001.dat`, any case, `.dat` optional),
//!   upright, turned by a multiple of 90° about −Y, on the stud grid at a layer from 1 up.
//! - Colours: a palette code; 16 (LDraw's "inherit from the parent") takes the colour of the
//!   submodel reference that places it, and at the top level reads as the default colour, since
//!   a plan has no parent to inherit from; a direct colour `0x2RRGGBB` reads as the nearest
//!   palette colour, as the task JSON's `[r, g, b]` does.
//! - Type 0 lines are comments or meta commands and are skipped, except `0 FILE` and `0 NOFILE`,
//!   which delimit MPD models. A file with `0 FILE` sections is a multi-part document: its first
//!   section is the plan, and a type 1 line of it that names another section places that
//!   submodel's bricks (its rotation and offset applied, nested up to 32 deep), so a LeoCAD model
//!   built from grouped submodels reads as one plan. Lines outside any section are not read.
//!   `0 STEP` needs no handling: the bricks' order is the order of their lines.
//! - Lines of types 2 to 5 draw raw geometry (lines, triangles, quads); no brick is drawn that way,
//!   so the reader refuses them rather than silently drop part of the model.
//!
//! Everything else — an unknown part, a tilted or mirrored rotation, an off-grid position (a
//! negative coordinate included: the plate's corner is the LDraw origin), an unknown colour, a
//! malformed line, a submodel that contains itself — is an error naming the file and line (and
//! the submodel, for a line inside one). The brick's `meta` (`brick_seq`, `press_side`, extra task
//! keys) has no place in LDraw and is not written; what LDraw keeps is kind, colour, position,
//! layer and orientation.

mod conventions;
mod read;

use std::fmt::Write;

pub use conventions::{INHERIT_COLOUR, LDU_PER_LAYER, LDU_PER_STUD};
pub use read::read;

use super::format::WriteOptions;
use crate::{Orientation, Structure};

/// The model name written into `0 Name:` and an MPD's `0 FILE` line.
const MODEL_NAME: &str = "plan.ldr";

/// The rotation matrix the writer uses for an orientation (row-major).
fn matrix(ori: Orientation) -> &'static str {
    match ori {
        Orientation::AlongX => "1 0 0 0 1 0 0 0 1",
        Orientation::AlongY => "0 0 1 0 1 0 -1 0 0",
    }
}

/// Writes a structure as an LDraw `.ldr` model: a header, then each brick as a type 1 line
/// followed by `0 STEP`, so a viewer steps through the plan brick by brick.
pub fn write(structure: &Structure, _options: &WriteOptions) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "0 salfd construction plan, {} bricks", structure.len());
    let _ = writeln!(out, "0 Name: {MODEL_NAME}");
    let _ = writeln!(out, "0 Author: salfd");
    for brick in &structure.bricks {
        let x = (2 * i64::from(brick.x) + i64::from(brick.extent_x())) * 10;
        let z = (2 * i64::from(brick.y) + i64::from(brick.extent_y())) * 10;
        let y = -24 * (i64::from(brick.z) - 1);
        let _ = writeln!(
            out,
            "1 {} {x} {y} {z} {} {}.dat",
            brick.colour.ldraw_code(),
            matrix(brick.ori),
            brick.kind.ldraw_part()
        );
        out.push_str("0 STEP\n");
    }
    out
}

/// Writes a structure as a single-model MPD: the `.ldr` model inside `0 FILE` … `0 NOFILE`.
pub fn write_mpd(structure: &Structure, options: &WriteOptions) -> String {
    format!(
        "0 FILE {MODEL_NAME}\n{}0 NOFILE\n",
        write(structure, options)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formats::error::{FormatError, Location};
    use crate::formats::format::ReadOptions;
    use crate::{Brick, BrickKind, Colour};

    fn read_text(text: &str) -> Result<Structure, FormatError> {
        read(text, "m.ldr", &ReadOptions::default())
    }

    fn one_line_error(line: &str) -> String {
        let err = read_text(&format!("0 a comment\n{line}\n")).unwrap_err();
        assert_eq!(err.location, Location::Line(2), "{err}");
        assert!(err.to_string().starts_with("m.ldr:2: "), "{err}");
        err.to_string()
    }

    #[test]
    fn reads_brickgpt_lines_in_both_orientations() {
        // BrickGPT's chair: `1x8 (7,12,6)` and `6x1 (1,19,6)`.
        let s = read_text(
            "1 115 150.0 -144 320.0 0 0 1 0 1 0 -1 0 0 3008.DAT\n0 STEP\n\
             1 115 80.0 -144 390.0 -1 0 0 0 1 0 0 0 -1 3009.DAT\n0 STEP\n",
        )
        .unwrap();
        let b = &s.bricks;
        assert_eq!(
            (b[0].kind, b[0].x, b[0].y, b[0].z, b[0].ori),
            (BrickKind::B1x8, 7, 12, 7, Orientation::AlongY)
        );
        assert_eq!(
            (b[1].kind, b[1].x, b[1].y, b[1].z, b[1].ori),
            (BrickKind::B1x6, 1, 19, 7, Orientation::AlongX)
        );
        assert_eq!(b[0].colour, Colour::MediumLime);
    }

    #[test]
    fn every_quarter_turn_reads_and_gives_the_same_footprint() {
        let turns = [
            ("1 0 0 0 1 0 0 0 1", Orientation::AlongX),
            ("0 0 1 0 1 0 -1 0 0", Orientation::AlongY),
            ("-1 0 0 0 1 0 0 0 -1", Orientation::AlongX),
            ("0 0 -1 0 1 0 1 0 0", Orientation::AlongY),
        ];
        for (m, ori) in turns {
            // A 2x4 from corner (2, 1): 4 x 2 studs along x, or 2 x 4 along y.
            let (x, z) = if ori == Orientation::AlongX {
                (80, 40)
            } else {
                (60, 60)
            };
            let s = read_text(&format!("1 4 {x} -24 {z} {m} 3001.dat")).unwrap();
            let b = &s.bricks[0];
            assert_eq!((b.x, b.y, b.z, b.ori), (2, 1, 2, ori), "{m}");
        }
    }

    #[test]
    fn writes_what_it_reads() {
        let mut bricks = Vec::new();
        for (i, kind) in BrickKind::ALL.into_iter().enumerate() {
            for ori in [Orientation::AlongX, Orientation::AlongY] {
                let colour = Colour::ALL[i % Colour::ALL.len()];
                bricks.push(Brick::new(kind, colour, i as u32, 3, 1 + i as u32, ori));
            }
        }
        let s = Structure::new(crate::Plate::STANDARD, bricks);
        let text = write(&s, &WriteOptions::default());
        assert_eq!(text.matches("0 STEP").count(), s.len());
        assert_eq!(read_text(&text).unwrap(), s);
        let mpd = write_mpd(&s, &WriteOptions::default());
        assert_eq!(read(&mpd, "m.mpd", &ReadOptions::default()).unwrap(), s);
    }

    #[test]
    fn mpd_reads_the_first_model_only() {
        let text = "0 FILE main.ldr\n1 16 10 0 10 0 0 1 0 1 0 -1 0 0 3005.dat\n0 NOFILE\n\
                    0 FILE other.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 nonsense.dat\n";
        let s = read(text, "m.mpd", &ReadOptions::default()).unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s.bricks[0].colour, Colour::default());
        let two = "0 FILE a.ldr\n1 4 10 0 10 1 0 0 0 1 0 0 0 1 3005.dat\n\
                   0 FILE b.ldr\n1 1 10 0 10 1 0 0 0 1 0 0 0 1 3005.dat\n";
        assert_eq!(read_text(two).unwrap().bricks[0].colour, Colour::Red);
    }

    #[test]
    fn comments_meta_commands_and_blank_lines_are_skipped() {
        let text = "\u{feff}0 Untitled\r\n0 Name: x.ldr\r\n\r\n0 BFC CERTIFY CCW\r\n0 ROTSTEP 0 0 0 REL\r\n\
                    1 0x2FF0000 10 0 10 1 0 0 0 1 0 0 0 1 3005.dat\r\n";
        let s = read_text(text).unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s.bricks[0].colour, Colour::Red);
    }

    #[test]
    fn unknown_part_is_named() {
        let e = one_line_error("1 4 10 0 10 1 0 0 0 1 0 0 0 1 3622.dat");
        assert!(e.contains("unknown part '3622.dat'"), "{e}");
    }

    #[test]
    fn rotation_not_a_quarter_turn_about_the_vertical_is_refused() {
        let c = std::f64::consts::FRAC_1_SQRT_2;
        let e = one_line_error(&format!("1 4 10 0 10 {c} 0 {c} 0 1 0 -{c} 0 {c} 3005.dat"));
        assert!(
            e.contains("by 45.0°") && e.contains("multiple of 90°"),
            "{e}"
        );
        let e = one_line_error("1 4 10 0 10 1 0 0 0 0 -1 0 1 0 3005.dat");
        assert!(e.contains("tilts or flips the brick"), "{e}");
        let e = one_line_error("1 4 10 0 10 1 0 0 0 -1 0 0 0 1 3005.dat");
        assert!(e.contains("tilts or flips the brick"), "{e}");
        let e = one_line_error("1 4 10 0 10 -1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(e.contains("mirrors"), "{e}");
    }

    #[test]
    fn off_grid_and_out_of_reach_positions_are_refused() {
        let e = one_line_error("1 4 15 0 10 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(
            e.contains("X = 15") && e.contains("off the stud grid"),
            "{e}"
        );
        let e = one_line_error("1 4 10 0 20 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(
            e.contains("Z = 20") && e.contains("off the stud grid"),
            "{e}"
        );
        let e = one_line_error("1 4 10 -12 10 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(
            e.contains("Y = -12") && e.contains("off the stud grid"),
            "{e}"
        );
        let e = one_line_error("1 4 10 24 10 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(e.contains("below or before the plate"), "{e}");
        let e = one_line_error("1 4 -10 0 10 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(e.contains("below or before the plate"), "{e}");
    }

    #[test]
    fn unknown_colours_and_malformed_lines_are_refused() {
        let e = one_line_error("1 3 10 0 10 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(e.contains("colour 3 is not in the palette"), "{e}");
        let e = one_line_error("1 red 10 0 10 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(e.contains("not an LDraw colour code"), "{e}");
        let e = one_line_error("1 4 10 0 10 1 0 0 0 1 0 0 0 3005.dat");
        assert!(e.contains("found 13 fields"), "{e}");
        let e = one_line_error("1 4 10 0 ten 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(e.contains("'ten' is not a number"), "{e}");
        let e = one_line_error("1 4 10 0 NaN 1 0 0 0 1 0 0 0 1 3005.dat");
        assert!(e.contains("'NaN' is not a number"), "{e}");
        let e = one_line_error("3 4 0 0 0 1 0 0 0 0 1");
        assert!(e.contains("line type 3 draws raw geometry"), "{e}");
        let e = one_line_error("brick 3001");
        assert!(e.contains("not an LDraw line type"), "{e}");
    }
}
