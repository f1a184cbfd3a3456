//! Schedule to Dynamixel Protocol 1.0 SYNC_WRITE packets: a binary stream and a hex dump, and
//! readers that parse both back and verify every checksum.
//!
//! This file owns the bus-level export. Step `j` becomes one broadcast packet that sets Goal
//! Position and Moving Speed (addresses 30..=33, START 0x1E, L = 4) of every servo at once:
//!
//! ```text
//! FF FF FE LEN 83 1E 04 (ID PL PH SL SH) x N CHK      LEN = 5 N + 4; 12 servos: 68 bytes
//! ```
//!
//! ([`sync_write_goal_position_and_speed`], byte-exact against the manual's vectors). Send
//! packet `j` one step time before its step time `t_j` (see [`crate::schedule`]); a 12-servo
//! packet takes 0.68 ms at 1 Mbps. Moving Speed is RAM: resend after a reconnect.
//!
//! The binary file is the packets back to back. The hex dump is text, one packet per line:
//!
//! ```text
//! # comment lines start with '#'
//! t=0.000000 FF FF FE 18 83 1E 04 01 FF 03 9C 01 ...
//! ```

use crate::error::HardwareError;
use crate::protocol::{
    InstructionPacket, ServoId, parse_instruction_packets, sync_write_goal_position_and_speed,
};
use crate::schedule::Schedule;
use crate::units::{SpeedUnits, Ticks};

const FORMAT: &str = "SYNC_WRITE hex dump";

/// One SYNC_WRITE per step, in step order.
pub fn schedule_to_packets(schedule: &Schedule) -> Result<Vec<InstructionPacket>, HardwareError> {
    (0..schedule.steps().len())
        .map(|j| sync_write_goal_position_and_speed(&schedule.commands(j)))
        .collect()
}

/// The packets back to back: the binary file.
pub fn schedule_to_syncwrite_bytes(schedule: &Schedule) -> Result<Vec<u8>, HardwareError> {
    Ok(schedule_to_packets(schedule)?
        .iter()
        .flat_map(InstructionPacket::encode)
        .collect())
}

/// The hex dump: a comment header, then `t=<t_j> <bytes>` per step.
pub fn schedule_to_hex_dump(schedule: &Schedule) -> Result<String, HardwareError> {
    let packets = schedule_to_packets(schedule)?;
    let ids: Vec<String> = schedule
        .servo_ids()
        .iter()
        .map(|id| id.get().to_string())
        .collect();
    let mut text = format!(
        "# polyroll SYNC_WRITE schedule: {} packets, Goal Position + Moving Speed \
         (START 0x1E, L = 4) for servo IDs {}\n\
         # step time {:.6} s; send each packet one step time before its t (s)\n",
        packets.len(),
        ids.join(" "),
        schedule.step_s()
    );
    for (step, packet) in schedule.steps().iter().zip(&packets) {
        let bytes: Vec<String> = packet.encode().iter().map(|b| format!("{b:02X}")).collect();
        text.push_str(&format!("t={:.6} {}\n", step.time_s, bytes.join(" ")));
    }
    Ok(text)
}

/// The commands of one packet: `(id, goal, speed)` per servo, in packet order.
pub type SyncWriteCommands = Vec<(ServoId, Ticks, SpeedUnits)>;

/// Parses a binary SYNC_WRITE stream: every packet must be well formed with a correct checksum
/// (errors carry the byte offset) and a SYNC_WRITE of Goal Position and Moving Speed.
pub fn read_syncwrite_bytes(bytes: &[u8]) -> Result<Vec<SyncWriteCommands>, HardwareError> {
    parse_instruction_packets(bytes)?
        .iter()
        .map(InstructionPacket::goal_positions_and_speeds)
        .collect()
}

/// A hex dump read back: the step times and each line's packet commands.
#[derive(Debug, Clone, PartialEq)]
pub struct HexDump {
    /// `t=` of each line, in s.
    pub times_s: Vec<f64>,
    /// The bytes of every line, back to back (the binary stream).
    pub bytes: Vec<u8>,
    /// The decoded commands of each line.
    pub packets: Vec<SyncWriteCommands>,
}

/// Parses a hex dump: each non-comment line must be `t=<s>` and exactly one valid SYNC_WRITE
/// packet (checksum verified); errors carry the 1-based line.
pub fn parse_hex_dump(text: &str) -> Result<HexDump, HardwareError> {
    let mut dump = HexDump {
        times_s: Vec::new(),
        bytes: Vec::new(),
        packets: Vec::new(),
    };
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = raw.trim();
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        let malformed = |reason: String| HardwareError::MalformedExport {
            format: FORMAT,
            line,
            reason,
        };
        let mut tokens = content.split_whitespace();
        let time_s: f64 = tokens
            .next()
            .and_then(|t| t.strip_prefix("t="))
            .and_then(|t| t.parse().ok())
            .ok_or_else(|| malformed("expected t=<seconds> first".into()))?;
        let bytes = tokens
            .map(|token| {
                u8::from_str_radix(token, 16)
                    .ok()
                    .filter(|_| token.len() == 2)
                    .ok_or_else(|| malformed(format!("{token:?} is not a hex byte")))
            })
            .collect::<Result<Vec<u8>, _>>()?;
        let packets = read_syncwrite_bytes(&bytes).map_err(|err| malformed(err.to_string()))?;
        let [packet] = <[SyncWriteCommands; 1]>::try_from(packets).map_err(|packets| {
            malformed(format!("{} packets on one line, expected 1", packets.len()))
        })?;
        dump.times_s.push(time_s);
        dump.bytes.extend_from_slice(&bytes);
        dump.packets.push(packet);
    }
    Ok(dump)
}
