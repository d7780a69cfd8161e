//! FANUC ASCII programs (`.LS`): `/PROG`, `/ATTR`, `/MN` with one motion line per waypoint (each
//! preceded by a `!S<step> <STAGE>` comment), `/POS` with the joint angles in degrees as the
//! controller measures them (J3 from the horizontal), and `/END`. No dates are written, so the
//! same plan gives the same file. [`parse`] reads such a program back.
//!
//! A joint move is `J P[n] v% FINE` (or `CNTk` where the plan blends through the waypoint, `k`
//! the share of the ramp blended, in percent); a straight move of a tool frame is `L P[n] v
//! mm/sec FINE` (`deg/sec` for a twist about its pivot, at the speed the plan gives it) after
//! `UTOOL_NUM=` selects that frame ([`TOOL_FRAMES`]), so that the controller, not the stream,
//! keeps the tool on its path. The controller rounds a `CNT` corner by its own rule; the stream
//! ([`crate::trajectory`]) is what the checks verify.

use crate::dh::ToolFrame;
use crate::error::RobotError;
use crate::kinematics::{angle_between, forward, to_controller_degrees};
use crate::motion::{Motion, Stage, Waypoint};
use crate::timed::Program;
use crate::trajectory::Segment;

/// The user tool frame numbers the programs use: 1 the tool tip, 2 the assembly pivot, 3 the
/// disassembly pivot (set them on the controller as [`TOOL_FRAMES`] gives them).
pub fn utool(frame: ToolFrame) -> u32 {
    match frame {
        ToolFrame::Flange => 0,
        ToolFrame::Tool => 1,
        ToolFrame::Assemble => 2,
        ToolFrame::Disassemble => 3,
    }
}

/// The user tool frames, with the name each is set under.
pub const TOOL_FRAMES: [(ToolFrame, &str); 3] = [
    (ToolFrame::Tool, "LEGO TIP"),
    (ToolFrame::Assemble, "ASSEMBLE PIVOT"),
    (ToolFrame::Disassemble, "DISASSEMBLE PIVOT"),
];

/// `frame`'s offset from the faceplate, millimetres along the faceplate's x and z axes to a tenth:
/// what its DH row adds to the flange's (the authors' tool rows).
pub fn tool_offset_mm(frame: ToolFrame) -> (f64, f64) {
    let (tool, flange) = (frame.last_row(), ToolFrame::Flange.last_row());
    let tenths = |metres: f64| (metres * 1e4).round() / 10.0;
    (tenths(tool.a), tenths(flange.d - tool.d))
}

/// The frame a user tool number names.
fn frame_of(number: u32) -> Option<ToolFrame> {
    TOOL_FRAMES
        .into_iter()
        .map(|(frame, _)| frame)
        .find(|&f| utool(f) == number)
}

/// The program text of `program`: joint moves at `speed_percent` of the joint speeds, straight
/// moves at the speed planned for them, blended (`CNT`) where the plan blends.
pub fn program(name: &str, comment: &str, program: &Program, speed_percent: u32) -> String {
    let waypoints = &program.waypoints;
    let mut mn: Vec<String> = TOOL_FRAMES
        .iter()
        .map(|&(frame, what)| {
            let (x, z) = tool_offset_mm(frame);
            format!("!UTOOL {} {what}: X {x} mm, Z {z} mm ;", utool(frame))
        })
        .collect();
    let mut tools = Vec::with_capacity(waypoints.len());
    let mut active = utool(ToolFrame::Tool);
    mn.push(format!("UTOOL_NUM={active} ;"));
    for (i, w) in waypoints.iter().enumerate() {
        mn.push(format!("!S{} {} ;", w.step, w.stage.name()));
        let termination = match program.blends.get(i).copied().unwrap_or(0.0) {
            share if share > 0.0 => format!("CNT{}", (share * 100.0).round() as u32),
            _ => "FINE".to_string(),
        };
        let line = match (w.motion, i.checked_sub(1).map(|k| &program.segments[k])) {
            (Motion::Linear(frame), Some(segment)) => {
                if utool(frame) != active {
                    active = utool(frame);
                    mn.push(format!("UTOOL_NUM={active} ;"));
                }
                format!(
                    "L P[{}] {} {termination} ;",
                    i + 1,
                    linear_speed(&waypoints[i - 1], w, frame, segment)
                )
            }
            _ => format!("J P[{}] {speed_percent}% {termination} ;", i + 1),
        };
        mn.push(line);
        tools.push(active);
    }
    let mut out = format!(
        "/PROG  {name}\n/ATTR\nOWNER\t\t= MNEDITOR;\nCOMMENT\t\t= \"{comment}\";\nPROG_SIZE\t= 0;\n\
         FILE_NAME\t= ;\nVERSION\t\t= 0;\nLINE_COUNT\t= {};\nMEMORY_SIZE\t= 0;\n\
         PROTECT\t\t= READ_WRITE;\nTCD:  STACK_SIZE\t= 0,\n      TASK_PRIORITY\t= 50,\n\
         \x20     TIME_SLICE\t= 0,\n      BUSY_LAMP_OFF\t= 0,\n      ABORT_REQUEST\t= 0,\n\
         \x20     PAUSE_REQUEST\t= 0;\nDEFAULT_GROUP\t= 1,*,*,*,*;\nCONTROL_CODE\t= 00000000 00000000;\n/MN\n",
        mn.len()
    );
    for (i, line) in mn.iter().enumerate() {
        out += &format!("{:4}:  {line}\n", i + 1);
    }
    out += "/POS\n";
    for (i, (w, tool)) in waypoints.iter().zip(tools).enumerate() {
        let j = to_controller_degrees(&w.q);
        out += &format!(
            "P[{}]{{\n   GP1:\n\tUF : 0, UT : {tool},\n\tJ1= {:.4} deg,\tJ2= {:.4} deg,\tJ3= {:.4} deg,\n\
             \tJ4= {:.4} deg,\tJ5= {:.4} deg,\tJ6= {:.4} deg\n}};\n",
            i + 1,
            j[0],
            j[1],
            j[2],
            j[3],
            j[4],
            j[5]
        );
    }
    out += "/END\n";
    out
}

/// The speed of a straight move of `frame` from `from` to `to` taking `segment`'s time: in mm/sec
/// where the frame travels a millimetre or more, else (a twist about its pivot) in deg/sec.
fn linear_speed(from: &Waypoint, to: &Waypoint, frame: ToolFrame, segment: &Segment) -> String {
    let (a, b) = (forward(&from.q, frame), forward(&to.q, frame));
    let mm = (b.translation.vector - a.translation.vector).norm() * 1e3;
    let deg = angle_between(&a.rotation, &b.rotation).to_degrees();
    let seconds = segment.duration().max(1e-3);
    if mm >= 1.0 {
        format!("{:.0}mm/sec", (mm / seconds).max(1.0))
    } else {
        format!("{:.0}deg/sec", (deg / seconds).max(1.0))
    }
}

/// Reads the waypoints back from a program written by [`program`]; `source` names it in errors.
pub fn parse(text: &str, source: &str) -> Result<Vec<Waypoint>, RobotError> {
    let fail = |line: usize, reason: String| RobotError::Parse {
        source_name: source.to_string(),
        reason: format!("line {}: {reason}", line + 1),
    };
    let lines: Vec<&str> = text.lines().collect();
    let section = |name: &str| lines.iter().position(|l| l.trim() == name);
    let (Some(mn), Some(pos)) = (section("/MN"), section("/POS")) else {
        return Err(fail(0, "no /MN and /POS sections".into()));
    };
    // /MN: (step, stage, position index) per motion line.
    let mut moves = Vec::new();
    let mut tag: Option<(usize, Stage)> = None;
    let mut active = utool(ToolFrame::Tool);
    for (n, line) in lines.iter().enumerate().take(pos).skip(mn + 1) {
        let body = line.split_once(':').map_or(*line, |(_, b)| b).trim();
        if let Some(comment) = body.strip_prefix("!S") {
            let comment = comment.trim_end_matches(';').trim();
            let (step, stage) = comment
                .split_once(' ')
                .ok_or_else(|| fail(n, format!("bad step comment {body:?}")))?;
            let step = step
                .parse()
                .map_err(|_| fail(n, format!("bad step in {body:?}")))?;
            let stage = Stage::from_name(stage.trim())
                .ok_or_else(|| fail(n, format!("unknown stage in {body:?}")))?;
            tag = Some((step, stage));
        } else if let Some(number) = body.strip_prefix("UTOOL_NUM=") {
            active = number
                .trim_end_matches(';')
                .trim()
                .parse()
                .map_err(|_| fail(n, format!("bad tool number in {body:?}")))?;
        } else if let Some((kind, rest)) = body.split_once(" P[") {
            let motion = match kind {
                "J" => Motion::Joint,
                "L" => Motion::Linear(
                    frame_of(active)
                        .ok_or_else(|| fail(n, format!("a straight move in user tool {active}")))?,
                ),
                _ => return Err(fail(n, format!("unknown motion {kind:?}"))),
            };
            let index: usize = rest
                .split_once(']')
                .and_then(|(i, _)| i.parse().ok())
                .ok_or_else(|| fail(n, format!("bad position reference in {body:?}")))?;
            let (step, stage) = tag
                .take()
                .ok_or_else(|| fail(n, "a motion line without its !S comment".into()))?;
            moves.push((n, step, stage, index, motion));
        }
    }
    // /POS: joint angles per position index.
    let mut positions = std::collections::BTreeMap::<usize, [f64; 6]>::new();
    let mut current: Option<(usize, [Option<f64>; 6])> = None;
    for (n, line) in lines.iter().enumerate().skip(pos + 1) {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix("P[") {
            let index = rest
                .split_once(']')
                .and_then(|(i, _)| i.parse().ok())
                .ok_or_else(|| fail(n, format!("bad position header {t:?}")))?;
            current = Some((index, [None; 6]));
        } else if t.starts_with("};") {
            let (index, values) = current
                .take()
                .ok_or_else(|| fail(n, "a position end without a start".into()))?;
            let mut deg = [0.0; 6];
            for (d, v) in deg.iter_mut().zip(values) {
                *d = v.ok_or_else(|| fail(n, format!("P[{index}] lacks a joint")))?;
            }
            positions.insert(index, deg);
        } else if let Some((_, values)) = current.as_mut() {
            for field in t.split(',') {
                let Some((key, value)) = field.split_once('=') else {
                    continue;
                };
                let key = key.trim();
                if let Some(j) = key.strip_prefix('J').and_then(|j| j.parse::<usize>().ok())
                    && (1..=6).contains(&j)
                {
                    let v = value.trim().trim_end_matches("deg").trim();
                    values[j - 1] = Some(
                        v.parse()
                            .map_err(|_| fail(n, format!("bad angle {value:?}")))?,
                    );
                }
            }
        }
    }
    moves
        .into_iter()
        .map(|(n, step, stage, index, motion)| {
            let mut deg = *positions
                .get(&index)
                .ok_or_else(|| fail(n, format!("P[{index}] is not in /POS")))?;
            deg[2] += deg[1];
            Ok(Waypoint {
                step,
                stage,
                q: deg.map(f64::to_radians),
                motion,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::program::{Options, build};
    use crate::storage::paper_workcell;

    #[test]
    fn a_program_reads_back_to_its_waypoints_and_moves() {
        let plan = crate::fixtures::one_brick();
        let programs = build(&plan, &paper_workcell(), &Options::default()).unwrap();
        let text = program("TEST", "test", &programs.assembly, 50);
        assert!(text.starts_with("/PROG  TEST\n/ATTR\n"));
        assert!(text.contains("J P[1] 50% FINE ;\n"), "home, a joint move");
        assert!(
            text.contains("J3= -44.1810 deg"),
            "the home J3 as the controller shows it"
        );
        // The press straight down in the tip's frame, the pick's twist about the disassembly
        // pivot, crossings blended.
        assert!(text.contains("UTOOL_NUM=3 ;"), "{text}");
        assert!(text.contains("mm/sec FINE ;") && text.contains("deg/sec FINE ;"));
        assert!(text.contains("% CNT"));
        assert!(text.ends_with("/END\n"));
        let back = parse(&text, "test").unwrap();
        assert_eq!(back.len(), programs.assembly.waypoints.len());
        for (a, b) in back.iter().zip(&programs.assembly.waypoints) {
            assert_eq!((a.step, a.stage, a.motion), (b.step, b.stage, b.motion));
            for (x, y) in a.q.iter().zip(b.q) {
                assert!((x - y).abs() < 1e-5);
            }
        }
        assert!(parse("/PROG X\n", "x").is_err());
    }
}
