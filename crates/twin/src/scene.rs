//! What the camera sees: the baseplate on a table, the bricks (with studs and their side
//! clearance), the hand and any extra shapes, under a light.

use glam::{Vec2, Vec3};
use lego::catalogue::{BRICK_HEIGHT, SIDE_CLEARANCE, STUD_PITCH};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};

use crate::geometry::{Aabb, Hit, Ray, Shape, StudGrid};
use crate::world::TableTexture;
use rgbd::colour::srgb_to_linear_rgb;

/// Baseplate thickness below its top face, metres.
pub const BASEPLATE_THICKNESS: f32 = 0.0032;

/// What a pixel shows, as stored in a render's surface buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Surface {
    /// No surface: the ray left the scene.
    Nothing,
    /// The table under the plate.
    Table,
    /// The build plate (its top, studs or sides).
    Plate,
    /// The storage plate.
    Storage,
    /// The brick with this id ([`BrickInstance::id`]: its step index in the plan).
    Brick(u32),
    /// The person's hand or forearm.
    Hand,
    /// The extra shape with this index in [`Scene::extras`].
    Extra(u32),
}

const BRICK_BASE: u32 = 16;
const EXTRA_BASE: u32 = 1 << 30;

impl Surface {
    /// The compact code stored per pixel.
    pub const fn code(self) -> u32 {
        match self {
            Surface::Nothing => 0,
            Surface::Table => 1,
            Surface::Plate => 2,
            Surface::Hand => 3,
            Surface::Storage => 4,
            Surface::Brick(i) => BRICK_BASE + i,
            Surface::Extra(i) => EXTRA_BASE + i,
        }
    }

    /// The surface for a stored code.
    pub const fn from_code(code: u32) -> Surface {
        match code {
            0 => Surface::Nothing,
            1 => Surface::Table,
            2 => Surface::Plate,
            3 => Surface::Hand,
            4 => Surface::Storage,
            c if c >= EXTRA_BASE => Surface::Extra(c - EXTRA_BASE),
            c if c >= BRICK_BASE => Surface::Brick(c - BRICK_BASE),
            _ => Surface::Nothing,
        }
    }
}

/// A brick in the scene: an axis-aligned body with studs on every top cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrickInstance {
    /// The brick type.
    pub kind: BrickKind,
    /// Which way its long side runs.
    pub ori: Orientation,
    /// The body (studs excluded), plate frame, metres.
    pub body: Aabb,
    /// Linear albedo; set it to override the palette colour (e.g. for a heat-map render).
    pub albedo: Vec3,
    /// The id the surface buffer reports for it (the step index in the plan).
    pub id: u32,
}

impl BrickInstance {
    /// The brick placed on the build plate as the plan says.
    pub fn placed(brick: &Brick, id: u32) -> BrickInstance {
        BrickInstance::placed_on(brick, Vec2::ZERO, id)
    }

    /// The brick placed on a plate whose cell (0, 0) has its minimum corner at `origin` (e.g.
    /// a [`Baseplate::origin`]), with the brick's stud position and layer.
    pub fn placed_on(brick: &Brick, origin: Vec2, id: u32) -> BrickInstance {
        let corner = Vec3::new(
            origin.x + (f64::from(brick.x) * STUD_PITCH) as f32,
            origin.y + (f64::from(brick.y) * STUD_PITCH) as f32,
            (f64::from(brick.z.saturating_sub(1)) * BRICK_HEIGHT) as f32,
        );
        BrickInstance::at_cell_corner(brick.kind, brick.ori, brick.colour, corner, id)
    }

    /// A brick whose stud cell (0, 0) has its minimum corner at `corner` (the bottom of the
    /// body), anywhere in space: a brick in the hand.
    pub fn at_cell_corner(
        kind: BrickKind,
        ori: Orientation,
        colour: Colour,
        corner: Vec3,
        id: u32,
    ) -> BrickInstance {
        let (nx, ny) = match ori {
            Orientation::AlongY => (kind.short(), kind.long()),
            Orientation::AlongX => (kind.long(), kind.short()),
        };
        let gap = SIDE_CLEARANCE as f32;
        let pitch = STUD_PITCH as f32;
        let size = Vec3::new(nx as f32 * pitch, ny as f32 * pitch, BRICK_HEIGHT as f32);
        BrickInstance {
            kind,
            ori,
            body: Aabb::new(
                corner + Vec3::new(gap, gap, 0.0),
                corner + size - Vec3::new(gap, gap, 0.0),
            ),
            albedo: srgb_to_linear_rgb(colour.rgb()),
            id,
        }
    }

    /// Replaces the colour by an sRGB value.
    pub fn set_colour(&mut self, rgb: [u8; 3]) {
        self.albedo = srgb_to_linear_rgb(rgb);
    }

    /// The studs on its top.
    pub fn studs(&self) -> StudGrid {
        let gap = SIDE_CLEARANCE as f32;
        let pitch = STUD_PITCH as f32;
        let extent = self.body.max - self.body.min + 2.0 * gap;
        StudGrid {
            origin: Vec2::new(self.body.min.x - gap, self.body.min.y - gap),
            cells: [
                (extent.x / pitch).round() as u32,
                (extent.y / pitch).round() as u32,
            ],
            base: self.body.max.z,
        }
    }

    /// The box holding body and studs.
    pub fn bounds(&self) -> Aabb {
        self.body.union(self.studs().bounds())
    }

    /// The nearest hit on body or studs.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        self.intersect_with_studs(&self.studs(), ray, t_max)
    }

    /// The nearest hit on body or studs, given the brick's [`BrickInstance::studs`] (which
    /// renderers compute once per frame).
    #[inline]
    pub fn intersect_with_studs(&self, studs: &StudGrid, ray: &Ray, t_max: f32) -> Option<Hit> {
        let body = self.body.intersect(ray, t_max);
        let limit = body.map_or(t_max, |h| h.t);
        Hit::nearer(body, studs.intersect(ray, limit))
    }
}

/// A free shape with a colour: a part of the hand, or an extra primitive such as a robot link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    /// The geometry.
    pub shape: Shape,
    /// Linear albedo.
    pub albedo: Vec3,
}

/// A baseplate: studs on every cell, top face at z = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Baseplate {
    /// Its size in studs.
    pub plate: Plate,
    /// The minimum corner (x, y) of its cell (0, 0) in the plate frame: zero for the build plate.
    pub origin: Vec2,
    /// Linear albedo.
    pub albedo: Vec3,
}

impl Baseplate {
    /// A dark bluish grey baseplate of the given size with its cell (0, 0) at `origin`.
    pub fn dark_grey(plate: Plate, origin: Vec2) -> Baseplate {
        Baseplate {
            plate,
            origin,
            albedo: srgb_to_linear_rgb(Colour::DarkBluishGrey.rgb()),
        }
    }

    /// The plate body below the top face.
    pub fn body(&self) -> Aabb {
        let pitch = STUD_PITCH as f32;
        let size = Vec2::new(self.plate.width as f32, self.plate.depth as f32) * pitch;
        Aabb::new(
            self.origin.extend(-BASEPLATE_THICKNESS),
            (self.origin + size).extend(0.0),
        )
    }

    /// The studs on its top.
    pub fn studs(&self) -> StudGrid {
        StudGrid {
            origin: self.origin,
            cells: [self.plate.width, self.plate.depth],
            base: 0.0,
        }
    }
}

/// A directional light that casts no shadow (a room's second or third lamp).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FillLight {
    /// Unit vector towards the light.
    pub direction: Vec3,
    /// Irradiance per channel (linear) on a surface facing it; zero is off.
    pub irradiance: Vec3,
}

impl FillLight {
    /// No light.
    pub const OFF: FillLight = FillLight {
        direction: Vec3::Z,
        irradiance: Vec3::ZERO,
    };

    /// Whether it lights anything.
    pub fn is_on(&self) -> bool {
        self.irradiance != Vec3::ZERO
    }
}

/// The light: ambient plus one directional source that casts shadows, and up to two fills.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// Ambient irradiance (fraction of white).
    pub ambient: f32,
    /// Irradiance of the directional light on a surface facing it.
    pub sun: f32,
    /// Unit vector towards the directional light.
    pub sun_direction: Vec3,
    /// Colour of the light (linear multipliers per channel; white is 1, 1, 1).
    pub tint: Vec3,
    /// Whether the directional light casts shadows.
    pub shadows: bool,
    /// Further lights that cast no shadow.
    pub fills: [FillLight; 2],
}

impl Lighting {
    /// The twin's nominal light: a face looking straight up, unshadowed, receives exactly
    /// irradiance 1, so it shows its albedo (a brick top shows its palette colour).
    pub fn nominal() -> Lighting {
        let sun_direction = Vec3::new(-0.35, -0.25, 1.0).normalize();
        let ambient = 0.4;
        Lighting {
            ambient,
            sun: (1.0 - ambient) / sun_direction.z,
            sun_direction,
            tint: Vec3::ONE,
            shadows: true,
            fills: [FillLight::OFF; 2],
        }
    }
}

/// The table's pattern: its albedo times a factor that varies over the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TablePattern {
    /// The kind of pattern.
    pub texture: TableTexture,
    /// How far the grain or weave swings the albedo, relative.
    pub contrast: f32,
    /// Period of the grain or weave, metres.
    pub period_m: f32,
    /// How far slow blotches swing the albedo, relative.
    pub blotch: f32,
    /// Phases of the pattern's waves, radians.
    pub phase: [f32; 4],
}

impl TablePattern {
    /// One colour.
    pub const PLAIN: TablePattern = TablePattern {
        texture: TableTexture::Plain,
        contrast: 0.0,
        period_m: 0.01,
        blotch: 0.0,
        phase: [0.0; 4],
    };

    /// Whether the table is one colour.
    pub fn is_plain(&self) -> bool {
        self.blotch == 0.0 && (self.texture == TableTexture::Plain || self.contrast == 0.0)
    }

    /// The albedo factor at table point `(x, y)`, metres.
    pub fn factor(&self, x: f32, y: f32) -> f32 {
        use std::f32::consts::TAU;
        let k = TAU / self.period_m;
        let [a, b, c, d] = self.phase;
        let pattern = match self.texture {
            TableTexture::Plain => 0.0,
            // Bands along x whose position wavers slowly with x and y.
            TableTexture::Wood => {
                let waver = 0.35 * (x * 9.0 + a).sin() + 0.2 * (x * 23.0 + b).sin();
                0.7 * ((y + waver * self.period_m * 3.0) * k).sin()
                    + 0.3 * ((y * 2.7 + x * 0.3) * k + c).sin()
            }
            // A fine weave: threads along x and y.
            TableTexture::Cloth => 0.5 * ((x * k + a).sin() + (y * k + b).sin()),
        };
        let slow = (x * 11.0 + c).sin() * (y * 7.0 + d).sin();
        (1.0 + self.contrast * pattern + self.blotch * slow).max(0.0)
    }
}

/// Everything the renderer draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The build plate, if any (its origin is the plate frame's).
    pub baseplate: Option<Baseplate>,
    /// The storage plate the robot picks from, if drawn (reported as [`Surface::Storage`]).
    pub storage: Option<Baseplate>,
    /// The table's linear albedo (an infinite plane under the plate).
    pub table_albedo: Vec3,
    /// The table's pattern.
    pub table_pattern: TablePattern,
    /// Strength of the key light's glossy highlight on bricks (0: matte).
    pub brick_gloss: f32,
    /// Linear colour of the background where rays leave the scene.
    pub background: Vec3,
    /// The bricks.
    pub bricks: Vec<BrickInstance>,
    /// The hand and forearm (reported as [`Surface::Hand`]).
    pub hand: Vec<Primitive>,
    /// Extra shapes (reported as [`Surface::Extra`] with their index), e.g. robot links.
    pub extras: Vec<Primitive>,
    /// The light.
    pub lighting: Lighting,
}

impl Scene {
    /// An empty dark grey baseplate of the given size on a light table, under nominal light.
    pub fn empty(plate: Plate) -> Scene {
        Scene {
            baseplate: Some(Baseplate::dark_grey(plate, Vec2::ZERO)),
            storage: None,
            table_albedo: srgb_to_linear_rgb([0xC8, 0xB4, 0x96]),
            table_pattern: TablePattern::PLAIN,
            brick_gloss: 0.0,
            background: srgb_to_linear_rgb([0x50, 0x50, 0x50]),
            bricks: Vec::new(),
            hand: Vec::new(),
            extras: Vec::new(),
            lighting: Lighting::nominal(),
        }
    }

    /// The structure's bricks on its plate; brick `i` gets id `i`.
    pub fn of_structure(structure: &Structure) -> Scene {
        let mut scene = Scene::empty(structure.plate);
        scene.bricks = structure
            .bricks
            .iter()
            .enumerate()
            .map(|(i, b)| BrickInstance::placed(b, i as u32))
            .collect();
        scene
    }

    /// The height of the table surface (below the plate).
    pub fn table_height(&self) -> f32 {
        -BASEPLATE_THICKNESS
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_placed_brick_has_its_metric_body_and_studs() {
        let brick = Brick::new(BrickKind::B2x4, Colour::Red, 3, 5, 2, Orientation::AlongX);
        let b = BrickInstance::placed(&brick, 7);
        let [cx, cy, cz] = brick.centre_m();
        let centre = (b.body.min + b.body.max) / 2.0;
        assert!((centre - Vec3::new(cx as f32, cy as f32, cz as f32)).length() < 1e-7);
        let size = b.body.max - b.body.min;
        assert!((size - Vec3::new(0.0318, 0.0158, 0.0096)).length() < 1e-6);
        let studs = b.studs();
        assert_eq!(studs.cells, [4, 2]);
        assert!((studs.origin - Vec2::new(0.024, 0.040)).length() < 1e-7);
    }

    #[test]
    fn surface_codes_round_trip() {
        for s in [
            Surface::Nothing,
            Surface::Table,
            Surface::Plate,
            Surface::Hand,
            Surface::Storage,
            Surface::Brick(0),
            Surface::Brick(1234),
            Surface::Extra(5),
        ] {
            assert_eq!(Surface::from_code(s.code()), s);
        }
    }
}
