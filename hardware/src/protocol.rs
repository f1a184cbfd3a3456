//! Dynamixel Protocol 1.0: instruction and status packets, encoding, parsing and bus timing.
//!
//! This file owns the bytes on the half-duplex TTL bus between the CM-5 (or a USB adapter) and
//! the AX-12+ servos. Layout (ROBOTIS e-Manual, Protocol 1.0 page; `docs/hardware.md`):
//!
//! ```text
//! instruction: FF FF ID LEN INST P1..PN CHK     LEN = N + 2
//! status:      FF FF ID LEN ERR  P1..PN CHK
//! checksum:    CHK = ~(ID + LEN + INST/ERR + P1 + ... + PN) & 0xFF
//! SYNC_WRITE:  FF FF FE LEN 83 START L (ID D1..DL) x N CHK     LEN = (L + 1) N + 4
//! ```
//!
//! Building a packet validates it once ([`InstructionPacket::new`] and the named constructors);
//! [`InstructionPacket::encode`] then cannot fail. Parsing ([`split_frames`],
//! [`parse_instruction_packets`], [`parse_status_packets`]) is strict: every byte of the stream
//! must belong to a well-formed packet, and errors carry the byte offset.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::control_table;
use crate::error::{HardwareError, check_positive};
use crate::units::{SpeedUnits, Ticks};

/// The two header bytes that start every packet.
pub const HEADER: [u8; 2] = [0xFF, 0xFF];

/// Bits on the wire per byte: 1 start bit, 8 data bits, 1 stop bit, no parity.
pub const BITS_PER_BYTE: f64 = 10.0;

/// Largest parameter count of one packet: LEN = N + 2 is one byte, so N <= 253.
pub const MAX_PARAMS: usize = 253;

/// Bytes of a packet besides its parameters: FF FF ID LEN INST/ERR CHK.
pub const FRAME_OVERHEAD_BYTES: usize = 6;

/// A Dynamixel ID on the bus: a servo 0..=253, or 254 (0xFE), the broadcast ID.
///
/// [`ServoId::new`] accepts servo IDs only; the broadcast ID is [`ServoId::BROADCAST`]. A
/// broadcast instruction gets no status reply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub struct ServoId(u8);

impl ServoId {
    /// The broadcast ID 0xFE: every servo executes the instruction and none replies.
    pub const BROADCAST: ServoId = ServoId(0xFE);
    /// Largest servo (unicast) ID.
    pub const MAX_SERVO_ID: u8 = 253;

    /// A servo ID; must be in 0..=253 (254 is [`ServoId::BROADCAST`], 255 is never valid).
    pub fn new(id: u8) -> Result<Self, HardwareError> {
        if id <= Self::MAX_SERVO_ID {
            Ok(Self(id))
        } else {
            Err(HardwareError::out_of_range(
                "servo_id",
                f64::from(id),
                0.0,
                f64::from(Self::MAX_SERVO_ID),
                "",
            ))
        }
    }

    /// An ID byte from a packet: 0..=253 or 254 (broadcast); 255 is rejected.
    pub fn from_byte(id: u8) -> Result<Self, HardwareError> {
        if id == Self::BROADCAST.0 {
            Ok(Self::BROADCAST)
        } else {
            Self::new(id)
        }
    }

    /// The ID byte (0..=254).
    pub fn get(self) -> u8 {
        self.0
    }

    /// True for the broadcast ID 0xFE.
    pub fn is_broadcast(self) -> bool {
        self == Self::BROADCAST
    }
}

impl TryFrom<u8> for ServoId {
    type Error = HardwareError;

    /// Same as [`ServoId::new`]: servo IDs 0..=253 only.
    fn try_from(id: u8) -> Result<Self, Self::Error> {
        Self::new(id)
    }
}

impl From<ServoId> for u8 {
    fn from(id: ServoId) -> u8 {
        id.0
    }
}

impl fmt::Display for ServoId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_broadcast() {
            write!(f, "broadcast (0xFE)")
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// Instruction byte values.
pub mod instruction_code {
    /// PING: ask for a status packet.
    pub const PING: u8 = 0x01;
    /// READ: read `length` bytes from `address`.
    pub const READ: u8 = 0x02;
    /// WRITE: write bytes from `address`.
    pub const WRITE: u8 = 0x03;
    /// REG_WRITE: stage a write until ACTION.
    pub const REG_WRITE: u8 = 0x04;
    /// ACTION: execute staged REG_WRITEs.
    pub const ACTION: u8 = 0x05;
    /// RESET: restore factory settings.
    pub const RESET: u8 = 0x06;
    /// SYNC_WRITE: write the same registers of several servos in one broadcast packet.
    pub const SYNC_WRITE: u8 = 0x83;
}

/// One servo's block of a SYNC_WRITE: its ID and `L` data bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SyncWriteEntry {
    /// The servo (never broadcast).
    pub id: ServoId,
    /// The bytes written from the SYNC_WRITE's start address; exactly `L` of them.
    pub data: Vec<u8>,
}

/// A Protocol 1.0 instruction with its parameters.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Instruction {
    /// PING (0x01), no parameters.
    Ping,
    /// READ (0x02): `length` >= 1 bytes from control-table `address`.
    Read {
        /// First control-table address.
        address: u8,
        /// Number of bytes to read, >= 1.
        length: u8,
    },
    /// WRITE (0x03): `data` (>= 1 byte) from control-table `address`.
    Write {
        /// First control-table address.
        address: u8,
        /// Bytes to write, >= 1.
        data: Vec<u8>,
    },
    /// REG_WRITE (0x04): like WRITE, executed at the next ACTION.
    RegWrite {
        /// First control-table address.
        address: u8,
        /// Bytes to write, >= 1.
        data: Vec<u8>,
    },
    /// ACTION (0x05), no parameters.
    Action,
    /// RESET (0x06), no parameters.
    Reset,
    /// SYNC_WRITE (0x83): for each entry, write its `data_length` bytes from `start_address`.
    SyncWrite {
        /// First control-table address written in every servo.
        start_address: u8,
        /// `L`, bytes per servo, >= 1.
        data_length: u8,
        /// One block per servo, >= 1, distinct IDs.
        entries: Vec<SyncWriteEntry>,
    },
}

impl Instruction {
    /// The instruction byte.
    pub fn code(&self) -> u8 {
        match self {
            Self::Ping => instruction_code::PING,
            Self::Read { .. } => instruction_code::READ,
            Self::Write { .. } => instruction_code::WRITE,
            Self::RegWrite { .. } => instruction_code::REG_WRITE,
            Self::Action => instruction_code::ACTION,
            Self::Reset => instruction_code::RESET,
            Self::SyncWrite { .. } => instruction_code::SYNC_WRITE,
        }
    }

    /// The parameter bytes P1..PN.
    fn params(&self) -> Vec<u8> {
        match self {
            Self::Ping | Self::Action | Self::Reset => Vec::new(),
            Self::Read { address, length } => vec![*address, *length],
            Self::Write { address, data } | Self::RegWrite { address, data } => {
                let mut params = Vec::with_capacity(1 + data.len());
                params.push(*address);
                params.extend_from_slice(data);
                params
            }
            Self::SyncWrite {
                start_address,
                data_length,
                entries,
            } => {
                let block = 1 + usize::from(*data_length);
                let mut params = Vec::with_capacity(2 + block * entries.len());
                params.push(*start_address);
                params.push(*data_length);
                for entry in entries {
                    params.push(entry.id.get());
                    params.extend_from_slice(&entry.data);
                }
                params
            }
        }
    }
}

/// A validated instruction packet: a destination ID and an instruction that fit in one packet.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InstructionPacket {
    id: ServoId,
    instruction: Instruction,
}

impl InstructionPacket {
    /// Validates and builds a packet. Rules: at most [`MAX_PARAMS`] parameter bytes; READ
    /// length >= 1; WRITE / REG_WRITE at least one data byte; SYNC_WRITE addressed to
    /// [`ServoId::BROADCAST`], `L` >= 1, at least one entry, every entry exactly `L` bytes and
    /// a distinct servo (non-broadcast) ID.
    pub fn new(id: ServoId, instruction: Instruction) -> Result<Self, HardwareError> {
        let invalid = |reason: String| Err(HardwareError::InvalidPacket { reason });
        match &instruction {
            Instruction::Ping | Instruction::Action | Instruction::Reset => {}
            Instruction::Read { length, .. } => {
                if *length == 0 {
                    return invalid("READ length must be >= 1 byte".into());
                }
            }
            Instruction::Write { data, .. } | Instruction::RegWrite { data, .. } => {
                if data.is_empty() {
                    return invalid("WRITE / REG_WRITE needs at least one data byte".into());
                }
            }
            Instruction::SyncWrite {
                data_length,
                entries,
                ..
            } => {
                if !id.is_broadcast() {
                    return invalid(format!(
                        "SYNC_WRITE must be sent to the broadcast ID 0xFE, not {id}"
                    ));
                }
                if *data_length == 0 {
                    return invalid("SYNC_WRITE data length L must be >= 1 byte".into());
                }
                if entries.is_empty() {
                    return invalid("SYNC_WRITE needs at least one servo".into());
                }
                for (index, entry) in entries.iter().enumerate() {
                    if entry.id.is_broadcast() {
                        return invalid(format!(
                            "SYNC_WRITE entry {index} uses the broadcast ID; servo IDs are \
                             0..=253"
                        ));
                    }
                    if entry.data.len() != usize::from(*data_length) {
                        return invalid(format!(
                            "SYNC_WRITE entry {index} (ID {}) has {} data bytes, L = {}",
                            entry.id,
                            entry.data.len(),
                            data_length
                        ));
                    }
                    if entries[..index].iter().any(|other| other.id == entry.id) {
                        return invalid(format!(
                            "SYNC_WRITE lists servo ID {} more than once",
                            entry.id
                        ));
                    }
                }
            }
        }
        let param_count = instruction.params().len();
        if param_count > MAX_PARAMS {
            return Err(HardwareError::out_of_range(
                "instruction_packet_parameter_count",
                param_count as f64,
                0.0,
                MAX_PARAMS as f64,
                "bytes",
            ));
        }
        Ok(Self { id, instruction })
    }

    /// PING `id`.
    pub fn ping(id: ServoId) -> Self {
        Self {
            id,
            instruction: Instruction::Ping,
        }
    }

    /// READ `length` (>= 1) bytes from `address` of servo `id`.
    pub fn read(id: ServoId, address: u8, length: u8) -> Result<Self, HardwareError> {
        Self::new(id, Instruction::Read { address, length })
    }

    /// WRITE `data` (1..=252 bytes) from `address` of `id`.
    pub fn write(id: ServoId, address: u8, data: &[u8]) -> Result<Self, HardwareError> {
        Self::new(
            id,
            Instruction::Write {
                address,
                data: data.to_vec(),
            },
        )
    }

    /// REG_WRITE `data` (1..=252 bytes) from `address` of `id`, executed at the next ACTION.
    pub fn reg_write(id: ServoId, address: u8, data: &[u8]) -> Result<Self, HardwareError> {
        Self::new(
            id,
            Instruction::RegWrite {
                address,
                data: data.to_vec(),
            },
        )
    }

    /// ACTION for `id` (usually [`ServoId::BROADCAST`]).
    pub fn action(id: ServoId) -> Self {
        Self {
            id,
            instruction: Instruction::Action,
        }
    }

    /// RESET `id` to factory settings.
    pub fn reset(id: ServoId) -> Self {
        Self {
            id,
            instruction: Instruction::Reset,
        }
    }

    /// SYNC_WRITE (broadcast) of `data_length` bytes from `start_address` to each servo.
    pub fn sync_write(
        start_address: u8,
        data_length: u8,
        entries: Vec<SyncWriteEntry>,
    ) -> Result<Self, HardwareError> {
        Self::new(
            ServoId::BROADCAST,
            Instruction::SyncWrite {
                start_address,
                data_length,
                entries,
            },
        )
    }

    /// The destination ID.
    pub fn id(&self) -> ServoId {
        self.id
    }

    /// The instruction and its parameters.
    pub fn instruction(&self) -> &Instruction {
        &self.instruction
    }

    /// The packet's bytes, FF FF ID LEN INST P1..PN CHK.
    pub fn encode(&self) -> Vec<u8> {
        encode_frame(
            self.id.get(),
            self.instruction.code(),
            &self.instruction.params(),
        )
    }

    /// The packet's length on the wire, in bytes (N + 6).
    pub fn encoded_len(&self) -> usize {
        self.instruction.params().len() + FRAME_OVERHEAD_BYTES
    }

    /// Time to send this packet at `baud_bps`, in s (see [`bus_time_s`]).
    pub fn bus_time_s(&self, baud_bps: f64) -> Result<f64, HardwareError> {
        bus_time_s(self.encoded_len(), baud_bps)
    }

    /// Decodes a SYNC_WRITE of Goal Position and Moving Speed (START 0x1E, L = 4) back into
    /// `(id, position, speed)` per servo. A Moving Speed of 0 decodes to
    /// [`SpeedUnits::no_speed_control`]; a position above 1023 ticks is an `OutOfRange` error.
    pub fn goal_positions_and_speeds(
        &self,
    ) -> Result<Vec<(ServoId, Ticks, SpeedUnits)>, HardwareError> {
        let Instruction::SyncWrite {
            start_address,
            data_length,
            entries,
        } = &self.instruction
        else {
            return Err(HardwareError::InvalidPacket {
                reason: format!(
                    "expected SYNC_WRITE (0x83), found instruction 0x{:02X}",
                    self.instruction.code()
                ),
            });
        };
        if *start_address != control_table::GOAL_POSITION || *data_length != 4 {
            return Err(HardwareError::InvalidPacket {
                reason: format!(
                    "expected SYNC_WRITE of Goal Position and Moving Speed (START 0x1E, L = 4), \
                     found START 0x{start_address:02X}, L = {data_length}"
                ),
            });
        }
        entries
            .iter()
            .map(|entry| {
                let position = u16::from_le_bytes([entry.data[0], entry.data[1]]);
                let speed = u16::from_le_bytes([entry.data[2], entry.data[3]]);
                Ok((
                    entry.id,
                    Ticks::new(position)?,
                    SpeedUnits::from_register(speed)?,
                ))
            })
            .collect()
    }

    /// Decodes an instruction packet from a checksum-verified frame.
    pub fn from_frame(frame: &Frame) -> Result<Self, HardwareError> {
        let malformed = |reason: String| HardwareError::MalformedPacket {
            offset: frame.offset,
            reason,
        };
        let id = ServoId::from_byte(frame.id).map_err(|err| malformed(err.to_string()))?;
        let params = frame.params.as_slice();
        let expect_len = |name: &str, expected: usize| {
            if params.len() == expected {
                Ok(())
            } else {
                Err(malformed(format!(
                    "{name} takes {expected} parameter bytes, found {}",
                    params.len()
                )))
            }
        };
        let instruction = match frame.code {
            instruction_code::PING => {
                expect_len("PING", 0)?;
                Instruction::Ping
            }
            instruction_code::READ => {
                expect_len("READ", 2)?;
                Instruction::Read {
                    address: params[0],
                    length: params[1],
                }
            }
            instruction_code::WRITE | instruction_code::REG_WRITE => {
                let Some((&address, data)) = params.split_first() else {
                    return Err(malformed("WRITE / REG_WRITE without an address".into()));
                };
                let data = data.to_vec();
                if frame.code == instruction_code::WRITE {
                    Instruction::Write { address, data }
                } else {
                    Instruction::RegWrite { address, data }
                }
            }
            instruction_code::ACTION => {
                expect_len("ACTION", 0)?;
                Instruction::Action
            }
            instruction_code::RESET => {
                expect_len("RESET", 0)?;
                Instruction::Reset
            }
            instruction_code::SYNC_WRITE => decode_sync_write(params).map_err(malformed)?,
            other => return Err(malformed(format!("unknown instruction 0x{other:02X}"))),
        };
        Self::new(id, instruction).map_err(|err| malformed(err.to_string()))
    }
}

/// Splits SYNC_WRITE parameters `START L (ID D1..DL) x N` into entries.
fn decode_sync_write(params: &[u8]) -> Result<Instruction, String> {
    let [start_address, data_length, blocks @ ..] = params else {
        return Err("SYNC_WRITE needs START and L parameter bytes".into());
    };
    if *data_length == 0 {
        return Err("SYNC_WRITE data length L is 0".into());
    }
    let block_len = 1 + usize::from(*data_length);
    if blocks.is_empty() || blocks.len() % block_len != 0 {
        return Err(format!(
            "SYNC_WRITE payload of {} bytes is not a positive multiple of L + 1 = {block_len}",
            blocks.len()
        ));
    }
    let entries = blocks
        .chunks_exact(block_len)
        .map(|block| {
            let id = ServoId::new(block[0]).map_err(|err| err.to_string())?;
            Ok(SyncWriteEntry {
                id,
                data: block[1..].to_vec(),
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Instruction::SyncWrite {
        start_address: *start_address,
        data_length: *data_length,
        entries,
    })
}

/// Builds the SYNC_WRITE that sets Goal Position and Moving Speed (addresses 30..=33, START 0x1E,
/// L = 4) of every listed servo at once: `FF FF FE LEN 83 1E 04 (ID PL PH SL SH) x N CHK`.
///
/// Positions are in ticks and speeds in 0.111 rpm units, both little-endian. IDs must be distinct
/// servo IDs; at most 50 servos fit in one packet. Moving Speed is a RAM register that resets at
/// power-up: send this again after any reconnect.
pub fn sync_write_goal_position_and_speed(
    commands: &[(ServoId, Ticks, SpeedUnits)],
) -> Result<InstructionPacket, HardwareError> {
    let entries = commands
        .iter()
        .map(|&(id, position, speed)| {
            let [position_low, position_high] = position.get().to_le_bytes();
            let [speed_low, speed_high] = speed.get().to_le_bytes();
            SyncWriteEntry {
                id,
                data: vec![position_low, position_high, speed_low, speed_high],
            }
        })
        .collect();
    InstructionPacket::sync_write(control_table::GOAL_POSITION, 4, entries)
}

/// The Protocol 1.0 checksum of the bytes from ID through the last parameter:
/// `~(ID + LEN + INST + P1 + ... + PN) & 0xFF`.
pub fn checksum(id_through_params: &[u8]) -> u8 {
    !id_through_params
        .iter()
        .fold(0u8, |sum, &byte| sum.wrapping_add(byte))
}

/// Frames `FF FF id LEN code params CHK`; `params.len()` must be at most [`MAX_PARAMS`].
fn encode_frame(id: u8, code: u8, params: &[u8]) -> Vec<u8> {
    debug_assert!(params.len() <= MAX_PARAMS);
    let mut bytes = Vec::with_capacity(params.len() + FRAME_OVERHEAD_BYTES);
    bytes.extend_from_slice(&HEADER);
    bytes.push(id);
    bytes.push((params.len() + 2) as u8);
    bytes.push(code);
    bytes.extend_from_slice(params);
    bytes.push(checksum(&bytes[2..]));
    bytes
}

/// One checksum-verified packet cut from a byte stream, not yet interpreted.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Byte offset of the first header byte in the parsed stream.
    pub offset: usize,
    /// The ID byte (0..=254).
    pub id: u8,
    /// The instruction byte (instruction packet) or error byte (status packet).
    pub code: u8,
    /// The parameter bytes P1..PN.
    pub params: Vec<u8>,
}

/// Splits a byte stream into packets and verifies every checksum.
///
/// Strict: the stream must be a sequence of complete packets with nothing between them. A bad
/// header, an ID of 0xFF, LEN < 2, a truncated packet or a wrong checksum is an error carrying the
/// byte offset.
pub fn split_frames(bytes: &[u8]) -> Result<Vec<Frame>, HardwareError> {
    let mut frames = Vec::new();
    let mut offset = 0;
    while offset < bytes.len() {
        let rest = &bytes[offset..];
        let malformed = |reason: String| HardwareError::MalformedPacket { offset, reason };
        if rest.len() < 4 {
            return Err(malformed(format!(
                "truncated packet: {} bytes, a header needs 4 (FF FF ID LEN)",
                rest.len()
            )));
        }
        if rest[..2] != HEADER {
            return Err(malformed(format!(
                "expected header FF FF, found {:02X} {:02X}",
                rest[0], rest[1]
            )));
        }
        let id = rest[2];
        if id == 0xFF {
            return Err(malformed("ID 0xFF is invalid".into()));
        }
        let len = usize::from(rest[3]);
        if len < 2 {
            return Err(malformed(format!("LEN = {len}, must be >= 2")));
        }
        let total = len + 4;
        if rest.len() < total {
            return Err(malformed(format!(
                "truncated packet: LEN = {len} needs {total} bytes, {} remain",
                rest.len()
            )));
        }
        let expected = checksum(&rest[2..total - 1]);
        let found = rest[total - 1];
        if expected != found {
            return Err(HardwareError::ChecksumMismatch {
                offset,
                expected,
                found,
            });
        }
        frames.push(Frame {
            offset,
            id,
            code: rest[4],
            params: rest[5..total - 1].to_vec(),
        });
        offset += total;
    }
    Ok(frames)
}

/// Parses a stream of instruction packets (as sent to the servos), verifying checksums and
/// decoding SYNC_WRITE payloads into per-servo entries.
pub fn parse_instruction_packets(bytes: &[u8]) -> Result<Vec<InstructionPacket>, HardwareError> {
    split_frames(bytes)?
        .iter()
        .map(InstructionPacket::from_frame)
        .collect()
}

/// Parses a stream of status packets (as returned by the servos), verifying checksums.
pub fn parse_status_packets(bytes: &[u8]) -> Result<Vec<StatusPacket>, HardwareError> {
    split_frames(bytes)?
        .iter()
        .map(StatusPacket::from_frame)
        .collect()
}

/// One of the seven error flags of a status packet's ERR byte.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StatusError {
    /// Bit 0: supply voltage outside the configured operating range.
    InputVoltage,
    /// Bit 1: Goal Position outside the CW/CCW angle limits.
    AngleLimit,
    /// Bit 2: internal temperature above the limit.
    Overheating,
    /// Bit 3: an instruction parameter out of range.
    Range,
    /// Bit 4: the instruction packet's checksum was wrong.
    Checksum,
    /// Bit 5: the load cannot be held with the set torque limit.
    Overload,
    /// Bit 6: undefined instruction, or ACTION without REG_WRITE.
    Instruction,
}

impl StatusError {
    /// All seven flags, in bit order 0..=6.
    pub const ALL: [StatusError; 7] = [
        Self::InputVoltage,
        Self::AngleLimit,
        Self::Overheating,
        Self::Range,
        Self::Checksum,
        Self::Overload,
        Self::Instruction,
    ];

    /// The flag's bit mask in the ERR byte.
    pub fn mask(self) -> u8 {
        1 << (self as u8)
    }
}

/// A status packet's ERR byte: a set of [`StatusError`] flags (bit 7 is reserved and must be 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct StatusErrors(u8);

impl StatusErrors {
    /// No error.
    pub const NONE: StatusErrors = StatusErrors(0);

    /// Decodes an ERR byte; bit 7 set is an error.
    pub fn from_byte(byte: u8) -> Result<Self, HardwareError> {
        if byte & 0x80 == 0 {
            Ok(Self(byte))
        } else {
            Err(HardwareError::out_of_range(
                "status_error_byte",
                f64::from(byte),
                0.0,
                127.0,
                "",
            ))
        }
    }

    /// The set holding exactly `flags`.
    pub fn from_flags(flags: &[StatusError]) -> Self {
        Self(flags.iter().fold(0, |bits, flag| bits | flag.mask()))
    }

    /// The ERR byte.
    pub fn bits(self) -> u8 {
        self.0
    }

    /// True when no flag is set.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// True when `flag` is set.
    pub fn contains(self, flag: StatusError) -> bool {
        self.0 & flag.mask() != 0
    }

    /// The set flags, in bit order.
    pub fn iter(self) -> impl Iterator<Item = StatusError> {
        StatusError::ALL
            .into_iter()
            .filter(move |&flag| self.contains(flag))
    }
}

/// A servo's reply: its ID, error flags and parameters (the data of a READ, empty otherwise).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StatusPacket {
    id: ServoId,
    errors: StatusErrors,
    params: Vec<u8>,
}

impl StatusPacket {
    /// A status packet from servo `id` (never broadcast) with at most [`MAX_PARAMS`] parameters.
    pub fn new(id: ServoId, errors: StatusErrors, params: Vec<u8>) -> Result<Self, HardwareError> {
        if id.is_broadcast() {
            return Err(HardwareError::InvalidPacket {
                reason: "a status packet comes from a servo ID 0..=253, not broadcast".into(),
            });
        }
        if params.len() > MAX_PARAMS {
            return Err(HardwareError::out_of_range(
                "status_packet_parameter_count",
                params.len() as f64,
                0.0,
                MAX_PARAMS as f64,
                "bytes",
            ));
        }
        Ok(Self { id, errors, params })
    }

    /// The replying servo.
    pub fn id(&self) -> ServoId {
        self.id
    }

    /// The error flags.
    pub fn errors(&self) -> StatusErrors {
        self.errors
    }

    /// The parameter bytes.
    pub fn params(&self) -> &[u8] {
        &self.params
    }

    /// The packet's bytes, FF FF ID LEN ERR P1..PN CHK.
    pub fn encode(&self) -> Vec<u8> {
        encode_frame(self.id.get(), self.errors.bits(), &self.params)
    }

    /// Decodes a status packet from a checksum-verified frame.
    pub fn from_frame(frame: &Frame) -> Result<Self, HardwareError> {
        let malformed = |err: HardwareError| HardwareError::MalformedPacket {
            offset: frame.offset,
            reason: err.to_string(),
        };
        let id = ServoId::from_byte(frame.id).map_err(malformed)?;
        let errors = StatusErrors::from_byte(frame.code).map_err(malformed)?;
        Self::new(id, errors, frame.params.clone()).map_err(malformed)
    }
}

/// Time to send `byte_count` bytes at `baud_bps` bit/s, in s: `10 * bytes / baud`
/// (10 bits a byte, see [`BITS_PER_BYTE`]; the servo's return delay is not included).
/// `baud_bps` must be finite and > 0.
pub fn bus_time_s(byte_count: usize, baud_bps: f64) -> Result<f64, HardwareError> {
    check_positive("baud_rate_bps", baud_bps, "bit/s")?;
    Ok(byte_count as f64 * BITS_PER_BYTE / baud_bps)
}

/// The bus speed set by a Baud Rate register value, in bit/s: `2 000 000 / (value + 1)`
/// (1 gives 1 Mbps, the AX-12+ default).
pub fn baud_rate_bps(register_value: u8) -> f64 {
    2_000_000.0 / (f64::from(register_value) + 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksum_of_the_write_vector() {
        // FF FF 01 05 03 0C 64 AA DC
        assert_eq!(checksum(&[0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA]), 0xDC);
    }

    #[test]
    fn ids() {
        assert!(ServoId::new(253).is_ok());
        assert_eq!(ServoId::new(254).unwrap_err().field(), Some("servo_id"));
        assert_eq!(ServoId::from_byte(254), Ok(ServoId::BROADCAST));
        assert!(ServoId::from_byte(255).is_err());
    }

    #[test]
    fn baud_register() {
        assert_eq!(baud_rate_bps(1), 1_000_000.0);
        assert_eq!(baud_rate_bps(0), 2_000_000.0);
    }
}
