//! Worlds: everything that differs between one real set-up and another — the baseplate and
//! table, the lights, where the camera stands and what its optics do, the bricks' plastic, the
//! person — as ranges that each demonstration draws from with its seed.
//!
//! A [`World`] is TOML (every key documented: [`World::documented_toml`], what `salfd demo
//! --print-world` shows). Three are named ([`World::named`]):
//! - `default`: the twin as it always was (one dark grey plate on a light table, the nominal
//!   light, the camera where the calibration puts it, one hand from the near side);
//! - `randomized`: the ranges training draws from;
//! - `heldout`: values outside those ranges, for evaluation only ([`World::evaluation_only`];
//!   [`TrainingWorld`] refuses it).
//!
//! [`World::draw`] turns a world and a seed into a [`Room`]: one drawn set-up.

mod doc;
mod light;
mod named;
mod room;
mod sections;

pub use light::temperature_rgb;
pub use room::{Nudge, Optics, Resting, Room};
pub use sections::{
    BrickLook, CameraPlacement, Capture, Lights, People, PlateLook, Rgb, Side, TableLook,
    TableTexture,
};

use serde::{Deserialize, Serialize};

/// The ranges one demonstration's set-up is drawn from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct World {
    /// The world's name, as reports show it.
    pub name: String,
    /// Drawn for evaluation only: training data refuses it.
    pub evaluation_only: bool,
    /// The baseplate.
    pub plate: PlateLook,
    /// The table under it.
    pub table: TableLook,
    /// The room's lights; absent, the twin's nominal light.
    pub light: Option<Lights>,
    /// Where the camera stands; absent, where the calibration puts it.
    pub camera: Option<CameraPlacement>,
    /// The bricks' plastic.
    pub bricks: BrickLook,
    /// The person.
    pub people: People,
    /// What the camera's optics and image pipeline do.
    pub capture: Capture,
}

impl Default for World {
    /// The `default` world.
    fn default() -> Self {
        World {
            name: "default".into(),
            evaluation_only: false,
            plate: PlateLook::default(),
            table: TableLook::default(),
            light: None,
            camera: None,
            bricks: BrickLook::default(),
            people: People::default(),
            capture: Capture::default(),
        }
    }
}

/// The names [`World::named`] knows.
pub const WORLD_NAMES: [&str; 3] = ["default", "randomized", "heldout"];

impl World {
    /// The named world, if `name` is one of [`WORLD_NAMES`].
    pub fn named(name: &str) -> Option<World> {
        match name {
            "default" => Some(World::default()),
            "randomized" => Some(named::randomized()),
            "heldout" => Some(named::heldout()),
            _ => None,
        }
    }
}

/// A world training may draw from: never an [`World::evaluation_only`] one.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TrainingWorld(World);

impl TrainingWorld {
    /// The world for training, or why it cannot be.
    pub fn new(world: World) -> Result<TrainingWorld, String> {
        if world.evaluation_only {
            return Err(format!(
                "the world `{}` is for evaluation only: training never draws from it",
                world.name
            ));
        }
        Ok(TrainingWorld(world))
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.0
    }
}
