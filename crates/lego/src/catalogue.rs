//! The brick catalogue: the paper's seven standard bricks plus the 1x1.
//!
//! Each kind knows its stud footprint (short side `h` ≤ long side `w`), the authors' brick id,
//! its LDraw part number, its mass and its metric size.

use serde::{Deserialize, Serialize};

/// Distance between neighbouring studs, metres.
pub const STUD_PITCH: f64 = 0.008;
/// Clearance on each side of a brick body, metres (a brick is n·8 − 0.2 mm long).
pub const SIDE_CLEARANCE: f64 = 0.0001;
/// Height of a brick body without its studs, metres.
pub const BRICK_HEIGHT: f64 = 0.0096;
/// Height of a plate, metres.
pub const PLATE_HEIGHT: f64 = 0.0032;
/// Stud diameter, metres.
pub const STUD_DIAMETER: f64 = 0.0048;
/// Stud height above the top face, metres.
pub const STUD_HEIGHT: f64 = 0.0017;

/// A brick type of the catalogue, named by its stud footprint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum BrickKind {
    /// 1x1 brick (LDraw 3005).
    B1x1,
    /// 1x2 brick (LDraw 3004).
    B1x2,
    /// 1x4 brick (LDraw 3010).
    B1x4,
    /// 1x6 brick (LDraw 3009).
    B1x6,
    /// 1x8 brick (LDraw 3008).
    B1x8,
    /// 2x2 brick (LDraw 3003).
    B2x2,
    /// 2x4 brick (LDraw 3001).
    B2x4,
    /// 2x6 brick (LDraw 2456).
    B2x6,
}

impl BrickKind {
    /// Every kind of the catalogue, smallest first.
    pub const ALL: [BrickKind; 8] = [
        BrickKind::B1x1,
        BrickKind::B1x2,
        BrickKind::B1x4,
        BrickKind::B1x6,
        BrickKind::B1x8,
        BrickKind::B2x2,
        BrickKind::B2x4,
        BrickKind::B2x6,
    ];

    /// Index of the kind in [`BrickKind::ALL`] (a class index for the networks).
    pub fn index(self) -> usize {
        BrickKind::ALL
            .iter()
            .position(|&k| k == self)
            .expect("every kind is in ALL")
    }

    /// The paper's seven standard bricks (the catalogue without the 1x1).
    pub const PAPER: [BrickKind; 7] = [
        BrickKind::B1x2,
        BrickKind::B1x4,
        BrickKind::B1x6,
        BrickKind::B1x8,
        BrickKind::B2x2,
        BrickKind::B2x4,
        BrickKind::B2x6,
    ];

    /// Studs along the short side (`h` in the authors' library).
    pub const fn short(self) -> u32 {
        match self {
            BrickKind::B2x2 | BrickKind::B2x4 | BrickKind::B2x6 => 2,
            _ => 1,
        }
    }

    /// Studs along the long side (`w` in the authors' library).
    pub const fn long(self) -> u32 {
        match self {
            BrickKind::B1x1 => 1,
            BrickKind::B1x2 | BrickKind::B2x2 => 2,
            BrickKind::B1x4 | BrickKind::B2x4 => 4,
            BrickKind::B1x6 | BrickKind::B2x6 => 6,
            BrickKind::B1x8 => 8,
        }
    }

    /// Number of studs on the top face.
    pub const fn studs(self) -> u32 {
        self.short() * self.long()
    }

    /// True when both sides are equal, so orientation does not change the footprint.
    pub const fn is_square(self) -> bool {
        self.short() == self.long()
    }

    /// The kind with footprint `short` x `long` (in either order), if the catalogue has one.
    pub fn from_size(a: u32, b: u32) -> Option<BrickKind> {
        let (short, long) = if a <= b { (a, b) } else { (b, a) };
        BrickKind::ALL
            .into_iter()
            .find(|k| k.short() == short && k.long() == long)
    }

    /// The authors' canonical brick id, used when writing task JSON.
    pub const fn authors_id(self) -> u32 {
        match self {
            BrickKind::B2x4 => 2,
            BrickKind::B2x6 => 3,
            BrickKind::B1x8 => 4,
            BrickKind::B1x4 => 5,
            BrickKind::B1x6 => 6,
            BrickKind::B1x2 => 9,
            BrickKind::B1x1 => 10,
            BrickKind::B2x2 => 12,
        }
    }

    /// The kind for an authors' brick id; ids 7 and 8 read as 1x4 and 11 as 1x2 (other stock).
    pub const fn from_authors_id(id: u32) -> Option<BrickKind> {
        Some(match id {
            2 => BrickKind::B2x4,
            3 => BrickKind::B2x6,
            4 => BrickKind::B1x8,
            5 | 7 | 8 => BrickKind::B1x4,
            6 => BrickKind::B1x6,
            9 | 11 => BrickKind::B1x2,
            10 => BrickKind::B1x1,
            12 => BrickKind::B2x2,
            _ => return None,
        })
    }

    /// The LDraw part number, without the `.dat` extension.
    pub const fn ldraw_part(self) -> &'static str {
        match self {
            BrickKind::B1x1 => "3005",
            BrickKind::B1x2 => "3004",
            BrickKind::B1x4 => "3010",
            BrickKind::B1x6 => "3009",
            BrickKind::B1x8 => "3008",
            BrickKind::B2x2 => "3003",
            BrickKind::B2x4 => "3001",
            BrickKind::B2x6 => "2456",
        }
    }

    /// The kind for an LDraw part number (case-insensitive, with or without `.dat`).
    pub fn from_ldraw_part(part: &str) -> Option<BrickKind> {
        let lower = part.to_ascii_lowercase();
        let stem = lower.strip_suffix(".dat").unwrap_or(&lower);
        BrickKind::ALL.into_iter().find(|k| k.ldraw_part() == stem)
    }

    /// Mass in kilograms (the authors' library).
    pub const fn mass_kg(self) -> f64 {
        match self {
            BrickKind::B1x1 => 0.00044,
            BrickKind::B1x2 => 0.0008,
            BrickKind::B1x4 => 0.0015,
            BrickKind::B1x6 => 0.0023,
            BrickKind::B1x8 => 0.00308,
            BrickKind::B2x2 => 0.0012,
            BrickKind::B2x4 => 0.0022,
            BrickKind::B2x6 => 0.00328,
        }
    }

    /// Metric body size (short side, long side, height) in metres, studs excluded.
    pub fn size_m(self) -> [f64; 3] {
        let side = |n: u32| f64::from(n) * STUD_PITCH - 2.0 * SIDE_CLEARANCE;
        [side(self.short()), side(self.long()), BRICK_HEIGHT]
    }

    /// The name people use, `"2x4"`.
    pub fn name(self) -> String {
        format!("{}x{}", self.short(), self.long())
    }

    /// The kind named `"2x4"` or `"4x2"`.
    pub fn from_name(name: &str) -> Option<BrickKind> {
        let (a, b) = name.trim().split_once(['x', 'X'])?;
        BrickKind::from_size(a.trim().parse().ok()?, b.trim().parse().ok()?)
    }
}

impl std::fmt::Display for BrickKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.short(), self.long())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn authors_ids_round_trip_and_alias() {
        for kind in BrickKind::ALL {
            assert_eq!(BrickKind::from_authors_id(kind.authors_id()), Some(kind));
        }
        assert_eq!(BrickKind::from_authors_id(7), Some(BrickKind::B1x4));
        assert_eq!(BrickKind::from_authors_id(8), Some(BrickKind::B1x4));
        assert_eq!(BrickKind::from_authors_id(11), Some(BrickKind::B1x2));
        assert_eq!(BrickKind::from_authors_id(1), None);
    }

    #[test]
    fn metric_sizes_follow_the_pitch_minus_clearance() {
        let [s, l, h] = BrickKind::B2x4.size_m();
        assert!((s - 0.0158).abs() < 1e-12);
        assert!((l - 0.0318).abs() < 1e-12);
        assert!((h - 0.0096).abs() < 1e-12);
    }

    #[test]
    fn ldraw_parts_and_names_round_trip() {
        for kind in BrickKind::ALL {
            assert_eq!(BrickKind::from_ldraw_part(kind.ldraw_part()), Some(kind));
            assert_eq!(BrickKind::from_name(&kind.name()), Some(kind));
        }
        assert_eq!(
            BrickKind::from_ldraw_part("3001.DAT"),
            Some(BrickKind::B2x4)
        );
        assert_eq!(BrickKind::from_name("6x2"), Some(BrickKind::B2x6));
        assert_eq!(BrickKind::from_name("3x3"), None);
    }
}
