//! The servo bus: Protocol 1.0 transactions over a serial port (a USB2Dynamixel / U2D2 adapter at
//! 1 Mbps, or the emulator's pseudo-terminal), with bounded timeouts and retries.
//!
//! One transaction: clear stale input, write the instruction packet, and (unless it is
//! broadcast) read one status packet: resynchronise on `FF FF`, read `LEN`, verify the checksum
//! and that the reply comes from the servo asked. The reply must arrive within
//!
//! ```text
//! timeout = 10 (request + reply bytes) / baud + return delay + adapter latency
//! ```
//!
//! (the return delay is the servo's register 5 in 2 us units, 500 us by default; the adapter's
//! latency is the USB-serial chip's buffering, 16 ms for an FTDI chip at its default latency
//! timer, so the default allowance is 20 ms). A timeout or a bad checksum is retried
//! `retries` times, then reported as an error that names the servo. A reply whose error byte is
//! not zero is an error at once, decoded flag by flag ([`BusError::Servo`]).

use std::io::{Read, Write};
use std::time::{Duration, Instant};

use crate::control_table;
use crate::protocol::{
    BITS_PER_BYTE, FRAME_OVERHEAD_BYTES, HEADER, InstructionPacket, ServoId, StatusError,
    StatusErrors, checksum,
};

/// How the bus is driven.
#[derive(Debug, Clone, PartialEq)]
pub struct BusConfig {
    /// Baud rate, in bit/s (the AX-12+ default is 1 000 000).
    pub baud: u32,
    /// The servos' return delay, in s (register 5 times 2 us; default 500 us).
    pub return_delay_s: f64,
    /// Allowance for the adapter's buffering, in s (default 20 ms: FTDI's 16 ms latency timer).
    pub latency_s: f64,
    /// Retries after a timeout or a bad checksum (default 2).
    pub retries: u32,
}

impl Default for BusConfig {
    fn default() -> Self {
        Self {
            baud: 1_000_000,
            return_delay_s: 500e-6,
            latency_s: 0.020,
            retries: 2,
        }
    }
}

impl BusConfig {
    /// The reply deadline of a transaction of `request` and `reply` bytes, in s.
    pub fn timeout_s(&self, request: usize, reply: usize) -> f64 {
        (request + reply) as f64 * BITS_PER_BYTE / f64::from(self.baud)
            + self.return_delay_s
            + self.latency_s
    }
}

/// What can go wrong on the bus; every variant names the servo where there is one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BusError {
    /// No (complete) reply within the timeout, after every retry.
    #[error(
        "servo {id}: no reply to {instruction} within {timeout_ms:.1} ms ({attempts} attempts)"
    )]
    Timeout {
        /// The servo.
        id: u8,
        /// The instruction asked.
        instruction: &'static str,
        /// The deadline of one attempt, in ms.
        timeout_ms: f64,
        /// Attempts made.
        attempts: u32,
    },
    /// Replies that kept failing their checks (checksum, wrong ID, malformed).
    #[error("servo {id}: bad reply to {instruction} ({reason}) after {attempts} attempts")]
    BadReply {
        /// The servo.
        id: u8,
        /// The instruction asked.
        instruction: &'static str,
        /// What was wrong with the last reply.
        reason: String,
        /// Attempts made.
        attempts: u32,
    },
    /// The servo replied with error flags set.
    #[error("servo {id} reports {} (error byte 0x{:02X}) after {instruction}", flag_names(*.errors), .errors.bits())]
    Servo {
        /// The servo.
        id: u8,
        /// The instruction asked.
        instruction: &'static str,
        /// The flags.
        errors: StatusErrors,
    },
    /// The serial port failed.
    #[error("serial port: {0}")]
    Io(String),
}

/// The manual's names of the error flags, comma separated.
pub fn flag_names(errors: StatusErrors) -> String {
    let names: Vec<&str> = errors
        .iter()
        .map(|f| match f {
            StatusError::InputVoltage => "input voltage error",
            StatusError::AngleLimit => "angle limit error",
            StatusError::Overheating => "overheating",
            StatusError::Range => "range error",
            StatusError::Checksum => "checksum error",
            StatusError::Overload => "overload",
            StatusError::Instruction => "instruction error",
        })
        .collect();
    names.join(", ")
}

/// Counters of one bus session.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BusStats {
    /// Packets written.
    pub sent: u64,
    /// Attempts repeated after a timeout or a bad reply.
    pub retries: u64,
    /// Attempts that timed out.
    pub timeouts: u64,
    /// Replies that failed their checks.
    pub bad_replies: u64,
}

/// A byte stream with a read timeout: a serial port (`serialport`) or any test double.
pub trait Link: Read + Write + Send {
    /// Sets the timeout of one `read`.
    fn set_read_timeout(&mut self, timeout: Duration) -> std::io::Result<()>;
    /// Discards bytes received and not read yet.
    fn clear_input(&mut self) -> std::io::Result<()>;
}

impl Link for Box<dyn serialport::SerialPort> {
    fn set_read_timeout(&mut self, timeout: Duration) -> std::io::Result<()> {
        self.set_timeout(timeout).map_err(std::io::Error::other)
    }
    fn clear_input(&mut self) -> std::io::Result<()> {
        self.clear(serialport::ClearBuffer::Input)
            .map_err(std::io::Error::other)
    }
}

impl Link for serialport::TTYPort {
    fn set_read_timeout(&mut self, timeout: Duration) -> std::io::Result<()> {
        serialport::SerialPort::set_timeout(self, timeout).map_err(std::io::Error::other)
    }
    fn clear_input(&mut self) -> std::io::Result<()> {
        serialport::SerialPort::clear(self, serialport::ClearBuffer::Input)
            .map_err(std::io::Error::other)
    }
}

/// Opens a serial port for the bus: 8N1, no flow control, at `baud`.
pub fn open_port(path: &str, baud: u32) -> Result<Box<dyn serialport::SerialPort>, BusError> {
    serialport::new(path, baud)
        .timeout(Duration::from_millis(2))
        .open()
        .map_err(|e| BusError::Io(format!("{path}: {e}")))
}

/// The bus over a link.
pub struct Bus<L: Link> {
    link: L,
    config: BusConfig,
    stats: BusStats,
}

/// Why one attempt failed.
enum Attempt {
    Timeout,
    Bad(String),
}

fn instruction_name(packet: &InstructionPacket) -> &'static str {
    use crate::protocol::Instruction as I;
    match packet.instruction() {
        I::Ping => "PING",
        I::Read { .. } => "READ",
        I::Write { .. } => "WRITE",
        I::RegWrite { .. } => "REG_WRITE",
        I::Action => "ACTION",
        I::Reset => "RESET",
        I::SyncWrite { .. } => "SYNC_WRITE",
    }
}

impl<L: Link> Bus<L> {
    /// A bus over `link`.
    pub fn new(link: L, config: BusConfig) -> Self {
        Self {
            link,
            config,
            stats: BusStats::default(),
        }
    }

    /// The configuration.
    pub fn config(&self) -> &BusConfig {
        &self.config
    }

    /// The counters so far.
    pub fn stats(&self) -> BusStats {
        self.stats
    }

    fn io(e: std::io::Error) -> BusError {
        BusError::Io(e.to_string())
    }

    /// Writes a packet that gets no reply (broadcast: SYNC_WRITE, or any instruction to 0xFE).
    pub fn send(&mut self, packet: &InstructionPacket) -> Result<(), BusError> {
        self.link.write_all(&packet.encode()).map_err(Self::io)?;
        self.link.flush().map_err(Self::io)?;
        self.stats.sent += 1;
        Ok(())
    }

    /// Sends `packet` to one servo and returns the parameters of its status reply
    /// (`reply_params` bytes are expected), retrying as configured.
    pub fn transact(
        &mut self,
        packet: &InstructionPacket,
        reply_params: usize,
    ) -> Result<Vec<u8>, BusError> {
        let id = packet.id().get();
        let instruction = instruction_name(packet);
        let bytes = packet.encode();
        let timeout = self
            .config
            .timeout_s(bytes.len(), reply_params + FRAME_OVERHEAD_BYTES);
        let attempts = self.config.retries + 1;
        let mut last = Attempt::Timeout;
        for attempt in 0..attempts {
            if attempt > 0 {
                self.stats.retries += 1;
            }
            self.link.clear_input().map_err(Self::io)?;
            self.link.write_all(&bytes).map_err(Self::io)?;
            self.link.flush().map_err(Self::io)?;
            self.stats.sent += 1;
            match self.read_reply(id, timeout)? {
                Ok((errors, params)) => {
                    if !errors.is_empty() {
                        return Err(BusError::Servo {
                            id,
                            instruction,
                            errors,
                        });
                    }
                    if params.len() != reply_params {
                        self.stats.bad_replies += 1;
                        last = Attempt::Bad(format!(
                            "{} parameter bytes, expected {reply_params}",
                            params.len()
                        ));
                        continue;
                    }
                    return Ok(params);
                }
                Err(Attempt::Timeout) => {
                    self.stats.timeouts += 1;
                    last = Attempt::Timeout;
                }
                Err(bad) => {
                    self.stats.bad_replies += 1;
                    last = bad;
                }
            }
        }
        Err(match last {
            Attempt::Timeout => BusError::Timeout {
                id,
                instruction,
                timeout_ms: timeout * 1e3,
                attempts,
            },
            Attempt::Bad(reason) => BusError::BadReply {
                id,
                instruction,
                reason,
                attempts,
            },
        })
    }

    /// Reads one status packet from `id` before `timeout_s`: (error flags, parameters).
    fn read_reply(
        &mut self,
        id: u8,
        timeout_s: f64,
    ) -> Result<Result<(StatusErrors, Vec<u8>), Attempt>, BusError> {
        let deadline = Instant::now() + Duration::from_secs_f64(timeout_s);
        let mut buf: Vec<u8> = Vec::with_capacity(64);
        let mut chunk = [0u8; 64];
        loop {
            // Resynchronise: drop bytes before the first FF FF.
            while buf.len() >= 2 && buf[..2] != HEADER {
                buf.remove(0);
            }
            if buf.len() >= 4 {
                let total = usize::from(buf[3]) + 4;
                if buf[3] < 2 {
                    return Ok(Err(Attempt::Bad(format!("LEN = {}", buf[3]))));
                }
                if buf.len() >= total {
                    let frame = &buf[..total];
                    let expected = checksum(&frame[2..total - 1]);
                    if expected != frame[total - 1] {
                        return Ok(Err(Attempt::Bad(format!(
                            "checksum 0x{:02X}, computed 0x{expected:02X}",
                            frame[total - 1]
                        ))));
                    }
                    if frame[2] != id {
                        return Ok(Err(Attempt::Bad(format!(
                            "reply from ID {}, asked {id}",
                            frame[2]
                        ))));
                    }
                    let Ok(errors) = StatusErrors::from_byte(frame[4]) else {
                        return Ok(Err(Attempt::Bad(format!("error byte 0x{:02X}", frame[4]))));
                    };
                    return Ok(Ok((errors, frame[5..total - 1].to_vec())));
                }
            }
            let now = Instant::now();
            if now >= deadline {
                return Ok(Err(Attempt::Timeout));
            }
            self.link
                .set_read_timeout((deadline - now).min(Duration::from_millis(5)))
                .map_err(Self::io)?;
            match self.link.read(&mut chunk) {
                Ok(0) => {}
                Ok(n) => buf.extend_from_slice(&chunk[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {}
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(Self::io(e)),
            }
        }
    }

    /// PING: true if the servo answers, false if it stays silent through every retry.
    pub fn ping(&mut self, id: ServoId) -> Result<bool, BusError> {
        match self.transact(&InstructionPacket::ping(id), 0) {
            Ok(_) => Ok(true),
            Err(BusError::Timeout { .. }) => Ok(false),
            Err(e) => Err(e),
        }
    }

    /// READ `length` bytes from `address`.
    pub fn read(&mut self, id: ServoId, address: u8, length: u8) -> Result<Vec<u8>, BusError> {
        let packet = InstructionPacket::read(id, address, length)
            .map_err(|e| BusError::Io(e.to_string()))?;
        self.transact(&packet, usize::from(length))
    }

    /// A little-endian 2-byte register.
    pub fn read_u16(&mut self, id: ServoId, address: u8) -> Result<u16, BusError> {
        let b = self.read(id, address, 2)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }

    /// WRITE `data` from `address`, acknowledged by the servo.
    pub fn write(&mut self, id: ServoId, address: u8, data: &[u8]) -> Result<(), BusError> {
        let packet =
            InstructionPacket::write(id, address, data).map_err(|e| BusError::Io(e.to_string()))?;
        self.transact(&packet, 0).map(|_| ())
    }

    /// What `polyroll servos scan` shows of one servo.
    pub fn identify(&mut self, id: ServoId) -> Result<ServoInfo, BusError> {
        let head = self.read(id, control_table::MODEL_NUMBER, 3)?;
        let limits = self.read(id, control_table::CW_ANGLE_LIMIT, 4)?;
        let state = self.read(id, control_table::PRESENT_VOLTAGE, 2)?;
        Ok(ServoInfo {
            id: id.get(),
            model_number: u16::from_le_bytes([head[0], head[1]]),
            firmware: head[2],
            cw_limit: u16::from_le_bytes([limits[0], limits[1]]),
            ccw_limit: u16::from_le_bytes([limits[2], limits[3]]),
            voltage_v: f64::from(state[0]) / 10.0,
            temperature_c: state[1],
        })
    }

    /// Present position, speed and load (addresses 36-41, one READ).
    pub fn present(&mut self, id: ServoId) -> Result<Present, BusError> {
        let b = self.read(id, control_table::PRESENT_POSITION, 6)?;
        let word = |i: usize| u16::from_le_bytes([b[i], b[i + 1]]);
        Ok(Present {
            position: word(0),
            speed: word(2),
            load: word(4),
        })
    }
}

/// A servo as the scan reads it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ServoInfo {
    /// Its ID.
    pub id: u8,
    /// Model number (12 for an AX-12 / AX-12+ / AX-12A).
    pub model_number: u16,
    /// Firmware version.
    pub firmware: u8,
    /// CW angle limit, in ticks.
    pub cw_limit: u16,
    /// CCW angle limit, in ticks.
    pub ccw_limit: u16,
    /// Present voltage, in V.
    pub voltage_v: f64,
    /// Present temperature, in deg C.
    pub temperature_c: u8,
}

/// Present position, speed and load as the registers hold them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Present {
    /// Ticks, 0..=1023.
    pub position: u16,
    /// Speed magnitude (bits 0-9, 0.111 rpm units) and direction (bit 10, 1 = CW).
    pub speed: u16,
    /// Load magnitude (bits 0-9, 0.1 % of the maximum torque) and direction (bit 10).
    pub load: u16,
}
