use learn::{LearnOptions, Learner, Method};
use lego::generate::{GenerateOptions, random_plan_between};
use rgbd::RecordingInfo;
use twin::{DemoOptions, Demonstration, World};
use vision::Networks;
use vision::weights::WeightsSource;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let world = World::named(&args[0])
        .unwrap_or_else(|| World::read(std::path::Path::new(&args[0])).unwrap());
    let plan_seed: u64 = args[1].parse().unwrap();
    let options = GenerateOptions {
        max_layers: 7,
        ..GenerateOptions::default()
    };
    let plan = random_plan_between(plan_seed, 8..=20, &options).unwrap();
    let demo = Demonstration::new(
        &plan,
        DemoOptions {
            seed: plan_seed,
            world,
            ..DemoOptions::new(plan.plate)
        },
    );
    let nets = Networks::load(&WeightsSource::Embedded).unwrap();
    let info = RecordingInfo::new(
        demo.real().camera,
        demo.options().fps,
        demo.len(),
        plan.plate,
    );
    let mut learner = Learner::for_method(&info, LearnOptions::new(Method::Salfd), &nets).unwrap();
    for frame in demo.frames() {
        learner.push(frame.label.index, frame.rgbd).unwrap();
    }
    let l = learner.finish().unwrap();
    println!(
        "keyframes {:?} unlearned {:?}",
        l.keyframes.iter().map(|k| k.frame).collect::<Vec<_>>(),
        l.unlearned
    );
    let short = |b: &lego::Brick| {
        format!(
            "{:?} {:?} ({},{},{}) {:?}",
            b.kind, b.colour, b.x, b.y, b.z, b.ori
        )
    };
    let right = l
        .steps
        .iter()
        .zip(&plan.bricks)
        .filter(|(s, t)| &s.brick == *t)
        .count();
    let among = l
        .steps
        .iter()
        .zip(&plan.bricks)
        .filter(|(s, t)| s.candidates.iter().any(|c| &c.brick == *t))
        .count();
    println!(
        "SUMMARY {} plan {plan_seed}: {right} of {} right, truth among candidates in {among}, unsure {}",
        args[0],
        plan.bricks.len(),
        l.steps.iter().filter(|s| s.unsure).count()
    );
    if args.len() > 2 {
        return;
    }
    for (i, s) in l.steps.iter().enumerate() {
        let t = plan.bricks.get(i);
        let ok = Some(&s.brick) == t;
        println!(
            "step {}: {} truth {} | got {} score {:?} unsure {}",
            i + 1,
            if ok { "ok" } else { "WRONG" },
            t.map(short).unwrap_or_default(),
            short(&s.brick),
            s.score,
            s.unsure
        );
        if !ok {
            let truth_rank = s.candidates.iter().position(|c| Some(&c.brick) == t);
            println!(
                "    truth among candidates at {:?} of {}",
                truth_rank,
                s.candidates.len()
            );
            if let Some(r) = truth_rank {
                let c = &s.candidates[r];
                println!(
                    "    truth: conf {:.2} fit {:?} score {:?} skip {:?}",
                    c.confidence, c.fit, c.score, c.skipped
                );
            }
            for c in s.candidates.iter().take(4) {
                println!(
                    "    {} conf {:.2} fit {:?} score {:?} skip {:?}",
                    short(&c.brick),
                    c.confidence,
                    c.fit,
                    c.score,
                    c.skipped
                );
            }
        }
    }
}
