//! The workcell: the assembly and storage plates' poses in the robot base frame and the storage
//! slots, read from the authors' `env_setup.json` or from our own format (the same keys plus a
//! `colour` LDraw code and a `kind` per slot).
//!
//! Plate poses are the plate's top-surface centre (`x`, `y`, `z`, metres, optional `roll`,
//! `pitch`, `yaw` radians applied as yaw·pitch·roll) and its size in studs (`width` along x,
//! `height` along y). A brick at stud `(x, y)`, layer `z`, covering `ex × ey` studs has its
//! top-face centre at `((x + ex/2 − W/2)·P − c, (y + ey/2 − H/2)·P − c, z·h)` in the plate frame
//! (P the stud pitch, c = 0.2 mm, h the brick height), as the authors' `calc_brick_loc`.
//!
//! Slot names are `b{code}_{n}`. The paper's workcell writes the code as the brick size
//! (`b24_3`, the third 2x4); the authors' earlier files write their brick id (`b2_3`). A file
//! whose codes are all sizes (11, 12, 14, 16, 18, 22, 24, 26) is read as sizes, any other as ids;
//! a slot's `kind` key, when present, settles it.

use std::path::Path;

use lego::{Brick, BrickKind, Colour, Orientation};
use nalgebra::{IsometryMatrix3, Rotation3, Translation3, Vector3};
use serde_json::{Map, Value, json};

use crate::error::RobotError;

/// The length the authors subtract from stud positions (half the clearance of both sides), m.
pub const POSITION_OFFSET: f64 = 0.0002;

/// A plate's pose in the robot base frame and its size in studs.
#[derive(Clone, Debug, PartialEq)]
pub struct PlatePose {
    /// Top-surface centre, metres, robot base frame.
    pub centre: [f64; 3],
    /// Roll, pitch, yaw, radians.
    pub rpy: [f64; 3],
    /// Studs along the plate's x axis.
    pub width: u32,
    /// Studs along the plate's y axis (the authors' `height`).
    pub depth: u32,
}

impl PlatePose {
    /// The plate frame (origin at the top-surface centre) in the robot base frame.
    pub fn frame(&self) -> IsometryMatrix3<f64> {
        let [x, y, z] = self.centre;
        let [roll, pitch, yaw] = self.rpy;
        IsometryMatrix3::from_parts(
            Translation3::new(x, y, z),
            Rotation3::from_euler_angles(roll, pitch, yaw),
        )
    }

    /// The brick frame of a brick on this plate in the robot base frame: origin at the centre of
    /// its top face, x along its short side, y along its long side, z up.
    pub fn brick_frame(&self, brick: &Brick) -> IsometryMatrix3<f64> {
        let p = lego::catalogue::STUD_PITCH;
        let local = Vector3::new(
            (f64::from(brick.x) + f64::from(brick.extent_x()) / 2.0 - f64::from(self.width) / 2.0)
                * p
                - POSITION_OFFSET,
            (f64::from(brick.y) + f64::from(brick.extent_y()) / 2.0 - f64::from(self.depth) / 2.0)
                * p
                - POSITION_OFFSET,
            f64::from(brick.z) * lego::catalogue::BRICK_HEIGHT,
        );
        let yaw = match brick.ori {
            Orientation::AlongY => 0.0,
            Orientation::AlongX => std::f64::consts::FRAC_PI_2,
        };
        self.frame()
            * IsometryMatrix3::from_parts(
                Translation3::from(local),
                Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
            )
    }

    /// The stud placement nearest a brick frame (the inverse of [`PlatePose::brick_frame`]), with
    /// how far the frame is from it: `(x, y, z, ori, position error m, yaw error rad)`. `None` when
    /// the frame lies off the plate or below it.
    pub fn snap(&self, kind: BrickKind, frame: &IsometryMatrix3<f64>) -> Option<Snapped> {
        let local = self.frame().inverse() * frame;
        let p = lego::catalogue::STUD_PITCH;
        let x_axis = local.rotation.matrix().column(0).into_owned();
        let yaw = x_axis.y.atan2(x_axis.x);
        // Square bricks look the same turned; long bricks only every half turn.
        let quarter = (yaw / std::f64::consts::FRAC_PI_2).round();
        let ori = if kind.is_square() || (quarter as i64).rem_euclid(2) == 0 {
            Orientation::AlongY
        } else {
            Orientation::AlongX
        };
        let yaw_error = (yaw - quarter * std::f64::consts::FRAC_PI_2).abs();
        let probe = Brick::new(kind, Colour::Black, 0, 0, 1, ori);
        let t = local.translation.vector;
        let fx = (t.x + POSITION_OFFSET) / p + f64::from(self.width) / 2.0
            - f64::from(probe.extent_x()) / 2.0;
        let fy = (t.y + POSITION_OFFSET) / p + f64::from(self.depth) / 2.0
            - f64::from(probe.extent_y()) / 2.0;
        let fz = t.z / lego::catalogue::BRICK_HEIGHT;
        let (x, y, z) = (fx.round(), fy.round(), fz.round());
        if x < 0.0 || y < 0.0 || z < 1.0 {
            return None;
        }
        let brick = Brick::new(kind, Colour::Black, x as u32, y as u32, z as u32, ori);
        if brick.x_end() > self.width || brick.y_end() > self.depth {
            return None;
        }
        let error = (self.brick_frame(&brick).translation.vector - frame.translation.vector).norm();
        Some(Snapped {
            x: brick.x,
            y: brick.y,
            z: brick.z,
            ori,
            position_error: error,
            yaw_error,
        })
    }
}

/// A brick frame snapped to the stud grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapped {
    /// Stud index of the minimum corner along x.
    pub x: u32,
    /// Stud index of the minimum corner along y.
    pub y: u32,
    /// Layer.
    pub z: u32,
    /// Orientation.
    pub ori: Orientation,
    /// Distance from the frame to the grid placement, metres.
    pub position_error: f64,
    /// Angle from the frame to the grid placement, radians.
    pub yaw_error: f64,
}

/// One stored brick's place on the storage plate.
#[derive(Clone, Debug, PartialEq)]
pub struct Slot {
    /// The slot's name, `b{code}_{n}`.
    pub name: String,
    /// The brick type stored there.
    pub kind: BrickKind,
    /// Its colour; `None` for the authors' files, which name none (such a slot serves any colour).
    pub colour: Option<Colour>,
    /// Stud index of the minimum corner along x.
    pub x: u32,
    /// Stud index of the minimum corner along y.
    pub y: u32,
    /// Layer (stacked slots have z > 1).
    pub z: u32,
    /// Orientation.
    pub ori: Orientation,
}

impl Slot {
    /// The stored brick, with `colour` standing in when the slot names none.
    pub fn brick(&self, colour: Colour) -> Brick {
        Brick::new(
            self.kind,
            self.colour.unwrap_or(colour),
            self.x,
            self.y,
            self.z,
            self.ori,
        )
    }

    /// The copy number `n` of the name `b{code}_{n}`.
    pub fn seq(&self) -> Option<u32> {
        self.name.rsplit_once('_')?.1.parse().ok()
    }
}

/// The plates and the storage.
#[derive(Clone, Debug, PartialEq)]
pub struct Workcell {
    /// The plate the design is built on.
    pub assembly: PlatePose,
    /// The plate the bricks are stored on.
    pub storage: PlatePose,
    /// The stored bricks.
    pub slots: Vec<Slot>,
}

/// Brick sizes as two-digit slot codes (`b24_n`).
const SIZE_CODES: [(u32, BrickKind); 8] = [
    (11, BrickKind::B1x1),
    (12, BrickKind::B1x2),
    (14, BrickKind::B1x4),
    (16, BrickKind::B1x6),
    (18, BrickKind::B1x8),
    (22, BrickKind::B2x2),
    (24, BrickKind::B2x4),
    (26, BrickKind::B2x6),
];

/// The slot code for a size, as the paper's workcell writes it.
pub fn size_code(kind: BrickKind) -> u32 {
    kind.short() * 10 + kind.long()
}

impl Workcell {
    /// Reads a workcell file (either format).
    pub fn read_path(path: &Path) -> Result<Workcell, RobotError> {
        let text = std::fs::read_to_string(path).map_err(|error| RobotError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        Workcell::from_json_str(&text, &path.display().to_string())
    }

    /// Parses a workcell from JSON text; `source` names it in errors.
    pub fn from_json_str(text: &str, source: &str) -> Result<Workcell, RobotError> {
        let fail = |reason: String| RobotError::Parse {
            source_name: source.to_string(),
            reason,
        };
        let value: Value =
            serde_json::from_str(text).map_err(|e| fail(format!("not JSON: {e}")))?;
        let object = value
            .as_object()
            .ok_or_else(|| fail("expected a JSON object".into()))?;
        let plate = |key: &str| -> Result<PlatePose, RobotError> {
            let p = object
                .get(key)
                .and_then(Value::as_object)
                .ok_or_else(|| fail(format!("missing the \"{key}\" object")))?;
            let number = |k: &str, default: Option<f64>| {
                p.get(k)
                    .and_then(Value::as_f64)
                    .or(default)
                    .ok_or_else(|| fail(format!("\"{key}\": missing number \"{k}\"")))
            };
            let studs = |k: &str| {
                p.get(k)
                    .and_then(Value::as_u64)
                    .filter(|n| (1..=1000).contains(n))
                    .map(|n| n as u32)
                    .ok_or_else(|| fail(format!("\"{key}\": \"{k}\" must be a stud count")))
            };
            Ok(PlatePose {
                centre: [number("x", None)?, number("y", None)?, number("z", None)?],
                rpy: [
                    number("roll", Some(0.0))?,
                    number("pitch", Some(0.0))?,
                    number("yaw", Some(0.0))?,
                ],
                width: studs("width")?,
                depth: studs("height")?,
            })
        };
        let assembly = plate("assemble_plate")?;
        let storage = plate("storage_plate")?;

        let slot_entries: Vec<(&String, &Value)> =
            object.iter().filter(|(k, _)| k.starts_with('b')).collect();
        let code_of = |name: &str| -> Result<u32, RobotError> {
            name[1..]
                .split_once('_')
                .and_then(|(code, seq)| seq.parse::<u32>().ok().and(code.parse().ok()))
                .ok_or_else(|| fail(format!("slot \"{name}\": expected a name b{{code}}_{{n}}")))
        };
        let mut codes = Vec::with_capacity(slot_entries.len());
        for (name, _) in &slot_entries {
            codes.push(code_of(name)?);
        }
        let sizes = codes.iter().all(|c| SIZE_CODES.iter().any(|(s, _)| s == c));
        let mut slots = Vec::with_capacity(slot_entries.len());
        for ((name, value), code) in slot_entries.into_iter().zip(codes) {
            let entry = value
                .as_object()
                .ok_or_else(|| fail(format!("slot \"{name}\": expected an object")))?;
            let kind = match entry.get("kind").and_then(Value::as_str) {
                Some(k) => BrickKind::from_name(k)
                    .ok_or_else(|| fail(format!("slot \"{name}\": unknown kind {k:?}")))?,
                None if sizes => SIZE_CODES
                    .iter()
                    .find(|(s, _)| *s == code)
                    .map(|(_, k)| *k)
                    .expect("checked above"),
                None => BrickKind::from_authors_id(code)
                    .ok_or_else(|| fail(format!("slot \"{name}\": unknown brick id {code}")))?,
            };
            let int = |k: &str| {
                entry
                    .get(k)
                    .and_then(Value::as_u64)
                    .map(|n| n as u32)
                    .ok_or_else(|| fail(format!("slot \"{name}\": missing integer \"{k}\"")))
            };
            let ori = match entry.get("ori") {
                None => Orientation::AlongY,
                Some(v) => v
                    .as_u64()
                    .and_then(Orientation::from_ori)
                    .ok_or_else(|| fail(format!("slot \"{name}\": \"ori\" must be 0 or 1")))?,
            };
            let colour = match entry.get("colour") {
                None => None,
                Some(v) => Some(
                    v.as_u64()
                        .and_then(|c| Colour::from_ldraw_code(c as u32))
                        .ok_or_else(|| {
                            fail(format!(
                                "slot \"{name}\": \"colour\" is not a palette LDraw code"
                            ))
                        })?,
                ),
            };
            let slot = Slot {
                name: name.clone(),
                kind,
                colour,
                x: int("x")?,
                y: int("y")?,
                z: int("z")?,
                ori,
            };
            let brick = slot.brick(Colour::Black);
            if slot.z == 0 || brick.x_end() > storage.width || brick.y_end() > storage.depth {
                return Err(fail(format!("slot \"{name}\": off the storage plate")));
            }
            slots.push(slot);
        }
        Ok(Workcell {
            assembly,
            storage,
            slots,
        })
    }

    /// The workcell in our own format (the authors' keys plus `kind` and `colour` per slot).
    pub fn to_json(&self) -> String {
        let plate = |p: &PlatePose| {
            json!({
                "x": p.centre[0], "y": p.centre[1], "z": p.centre[2],
                "roll": p.rpy[0], "pitch": p.rpy[1], "yaw": p.rpy[2],
                "width": p.width, "height": p.depth,
            })
        };
        let mut object = Map::new();
        object.insert("assemble_plate".into(), plate(&self.assembly));
        object.insert("storage_plate".into(), plate(&self.storage));
        for slot in &self.slots {
            let mut entry = json!({
                "x": slot.x, "y": slot.y, "z": slot.z, "ori": slot.ori.ori(),
                "kind": slot.kind.name(),
            });
            if let Some(colour) = slot.colour {
                entry["colour"] = json!(colour.ldraw_code());
            }
            object.insert(slot.name.clone(), entry);
        }
        let mut text = serde_json::to_string_pretty(&Value::Object(object)).expect("plain JSON");
        text.push('\n');
        text
    }

    /// The stored bricks as bricks on the storage plate (slots without a colour shown black).
    pub fn stored_bricks(&self) -> Vec<Brick> {
        self.slots.iter().map(|s| s.brick(Colour::Black)).collect()
    }
}
