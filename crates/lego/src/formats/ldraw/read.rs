//! The LDraw reader: splits an MPD into its models, walks the first one (placing the bricks of
//! any submodel it references), and turns each brick reference into a placed [`Brick`].

use super::conventions::{INHERIT_COLOUR, LDU_PER_LAYER, LDU_PER_STUD};
use crate::formats::error::{FormatError, Location};
use crate::formats::format::{MAX_INDEX, ReadOptions};
use crate::{Brick, BrickKind, Colour, Orientation, Structure};

/// How far (in studs or layers, and in matrix entries) a value may lie from the grid.
const TOLERANCE: f64 = 1e-3;
/// The deepest nesting of submodels the reader follows.
const MAX_NESTING: usize = 32;
/// The most type 1 lines a walk may visit (a submodel placed many times counts each time), so
/// that nested submodels cannot multiply into an endless walk.
const MAX_REFERENCES: usize = 1 << 18;

/// One model of the file: an MPD `0 FILE` section, or the whole of a plain `.ldr`.
struct Model<'a> {
    /// The section's name, lower case (LDraw names are case-insensitive); empty for a plain file.
    name: String,
    /// The model's lines that are not comments or meta commands: (line number, fields).
    lines: Vec<(usize, Vec<&'a str>)>,
}

/// The placement of a part or submodel: LDraw's rotation (row-major) and translation.
#[derive(Clone, Copy, Debug)]
struct Placement {
    rotation: [[f64; 3]; 3],
    offset: [f64; 3],
}

impl Placement {
    const IDENTITY: Placement = Placement {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        offset: [0.0; 3],
    };

    /// `local` placed inside a model that is itself placed by `self`.
    fn then(&self, local: &Placement) -> Placement {
        let r = &self.rotation;
        let rotation = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| r[i][k] * local.rotation[k][j]).sum())
        });
        let offset = std::array::from_fn(|i| {
            self.offset[i] + (0..3).map(|k| r[i][k] * local.offset[k]).sum::<f64>()
        });
        Placement { rotation, offset }
    }
}

/// A parsed type 1 line.
struct Reference {
    /// `None` for colour 16, "inherit the parent's colour".
    colour: Option<Colour>,
    placement: Placement,
    part: String,
}

/// Reads an LDraw `.ldr` or `.mpd` text (the first model of an MPD); `file` names it in errors.
pub fn read(text: &str, file: &str, options: &ReadOptions) -> Result<Structure, FormatError> {
    let models = split_models(text);
    let mut bricks = Vec::new();
    if !models.is_empty() {
        let mut walk = Walk {
            file,
            models: &models,
            bricks: &mut bricks,
            chain: vec![0],
            references: 0,
        };
        walk.model(0, &Placement::IDENTITY, Colour::default())?;
    }
    Ok(Structure::new(options.plate, bricks))
}

/// The file's models in order: its `0 FILE` sections, or the whole file when it has none.
/// Lines outside any section (after `0 NOFILE`) belong to no model.
fn split_models(text: &str) -> Vec<Model<'_>> {
    let mut models = Vec::new();
    let mut current = Some(Model {
        name: String::new(),
        lines: Vec::new(),
    });
    let mut sectioned = false;
    for (index, raw) in text.lines().enumerate() {
        let fields: Vec<&str> = raw
            .trim_start_matches('\u{feff}')
            .split_whitespace()
            .collect();
        match fields.as_slice() {
            [] => {}
            ["0", meta, name @ ..] if meta.eq_ignore_ascii_case("FILE") => {
                if sectioned {
                    models.extend(current.take());
                }
                sectioned = true;
                current = Some(Model {
                    name: name.join(" ").to_ascii_lowercase(),
                    lines: Vec::new(),
                });
            }
            ["0", meta, ..] if meta.eq_ignore_ascii_case("NOFILE") => {
                models.extend(current.take());
            }
            ["0", ..] => {}
            _ => {
                if let Some(model) = current.as_mut() {
                    model.lines.push((index + 1, fields));
                }
            }
        }
    }
    models.extend(current);
    models
}

/// The walk through the first model and the submodels it references.
struct Walk<'a, 'b> {
    file: &'a str,
    models: &'a [Model<'b>],
    bricks: &'a mut Vec<Brick>,
    /// The models being walked, outermost first (to refuse a model that references itself).
    chain: Vec<usize>,
    /// Type 1 lines visited so far.
    references: usize,
}

impl Walk<'_, '_> {
    /// Places the bricks of model `index`, itself placed by `parent` with colour `inherited`.
    fn model(
        &mut self,
        index: usize,
        parent: &Placement,
        inherited: Colour,
    ) -> Result<(), FormatError> {
        let models = self.models;
        for (line_no, fields) in &models[index].lines {
            let error = |message: String| {
                let within = if index == 0 {
                    String::new()
                } else {
                    format!(" (in submodel '{}')", models[index].name)
                };
                FormatError::new(self.file, Location::Line(*line_no), message + &within)
            };
            match fields[0] {
                "1" => {
                    self.references += 1;
                    if self.references > MAX_REFERENCES {
                        return Err(error(format!(
                            "the model and its submodels place more than {MAX_REFERENCES} parts"
                        )));
                    }
                    let reference = read_reference(&fields[1..]).map_err(error)?;
                    let colour = reference.colour.unwrap_or(inherited);
                    let placement = parent.then(&reference.placement);
                    if let Some(kind) = BrickKind::from_ldraw_part(&reference.part) {
                        let brick = place_brick(kind, colour, &placement).map_err(error)?;
                        self.bricks.push(brick);
                    } else if let Some(sub) = self.submodel(&reference.part) {
                        if self.chain.contains(&sub) {
                            return Err(error(format!(
                                "submodel '{}' contains itself",
                                reference.part
                            )));
                        }
                        if self.chain.len() > MAX_NESTING {
                            return Err(error(format!(
                                "submodels nest more than {MAX_NESTING} deep"
                            )));
                        }
                        self.chain.push(sub);
                        self.model(sub, &placement, colour)?;
                        self.chain.pop();
                    } else {
                        return Err(error(format!(
                            "unknown part '{}'; salfd knows {}",
                            reference.part,
                            BrickKind::ALL
                                .map(|k| format!("{}.dat ({k})", k.ldraw_part()))
                                .join(", ")
                        )));
                    }
                }
                kind @ ("2" | "3" | "4" | "5") => {
                    return Err(error(format!(
                        "line type {kind} draws raw geometry; a plan holds only bricks (type 1 \
                         lines)"
                    )));
                }
                other => {
                    return Err(error(format!(
                        "'{other}' is not an LDraw line type (0 to 5)"
                    )));
                }
            }
        }
        Ok(())
    }

    /// The model of this file named `part` (case-insensitive).
    fn submodel(&self, part: &str) -> Option<usize> {
        let name = part.to_ascii_lowercase();
        self.models.iter().position(|m| m.name == name)
    }
}

/// Parses the fields of a type 1 line after the `1`.
fn read_reference(fields: &[&str]) -> Result<Reference, String> {
    if fields.len() < 14 {
        return Err(format!(
            "a type 1 line needs a colour, 3 coordinates, 9 matrix entries and a part; found {} \
             fields after the 1",
            fields.len()
        ));
    }
    let colour = read_colour(fields[0])?;
    let mut numbers = [0.0; 12];
    for (value, field) in numbers.iter_mut().zip(&fields[1..13]) {
        *value = field
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{field}' is not a number"))?;
    }
    let [x, y, z, a, b, c, d, e, f, g, h, i] = numbers;
    Ok(Reference {
        colour,
        placement: Placement {
            rotation: [[a, b, c], [d, e, f], [g, h, i]],
            offset: [x, y, z],
        },
        part: fields[13..].join(" "),
    })
}

/// A colour field: a palette code, 16 (inherit: `None`), or a direct colour `0x2RRGGBB`.
fn read_colour(field: &str) -> Result<Option<Colour>, String> {
    if let Some(hex) = field
        .strip_prefix("0x2")
        .or_else(|| field.strip_prefix("0X2"))
        .filter(|hex| hex.len() == 6)
        && let Ok(rgb) = u32::from_str_radix(hex, 16)
    {
        let [_, r, g, b] = rgb.to_be_bytes();
        return Ok(Some(Colour::nearest([r, g, b])));
    }
    let code: u32 = field
        .parse()
        .map_err(|_| format!("colour '{field}' is not an LDraw colour code"))?;
    if code == INHERIT_COLOUR {
        return Ok(None);
    }
    Colour::from_ldraw_code(code).map(Some).ok_or_else(|| {
        format!(
            "colour {code} is not in the palette ({}; 16 reads as {})",
            Colour::ALL
                .map(|c| format!("{} {c}", c.ldraw_code()))
                .join(", "),
            Colour::default()
        )
    })
}

/// The brick a part placed at `placement` (in the file's own frame) makes on the plate.
fn place_brick(kind: BrickKind, colour: Colour, placement: &Placement) -> Result<Brick, String> {
    let ori = read_orientation(&placement.rotation)?;
    let mut brick = Brick::new(kind, colour, 0, 0, 1, ori);
    let [px, py, pz] = placement.offset;
    let corner = |centre: f64, extent: u32, axis: &str| {
        let studs = centre / LDU_PER_STUD - f64::from(extent) / 2.0;
        grid_index(studs).map_err(|problem| {
            format!(
                "{axis} = {centre} puts the brick's corner at stud {studs} along {}: {problem} \
                 ({axis} = (corner + extent / 2)·20 LDU)",
                if axis == "X" { "x" } else { "y" }
            )
        })
    };
    brick.x = corner(px, brick.extent_x(), "X")?;
    brick.y = corner(pz, brick.extent_y(), "Z")?;
    let layer = -py / LDU_PER_LAYER;
    brick.z = 1 + grid_index(layer).map_err(|problem| {
        format!(
            "Y = {py} puts the brick at layer {} counted from 1: {problem} (Y = −24·(layer − 1) \
             LDU, −Y up)",
            layer + 1.0
        )
    })?;
    Ok(brick)
}

/// A whole, non-negative grid index within reach of a plate.
fn grid_index(value: f64) -> Result<u32, &'static str> {
    let rounded = value.round();
    if (value - rounded).abs() > TOLERANCE {
        Err("off the stud grid")
    } else if rounded < 0.0 {
        Err("below or before the plate")
    } else if rounded >= f64::from(MAX_INDEX) {
        Err("far beyond any plate")
    } else {
        Ok(rounded as u32)
    }
}

/// The orientation a rotation gives a brick, when it turns the part by a multiple of 90° about
/// the vertical.
fn read_orientation(m: &[[f64; 3]; 3]) -> Result<Orientation, String> {
    let near = |v: f64, target: f64| (v - target).abs() <= TOLERANCE;
    let written = m
        .as_flattened()
        .iter()
        .map(f64::to_string)
        .collect::<Vec<_>>()
        .join(" ");
    let upright = near(m[0][1], 0.0)
        && near(m[1][0], 0.0)
        && near(m[1][1], 1.0)
        && near(m[1][2], 0.0)
        && near(m[2][1], 0.0);
    if !upright {
        return Err(format!(
            "rotation {written} tilts or flips the brick; salfd takes only turns about the \
             vertical (−Y) axis by a multiple of 90°"
        ));
    }
    // A turn by θ about Y: a = i = cos θ, c = −g = sin θ.
    let (cos, sin) = (m[0][0], m[0][2]);
    if !(near(m[2][2], cos) && near(m[2][0], -sin)) {
        return Err(format!(
            "rotation {written} mirrors or distorts the brick; salfd takes only turns about the \
             vertical (−Y) axis by a multiple of 90°"
        ));
    }
    let quarter = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
        .into_iter()
        .position(|(c, s)| near(cos, c) && near(sin, s))
        .ok_or_else(|| {
            format!(
                "rotation {written} turns the brick by {:.1}° about the vertical; it must be a \
                 multiple of 90°",
                sin.atan2(cos).to_degrees()
            )
        })?;
    // The part's long axis (its own X) ends up along LDraw X for 0° and 180°, along Z otherwise.
    Ok(if quarter % 2 == 0 {
        Orientation::AlongX
    } else {
        Orientation::AlongY
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_mpd(text: &str) -> Result<Structure, FormatError> {
        read(text, "m.mpd", &ReadOptions::default())
    }

    /// A red 2x4 along x with its corner at the submodel's origin.
    const WALL: &str = "0 FILE wall.ldr\n1 16 40 0 20 1 0 0 0 1 0 0 0 1 3001.dat\n0 NOFILE\n";

    #[test]
    fn submodels_are_placed_turned_and_coloured_by_their_reference() {
        let text = format!(
            "0 FILE main.ldr\n\
             1 4 0 0 0 1 0 0 0 1 0 0 0 1 wall.ldr\n\
             1 1 100 -24 100 0 0 1 0 1 0 -1 0 0 WALL.LDR\n\
             1 16 0 -48 0 1 0 0 0 1 0 0 0 1 wall.ldr\n\
             0 NOFILE\n{WALL}"
        );
        let s = read_mpd(&text).unwrap();
        let got: Vec<_> = s
            .bricks
            .iter()
            .map(|b| (b.colour, b.x, b.y, b.z, b.ori))
            .collect();
        assert_eq!(
            got,
            vec![
                (Colour::Red, 0, 0, 1, Orientation::AlongX),
                (Colour::Blue, 5, 1, 2, Orientation::AlongY),
                (Colour::default(), 0, 0, 3, Orientation::AlongX),
            ]
        );
    }

    #[test]
    fn a_submodel_placed_off_the_grid_names_its_line_and_itself() {
        let text = format!("0 FILE main.ldr\n1 4 10 0 0 1 0 0 0 1 0 0 0 1 wall.ldr\n{WALL}");
        let err = read_mpd(&text).unwrap_err();
        assert_eq!(err.location, Location::Line(4), "{err}");
        let text = err.to_string();
        assert!(
            text.contains("off the stud grid") && text.contains("(in submodel 'wall.ldr')"),
            "{text}"
        );
    }

    #[test]
    fn a_model_that_contains_itself_is_refused() {
        let text = "0 FILE a.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 b.ldr\n\
                    0 FILE b.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 a.ldr\n";
        let err = read_mpd(text).unwrap_err();
        assert_eq!(err.location, Location::Line(4), "{err}");
        assert!(
            err.to_string().contains("submodel 'a.ldr' contains itself"),
            "{err}"
        );
    }

    #[test]
    fn submodels_that_multiply_without_end_are_refused() {
        let mut text = String::new();
        for level in 0..15 {
            text += &format!("0 FILE m{level}.ldr\n");
            for _ in 0..3 {
                text += &format!("1 4 0 0 0 1 0 0 0 1 0 0 0 1 m{}.ldr\n", level + 1);
            }
        }
        text += "0 FILE m15.ldr\n";
        let err = read_mpd(&text).unwrap_err();
        assert!(
            err.to_string().contains("place more than 262144 parts"),
            "{err}"
        );
        let mut deep = String::new();
        for level in 0..40 {
            deep += &format!(
                "0 FILE m{level}.ldr\n1 4 0 0 0 1 0 0 0 1 0 0 0 1 m{}.ldr\n",
                level + 1
            );
        }
        let err = read_mpd(&deep).unwrap_err();
        assert!(err.to_string().contains("nest more than 32 deep"), "{err}");
    }

    #[test]
    fn lines_outside_any_model_are_not_read() {
        let text = "1 4 0 0 0 1 0 0 0 1 0 0 0 1 junk.dat\n\
                    0 FILE main.ldr\n1 4 10 0 10 1 0 0 0 1 0 0 0 1 3005.dat\n0 NOFILE\n\
                    2 24 0 0 0 1 1 1\n";
        assert_eq!(read_mpd(text).unwrap().len(), 1);
    }
}
