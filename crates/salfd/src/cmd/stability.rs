//! `salfd stability PLAN [--json]`: whether every state of building the plan, and of taking it
//! apart in reverse, stands; per step the verdict and the weakest brick. Exit 0 when every state
//! stands, 1 when one falls, 2 when the plan cannot be read or analysed.

use std::process::ExitCode;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use lego::Structure;
use lego::stability::{self, Analysis, SequenceAnalysis};
use serde_json::{Map, Value, json};

use super::plan_args::PlanArgs;

/// Arguments of `salfd stability`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    plan: PlanArgs,
    /// Print the result as JSON (per state: verdict, peak utilisation, weakest brick; per brick
    /// of the finished structure: score and status).
    #[arg(long)]
    json: bool,
}

/// Runs `salfd stability`.
pub fn run(args: Args) -> Result<ExitCode> {
    let structure = args.plan.read()?;
    let name = args.plan.plan.display().to_string();
    let progress = ProgressBar::new(structure.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} states {elapsed}")
            .expect("valid progress template"),
    );
    let sequence =
        stability::analyse_sequence_with_progress(&structure, |k| progress.set_position(k as u64))
            .with_context(|| format!("{name}: cannot analyse the plan's stability"))?;
    progress.finish_and_clear();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&name, &structure, &sequence))?
        );
    } else {
        print_report(&name, &structure, &sequence);
    }
    Ok(if sequence.all_stand() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn verdict_word(state: &Analysis) -> &'static str {
    if state.stands() { "stands" } else { "FALLS" }
}

fn print_report(name: &str, structure: &Structure, sequence: &SequenceAnalysis) {
    println!("{name}: {} bricks", structure.len());
    println!("assembly (state after each step):");
    for (k, state) in sequence.states.iter().enumerate() {
        println!(
            "  step {:>3}: {:<6} peak {:.3}  weakest {}",
            k + 1,
            verdict_word(state),
            state.peak_utilisation,
            state.weakest_words(&structure.bricks)
        );
    }
    let n = structure.len();
    match sequence.first_disassembly_fall() {
        None => println!("disassembly: every state stands (the assembly states in reverse)"),
        Some(removed) => println!(
            "disassembly: FALLS after removing {removed} of {n} bricks (the state after step {})",
            n - removed
        ),
    }
    match sequence.first_assembly_fall() {
        None => println!("{name}: every state stands"),
        Some(step) => println!("{name}: falls, first after assembly step {step}"),
    }
}

/// A state's verdict, peak utilisation and weakest brick.
fn state_fields(structure: &Structure, state: &Analysis) -> Map<String, Value> {
    let weakest = state.weakest().map(|i| {
        json!({
            "step": i + 1,
            "brick": structure.bricks[i].to_string(),
            "score": state.bricks[i].score,
            "status": state.bricks[i].status,
        })
    });
    let mut fields = Map::new();
    fields.insert("verdict".into(), json!(state.verdict()));
    fields.insert("peak_utilisation".into(), json!(state.peak_utilisation));
    fields.insert("weakest".into(), json!(weakest));
    fields
}

fn report_json(name: &str, structure: &Structure, sequence: &SequenceAnalysis) -> Value {
    let n = structure.len();
    let assembly: Vec<Value> = sequence
        .states
        .iter()
        .enumerate()
        .map(|(k, state)| {
            let mut entry = Map::new();
            entry.insert("step".into(), json!(k + 1));
            entry.extend(state_fields(structure, state));
            Value::Object(entry)
        })
        .collect();
    let disassembly: Vec<Value> = (0..n)
        .map(|removed| {
            json!({
                "removed": removed,
                "state_after_step": n - removed,
                "verdict": sequence.after_removing(removed).map(Analysis::verdict),
            })
        })
        .collect();
    let finished = sequence.states.last().map(|state| {
        let bricks: Vec<Value> = state
            .bricks
            .iter()
            .enumerate()
            .map(|(i, b)| json!({ "step": i + 1, "score": b.score, "status": b.status }))
            .collect();
        json!({ "state": state_fields(structure, state), "bricks": bricks })
    });
    json!({
        "plan": name,
        "bricks": n,
        "all_stand": sequence.all_stand(),
        "first_assembly_fall": sequence.first_assembly_fall(),
        "first_disassembly_fall": sequence.first_disassembly_fall(),
        "finished": finished,
        "assembly": assembly,
        "disassembly": disassembly,
    })
}
