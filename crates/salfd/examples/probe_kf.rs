use lego::generate::{GenerateOptions, random_plan_between};
use twin::{DemoOptions, Demonstration, World};
use vision::Networks;
use vision::keyframe_input::MotionWindow;
use vision::weights::WeightsSource;

fn auc(pos: &[f32], neg: &[f32]) -> f64 {
    let mut wins = 0.0;
    for &p in pos {
        for &n in neg {
            if p > n {
                wins += 1.0
            } else if p == n {
                wins += 0.5
            }
        }
    }
    wins / (pos.len() * neg.len()).max(1) as f64
}

fn main() {
    let world_name = std::env::args().nth(1).unwrap_or("randomized".into());
    let world = World::named(&world_name).unwrap();
    let nets = Networks::load(&WeightsSource::Embedded).unwrap();
    let options = GenerateOptions {
        max_layers: 7,
        ..GenerateOptions::default()
    };
    for s in 0..6u64 {
        let plan = random_plan_between(2_000_000 + s, 8..=20, &options).unwrap();
        let demo = Demonstration::new(
            &plan,
            DemoOptions {
                seed: 100 + s,
                world: world.clone(),
                ..DemoOptions::new(plan.plate)
            },
        );
        let mut window = MotionWindow::new(demo.options().fps);
        let mut p = Vec::new();
        let mut labels = Vec::new();
        for f in demo.frames() {
            labels.push(f.label.hand_or_brick_visible);
            if let Some(input) = window.push(&f.rgbd) {
                p.extend(nets.keyframe.operating(&[input]));
            }
        }
        let rest = window.finish();
        if !rest.is_empty() {
            p.extend(nets.keyframe.operating(&rest));
        }
        let (pos, neg): (Vec<f32>, Vec<f32>) = (
            p.iter()
                .zip(&labels)
                .filter(|(_, l)| **l)
                .map(|(p, _)| *p)
                .collect(),
            p.iter()
                .zip(&labels)
                .filter(|(_, l)| !**l)
                .map(|(p, _)| *p)
                .collect(),
        );
        let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len().max(1) as f32;
        let still_called_still =
            neg.iter().filter(|&&v| v < 0.5).count() as f32 / neg.len().max(1) as f32;
        let hand_called_hand =
            pos.iter().filter(|&&v| v >= 0.5).count() as f32 / pos.len().max(1) as f32;
        let mut sn = neg.clone();
        sn.sort_by(f32::total_cmp);
        let mut sp = pos.clone();
        sp.sort_by(f32::total_cmp);
        println!(
            "{world_name} demo {s}: frames {} hand {} | p(op) hand mean {:.3} still mean {:.3} | still<0.5 {:.2} hand>=0.5 {:.2} | AUC {:.3} | still p10/50/90 {:.3} {:.3} {:.3} | hand p10/50 {:.3} {:.3}",
            p.len(),
            pos.len(),
            mean(&pos),
            mean(&neg),
            still_called_still,
            hand_called_hand,
            auc(&pos, &neg),
            sn[sn.len() / 10],
            sn[sn.len() / 2],
            sn[sn.len() * 9 / 10],
            sp[sp.len() / 10],
            sp[sp.len() / 2]
        );
    }
}
