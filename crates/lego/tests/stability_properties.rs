//! The fast verdict along a plan ([`stability::first_fall`]) is the verdict of analysing every
//! state ([`stability::analyse_sequence`]): on random plans of bricks dropped onto a small area
//! (stacks, bridges), of bricks stepped out from the one before (overhangs and cantilevers that
//! may break), and now and then of a brick placed in mid-air or under an earlier one.

use lego::stability;
use lego::{Brick, BrickKind, Colour, Occupancy, Orientation, Plate, Structure};
use proptest::prelude::*;

/// Where a brick goes: dropped onto what is below it, dropped onto the brick before it shifted
/// along x, or at a layer of its own.
#[derive(Clone, Debug)]
enum Placement {
    Dropped,
    Stepped(i32),
    AtLayer(u32),
}

fn step() -> impl Strategy<Value = (BrickKind, Orientation, u32, u32, Placement)> {
    (
        prop::sample::select(BrickKind::ALL.to_vec()),
        prop_oneof![Just(Orientation::AlongX), Just(Orientation::AlongY)],
        0u32..10,
        0u32..10,
        prop_oneof![
            12 => Just(Placement::Dropped),
            12 => (-4i32..=4).prop_map(Placement::Stepped),
            1 => (1u32..5).prop_map(Placement::AtLayer),
        ],
    )
}

fn plan() -> impl Strategy<Value = Structure> {
    proptest::collection::vec(step(), 1..28).prop_map(|steps| {
        let mut occupancy = Occupancy::new(Plate::STANDARD);
        let mut bricks = Vec::new();
        for (kind, ori, x, y, placement) in steps {
            let mut brick = Brick::new(kind, Colour::Red, x, y, 1, ori);
            if let (Placement::Stepped(dx), Some(before)) = (&placement, bricks.last()) {
                let before: &Brick = before;
                (brick.x, brick.y) = (before.x.saturating_add_signed(*dx), before.y);
            }
            brick.z = match placement {
                Placement::Dropped | Placement::Stepped(_) => occupancy.resting_layer(&brick),
                Placement::AtLayer(z) => z,
            };
            occupancy.fill(bricks.len(), &brick);
            bricks.push(brick);
        }
        Structure::new(Plate::STANDARD, bricks)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn the_first_fall_is_that_of_every_state(plan in plan()) {
        let sequence = stability::analyse_sequence(&plan).unwrap();
        let mut settled = 0;
        let fall = stability::first_fall(&plan, |k| settled = k).unwrap();
        prop_assert_eq!(fall.as_ref().map(|f| f.step), sequence.first_assembly_fall());
        match fall {
            Some(fall) => {
                prop_assert_eq!(&fall.analysis, &sequence.states[fall.step - 1]);
                prop_assert_eq!(settled, fall.step - 1);
            }
            None => prop_assert_eq!(settled, plan.len()),
        }
    }
}
