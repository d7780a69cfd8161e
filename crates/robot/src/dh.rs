//! The FANUC LR Mate 200iD/7L's standard Denavit–Hartenberg table and its tool rows.
//!
//! Rows are `(θ offset, d, a, α)` in metres and radians, as in the authors' `FANUC_DH.txt`.
//! The first DH frame sits [`BASE_HEIGHT`] above the robot's mounting frame (`FANUC_base.txt`).

use std::f64::consts::{FRAC_PI_2, PI};

use crate::error::RobotError;

/// Height of the first DH frame above the robot's mounting frame, metres.
pub const BASE_HEIGHT: f64 = 0.33;

/// One standard DH row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow {
    /// Added to the joint angle, radians.
    pub theta_offset: f64,
    /// Offset along the previous z axis, metres.
    pub d: f64,
    /// Length along the new x axis, metres.
    pub a: f64,
    /// Twist about the new x axis, radians.
    pub alpha: f64,
}

impl DhRow {
    const fn new(theta_offset: f64, d: f64, a: f64, alpha: f64) -> DhRow {
        DhRow {
            theta_offset,
            d,
            a,
            alpha,
        }
    }
}

/// The five arm rows (joints 1 to 5); the sixth row depends on the tool.
pub const ARM_ROWS: [DhRow; 5] = [
    DhRow::new(0.0, 0.0, 0.05, -FRAC_PI_2),
    DhRow::new(-FRAC_PI_2, 0.0, 0.44, PI),
    DhRow::new(0.0, 0.0, 0.035, -FRAC_PI_2),
    DhRow::new(0.0, -0.42, 0.0, FRAC_PI_2),
    DhRow::new(0.0, 0.0, 0.0, -FRAC_PI_2),
];

/// Which frame the sixth DH row ends in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ToolFrame {
    /// The bare flange (`FANUC_DH.txt`): d = −0.08.
    Flange,
    /// The LEGO tool's tip (`FANUC_tool_DH.txt`): d = −0.1942; approach, press and lift poses.
    Tool,
    /// The assembly twist pivot (`FANUC_tool_assemble_DH.txt`): d = −0.1942, a = 0.0078.
    Assemble,
    /// The disassembly twist pivot (`FANUC_tool_disassemble_DH.txt`): d = −0.2038, one brick
    /// height below the tip.
    Disassemble,
}

impl ToolFrame {
    /// Every tool frame, with the authors' file name for each.
    pub const ALL: [(ToolFrame, &'static str); 4] = [
        (ToolFrame::Flange, "FANUC_DH.txt"),
        (ToolFrame::Tool, "FANUC_tool_DH.txt"),
        (ToolFrame::Assemble, "FANUC_tool_assemble_DH.txt"),
        (ToolFrame::Disassemble, "FANUC_tool_disassemble_DH.txt"),
    ];

    /// The sixth DH row for this frame.
    pub const fn last_row(self) -> DhRow {
        match self {
            ToolFrame::Flange => DhRow::new(0.0, -0.08, 0.0, PI),
            ToolFrame::Tool => DhRow::new(0.0, -0.1942, 0.0, PI),
            ToolFrame::Assemble => DhRow::new(0.0, -0.1942, 0.0078, PI),
            ToolFrame::Disassemble => DhRow::new(0.0, -0.2038, 0.0, PI),
        }
    }

    /// All six rows for this frame.
    pub fn table(self) -> [DhRow; 6] {
        let [r1, r2, r3, r4, r5] = ARM_ROWS;
        [r1, r2, r3, r4, r5, self.last_row()]
    }
}

/// Parses a DH table in the authors' text layout: one row per line, four numbers separated by
/// white space (`θ offset d a α`).
pub fn parse_table(text: &str, source: &str) -> Result<Vec<DhRow>, RobotError> {
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let values: Result<Vec<f64>, _> = line.split_whitespace().map(str::parse).collect();
        match values.as_deref() {
            Ok([t, d, a, alpha]) => rows.push(DhRow::new(*t, *d, *a, *alpha)),
            _ => {
                return Err(RobotError::Parse {
                    source_name: source.to_string(),
                    reason: format!("line {}: expected four numbers, found {line:?}", n + 1),
                });
            }
        }
    }
    Ok(rows)
}
