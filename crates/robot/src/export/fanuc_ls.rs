//! FANUC ASCII programs (`.LS`): `/PROG`, `/ATTR`, `/MN` with one `J P[n] v% FINE ;` line per
//! waypoint (each preceded by a `!S<step> <STAGE>` comment), `/POS` with the joint angles in
//! degrees as the controller measures them (J3 from the horizontal), and `/END`. No dates are
//! written, so the same plan gives the same file. [`parse`] reads such a program back.

use crate::error::RobotError;
use crate::kinematics::to_controller_degrees;
use crate::motion::{Stage, Waypoint};

/// The program text.
pub fn program(name: &str, comment: &str, waypoints: &[Waypoint], speed_percent: u32) -> String {
    let mut mn = Vec::with_capacity(2 * waypoints.len());
    for (i, w) in waypoints.iter().enumerate() {
        mn.push(format!("!S{} {} ;", w.step, w.stage.name()));
        mn.push(format!("J P[{}] {speed_percent}% FINE ;", i + 1));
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
    for (i, w) in waypoints.iter().enumerate() {
        let j = to_controller_degrees(&w.q);
        out += &format!(
            "P[{}]{{\n   GP1:\n\tUF : 0, UT : 1,\n\tJ1= {:.4} deg,\tJ2= {:.4} deg,\tJ3= {:.4} deg,\n\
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
        } else if let Some(rest) = body.strip_prefix("J P[") {
            let index: usize = rest
                .split_once(']')
                .and_then(|(i, _)| i.parse().ok())
                .ok_or_else(|| fail(n, format!("bad position reference in {body:?}")))?;
            let (step, stage) = tag
                .take()
                .ok_or_else(|| fail(n, "a motion line without its !S comment".into()))?;
            moves.push((n, step, stage, index));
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
        .map(|(n, step, stage, index)| {
            let mut deg = *positions
                .get(&index)
                .ok_or_else(|| fail(n, format!("P[{index}] is not in /POS")))?;
            deg[2] += deg[1];
            Ok(Waypoint {
                step,
                stage,
                q: deg.map(f64::to_radians),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::home;

    #[test]
    fn a_program_reads_back_to_its_waypoints() {
        let mut q = home();
        q[2] = 3.5;
        let waypoints = vec![
            Waypoint {
                step: 1,
                stage: Stage::Home,
                q: home(),
            },
            Waypoint {
                step: 1,
                stage: Stage::Press,
                q,
            },
        ];
        let text = program("TEST", "test", &waypoints, 50);
        assert!(text.starts_with("/PROG  TEST\n/ATTR\n"));
        assert!(text.contains("   2:  J P[1] 50% FINE ;\n"));
        assert!(
            text.contains("J3= -44.1810 deg"),
            "the home J3 as the controller shows it"
        );
        assert!(text.ends_with("/END\n"));
        let back = parse(&text, "test").unwrap();
        assert_eq!(back.len(), 2);
        for (a, b) in back.iter().zip(&waypoints) {
            assert_eq!((a.step, a.stage), (b.step, b.stage));
            for (x, y) in a.q.iter().zip(b.q) {
                assert!((x - y).abs() < 1e-5);
            }
        }
        assert!(parse("/PROG X\n", "x").is_err());
    }
}
