//! LDraw's units and the colour code salfd reads and writes (see the module notes of
//! [`ldraw`](super)).

/// LDraw units per stud, along X and Z.
pub const LDU_PER_STUD: f64 = 20.0;
/// LDraw units per brick layer, along −Y.
pub const LDU_PER_LAYER: f64 = 24.0;
/// LDraw's colour code "inherit the parent's colour", read as [`crate::Colour::default`].
pub const INHERIT_COLOUR: u32 = 16;
