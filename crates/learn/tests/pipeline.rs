//! The pipeline on the twin's demonstrations: the baseline learns flat plans, and bad recordings
//! are refused with a message saying what was found.

use learn::{LearnError, Method};
use learn::{LearnOptions, Learner, Rules};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rgbd::{RecordingInfo, RgbdFrame};
use twin::{DemoOptions, Demonstration};

fn flat_plan() -> Structure {
    Structure::new(
        Plate::STANDARD,
        vec![
            Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongY),
            Brick::new(
                BrickKind::B1x6,
                Colour::Blue,
                24,
                18,
                1,
                Orientation::AlongX,
            ),
            Brick::new(
                BrickKind::B2x2,
                Colour::Yellow,
                27,
                24,
                1,
                Orientation::AlongY,
            ),
        ],
    )
}

fn demo(structure: &Structure, seed: u64) -> Demonstration {
    Demonstration::new(
        structure,
        DemoOptions {
            seed,
            ..DemoOptions::new(structure.plate)
        },
    )
}

fn info_of(demo: &Demonstration) -> RecordingInfo {
    RecordingInfo::new(
        *demo.calibration(),
        demo.options().fps,
        demo.len(),
        demo.structure().plate,
    )
}

fn baseline(demo: &Demonstration) -> Learner {
    Learner::baseline(&info_of(demo), LearnOptions::new(Method::Baseline)).unwrap()
}

/// The flat plan as the baseline learns demonstration `seed` of it through the calibration
/// `calibrated` makes of the stated one, asserted exact.
fn assert_baseline_learns_the_flat_plan(seed: u64, calibrated: impl Fn(&mut RecordingInfo)) {
    let plan = flat_plan();
    let demo = demo(&plan, seed);
    let mut info = info_of(&demo);
    calibrated(&mut info);
    let mut learner = Learner::baseline(&info, LearnOptions::new(Method::Baseline)).unwrap();
    for frame in demo.frames() {
        learner.push(frame.label.index, frame.rgbd).unwrap();
    }
    let learned = learner.finish().unwrap();
    let comparison = lego::compare::compare(learned.plan().unwrap(), &plan);
    assert!(
        comparison.identical(),
        "seed {seed}: {:?}\nlearned {:?}",
        comparison.differences,
        learned.structure.bricks
    );
    assert!(learned.keyframes.len() > plan.len());
}

#[test]
fn the_baseline_learns_a_flat_plan_exactly() {
    for seed in [1, 2] {
        assert_baseline_learns_the_flat_plan(seed, |_| ());
    }
}

#[test]
fn the_baseline_learns_a_flat_plan_through_a_calibration_off_by_half_a_stud() {
    // As the networks' methods do, the baseline reads every step through the camera registered
    // against the twin at its keyframe, not through the calibration as stated.
    for seed in [1, 2] {
        assert_baseline_learns_the_flat_plan(seed, |info| {
            info.camera.pose.translation += glam::DVec3::new(0.004, -0.004, 0.0);
        });
    }
}

/// A flat plan of red and green, dark colours whose lit colour reads near black or dark grey.
fn dark_colours_plan() -> Structure {
    let brick = |kind, colour, x, y| Brick::new(kind, colour, x, y, 1, Orientation::AlongY);
    Structure::new(
        Plate::STANDARD,
        vec![
            brick(BrickKind::B2x4, Colour::Red, 18, 18),
            brick(BrickKind::B2x2, Colour::Green, 24, 18),
            brick(BrickKind::B2x4, Colour::Green, 18, 25),
            brick(BrickKind::B2x2, Colour::Red, 24, 25),
        ],
    )
}

/// The colours the baseline learns from [`dark_colours_plan`] demonstrated with `seed` under the
/// randomized world's lamps (2,700 to 6,500 K, the white balance 10 % off, 0.7 to 1.4 times
/// the twin's light), with `rules`.
fn baselines_colours_under_lamps(seed: u64, rules: Rules) -> Vec<Colour> {
    let plan = dark_colours_plan();
    let world = twin::World {
        light: twin::World::named("randomized").and_then(|w| w.light),
        ..twin::World::default()
    };
    let demo = Demonstration::new(
        &plan,
        DemoOptions {
            seed,
            world,
            ..DemoOptions::new(plan.plate)
        },
    );
    let options = LearnOptions {
        rules,
        ..LearnOptions::new(Method::Baseline)
    };
    let mut learner = Learner::baseline(&info_of(&demo), options).unwrap();
    for frame in demo.frames() {
        learner.push(frame.label.index, frame.rgbd).unwrap();
    }
    let learned = learner.finish().unwrap();
    learned
        .plan()
        .unwrap()
        .bricks
        .iter()
        .map(|b| b.colour)
        .collect()
}

#[test]
fn the_baseline_reads_dark_colours_under_a_rooms_lamps_as_salfd_does() {
    // The baseline's bricks take the colour their tops show against the twin, under the room's
    // light, as SaLfD's do; the lit colour's nearest palette colour takes some for black or
    // dark grey.
    let truth: Vec<Colour> = dark_colours_plan()
        .bricks
        .iter()
        .map(|b| b.colour)
        .collect();
    let lit = Rules {
        colour_from_top: false,
        ..Rules::ALL
    };
    let mut mistaken_lit = 0;
    for seed in 1..=3 {
        let read = baselines_colours_under_lamps(seed, Rules::ALL);
        assert_eq!(read, truth, "seed {seed}");
        let read_lit = baselines_colours_under_lamps(seed, lit);
        mistaken_lit += read_lit.iter().zip(&truth).filter(|(a, b)| a != b).count();
    }
    assert!(mistaken_lit > 0);
}

#[test]
fn an_empty_recording_is_refused() {
    let demo = demo(&flat_plan(), 3);
    let err = baseline(&demo).finish().unwrap_err();
    assert!(matches!(err, LearnError::Empty), "{err}");
}

#[test]
fn frames_out_of_order_or_missing_are_refused() {
    let demo = demo(&flat_plan(), 3);
    let mut learner = baseline(&demo);
    learner.push(0, demo.frame(0).rgbd).unwrap();
    let err = learner.push(2, demo.frame(2).rgbd).unwrap_err();
    assert!(
        matches!(
            err,
            LearnError::FrameOrder {
                expected: 1,
                got: 2
            }
        ),
        "{err}"
    );
    assert!(
        err.to_string()
            .contains("frame 2 arrived where frame 1 was due")
    );
}

#[test]
fn a_frame_of_the_wrong_size_is_refused() {
    let demo = demo(&flat_plan(), 3);
    let err = baseline(&demo)
        .push(0, RgbdFrame::new(320, 240))
        .unwrap_err();
    assert!(err.to_string().contains("320x240"), "{err}");
}

#[test]
fn another_plate_size_is_refused() {
    let demo = demo(&flat_plan(), 3);
    let mut info = info_of(&demo);
    info.plate = Plate {
        width: 32,
        depth: 32,
    };
    let err = Learner::baseline(&info, LearnOptions::new(Method::Baseline))
        .err()
        .expect("refused");
    assert!(err.to_string().contains("32x32 plate"), "{err}");
}

/// Only the frames of a demonstration with the hand in view, renumbered.
fn hand_frames(demo: &Demonstration) -> Vec<RgbdFrame> {
    demo.frames()
        .filter(|f| f.label.hand_visible)
        .map(|f| f.rgbd)
        .collect()
}

#[test]
fn a_hand_that_never_leaves_is_refused() {
    let demo = demo(&flat_plan().prefix(1), 4);
    let mut learner = baseline(&demo);
    for (i, frame) in hand_frames(&demo).into_iter().enumerate() {
        learner.push(i, frame).unwrap();
    }
    let err = learner.finish().unwrap_err();
    assert!(
        matches!(
            err,
            LearnError::NoStill { .. } | LearnError::StartsOperating { .. }
        ),
        "{err}"
    );
}

#[test]
fn a_recording_cut_before_the_hand_leaves_is_refused() {
    let demo = demo(&flat_plan().prefix(1), 5);
    let last_hand = demo
        .frames()
        .filter(|f| f.label.hand_visible)
        .map(|f| f.label.index)
        .last()
        .unwrap();
    let mut learner = baseline(&demo);
    for frame in demo.frames().take(last_hand - 3) {
        learner.push(frame.label.index, frame.rgbd).unwrap();
    }
    let err = learner.finish().unwrap_err();
    assert!(matches!(err, LearnError::EndsOperating { .. }), "{err}");
}

#[test]
fn a_still_recording_has_nothing_to_learn() {
    let demo = demo(&flat_plan(), 6);
    let still = demo.frame(0).rgbd;
    let mut learner = baseline(&demo);
    for i in 0..40 {
        learner.push(i, still.clone()).unwrap();
    }
    let err = learner.finish().unwrap_err();
    assert!(
        matches!(err, LearnError::NothingPlaced { frames: 40 }),
        "{err}"
    );
}

/// Three dark bluish grey 2x4s pressed one onto another: each press changes the colour image
/// little (the top face moves up a layer and looks the same), the depth by a layer.
fn dark_stack() -> Structure {
    let brick = |z| {
        Brick::new(
            BrickKind::B2x4,
            Colour::DarkBluishGrey,
            22,
            16,
            z,
            Orientation::AlongY,
        )
    };
    Structure::new(Plate::STANDARD, (1..=3).map(brick).collect())
}

/// The embedded networks, loaded once for every test of this file.
fn networks() -> &'static vision::Networks {
    static NETS: std::sync::OnceLock<vision::Networks> = std::sync::OnceLock::new();
    NETS.get_or_init(|| vision::Networks::load(&vision::weights::WeightsSource::Embedded).unwrap())
}

fn learned_with(method: Method, demo: &Demonstration) -> learn::Learned {
    learned_with_options(LearnOptions::new(method), demo)
}

fn learned_with_options(options: LearnOptions, demo: &Demonstration) -> learn::Learned {
    let mut learner = Learner::for_method(&info_of(demo), options, networks()).unwrap();
    for frame in demo.frames() {
        learner.push(frame.label.index, frame.rgbd).unwrap();
    }
    learner.finish().unwrap()
}

#[test]
fn without_depth_candidates_a_step_weighs_the_extractors_candidates_alone() {
    // The ablation of the step's rise: no candidate comes from, or is weighed by, where the
    // depth rose.
    let demo = demo(&flat_plan(), 1);
    let weighed = |learned: &learn::Learned| {
        learned
            .steps
            .iter()
            .flat_map(|s| &s.candidates)
            .filter(|c| c.fit.is_some())
            .count()
    };
    let ablated = LearnOptions {
        rules: Rules {
            depth_candidates: false,
            ..Rules::ALL
        },
        ..LearnOptions::new(Method::Lfd)
    };
    assert_eq!(weighed(&learned_with_options(ablated, &demo)), 0);
    assert!(weighed(&learned_with(Method::Lfd, &demo)) > 0);
}

#[test]
fn the_keyframe_networks_ablation_finds_the_baselines_keyframes() {
    // With frame differencing as the judge, LfD reads the steps between the keyframes the
    // baseline finds: the ablation changes the judge and nothing else.
    let demo = demo(&flat_plan(), 1);
    let frames = |learned: &learn::Learned| -> Vec<usize> {
        learned.keyframes.iter().map(|k| k.frame).collect()
    };
    let differencing = LearnOptions {
        keyframes: learn::KeyframeJudge::Differencing,
        ..LearnOptions::new(Method::Lfd)
    };
    let ablated = learned_with_options(differencing, &demo);
    let baseline = learned_with(Method::Baseline, &demo);
    assert_eq!(frames(&ablated), frames(&baseline));
    assert_ne!(frames(&learned_with(Method::Lfd, &demo)), frames(&baseline));
}

#[test]
fn salfd_learns_a_brick_pressed_onto_one_of_its_own_colour() {
    let truth = dark_stack();
    let salfd = learned_with(Method::Salfd, &demo(&truth, 0));
    assert_eq!(salfd.plan().unwrap().bricks, truth.bricks);
}

/// Six red 1x8s one on another (the example `stack_1x8_red`): high up, the extractor's μ and the
/// verifier's score of a near miss (a 1x6, or the 1x8 a stud along) are at their least
/// reliable, and the candidates from where the depth rose carry the step.
#[test]
fn salfd_learns_a_tower_of_six_1x8s() {
    let truth = example("stack_1x8_red");
    assert_eq!(truth.top_layer(), 6);
    assert_salfd_learns(&truth, 3);
}

/// The example plan `name`.
fn example(name: &str) -> Structure {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../examples/{name}.json"));
    learn::eval::read_tasks(&[path])
        .unwrap()
        .remove(0)
        .structure
}

/// SaLfD learns `truth` exactly from the twin's demonstration with `seed`.
fn assert_salfd_learns(truth: &Structure, seed: u64) {
    let salfd = learned_with(Method::Salfd, &demo(truth, seed));
    let comparison = lego::compare::compare(salfd.plan().unwrap(), truth);
    assert!(comparison.identical(), "{:?}", comparison.differences);
}

/// The evaluation's trial 9 of the 2x6 tower (seed 0): between two still stretches of the same
/// state the depth beside the tower "rose" under a 1x1 (cells the tower hides take their
/// neighbours' heights, which move with the depth noise), and SaLfD took it, putting every
/// later step one out. No cell the camera saw in both keyframes rose.
#[test]
fn salfd_takes_no_step_for_depth_noise_beside_a_tower() {
    assert_salfd_learns(&example("stack_2x6_red"), 1_570_731_569_212_790_704);
}

/// The evaluation's trial 13 of the yellow 1x6 tower (seed 0): the verifier scored the first
/// 1x6 higher in orange than in yellow; its top, against the twin's render, reads yellow.
#[test]
fn salfd_reads_a_yellow_brick_yellow() {
    assert_salfd_learns(&example("stack_1x6_yellow"), 11_553_639_375_162_667_176);
}

/// The evaluation's trial 15 of ri (seed 0): the verifier accepted a blue 2x2 (0.97) where a 1x2
/// went, the cell in front of the 1x2 reading its wall half a layer up; where the two renders
/// differ, the depth reads the plate.
#[test]
fn salfd_takes_the_1x2_placed_not_the_2x2_the_verifier_liked() {
    assert_salfd_learns(&example("ri"), 17_094_337_999_376_543_708);
}

/// The evaluation's trial 4 of the human (seed 0): the verifier accepted a 1x4 (0.965) over the
/// 1x2 placed on his hand nine layers up (0.94); the depth past the 1x2's end reads the hand.
#[test]
fn salfd_takes_the_1x2_on_the_humans_hand_not_the_1x4_over_it() {
    assert_salfd_learns(&example("human"), 6_084_641_473_692_424_953);
}

/// The evaluation's trial 6 of the bridge (seed 0): the red 2x4 placed on the black legs scored
/// 0.70 (unsure) and lost its duel to a 1x4 on its front row: its back row, away from the
/// camera, had one pixel row left to vote, its far edge's, where the camera saw past its top.
/// A brick read high spills toward the camera, not away from it.
#[test]
fn salfd_takes_the_2x4_on_the_bridge_not_its_front_row() {
    assert_salfd_learns(&example("bridge"), 6_027_435_060_949_046_644);
}

/// The evaluation's trial 0 of the bridge (seed 0): the verifier accepted a 1x4 (0.996) on the
/// front row of the 2x4 placed, which explained the rise better but was never verified, and so
/// never duelled.
#[test]
fn salfd_verifies_the_2x4_that_explains_the_rise_better_than_the_1x4_accepted() {
    assert_salfd_learns(&example("bridge"), 10_043_325_488_452_129_877);
}

/// The evaluation's trial 18 of the chair (seed 0): a dark grey 2x2 pressed onto dark grey rose
/// on too few cells for the rise to prefer it to a 1x2 on half of it; the 2x2 covering the
/// 1x2 duels it all the same, on the camera's finer pixels.
#[test]
fn salfd_takes_the_dark_grey_2x2_on_dark_grey_not_half_of_it() {
    assert_salfd_learns(&example("chair"), 228_605_359_068_960_918);
}

/// The evaluation's trial 15 of the red 2x6 tower (seed 0): a red 2x6 pressed onto red rose on
/// few cells; a 1x4 was taken, a 2x4 won its duels, and only a second round, with the bricks
/// covering the 2x4, heard the 2x6.
#[test]
fn salfd_takes_the_red_2x6_on_red_in_a_second_round_of_duels() {
    assert_salfd_learns(&example("stack_2x6_red"), 5_794_486_681_459_184_474);
}

/// The evaluation's trial 16 of the bridge (seed 0): the second dark grey 2x4 pressed onto the
/// first read 1.6 to 1.9 layers (the one under it 0.5 high, itself 0.2 low): no cell rose by
/// the 0.3 a rise takes, the step was taken for depth noise and every later one went one out.
/// Its top read 0.8 over the twin's render of the plan so far.
#[test]
fn salfd_learns_a_2x4_pressed_onto_one_that_reads_high() {
    assert_salfd_learns(&example("bridge"), 17_292_605_873_313_133_486);
}

/// The evaluation's trial 8 of the human (seed 0): the 1x2 on his hand nine layers up lost
/// the back rows of its first stud to the flying pixels on its edge, which read the plate under
/// the hand; with them the duel took the brick's top as read eight layers low, and a 1x1 on its
/// second stud won.
#[test]
fn salfd_takes_the_1x2_on_the_humans_hand_whose_back_rows_the_camera_lost() {
    assert_salfd_learns(&example("human"), 9_530_166_039_232_060_235);
}

/// The evaluation's trial 10 of the human (seed 0): his black 2x2 head lost most of its depth
/// returns (black), and what the camera read of it rose too little between the keyframes for
/// the rise; over the twin's render of the plan so far it rose.
#[test]
fn salfd_learns_the_humans_black_head() {
    assert_salfd_learns(&example("human"), 14_684_937_416_268_937_474);
}

/// The evaluation's trial 19 of the pyramid (seed 0): between two keyframes, cells on old
/// bricks that read 0.45 high moved up 0.1–0.25, alone, to over half a layer above the twin's
/// render of the plan: no brick's top (a first version of the rise over the plan took a 1x1
/// there and put every later step one out).
#[test]
fn salfd_takes_no_step_for_lone_cells_over_bricks_that_read_high() {
    assert_salfd_learns(&example("pyramid"), 14_595_380_081_099_839_153);
}

/// Trial 7 of the bridge in a held-out evaluation of four prompts (seed 1, trials seeded
/// by their index): the black 2x6 corbel reaching over the plate from its pier lost
/// a duel to a 2x4 on its middle. The plate-wide registration left the keyframes a quarter of
/// a stud off there (the camera, turned, saw past the corbel's far row); registered in that
/// window against the twin's render, they are not.
#[test]
fn salfd_takes_the_black_corbel_over_the_plate_not_the_2x4_on_its_middle() {
    assert_salfd_learns(&example("bridge"), 7_731_762_941_764_158_182);
}

/// Trial 9 of the bridge in a held-out evaluation of four prompts (seed 1, trials seeded
/// by their index): the red 2x4 on the corbels read half a stud toward the camera
/// (what the plate-wide registration left, and its own depth offset), its third row's cells
/// rose, and the rise, the verifier and the duels took it a stud out.
#[test]
fn salfd_takes_the_red_2x4_where_it_went_not_a_row_toward_the_camera() {
    assert_salfd_learns(&example("bridge"), 1_335_302_730_827_994_718);
}

/// The evaluation's trial 17 of the bridge (seed 0): between two keyframes with no brick
/// placed, the plate deep in the slot between the corbels, seen past one of them in one
/// keyframe and not the other, rose to no height a brick's top there would read; a black 1x1
/// verified at 0.90 was taken and put every later step one out.
#[test]
fn salfd_takes_no_step_where_the_depth_rose_to_no_brick_top() {
    assert_salfd_learns(&example("bridge"), 557_049_719_092_584_527);
}

/// The evaluation's trial 3 of the human (seed 0): the yellow 1x2 pressed onto his yellow arm
/// beat the 2x2 taken in their duel (4 votes to none), but a 1x1 under both gathered more votes
/// over all its duels by agreeing with each where the other differed, beat neither clearly,
/// and the 2x2 stayed.
#[test]
fn salfd_takes_the_1x2_on_the_humans_arm_not_the_2x2_covering_it() {
    assert_salfd_learns(&example("human"), 4_637_762_881_382_116_127);
}

/// Trial 11 of the yellow 1x6 tower in a fresh evaluation (seed 1): the
/// fourth brick, pressed on the third, read 3.6 to 3.95 layers (its depth offset low, the
/// third's high), under the half layer the change detection asks of a cell's mean; the step
/// went unlearned and every later one a layer out.
#[test]
fn salfd_learns_a_tower_brick_that_rose_a_third_of_a_layer() {
    assert_salfd_learns(&example("stack_1x6_yellow"), 17_469_349_204_655_849_072);
}

/// Bridge trial 10 of the fresh evaluation (seed 1): the first pier's second dark grey 2x4,
/// pressed onto the first, changed the depth alone, and the twin's render of it scored 0.29,
/// under the 0.7 a depth-only step asked; the plan without it scored 0.0000017. The step went
/// unlearned and every later one a brick out.
#[test]
fn salfd_learns_a_depth_only_brick_the_plan_without_it_cannot_explain() {
    assert_salfd_learns(&example("bridge"), 2_385_856_860_711_135_613);
}

/// Bridge trial 3 of the fresh evaluation (seed 1): eight cells hidden behind the pier changed
/// between two keyframes as much as the eight of the red 2x4 pressed onto the black deck, and
/// were found first; the patch was cut around them and a green 1x2 taken on the plate.
#[test]
fn salfd_cuts_the_patch_around_cells_the_camera_saw_change() {
    assert_salfd_learns(&example("bridge"), 7_393_642_243_933_495_438);
}

/// Chair trial 15 of the fresh evaluation (seed 1): the camera read the whole window 0.5 to 0.7
/// layers high, and the seat's second 2x6 at 4.84 to 5.02, more than the 0.8 over its top a
/// cell may read to show it; nothing explained the rise, and a 1x6 was taken.
#[test]
fn salfd_reads_a_brick_top_as_high_as_the_camera_read_the_window() {
    assert_salfd_learns(&example("chair"), 493_451_402_765_437_473);
}

/// Human trial 3 of the fresh evaluation (seed 1): a blue 2x4 over the gap between the legs was
/// accepted at 0.99 for the 2x2 pressed onto the near one (the far leg's face lent the gap's
/// first row a blue top), though the camera saw past its top on the gap's second row.
#[test]
fn salfd_takes_no_brick_whose_top_the_camera_saw_past() {
    assert_salfd_learns(&example("human"), 9_056_053_348_289_634_509);
}

/// Human trial 8 of the evaluation (seed 0): the window of the yellow 1x2 pressed onto his
/// yellow hand nine layers up, seen through the plate-wide registration, sat a third of a stud
/// off the twin's render, and every colour scored under 0.02 (an orange one was taken). Scored
/// through the registration refined on the window too, it is taken yellow.
#[test]
fn salfd_takes_the_yellow_1x2_on_the_humans_hand_yellow() {
    assert_salfd_learns(&example("human"), 1_335_302_730_827_994_718);
}

/// Human trial 14 of the evaluation (seed 0): his black 2x2 head scored 0.07 and a black 2x4
/// over it, 0.33, was taken.
#[test]
fn salfd_takes_the_humans_2x2_head_not_a_2x4_over_it() {
    assert_salfd_learns(&example("human"), 12_677_863_645_857_594_230);
}

/// Human trial 13 of the fresh evaluation (seed 2): the yellow 1x2 on his arm scored best
/// (0.38) through the plate-wide registration, and the colour read off its top there, orange
/// (0.09), replaced it.
#[test]
fn salfd_reads_the_humans_yellow_hand_yellow() {
    assert_salfd_learns(&example("human"), 14_114_708_990_752_734_112);
}

/// Human trial 17 of the fresh evaluation (seed 2): between two keyframes of the same state (a
/// hand passing over between them) the depth "rose" in the deep slot beside his hand, and a
/// white 1x1 there scored 0.91; so did the plan without it.
#[test]
fn salfd_takes_no_step_the_plan_without_it_explains_as_well() {
    assert_salfd_learns(&example("human"), 2_602_484_207_314_938_741);
}

/// Trial 7 of the red 1x8 tower (seed 0): through the registration refined on the window alone
/// (matched on colour, the tower's shaded side pulling it), the 1x8 pressed onto the tower read
/// half a stud off and scored 0.29, and a 1x6 at 0.97 was taken; through the plate-wide one it
/// scores 0.998.
#[test]
fn salfd_takes_the_red_1x8_on_its_tower_not_a_1x6() {
    assert_salfd_learns(&example("stack_1x8_red"), 1_557_079_817_353_284_272);
}

/// Human trial 0 of the fresh evaluation (seed 2): the blue 2x2 on his near leg, which explains
/// the rise wholly, scored 0.91 (under δ_s), and a blue 1x1 beside it that explains none of the
/// rise — one of the heads' own candidates, which the fit did not skip — scored 0.97 and was
/// taken.
#[test]
fn salfd_skips_the_heads_candidates_that_explain_none_of_the_rise() {
    assert_salfd_learns(&example("human"), 16_491_094_976_904_918_990);
}

/// Ri trial 18 of the fresh evaluation (seed 3): step 5's yellow 1x2 scored 0.63 and a lime 2x2
/// over it 0.30, which the rise explained twice as well and was taken; its duel gave back the
/// 1x2's placement in the lime of the shape it beat. Then step 7's blue 2x2 passed δ_s over the
/// blue 1x2 placed inside it, which was never verified and so never heard in the duels.
#[test]
fn salfd_takes_the_colour_the_verifier_saw_and_hears_the_bricks_an_accepted_one_covers() {
    assert_salfd_learns(&example("ri"), 5_482_329_070_491_792_409);
}

/// Human trial 10 of the fresh evaluation (seed 2): step 16's yellow 1x2 on his hand nine
/// layers up read its far half-stud as the plate seen under the hand, before and after, so the
/// rise held one of its two cells. It was the eleventh placement by fit, left out of the duels
/// of the 1x1 taken that it covers, and there the far half-stud voted for the 1x1.
#[test]
fn salfd_takes_the_1x2_on_the_humans_hand_whose_far_half_stud_the_camera_saw_past() {
    assert_salfd_learns(&example("human"), 17_299_578_890_712_986_884);
}
