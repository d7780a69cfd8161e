//! The colour palette: LDraw colour codes with their names and sRGB values.

use serde::{Deserialize, Serialize};

/// A brick colour of the palette, identified by its LDraw colour code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Colour {
    /// LDraw 0.
    Black,
    /// LDraw 1.
    Blue,
    /// LDraw 2.
    Green,
    /// LDraw 4.
    Red,
    /// LDraw 13.
    Pink,
    /// LDraw 14.
    Yellow,
    /// LDraw 15.
    White,
    /// LDraw 25.
    Orange,
    /// LDraw 71.
    LightBluishGrey,
    /// LDraw 72.
    DarkBluishGrey,
    /// LDraw 115, the colour BrickGPT writes.
    MediumLime,
}

/// The colours LEGO baseplates come in, sRGB as LDraw's LDConfig gives them: green, bright
/// green, blue, light and dark bluish grey, tan, dark tan, sand green, white and black. A
/// user's plate is one of them, which tells the room's light from the plate's colour.
pub const BASEPLATE_RGB: [[u8; 3]; 10] = [
    [0x00, 0x85, 0x2B],
    [0x58, 0xAB, 0x41],
    [0x1E, 0x5A, 0xA8],
    [0xA0, 0xA5, 0xA9],
    [0x6C, 0x6E, 0x68],
    [0xE4, 0xCD, 0x9E],
    [0x95, 0x8A, 0x73],
    [0xA0, 0xBC, 0xAC],
    [0xF4, 0xF4, 0xF4],
    [0x1B, 0x2A, 0x34],
];

impl Colour {
    /// Every palette colour, in LDraw code order.
    pub const ALL: [Colour; 11] = [
        Colour::Black,
        Colour::Blue,
        Colour::Green,
        Colour::Red,
        Colour::Pink,
        Colour::Yellow,
        Colour::White,
        Colour::Orange,
        Colour::LightBluishGrey,
        Colour::DarkBluishGrey,
        Colour::MediumLime,
    ];

    /// The LDraw colour code.
    pub const fn ldraw_code(self) -> u32 {
        match self {
            Colour::Black => 0,
            Colour::Blue => 1,
            Colour::Green => 2,
            Colour::Red => 4,
            Colour::Pink => 13,
            Colour::Yellow => 14,
            Colour::White => 15,
            Colour::Orange => 25,
            Colour::LightBluishGrey => 71,
            Colour::DarkBluishGrey => 72,
            Colour::MediumLime => 115,
        }
    }

    /// The palette colour with LDraw code `code`.
    pub fn from_ldraw_code(code: u32) -> Option<Colour> {
        Colour::ALL.into_iter().find(|c| c.ldraw_code() == code)
    }

    /// sRGB value, as LDraw's LDConfig gives it.
    pub const fn rgb(self) -> [u8; 3] {
        match self {
            Colour::Black => [0x1B, 0x2A, 0x34],
            Colour::Blue => [0x1E, 0x5A, 0xA8],
            Colour::Green => [0x00, 0x85, 0x2B],
            Colour::Red => [0xB4, 0x00, 0x00],
            Colour::Pink => [0xFC, 0x97, 0xAC],
            Colour::Yellow => [0xFA, 0xC8, 0x0A],
            Colour::White => [0xF4, 0xF4, 0xF4],
            Colour::Orange => [0xD6, 0x79, 0x23],
            Colour::LightBluishGrey => [0xA0, 0xA5, 0xA9],
            Colour::DarkBluishGrey => [0x6C, 0x6E, 0x68],
            Colour::MediumLime => [0xC7, 0xD2, 0x3C],
        }
    }

    /// The palette colour nearest to an sRGB value (squared distance in sRGB).
    pub fn nearest(rgb: [u8; 3]) -> Colour {
        let dist = |c: Colour| {
            c.rgb()
                .iter()
                .zip(rgb)
                .map(|(&a, b)| (i32::from(a) - i32::from(b)).pow(2))
                .sum::<i32>()
        };
        Colour::ALL
            .into_iter()
            .min_by_key(|&c| dist(c))
            .expect("palette is not empty")
    }

    /// The name LDraw gives the colour, e.g. `"Light_Bluish_Grey"` as `"light bluish grey"`.
    pub const fn name(self) -> &'static str {
        match self {
            Colour::Black => "black",
            Colour::Blue => "blue",
            Colour::Green => "green",
            Colour::Red => "red",
            Colour::Pink => "pink",
            Colour::Yellow => "yellow",
            Colour::White => "white",
            Colour::Orange => "orange",
            Colour::LightBluishGrey => "light bluish grey",
            Colour::DarkBluishGrey => "dark bluish grey",
            Colour::MediumLime => "medium lime",
        }
    }

    /// Index of the colour in [`Colour::ALL`] (a class index for the networks).
    pub fn index(self) -> usize {
        Colour::ALL
            .iter()
            .position(|&c| c == self)
            .expect("every colour is in ALL")
    }
}

impl Default for Colour {
    /// Light bluish grey, the colour of a brick whose colour is not given.
    fn default() -> Self {
        Colour::LightBluishGrey
    }
}

impl std::fmt::Display for Colour {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for c in Colour::ALL {
            assert_eq!(Colour::from_ldraw_code(c.ldraw_code()), Some(c));
            assert_eq!(Colour::nearest(c.rgb()), c);
            assert_eq!(Colour::ALL[c.index()], c);
        }
        assert_eq!(Colour::from_ldraw_code(3), None);
    }

    #[test]
    fn pure_rgb_maps_to_the_nearest_palette_colour() {
        assert_eq!(Colour::nearest([0, 0, 0]), Colour::Black);
        assert_eq!(Colour::nearest([255, 0, 0]), Colour::Red);
        assert_eq!(Colour::nearest([255, 255, 255]), Colour::White);
        assert_eq!(Colour::nearest([0, 0, 255]), Colour::Blue);
        assert_eq!(Colour::nearest([255, 255, 0]), Colour::Yellow);
    }
}
