//! The model's physical constants: gravity and the knob capacity (StableLego's values).

/// Gravity, m/s² (StableLego's value).
pub const STANDARD_GRAVITY: f64 = 9.8;

/// The most a stud joint's contact point can pull, newtons (StableLego's T: 100 g-force).
pub const KNOB_CAPACITY_N: f64 = 0.98;
