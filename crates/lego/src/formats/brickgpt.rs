//! BrickGPT's text format: one brick per line, `hxw (x,y,z)`.
//!
//! `h` is the brick's extent along x and `w` its extent along y (so `6x2` is a 2x6 lying along x),
//! `(x, y)` the stud cell of its minimum corner and `z` its layer counted from 0. Blank lines are
//! skipped and spaces around the numbers are allowed. A brick whose extents are equal (`2x2`,
//! `1x1`) reads with [`Orientation::AlongY`] (`ori = 0`), as the format cannot tell.
//!
//! The format holds the kind, position, layer and footprint of each brick, in order; it holds no
//! colour (bricks read with [`Colour::default`]), no orientation of square bricks and none of the
//! task keys of [`crate::StepMeta`].

use std::fmt::Write;

use super::error::{FormatError, Location};
use super::format::{MAX_INDEX, ReadOptions, WriteOptions};
use crate::{Brick, BrickKind, Colour, Orientation, Structure};

/// Reads BrickGPT text; `file` names it in errors.
pub fn read(text: &str, file: &str, options: &ReadOptions) -> Result<Structure, FormatError> {
    let mut bricks = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = raw.trim_start_matches('\u{feff}').trim();
        if line.is_empty() {
            continue;
        }
        let brick = read_line(line)
            .map_err(|message| FormatError::new(file, Location::Line(index + 1), message))?;
        bricks.push(brick);
    }
    Ok(Structure::new(options.plate, bricks))
}

/// Parses one non-blank line.
fn read_line(line: &str) -> Result<Brick, String> {
    let shape =
        || format!("expected a brick as 'hxw (x,y,z)', such as '2x4 (0,3,1)'; found '{line}'");
    let (size, rest) = line.split_once('(').ok_or_else(shape)?;
    let coordinates = rest.trim_end().strip_suffix(')').ok_or_else(shape)?;
    let (h, w) = size.trim().split_once(['x', 'X']).ok_or_else(shape)?;
    let (h, w) = (number(h, "h")?, number(w, "w")?);
    let kind = BrickKind::from_size(h, w)
        .ok_or_else(|| format!("no {h}x{w} brick in the catalogue ({})", catalogue()))?;
    let values: Vec<&str> = coordinates.split(',').collect();
    let [x, y, z] = values[..] else {
        return Err(shape());
    };
    let ori = if h <= w {
        Orientation::AlongY
    } else {
        Orientation::AlongX
    };
    Ok(Brick::new(
        kind,
        Colour::default(),
        number(x, "x")?,
        number(y, "y")?,
        number(z, "z")? + 1,
        ori,
    ))
}

/// A non-negative integer within reach of a plate.
fn number(field: &str, name: &str) -> Result<u32, String> {
    let field = field.trim();
    field
        .parse::<u32>()
        .ok()
        .filter(|&v| v < MAX_INDEX)
        .ok_or_else(|| {
            format!("{name} is '{field}'; it must be a whole number from 0 to {MAX_INDEX}")
        })
}

fn catalogue() -> String {
    BrickKind::ALL.map(BrickKind::name).join(", ")
}

/// Writes a structure as BrickGPT text, one `hxw (x,y,z)` line per brick, layers from 0.
pub fn write(structure: &Structure, _options: &WriteOptions) -> String {
    let mut out = String::new();
    for b in &structure.bricks {
        let _ = writeln!(
            out,
            "{}x{} ({},{},{})",
            b.extent_x(),
            b.extent_y(),
            b.x,
            b.y,
            b.z - 1
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(text: &str) -> Result<Structure, FormatError> {
        read(text, "s.txt", &ReadOptions::default())
    }

    #[test]
    fn reads_the_facts_example_and_writes_it_back() {
        let s = read_text("6x2 (0,1,2)\n\n  1x1 ( 3 , 4 , 0 )  \n2x2 (5,5,0)\n").unwrap();
        let b = &s.bricks[0];
        assert_eq!(
            (b.kind, b.x, b.y, b.z, b.ori),
            (BrickKind::B2x6, 0, 1, 3, Orientation::AlongX)
        );
        assert_eq!(b.kind.authors_id(), 3);
        assert_eq!((s.bricks[1].x, s.bricks[1].y, s.bricks[1].z), (3, 4, 1));
        assert_eq!(s.bricks[2].ori, Orientation::AlongY);
        let text = write(&s, &WriteOptions::default());
        assert_eq!(text, "6x2 (0,1,2)\n1x1 (3,4,0)\n2x2 (5,5,0)\n");
        assert_eq!(read_text(&text).unwrap(), s);
    }

    #[test]
    fn bad_lines_are_named() {
        let cases = [
            ("3x3 (0,0,0)", "no 3x3 brick in the catalogue"),
            ("2x4 (-1,0,0)", "x is '-1'"),
            ("2x4 (0,1.5,0)", "y is '1.5'"),
            ("2x4 (0,0)", "expected a brick as 'hxw (x,y,z)'"),
            ("2x4 0,0,0", "expected a brick as 'hxw (x,y,z)'"),
            ("2x4 (0,0,0", "expected a brick as 'hxw (x,y,z)'"),
            ("24 (0,0,0)", "expected a brick as 'hxw (x,y,z)'"),
            ("2xfour (0,0,0)", "w is 'four'"),
            ("2x4 (0,0,99999999999)", "z is '99999999999'"),
        ];
        for (line, expected) in cases {
            let err = read_text(&format!("1x2 (0,0,0)\n\n{line}\n")).unwrap_err();
            assert_eq!(err.location, Location::Line(3), "{err}");
            let text = err.to_string();
            assert!(text.starts_with("s.txt:3: "), "{text}");
            assert!(text.contains(expected), "{text} lacks {expected}");
        }
    }
}
