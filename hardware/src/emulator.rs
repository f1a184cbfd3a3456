//! An AX-12+ bus emulator: the servos polyroll talks to when there is no robot, and in the
//! tests, behind a real pseudo-terminal.
//!
//! Each emulated servo has the control-table fields polyroll uses (model number 12, firmware,
//! ID, return delay, angle limits, torque enable, compliance, goal, Moving Speed, torque limit,
//! present position / speed / load, voltage, temperature, moving, punch) and moves toward its
//! goal at its Moving Speed, capped at the no-load speed at the emulated supply voltage
//! (`ServoSpec`: 59 rpm x V / 12; Moving Speed 0 means that cap). It replies to PING, READ and
//! WRITE after the return delay and executes SYNC_WRITE silently, as the manual describes: a
//! goal outside the CW / CCW angle limits sets the angle-limit flag and is not applied; a write
//! to a read-only address sets the range flag; an instruction packet with a bad checksum is
//! answered with the checksum flag.
//!
//! Faults for tests and rehearsals ([`Faults`]): servos that are absent (simply not emulated),
//! replies dropped or corrupted (a flipped checksum), an overload on one servo (its replies
//! carry the overload flag and its torque goes off, as the real servo does), replies sent late.

use std::collections::BTreeMap;
use std::time::Duration;

use crate::control_table as ct;
use crate::protocol::{
    ServoId, StatusError, StatusErrors, StatusPacket, checksum, instruction_code,
};
use crate::servo::ServoSpec;
use crate::units::SPEED_UNITS_PER_TICK_PER_S;

/// Faults to inject, each counted down as it fires.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Faults {
    /// Replies to drop (not sent at all), the next ones first.
    pub drop_replies: u32,
    /// Replies to corrupt (checksum flipped).
    pub corrupt_replies: u32,
    /// Replies to send late, by `late_s`.
    pub late_replies: u32,
    /// How late, in s.
    pub late_s: f64,
    /// A servo that overloads after this many of its instructions: (id, count).
    pub overload: Option<(u8, u32)>,
}

impl Faults {
    /// Parses `drop:N`, `corrupt:N`, `late:N[@SECONDS]`, `overload:ID[@AFTER]`, comma separated.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut f = Faults {
            late_s: 0.1,
            ..Faults::default()
        };
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (kind, value) = item
                .split_once(':')
                .ok_or_else(|| format!("--fault {item:?}: expected kind:value"))?;
            let (value, at) = match value.split_once('@') {
                Some((v, a)) => (v, Some(a)),
                None => (value, None),
            };
            let count = |v: &str| {
                v.parse::<u32>()
                    .map_err(|_| format!("--fault {item}: {v:?} is not a count 0..=4294967295"))
            };
            match kind {
                "drop" => f.drop_replies = count(value)?,
                "corrupt" => f.corrupt_replies = count(value)?,
                "late" => {
                    f.late_replies = count(value)?;
                    if let Some(a) = at {
                        f.late_s = a
                            .parse::<f64>()
                            .ok()
                            .filter(|s| (0.0..=10.0).contains(s))
                            .ok_or_else(|| {
                                format!("--fault {item}: delay {a:?} s, allowed 0..=10")
                            })?;
                    }
                }
                "overload" => {
                    let id = value
                        .parse::<u8>()
                        .ok()
                        .filter(|&id| id <= ServoId::MAX_SERVO_ID)
                        .ok_or_else(|| {
                            format!("--fault {item}: servo ID {value:?}, allowed 0..=253")
                        })?;
                    f.overload = Some((id, at.map(count).transpose()?.unwrap_or(0)));
                }
                other => {
                    return Err(format!(
                        "--fault {other:?}: allowed drop:N, corrupt:N, late:N[@S], overload:ID[@AFTER]"
                    ));
                }
            }
        }
        Ok(f)
    }
}

/// One emulated servo.
#[derive(Debug, Clone)]
struct Servo {
    table: [u8; ct::TABLE_SIZE],
    /// Position in ticks (continuous; the register holds it rounded).
    position: f64,
    /// Instructions addressed to it so far (for the overload fault).
    instructions: u32,
    overloaded: bool,
}

impl Servo {
    fn new(id: u8, voltage_v: f64) -> Self {
        let mut table = [0u8; ct::TABLE_SIZE];
        let mut put = |a: u8, v: u16, two: bool| {
            table[usize::from(a)] = v.to_le_bytes()[0];
            if two {
                table[usize::from(a) + 1] = v.to_le_bytes()[1];
            }
        };
        put(ct::MODEL_NUMBER, 12, true);
        put(ct::FIRMWARE_VERSION, 24, false);
        put(ct::ID, u16::from(id), false);
        put(ct::BAUD_RATE, 1, false);
        put(ct::RETURN_DELAY_TIME, 250, false);
        put(ct::CW_ANGLE_LIMIT, 0, true);
        put(ct::CCW_ANGLE_LIMIT, 1023, true);
        put(ct::CW_COMPLIANCE_MARGIN, 1, false);
        put(ct::CCW_COMPLIANCE_MARGIN, 1, false);
        put(ct::CW_COMPLIANCE_SLOPE, 32, false);
        put(ct::CCW_COMPLIANCE_SLOPE, 32, false);
        put(ct::GOAL_POSITION, 512, true);
        put(ct::TORQUE_LIMIT, 1023, true);
        put(ct::PRESENT_POSITION, 512, true);
        put(
            ct::PRESENT_VOLTAGE,
            (voltage_v * 10.0).round() as u16,
            false,
        );
        put(ct::PRESENT_TEMPERATURE, 32, false);
        put(ct::PUNCH, 32, true);
        Self {
            table,
            position: 512.0,
            instructions: 0,
            overloaded: false,
        }
    }

    fn word(&self, a: u8) -> u16 {
        u16::from_le_bytes([self.table[usize::from(a)], self.table[usize::from(a) + 1]])
    }

    fn set_word(&mut self, a: u8, v: u16) {
        let [lo, hi] = v.to_le_bytes();
        self.table[usize::from(a)] = lo;
        self.table[usize::from(a) + 1] = hi;
    }

    /// Applies a write; returns the flags the reply carries.
    fn write(&mut self, address: u8, data: &[u8]) -> StatusErrors {
        let end = usize::from(address) + data.len();
        let read_only = |a: usize| a <= 2 || (36..=47).contains(&a);
        if end > ct::TABLE_SIZE || (usize::from(address)..end).any(read_only) {
            return StatusErrors::from_flags(&[StatusError::Range]);
        }
        let mut next = self.table;
        next[usize::from(address)..end].copy_from_slice(data);
        let goal = u16::from_le_bytes([next[30], next[31]]);
        let (cw, ccw) = (
            u16::from_le_bytes([next[6], next[7]]),
            u16::from_le_bytes([next[8], next[9]]),
        );
        let goal_written = (usize::from(address)..end).any(|a| a == 30 || a == 31);
        if goal_written && (goal < cw || goal > ccw) {
            return StatusErrors::from_flags(&[StatusError::AngleLimit]);
        }
        self.table = next;
        if goal_written && !self.overloaded {
            // Writing a goal turns the torque on, as on the real servo.
            self.table[usize::from(ct::TORQUE_ENABLE)] = 1;
        }
        StatusErrors::NONE
    }

    fn advance(&mut self, dt_s: f64, ceiling_units: f64) {
        let goal = f64::from(self.word(ct::GOAL_POSITION));
        let torque = self.table[usize::from(ct::TORQUE_ENABLE)] == 1 && !self.overloaded;
        let units = match self.word(ct::MOVING_SPEED) & 0x3FF {
            0 => ceiling_units,
            u => f64::from(u).min(ceiling_units),
        };
        let max_step = units / SPEED_UNITS_PER_TICK_PER_S * dt_s;
        let error = goal - self.position;
        let moving = torque && error.abs() > 0.5;
        let step = if torque {
            error.clamp(-max_step, max_step)
        } else {
            0.0
        };
        self.position += step;
        let speed_units = if dt_s > 0.0 {
            (step.abs() / dt_s * SPEED_UNITS_PER_TICK_PER_S).round() as u16
        } else {
            0
        };
        let direction = if step < 0.0 { 1 << 10 } else { 0 };
        self.set_word(
            ct::PRESENT_POSITION,
            self.position.round().clamp(0.0, 1023.0) as u16,
        );
        self.set_word(ct::PRESENT_SPEED, speed_units.min(1023) | direction);
        self.table[usize::from(ct::MOVING)] = u8::from(moving);
    }
}

/// A reply to send: its bytes and the delay after the instruction, in s.
#[derive(Debug, Clone, PartialEq)]
pub struct Reply {
    /// Delay after the instruction was received, in s.
    pub delay_s: f64,
    /// The status packet's bytes (possibly corrupted by a fault).
    pub bytes: Vec<u8>,
}

/// The emulated bus: its servos, faults and the bytes received but not yet parsed.
#[derive(Debug, Clone)]
pub struct Emulator {
    servos: BTreeMap<u8, Servo>,
    faults: Faults,
    ceiling_units: f64,
    inbox: Vec<u8>,
    /// Every complete instruction packet received, in order (for checking the wire).
    pub received: Vec<Vec<u8>>,
}

impl Emulator {
    /// Servos `ids` at supply `voltage_v` (9-12 V), with `faults`.
    pub fn new(ids: &[u8], voltage_v: f64, faults: Faults) -> Result<Self, String> {
        let spec = ServoSpec::ax12()
            .with_supply_voltage(voltage_v)
            .map_err(|e| e.to_string())?;
        Ok(Self {
            servos: ids
                .iter()
                .map(|&id| (id, Servo::new(id, voltage_v)))
                .collect(),
            faults,
            ceiling_units: spec.speed_ceiling_units(),
            inbox: Vec::new(),
            received: Vec::new(),
        })
    }

    /// Moves every servo toward its goal for `dt_s` seconds.
    pub fn advance(&mut self, dt_s: f64) {
        for s in self.servos.values_mut() {
            s.advance(dt_s, self.ceiling_units);
        }
    }

    /// A servo's present position, in ticks (None if it is not emulated).
    pub fn position(&self, id: u8) -> Option<u16> {
        self.servos.get(&id).map(|s| s.word(ct::PRESENT_POSITION))
    }

    /// Feeds received bytes; returns the replies to send, in order.
    pub fn receive(&mut self, bytes: &[u8]) -> Vec<Reply> {
        self.inbox.extend_from_slice(bytes);
        let mut replies = Vec::new();
        loop {
            while self.inbox.len() >= 2 && self.inbox[..2] != [0xFF, 0xFF] {
                self.inbox.remove(0);
            }
            if self.inbox.len() < 4 {
                break;
            }
            let total = usize::from(self.inbox[3]) + 4;
            if self.inbox.len() < total {
                break;
            }
            let frame: Vec<u8> = self.inbox.drain(..total).collect();
            self.received.push(frame.clone());
            if let Some(reply) = self.execute(&frame) {
                replies.push(reply);
            }
        }
        replies
    }

    fn execute(&mut self, frame: &[u8]) -> Option<Reply> {
        let (id, len) = (frame[2], frame.len());
        let code = frame[4];
        let params = &frame[5..len - 1];
        let checksum_ok = checksum(&frame[2..len - 1]) == frame[len - 1];
        if code == instruction_code::SYNC_WRITE && id == 0xFE && checksum_ok && params.len() >= 2 {
            let (start, l) = (params[0], usize::from(params[1]));
            for block in params[2..].chunks(l + 1) {
                if block.len() == l + 1
                    && let Some(s) = self.servos.get_mut(&block[0])
                {
                    s.instructions += 1;
                    let _ = s.write(start, &block[1..]);
                }
            }
            return None;
        }
        let servo = self.servos.get_mut(&id)?;
        servo.instructions += 1;
        if let Some((oid, after)) = self.faults.overload
            && oid == id
            && servo.instructions > after
        {
            servo.overloaded = true;
            servo.table[usize::from(ct::TORQUE_ENABLE)] = 0;
        }
        let mut flags = StatusErrors::NONE;
        let mut data = Vec::new();
        if !checksum_ok {
            flags = StatusErrors::from_flags(&[StatusError::Checksum]);
        } else {
            match code {
                instruction_code::PING => {}
                instruction_code::READ if params.len() == 2 => {
                    let (a, n) = (usize::from(params[0]), usize::from(params[1]));
                    if a + n <= ct::TABLE_SIZE {
                        data = servo.table[a..a + n].to_vec();
                    } else {
                        flags = StatusErrors::from_flags(&[StatusError::Range]);
                    }
                }
                instruction_code::WRITE if !params.is_empty() => {
                    flags = servo.write(params[0], &params[1..]);
                }
                _ => flags = StatusErrors::from_flags(&[StatusError::Instruction]),
            }
        }
        if servo.overloaded {
            flags = StatusErrors::from_byte(flags.bits() | StatusError::Overload.mask())
                .unwrap_or(flags);
        }
        let delay = f64::from(servo.table[usize::from(ct::RETURN_DELAY_TIME)]) * 2e-6;
        let sid = ServoId::new(id).ok()?;
        let mut bytes = StatusPacket::new(sid, flags, data).ok()?.encode();
        if self.faults.drop_replies > 0 {
            self.faults.drop_replies -= 1;
            return None;
        }
        if self.faults.corrupt_replies > 0 {
            self.faults.corrupt_replies -= 1;
            let last = bytes.len() - 1;
            bytes[last] ^= 0x5A;
        }
        let mut delay_s = delay;
        if self.faults.late_replies > 0 {
            self.faults.late_replies -= 1;
            delay_s += self.faults.late_s;
        }
        Some(Reply { delay_s, bytes })
    }
}

/// Serves `emulator` on `link` until `stop` is set: reads instructions, advances the servos by
/// the real time elapsed, and writes each reply after its delay.
pub fn serve(
    link: &mut impl crate::bus::Link,
    emulator: &mut Emulator,
    stop: &std::sync::atomic::AtomicBool,
) -> std::io::Result<()> {
    use std::sync::atomic::Ordering;
    link.set_read_timeout(Duration::from_millis(1))?;
    let mut last = std::time::Instant::now();
    let mut chunk = [0u8; 256];
    while !stop.load(Ordering::Relaxed) {
        let n = match link.read(&mut chunk) {
            Ok(n) => n,
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::TimedOut | std::io::ErrorKind::Interrupted
                ) =>
            {
                0
            }
            Err(e) => return Err(e),
        };
        let now = std::time::Instant::now();
        emulator.advance((now - last).as_secs_f64());
        last = now;
        if n == 0 {
            continue;
        }
        for reply in emulator.receive(&chunk[..n]) {
            std::thread::sleep(Duration::from_secs_f64(reply.delay_s));
            link.write_all(&reply.bytes)?;
            link.flush()?;
        }
    }
    Ok(())
}
