//! The workcell as a digital-twin [`Scene`]: both plates, the built and stored bricks, the robot's
//! base and arm drawn as simple links, and the brick in the tool.
//!
//! **Frames.** The workcell's poses are in the robot base frame; the twin draws in the build
//! plate's frame (origin at the minimum corner of stud cell (0, 0) on the plate's top face, x and
//! y along the stud indices, z up). [`TwinFrame`] maps one to the other: a base-frame point `p`
//! goes to `A⁻¹·p + (W/2·P + c, H/2·P + c, 0)`, where `A` is the build plate's frame
//! ([`PlatePose::frame`], its top-surface centre), `W × H` its size in studs, `P` the stud pitch and
//! `c` the authors' [`POSITION_OFFSET`] (their stud grid sits `c` off the plate's centre), so that
//! a brick's twin body is centred on [`PlatePose::brick_frame`]. The twin's plates are level and
//! axis-aligned, so the storage plate must be parallel to the build plate (turned less than
//! [`PARALLEL_TOLERANCE`], its top within [`LEVEL_TOLERANCE`] of the build plate's): its stud cell
//! (0, 0) then maps to the twin's [`Scene::storage`] origin.
//!
//! **The arm.** [`scene`] puts the arm into [`Scene::extras`] in a fixed order ([`ArmPart`]): a
//! box for the base, capsules between consecutive joint origins of
//! [`link_points`](crate::kinematics::link_points) up to the flange, the tool as a wide box below
//! the flange and a narrow finger down to its tip, and the held brick rigid with the tool (an
//! oriented box, with a capsule for each stud).

use glam::{DVec3, Mat3, Vec2, Vec3};
use lego::Plate;
use lego::catalogue::{STUD_DIAMETER, STUD_HEIGHT, STUD_PITCH};
use nalgebra::{IsometryMatrix3, Rotation3, Translation3, Vector3};
use rgbd::colour::srgb_to_linear_rgb;
use twin::geometry::{Capsule, OrientedBox, Shape};
use twin::scene::Baseplate;
use twin::{BrickInstance, Primitive, Scene};

use crate::dh::ToolFrame;
use crate::error::RobotError;
use crate::kinematics::{Joints, forward, link_points};
use crate::simulate::{Held, World};
use crate::workcell::{POSITION_OFFSET, PlatePose, Workcell};

/// How far the storage plate may be turned from the build plate for the twin to draw it, radians.
pub const PARALLEL_TOLERANCE: f64 = 0.01;

/// How far the storage plate's top may be above or below the build plate's, metres.
pub const LEVEL_TOLERANCE: f64 = 0.001;

/// The arm's colour (FANUC yellow), sRGB.
pub const ARM_RGB: [u8; 3] = [0xF2, 0xB7, 0x05];

/// The tool's colour (anodised dark grey), sRGB.
pub const TOOL_RGB: [u8; 3] = [0x3A, 0x3D, 0x42];

/// Height of the base housing above the robot's mounting frame, metres.
const BASE_HOUSING_HEIGHT: f64 = 0.12;

/// Half the side of the square base housing, metres.
const BASE_HOUSING_HALF: f32 = 0.1;

/// The radii of the links between consecutive [`link_points`] (base to J1 frame, shoulder, upper
/// arm, elbow, forearm, wrist to flange), metres.
const LINK_RADII: [f32; 6] = [0.07, 0.06, 0.045, 0.045, 0.035, 0.03];

/// Half the cross-section of the tool's body (along its x and y axes), metres.
const TOOL_BODY_HALF_SECTION: [f32; 2] = [0.014, 0.014];

/// Half the cross-section of the tool's finger, the part that presses a brick's edge, metres.
const TOOL_FINGER_HALF_SECTION: [f32; 2] = [0.004, 0.007];

/// The length of the tool's finger above its tip, metres.
const TOOL_FINGER_LENGTH: f32 = 0.035;

/// What each of the arm's [`Scene::extras`] is, in the order [`scene`] adds them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmPart {
    /// The base housing on the table.
    Base,
    /// A link between two joint origins.
    Link,
    /// The end-of-arm tool: its body below the flange, then its finger down to the tip.
    Tool,
    /// The brick in the tool.
    Held,
}

/// The arm at one moment: joint angles and the brick in the tool, if any.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arm {
    /// Joint angles, radians.
    pub q: Joints,
    /// The brick the tool holds.
    pub held: Option<Held>,
}

/// The map from the robot base frame to the twin's plate frame (see the module notes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwinFrame {
    to_twin: IsometryMatrix3<f64>,
}

impl TwinFrame {
    /// The map for the workcell's build plate.
    pub fn of(assembly: &PlatePose) -> TwinFrame {
        let corner = Vector3::new(
            f64::from(assembly.width) / 2.0 * STUD_PITCH + POSITION_OFFSET,
            f64::from(assembly.depth) / 2.0 * STUD_PITCH + POSITION_OFFSET,
            0.0,
        );
        TwinFrame {
            to_twin: Translation3::from(corner) * assembly.frame().inverse(),
        }
    }

    /// A base-frame point in the twin's frame.
    pub fn point(&self, p: &Vector3<f64>) -> DVec3 {
        let q = self.to_twin * nalgebra::Point3::from(*p);
        DVec3::new(q.x, q.y, q.z)
    }

    /// A base-frame rotation in the twin's frame.
    pub fn rotation(&self, r: &Rotation3<f64>) -> Mat3 {
        let m = (self.to_twin.rotation * r).into_inner();
        let column = |j: usize| Vec3::new(m[(0, j)] as f32, m[(1, j)] as f32, m[(2, j)] as f32);
        Mat3::from_cols(column(0), column(1), column(2))
    }

    /// The twin's origin for a plate parallel to the build plate: the minimum corner of its stud
    /// cell (0, 0); an error when the plate is turned or raised against the build plate.
    pub fn plate_origin(&self, plate: &PlatePose) -> Result<Vec2, RobotError> {
        let turn = self.to_twin.rotation * plate.frame().rotation;
        if turn.angle() > PARALLEL_TOLERANCE {
            return Err(RobotError::Picture {
                reason: format!(
                    "the storage plate is turned {:.1}° from the build plate; the twin draws both level and parallel",
                    turn.angle().to_degrees()
                ),
            });
        }
        let corner = plate.frame()
            * nalgebra::Point3::new(
                -f64::from(plate.width) / 2.0 * STUD_PITCH - POSITION_OFFSET,
                -f64::from(plate.depth) / 2.0 * STUD_PITCH - POSITION_OFFSET,
                0.0,
            );
        let at = self.point(&corner.coords);
        if at.z.abs() > LEVEL_TOLERANCE {
            return Err(RobotError::Picture {
                reason: format!(
                    "the storage plate's top is {:+.1} mm from the build plate's; the twin draws both at one height",
                    at.z * 1e3
                ),
            });
        }
        Ok(Vec2::new(at.x as f32, at.y as f32))
    }
}

/// The workcell with `world`'s bricks on both plates and, when given, the arm: built bricks get
/// ids `0..`, stored ones the ids after them.
pub fn scene(workcell: &Workcell, world: &World, arm: Option<&Arm>) -> Result<Scene, RobotError> {
    let frame = TwinFrame::of(&workcell.assembly);
    let plate = |p: &PlatePose| Plate {
        width: p.width,
        depth: p.depth,
    };
    let storage_origin = frame.plate_origin(&workcell.storage)?;
    let mut scene = Scene::empty(plate(&workcell.assembly));
    scene.storage = Some(Baseplate::dark_grey(
        plate(&workcell.storage),
        storage_origin,
    ));
    scene.bricks = world
        .built
        .iter()
        .map(|b| (b, Vec2::ZERO))
        .chain(world.stored.iter().map(|b| (b, storage_origin)))
        .enumerate()
        .map(|(i, (b, origin))| BrickInstance::placed_on(b, origin, i as u32))
        .collect();
    scene.extras = arm_parts(&frame, scene.table_height(), arm)
        .into_iter()
        .map(|(_, p)| p)
        .collect();
    Ok(scene)
}

/// The arm's primitives in the twin's frame with what each is: the base alone when `arm` is
/// `None`.
pub fn arm_parts(frame: &TwinFrame, table_z: f32, arm: Option<&Arm>) -> Vec<(ArmPart, Primitive)> {
    let arm_colour = srgb_to_linear_rgb(ARM_RGB);
    let tool_colour = srgb_to_linear_rgb(TOOL_RGB);
    let v = |p: DVec3| p.as_vec3();
    let base_top = v(frame.point(&Vector3::new(0.0, 0.0, BASE_HOUSING_HEIGHT)));
    let base_bottom = base_top.with_z(table_z);
    let mut parts = vec![(
        ArmPart::Base,
        Primitive {
            shape: Shape::Box(OrientedBox {
                centre: (base_top + base_bottom) / 2.0,
                rotation: frame.rotation(&Rotation3::identity()),
                half: Vec3::new(
                    BASE_HOUSING_HALF,
                    BASE_HOUSING_HALF,
                    (base_top.z - base_bottom.z) / 2.0,
                ),
            }),
            albedo: arm_colour,
        },
    )];
    let Some(arm) = arm else {
        return parts;
    };
    let points = link_points(&arm.q, ToolFrame::Tool);
    let flange = forward(&arm.q, ToolFrame::Flange).translation.vector;
    // The wrist centre (points[5] and [6]) to the flange replaces the DH tool row's segment.
    let mut joints: Vec<Vec3> = points[..6].iter().map(|p| v(frame.point(p))).collect();
    joints[0] = base_top;
    joints.push(v(frame.point(&flange)));
    for (pair, radius) in joints.windows(2).zip(LINK_RADII) {
        parts.push((
            ArmPart::Link,
            Primitive {
                shape: Shape::Capsule(Capsule {
                    a: pair[0],
                    b: pair[1],
                    radius,
                }),
                albedo: arm_colour,
            },
        ));
    }
    let tool = forward(&arm.q, ToolFrame::Tool);
    let tool_rotation = frame.rotation(&tool.rotation);
    let tip = v(frame.point(&tool.translation.vector));
    let top = *joints.last().expect("the flange");
    let up = (top - tip).normalize_or_zero();
    let finger_top = tip + up * TOOL_FINGER_LENGTH;
    for (from, to, [hx, hy]) in [
        (finger_top, top, TOOL_BODY_HALF_SECTION),
        (tip, finger_top, TOOL_FINGER_HALF_SECTION),
    ] {
        parts.push((
            ArmPart::Tool,
            Primitive {
                shape: Shape::Box(OrientedBox {
                    centre: (from + to) / 2.0,
                    rotation: tool_rotation,
                    half: Vec3::new(hx, hy, (to - from).length() / 2.0),
                }),
                albedo: tool_colour,
            },
        ));
    }
    if let Some(held) = &arm.held {
        parts.extend(held_brick(frame, held, &held.brick_frame(&tool)));
    }
    parts
}

/// The held brick at `brick` (its frame in the base frame): its body as an oriented box and each
/// stud as a capsule standing on its top, whose rounded end rises the stud's height above it.
fn held_brick(
    frame: &TwinFrame,
    held: &Held,
    brick: &IsometryMatrix3<f64>,
) -> Vec<(ArmPart, Primitive)> {
    let albedo = srgb_to_linear_rgb(held.colour.rgb());
    let at = |x: f64, y: f64, z: f64| {
        frame
            .point(&(brick * nalgebra::Point3::new(x, y, z)).coords)
            .as_vec3()
    };
    let [sx, sy, h] = held.kind.size_m();
    let mut parts = vec![(
        ArmPart::Held,
        Primitive {
            shape: Shape::Box(OrientedBox {
                centre: at(0.0, 0.0, -h / 2.0),
                rotation: frame.rotation(&brick.rotation),
                half: Vec3::new(sx as f32, sy as f32, h as f32) / 2.0,
            }),
            albedo,
        },
    )];
    let r = STUD_DIAMETER / 2.0;
    let (nx, ny) = (held.kind.short(), held.kind.long());
    for i in 0..nx {
        for j in 0..ny {
            let x = (f64::from(i) + 0.5 - f64::from(nx) / 2.0) * STUD_PITCH;
            let y = (f64::from(j) + 0.5 - f64::from(ny) / 2.0) * STUD_PITCH;
            parts.push((
                ArmPart::Held,
                Primitive {
                    shape: Shape::Capsule(Capsule {
                        a: at(x, y, -r),
                        b: at(x, y, STUD_HEIGHT - r),
                        radius: r as f32,
                    }),
                    albedo,
                },
            ));
        }
    }
    parts
}

/// The four corners of a plate's top face in the twin's frame (for framing a camera).
pub fn plate_corners(frame: &TwinFrame, plate: &PlatePose) -> [DVec3; 4] {
    let (hw, hd) = (
        f64::from(plate.width) / 2.0 * STUD_PITCH,
        f64::from(plate.depth) / 2.0 * STUD_PITCH,
    );
    [(-hw, -hd), (hw, -hd), (-hw, hd), (hw, hd)]
        .map(|(x, y)| frame.point(&(plate.frame() * nalgebra::Point3::new(x, y, 0.0)).coords))
}
