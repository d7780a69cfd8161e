//! The stability model against StableLego's published examples and hand-computable cases.
//!
//! The published structures (StableLego's README figures and its `test_lego/` files), rebuilt
//! here brick by brick:
//! - **Staircase**: 2x4 bricks lying along x at y = 21, one per layer, each stepped 2 studs
//!   further along x than the one below (so consecutive steps share a 2x2 block of studs). The
//!   prop is a 1x2 (long side along y) on the plate at x = 4, beside the first step and under the
//!   second step's free half.
//! - **Stick**: a horizontal beam of 1-wide bricks along x at y = 21, cantilevered from one 1x8
//!   on the plate (x 0–7): two 1x4 steps (layer 2 at x 6, layer 3 at x 8) climb to a beam of two
//!   courses, layers 3 and 4, whose bricks overlap by 2 studs (a running bond): layer 4 has 1x8
//!   at x 10 and 1x6 at 22, 30, 38; layer 3 has 1x8 at 16 and 1x6 at 26, 34, 42, so the beam ends
//!   at x = 47. The **end loads** are 1x4 bricks stacked at the free end (x 44–47) from layer 4
//!   up: the first completes the upper course, the others stand on it. The prop is a 1x2 along x
//!   on the plate at x 8–9, under the first step.
//!
//! Nothing is tuned per case: the model's constants (T = 0.98 N per contact point, g = 9.8, the
//! authors' brick masses, StableLego's contact-point layout) are the same everywhere.

use lego::stability::{self, BrickStatus, Verdict};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};

fn brick(kind: BrickKind, x: u32, y: u32, z: u32, ori: Orientation) -> Brick {
    Brick::new(kind, Colour::Red, x, y, z, ori)
}

fn staircase(levels: u32) -> Vec<Brick> {
    (1..=levels)
        .map(|z| brick(BrickKind::B2x4, 2 * (z - 1), 21, z, Orientation::AlongX))
        .collect()
}

fn staircase_prop() -> Brick {
    brick(BrickKind::B1x2, 4, 21, 1, Orientation::AlongY)
}

fn stick(loads: u32) -> Vec<Brick> {
    use BrickKind::{B1x4, B1x6, B1x8};
    let beam = [
        (B1x8, 0, 1),
        (B1x4, 6, 2),
        (B1x4, 8, 3),
        (B1x8, 10, 4),
        (B1x8, 16, 3),
        (B1x6, 22, 4),
        (B1x6, 26, 3),
        (B1x6, 30, 4),
        (B1x6, 34, 3),
        (B1x6, 38, 4),
        (B1x6, 42, 3),
    ];
    let loads = (0..loads).map(|k| (B1x4, 44, 4 + k));
    beam.into_iter()
        .chain(loads)
        .map(|(kind, x, z)| brick(kind, x, 21, z, Orientation::AlongX))
        .collect()
}

fn stick_prop() -> Brick {
    brick(BrickKind::B1x2, 8, 21, 1, Orientation::AlongX)
}

fn on_plate(bricks: Vec<Brick>) -> Structure {
    Structure::new(Plate::STANDARD, bricks)
}

fn verdict(bricks: Vec<Brick>) -> Verdict {
    stability::analyse(&on_plate(bricks)).unwrap().verdict()
}

fn with(mut bricks: Vec<Brick>, extra: Brick) -> Vec<Brick> {
    bricks.push(extra);
    bricks
}

#[test]
fn staircase_of_19_stands_20_falls_20_propped_stands() {
    assert_eq!(verdict(staircase(19)), Verdict::Stands);
    assert_eq!(verdict(staircase(20)), Verdict::Falls);
    assert_eq!(
        verdict(with(staircase(20), staircase_prop())),
        Verdict::Stands
    );
}

#[test]
fn staircase_breaks_at_the_second_step() {
    let analysis = stability::analyse(&on_plate(staircase(20))).unwrap();
    assert_eq!(analysis.weakest(), Some(1));
    assert_eq!(analysis.bricks[1].status, BrickStatus::Breaks);
    // Higher steps carry less and less: scores fall toward the top.
    let scores: Vec<f64> = analysis.bricks.iter().map(|b| b.score).collect();
    assert!(
        scores[2..].windows(2).all(|w| w[0] >= w[1] - 1e-6),
        "{scores:?}"
    );
    assert!(scores[19] < 0.05, "{scores:?}");
}

#[test]
fn stick_holds_two_end_loads_not_three_unless_propped() {
    assert_eq!(verdict(stick(2)), Verdict::Stands);
    assert_eq!(verdict(stick(3)), Verdict::Falls);
    assert_eq!(verdict(with(stick(3), stick_prop())), Verdict::Stands);
}

#[test]
fn a_brick_on_the_plate_stands_relaxed() {
    for kind in BrickKind::ALL {
        let analysis =
            stability::analyse(&on_plate(vec![brick(kind, 3, 4, 1, Orientation::AlongY)])).unwrap();
        assert_eq!(analysis.verdict(), Verdict::Stands);
        assert!(analysis.bricks[0].score < 1e-6, "{kind}: {analysis:?}");
    }
}

/// A 1x8 on a 1x1 post by its first stud, with `load` more 1x8 stacked flush on it. The single
/// joint (4 points a quarter pitch from the stud centre) tips about its +x point: pulls at the
/// −x point (arm ½ pitch) and the ±y points (¼ each) resist `count × m·g × 3¼ pitch`.
fn lever(load: u32) -> Vec<Brick> {
    let mut bricks = vec![brick(BrickKind::B1x1, 5, 5, 1, Orientation::AlongY)];
    bricks.extend((0..=load).map(|k| brick(BrickKind::B1x8, 5, 5, 2 + k, Orientation::AlongX)));
    bricks
}

#[test]
fn a_lever_on_one_stud_matches_the_hand_calculation() {
    let weight = BrickKind::B1x8.mass_kg() * stability::STANDARD_GRAVITY;
    for load in [0, 4] {
        let analysis = stability::analyse(&on_plate(lever(load))).unwrap();
        let expected = f64::from(load + 1) * weight * 3.25 / (stability::KNOB_CAPACITY_N * 1.0);
        assert!(
            (analysis.peak_utilisation - expected).abs() < 1e-4,
            "load {load}: {} vs {expected}",
            analysis.peak_utilisation
        );
        assert_eq!(analysis.weakest(), Some(1));
    }
}

#[test]
fn an_overloaded_overhang_falls() {
    assert_eq!(verdict(lever(8)), Verdict::Stands);
    let analysis = stability::analyse(&on_plate(lever(10))).unwrap();
    assert_eq!(analysis.verdict(), Verdict::Falls);
    assert_eq!(analysis.bricks[1].status, BrickStatus::Breaks);
    assert_eq!(analysis.bricks[1].score, 1.0);
}

#[test]
fn a_brick_held_by_nothing_floats_and_falls() {
    let analysis = stability::analyse(&on_plate(vec![
        brick(BrickKind::B2x4, 0, 0, 1, Orientation::AlongY),
        brick(BrickKind::B2x2, 10, 10, 3, Orientation::AlongY),
        // Touching the first brick's side is no support.
        brick(BrickKind::B1x2, 2, 0, 2, Orientation::AlongY),
    ]))
    .unwrap();
    assert_eq!(analysis.verdict(), Verdict::Falls);
    assert_eq!(analysis.bricks[0].status, BrickStatus::Holds);
    assert_eq!(analysis.bricks[1].status, BrickStatus::Floating);
    assert_eq!(analysis.bricks[2].status, BrickStatus::Floating);
    assert_eq!(analysis.weakest(), Some(1));
}

#[test]
fn a_side_neighbour_can_hold_a_lever_up_by_pushing() {
    // The overloaded lever tips its free end down, driving the top edge of its end face into a
    // two-brick 2x2 tower standing beside it in the same layer; the tower pushes back.
    let tower = [
        brick(BrickKind::B2x2, 13, 4, 1, Orientation::AlongY),
        brick(BrickKind::B2x2, 13, 4, 2, Orientation::AlongY),
    ];
    let mut braced = lever(10);
    braced.extend(tower);
    assert_eq!(verdict(lever(10)), Verdict::Falls);
    assert_eq!(verdict(braced), Verdict::Stands);
}

#[test]
fn every_state_of_building_and_taking_apart() {
    // The propped 20-step staircase, built steps first and prop last: step 20 falls, the
    // finished structure stands, and taking the prop away first makes it fall.
    let plan = on_plate(with(staircase(20), staircase_prop()));
    let sequence = stability::analyse_sequence(&plan).unwrap();
    assert_eq!(sequence.states.len(), 21);
    assert_eq!(sequence.first_assembly_fall(), Some(20));
    assert!(sequence.after_step(21).unwrap().stands());
    assert_eq!(sequence.first_disassembly_fall(), Some(1));
    assert!(!sequence.all_stand());
    for step in 1..=21 {
        let alone = stability::analyse(&plan.prefix(step)).unwrap();
        let state = sequence.after_step(step).unwrap();
        assert_eq!(state.verdict(), alone.verdict(), "step {step}");
        assert!((state.peak_utilisation - alone.peak_utilisation).abs() < 1e-6);
    }
}

#[test]
fn reused_components_match_fresh_solutions() {
    // Two separate towers built alternately: each step changes one of them only.
    let mut bricks = Vec::new();
    for z in 1..=6 {
        bricks.push(brick(BrickKind::B2x4, z, 0, z, Orientation::AlongX));
        bricks.push(brick(BrickKind::B1x6, 20, z, z, Orientation::AlongY));
    }
    let plan = on_plate(bricks);
    let sequence = stability::analyse_sequence(&plan).unwrap();
    for (k, state) in sequence.states.iter().enumerate() {
        let alone = stability::analyse(&plan.prefix(k + 1)).unwrap();
        for (a, b) in state.bricks.iter().zip(&alone.bricks) {
            assert!(
                (a.score - b.score).abs() < 1e-5,
                "step {}: {a:?} vs {b:?}",
                k + 1
            );
        }
    }
}

/// The buildable task plans of `dir` (files that do not read as plans are passed over), or
/// `None` when the folder is absent.
fn buildable_plans(dir: &str) -> Option<Vec<(String, Structure)>> {
    let entries = std::fs::read_dir(dir).ok()?;
    let mut plans: Vec<(String, Structure)> = Vec::new();
    for path in entries.map(|e| e.unwrap().path()) {
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let Ok(plan) = lego::formats::read_path(&path, &Default::default()) else {
            continue;
        };
        if lego::buildability::check(&plan).is_buildable() {
            plans.push((path.file_name().unwrap().to_string_lossy().into(), plan));
        }
    }
    plans.sort_by(|a, b| a.0.cmp(&b.0));
    Some(plans)
}

fn assert_every_state_stands(plans: &[(String, Structure)]) {
    for (name, plan) in plans {
        let sequence = stability::analyse_sequence(plan).unwrap();
        assert!(
            sequence.all_stand(),
            "{name}: falls after step {:?}",
            sequence.first_assembly_fall()
        );
    }
}

#[test]
fn the_projects_examples_stand_in_every_state() {
    let plans = buildable_plans(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples")).unwrap();
    assert!(plans.len() >= 11, "{} examples", plans.len());
    assert_every_state_stands(&plans);
}

#[test]
fn the_authors_buildable_plans_stand_in_every_state() {
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/reference/robotic_lego_manipulation"
    );
    let Some(plans) = buildable_plans(dir) else {
        println!("skipped: {dir} is absent");
        return;
    };
    assert!(plans.len() >= 5, "too few plans: {}", plans.len());
    assert_every_state_stands(&plans);
}

mod random_structures {
    use super::*;
    use proptest::prelude::*;

    fn any_brick() -> impl Strategy<Value = Brick> {
        (
            0..BrickKind::ALL.len(),
            0u32..10,
            0u32..10,
            1u32..5,
            any::<bool>(),
        )
            .prop_map(|(kind, x, y, z, along_x)| {
                let ori = if along_x {
                    Orientation::AlongX
                } else {
                    Orientation::AlongY
                };
                brick(BrickKind::ALL[kind], x, y, z, ori)
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn scores_are_fractions_and_the_verdict_follows_them(
            bricks in prop::collection::vec(any_brick(), 1..14)
        ) {
            let plan = on_plate(bricks);
            let sequence = stability::analyse_sequence(&plan).unwrap();
            let finished = stability::analyse(&plan).unwrap();
            prop_assert_eq!(sequence.states.last().unwrap().verdict(), finished.verdict());
            for state in &sequence.states {
                for b in &state.bricks {
                    prop_assert!((0.0..=1.0).contains(&b.score), "{:?}", b);
                    if b.status != BrickStatus::Holds {
                        prop_assert_eq!(b.score, 1.0);
                    }
                }
                let held = state.bricks.iter().all(|b| b.status == BrickStatus::Holds);
                prop_assert_eq!(state.stands(), held && state.peak_utilisation <= 1.0 + 1e-6);
            }
            // A brick on the plate that owns its cells is never floating.
            for (i, b) in plan.bricks.iter().enumerate() {
                let collides = plan.bricks[..i].iter().any(|e| e.collides(b));
                if b.z == 1 && !collides {
                    prop_assert_ne!(finished.bricks[i].status, BrickStatus::Floating);
                }
            }
        }
    }
}

#[test]
fn a_brick_hanging_from_the_one_above_is_scored_on_its_pull() {
    // Two 2x2 towers bridged by a 1x8 in layer 3, a 1x2 clipped under the bridge's middle.
    let plan = on_plate(vec![
        brick(BrickKind::B2x2, 0, 0, 1, Orientation::AlongY),
        brick(BrickKind::B2x2, 0, 0, 2, Orientation::AlongY),
        brick(BrickKind::B2x2, 6, 0, 1, Orientation::AlongY),
        brick(BrickKind::B2x2, 6, 0, 2, Orientation::AlongY),
        brick(BrickKind::B1x8, 0, 0, 3, Orientation::AlongX),
        brick(BrickKind::B1x2, 3, 0, 2, Orientation::AlongX),
    ]);
    let analysis = stability::analyse(&plan).unwrap();
    assert!(analysis.stands());
    // Its weight shared evenly by the 8 contact points of its two studs.
    let expected = BrickKind::B1x2.mass_kg() * stability::STANDARD_GRAVITY
        / (8.0 * stability::KNOB_CAPACITY_N);
    let score = analysis.bricks[5].score;
    assert!((score - expected).abs() < 1e-6, "{score} vs {expected}");
}

#[test]
fn bricks_off_the_plate_or_below_it_float_without_a_panic() {
    let plate = Plate { width: 8, depth: 8 };
    let analysis = stability::analyse(&Structure::new(
        plate,
        vec![
            brick(BrickKind::B2x4, 2, 2, 1, Orientation::AlongY),
            brick(BrickKind::B2x4, 20, 20, 1, Orientation::AlongY),
            brick(BrickKind::B2x2, 2, 2, 0, Orientation::AlongY),
        ],
    ))
    .unwrap();
    let status: Vec<BrickStatus> = analysis.bricks.iter().map(|b| b.status).collect();
    assert_eq!(
        status,
        [
            BrickStatus::Holds,
            BrickStatus::Floating,
            BrickStatus::Floating
        ]
    );
}

#[test]
fn the_fast_verdict_finds_the_same_first_falls() {
    let plans = [
        ("staircase", staircase(20)),
        ("propped staircase", with(staircase(20), staircase_prop())),
        ("stick", stick(3)),
        ("propped stick", with(stick(3), stick_prop())),
        ("overloaded lever", lever(10)),
        ("lever", lever(8)),
    ];
    for (name, bricks) in plans {
        let plan = on_plate(bricks);
        let every_state = stability::analyse_sequence(&plan).unwrap();
        let fast = stability::first_fall(&plan, |_| {}).unwrap();
        assert_eq!(
            fast.map(|f| f.step),
            every_state.first_assembly_fall(),
            "{name}"
        );
    }
}
