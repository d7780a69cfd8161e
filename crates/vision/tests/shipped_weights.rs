//! The shipped weights (embedded from `assets/weights/`) reach the model card's figures on a
//! small held-out set made now: the first demonstrations and steps of the card's own held-out
//! set (same seed), within margins of about three standard errors at these sample sizes; the
//! keyframe figures in every world among them.

use vision::training::heldout::{self, HeldOut, HeldOutConfig};
use vision::weights::{Network, WeightsSource};
use vision::{ExtractorConfig, KeyframeNetConfig, VerifierConfig};

fn card() -> HeldOut {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/weights/card.json"
    );
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{path}: the model card's figures are missing: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Three standard errors of a rate `p` measured on `n` samples.
fn three_standard_errors(p: f32, n: f32) -> f32 {
    3.0 * (p * (1.0 - p) / n).sqrt()
}

fn mean(values: impl Iterator<Item = f32>) -> f32 {
    let values: Vec<f32> = values.collect();
    values.iter().sum::<f32>() / values.len().max(1) as f32
}

#[test]
fn the_shipped_weights_reach_the_model_cards_figures() {
    let card = card();
    let device = vision::device();
    let source = WeightsSource::Embedded;
    let keyframe = source
        .load(Network::Keyframe, KeyframeNetConfig::new().init(&device))
        .expect("shipped keyframe weights");
    let extractor = source
        .load(Network::Extractor, ExtractorConfig::new().init(&device))
        .expect("shipped extractor weights");
    let verifier = source
        .load(Network::Verifier, VerifierConfig::new().init(&device))
        .expect("shipped verifier weights");
    let config = HeldOutConfig {
        demos: 2,
        world_demos: 2,
        steps: 80,
        world_steps: 30,
        ..HeldOutConfig::card()
    };
    let now = heldout::measure(&keyframe, &extractor, &verifier, &config);
    let report = format!("now {now:#?}\ncard {card:#?}");
    assert!(
        now.keyframe_frame_accuracy >= card.keyframe_frame_accuracy - 0.03,
        "{report}"
    );
    let recall = |f: &HeldOut| mean(f.keyframe_demos.iter().map(|d| d.recall));
    let precision = |f: &HeldOut| mean(f.keyframe_demos.iter().map(|d| d.precision));
    assert!(recall(&now) >= recall(&card) - 0.1, "{report}");
    assert!(precision(&now) >= precision(&card) - 0.1, "{report}");
    // Per world, the same first demonstrations the card measured: their figures again, within
    // a stretch or two of rounding at probabilities near 0.5.
    for (now, card) in now.keyframe_worlds.iter().zip(&card.keyframe_worlds) {
        assert_eq!(now.world, card.world);
        let same = &card.per_demo[..now.per_demo.len()];
        let mean_of = |demos: &[heldout::DemoKeyframes], f: fn(&heldout::DemoKeyframes) -> f32| {
            mean(demos.iter().map(f))
        };
        for (name, f) in [
            (
                "recall",
                (|d| d.recall) as fn(&heldout::DemoKeyframes) -> f32,
            ),
            ("precision", |d| d.precision),
        ] {
            let (got, want) = (mean_of(&now.per_demo, f), mean_of(same, f));
            assert!(
                (got - want).abs() <= 0.1,
                "{} keyframe {name}: {got:.3} now, {want:.3} on the card's same demonstrations",
                now.world
            );
        }
    }
    assert_eq!(now.keyframe_worlds.len(), HeldOutConfig::WORLDS.len());
    assert_eq!(now.step_worlds.len(), HeldOutConfig::WORLDS.len());
    let pairs = std::iter::once((&now.steps, &card.steps))
        .chain(now.step_worlds.iter().zip(&card.step_worlds));
    for (now, card) in pairs {
        assert_eq!(now.world, card.world);
        let steps = now.extract_steps as f32;
        let report = format!("steps of {}: now {now:#?}\ncard {card:#?}", now.world);
        let within = |got: f32, want: f32| got >= want - three_standard_errors(want, steps);
        assert!(within(now.extract_top1, card.extract_top1), "{report}");
        assert!(within(now.extract_top5, card.extract_top5), "{report}");
        assert!(
            now.position_error.p50 <= card.position_error.p50 + 0.15,
            "{report}"
        );
        assert!(now.verify_roc_auc >= card.verify_roc_auc - 0.03, "{report}");
        assert!(
            now.verify_accuracy >= card.verify_accuracy - 0.06,
            "{report}"
        );
    }
}
