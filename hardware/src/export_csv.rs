//! Schedule CSV: one row per step, the time, then the Goal Position and Moving Speed per servo.
//!
//! This file owns the plain-text table a host program (or a spreadsheet) plays:
//!
//! ```text
//! t_s,goal_1,speed_1,goal_2,speed_2,...      header: one goal/speed pair per servo ID
//! 0.000000,1023,412,...                      t_j in s (6 decimals), ticks, speed units
//! ```
//!
//! Row `j` means "be at these goals at `t_s`" (see [`crate::schedule`]): send it, goals and
//! speeds together, one step time before `t_s` (a looping player sends row `j + 1` at row `j`'s
//! time). Speed 0 appears only for a schedule built with "no speed control". The reader
//! ([`parse_schedule_csv`]) checks the header, every ID, tick and speed range, and reports the
//! 1-based line of any error.

use crate::error::HardwareError;
use crate::protocol::ServoId;
use crate::schedule::Schedule;
use crate::units::{SpeedUnits, Ticks};

const FORMAT: &str = "schedule CSV";

/// The schedule as CSV text (header, then one row per step, `\n` line endings).
pub fn schedule_to_csv(schedule: &Schedule) -> String {
    let mut text = String::from("t_s");
    for id in schedule.servo_ids() {
        text.push_str(&format!(",goal_{0},speed_{0}", id.get()));
    }
    text.push('\n');
    for step in schedule.steps() {
        text.push_str(&format!("{:.6}", step.time_s));
        for (goal, speed) in step.goals.iter().zip(&step.speeds) {
            text.push_str(&format!(",{},{}", goal.get(), speed.get()));
        }
        text.push('\n');
    }
    text
}

/// One row read back: the step time and each servo's (goal, speed), in header order.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvRow {
    /// t_j, in s.
    pub time_s: f64,
    /// Goal Position and Moving Speed per servo, in the header's ID order.
    pub commands: Vec<(Ticks, SpeedUnits)>,
}

/// A schedule CSV read back.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvSchedule {
    /// Servo IDs, in column order.
    pub servo_ids: Vec<ServoId>,
    /// The rows, in file order.
    pub rows: Vec<CsvRow>,
}

/// Reads schedule CSV text (as [`schedule_to_csv`] writes it; `\r\n` accepted, blank lines
/// skipped).
pub fn parse_schedule_csv(text: &str) -> Result<CsvSchedule, HardwareError> {
    let malformed = |line: usize, reason: String| HardwareError::MalformedExport {
        format: FORMAT,
        line,
        reason,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(index, line)| (index + 1, line.trim_end_matches('\r')))
        .filter(|(_, line)| !line.trim().is_empty());
    let Some((header_line, header)) = lines.next() else {
        return Err(malformed(
            1,
            "empty file, expected the header t_s,goal_<id>,...".into(),
        ));
    };
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    if columns.first() != Some(&"t_s") || columns.len() < 3 || columns.len() % 2 == 0 {
        return Err(malformed(
            header_line,
            format!("expected t_s,goal_<id>,speed_<id>,... found {header:?}"),
        ));
    }
    let mut servo_ids = Vec::new();
    for pair in columns[1..].chunks_exact(2) {
        let id_of = |name: &str, prefix: &str| {
            name.strip_prefix(prefix)
                .and_then(|raw| raw.parse::<u8>().ok())
                .ok_or_else(|| {
                    malformed(header_line, format!("column {name:?} is not {prefix}<id>"))
                })
        };
        let goal_id = id_of(pair[0], "goal_")?;
        let speed_id = id_of(pair[1], "speed_")?;
        if goal_id != speed_id {
            return Err(malformed(
                header_line,
                format!("columns {} and {} name different servos", pair[0], pair[1]),
            ));
        }
        let id = ServoId::new(goal_id).map_err(|err| malformed(header_line, err.to_string()))?;
        if servo_ids.contains(&id) {
            return Err(malformed(
                header_line,
                format!("servo ID {id} appears twice"),
            ));
        }
        servo_ids.push(id);
    }
    let mut rows = Vec::new();
    for (line, text) in lines {
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != columns.len() {
            return Err(malformed(
                line,
                format!("{} fields, the header has {}", fields.len(), columns.len()),
            ));
        }
        let time_s: f64 = fields[0]
            .parse()
            .map_err(|_| malformed(line, format!("t_s {:?} is not a number", fields[0])))?;
        let commands = fields[1..]
            .chunks_exact(2)
            .map(|pair| {
                let integer = |raw: &str| {
                    raw.parse::<u16>().map_err(|_| {
                        malformed(line, format!("{raw:?} is not an integer 0..=65535"))
                    })
                };
                let goal = Ticks::new(integer(pair[0])?)
                    .map_err(|err| malformed(line, err.to_string()))?;
                let speed = SpeedUnits::from_register(integer(pair[1])?)
                    .map_err(|err| malformed(line, err.to_string()))?;
                Ok((goal, speed))
            })
            .collect::<Result<Vec<_>, HardwareError>>()?;
        rows.push(CsvRow { time_s, commands });
    }
    Ok(CsvSchedule { servo_ids, rows })
}
