//! AX-12+ control-table addresses (register map) used by the packets in [`crate::protocol`].
//!
//! This file owns only the byte addresses; units live in [`crate::units`]. Two-byte registers are
//! little-endian (low byte at the address, high byte at address + 1). Registers from
//! [`TORQUE_ENABLE`] on are RAM: they reset at power-up, so Moving Speed must be re-sent after any
//! reconnect (source: ROBOTIS e-Manual, AX-12A control table; `docs/hardware.md`).

/// Model number (EEPROM, read-only, 2 bytes; 12 for the AX-12 family).
pub const MODEL_NUMBER: u8 = 0;
/// Firmware version (EEPROM, read-only, 1 byte).
pub const FIRMWARE_VERSION: u8 = 2;
/// ID register (EEPROM, 1 byte, 0..=253).
pub const ID: u8 = 3;
/// Baud rate register (EEPROM, 1 byte): bps = 2 000 000 / (value + 1); see
/// [`crate::protocol::baud_rate_bps`].
pub const BAUD_RATE: u8 = 4;
/// Return delay time (EEPROM, 1 byte, in 2 us units; default 250 = 500 us).
pub const RETURN_DELAY_TIME: u8 = 5;
/// Clockwise angle limit (EEPROM, 2 bytes, ticks).
pub const CW_ANGLE_LIMIT: u8 = 6;
/// Counter-clockwise angle limit (EEPROM, 2 bytes, ticks).
pub const CCW_ANGLE_LIMIT: u8 = 8;
/// Torque enable (RAM, 1 byte, 0 or 1).
pub const TORQUE_ENABLE: u8 = 24;
/// LED (RAM, 1 byte, 0 or 1).
pub const LED: u8 = 25;
/// Clockwise compliance margin (RAM, 1 byte, 0..=255 ticks).
pub const CW_COMPLIANCE_MARGIN: u8 = 26;
/// Counter-clockwise compliance margin (RAM, 1 byte, 0..=255 ticks).
pub const CCW_COMPLIANCE_MARGIN: u8 = 27;
/// Clockwise compliance slope (RAM, 1 byte, 7 steps, default 32).
pub const CW_COMPLIANCE_SLOPE: u8 = 28;
/// Counter-clockwise compliance slope (RAM, 1 byte, 7 steps, default 32).
pub const CCW_COMPLIANCE_SLOPE: u8 = 29;
/// Goal Position (RAM, 2 bytes, ticks 0..=1023). Followed directly by [`MOVING_SPEED`].
pub const GOAL_POSITION: u8 = 30;
/// Moving Speed (RAM, 2 bytes, 0.111 rpm units, 0 = no speed control).
pub const MOVING_SPEED: u8 = 32;
/// Torque limit (RAM, 2 bytes).
pub const TORQUE_LIMIT: u8 = 34;
/// Present Position (RAM, read-only, 2 bytes, ticks).
pub const PRESENT_POSITION: u8 = 36;
/// Present Speed (RAM, read-only, 2 bytes).
pub const PRESENT_SPEED: u8 = 38;
/// Present Load (RAM, read-only, 2 bytes).
pub const PRESENT_LOAD: u8 = 40;
/// Present Voltage (RAM, read-only, 1 byte, in units of 0.1 V).
pub const PRESENT_VOLTAGE: u8 = 42;
/// Present Temperature (RAM, read-only, 1 byte, deg C).
pub const PRESENT_TEMPERATURE: u8 = 43;
/// Moving flag (RAM, read-only, 1 byte, 0 or 1).
pub const MOVING: u8 = 46;
/// Punch (RAM, 2 bytes).
pub const PUNCH: u8 = 48;
/// Size of the control table (addresses 0..=49).
pub const TABLE_SIZE: usize = 50;
