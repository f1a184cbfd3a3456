//! `HardwareError`: every way a hardware value, packet or motion file can be rejected.
//!
//! This file owns the crate's single error type. The rule it encodes: nothing in this crate clamps
//! silently. A value outside its allowed range becomes [`HardwareError::OutOfRange`] naming the
//! field, the offending value, the inclusive range and the unit; bytes that do not form a valid
//! Dynamixel packet carry their byte offset; `.mtn` text errors carry their 1-based line number.

use thiserror::Error;

/// " unit", or nothing for a unitless value (no double space in the message).
fn with_space(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// Everything that can go wrong in `polyroll-hardware`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HardwareError {
    /// A numeric value lies outside its inclusive allowed range `min..=max`.
    #[error(
        "{field} = {value}{} is outside the allowed range {min}..={max}{}",
        with_space(unit),
        with_space(unit)
    )]
    OutOfRange {
        /// Name of the field or argument, e.g. `"goal_position_deg"`.
        field: String,
        /// The rejected value, in `unit`.
        value: f64,
        /// Smallest allowed value, in `unit` (inclusive).
        min: f64,
        /// Largest allowed value, in `unit` (inclusive).
        max: f64,
        /// Unit of `value`, `min` and `max`, e.g. `"deg"`, `"s"`, `"ticks"`.
        unit: &'static str,
    },

    /// A numeric value violates a requirement that is not an inclusive range
    /// (non-finite, not strictly positive, a half-open interval such as `(0, 1]`).
    #[error(
        "{field} = {value}{} is invalid: it must be {requirement}",
        with_space(unit)
    )]
    InvalidValue {
        /// Name of the field or argument.
        field: String,
        /// The rejected value, in `unit`.
        value: f64,
        /// The requirement, in words, e.g. `"finite and > 0"`.
        requirement: &'static str,
        /// Unit of `value`.
        unit: &'static str,
    },

    /// A packet checksum does not match its contents.
    #[error(
        "checksum mismatch in the packet at byte offset {offset}: computed 0x{expected:02X}, \
         found 0x{found:02X}"
    )]
    ChecksumMismatch {
        /// Byte offset of the packet's first 0xFF header byte in the parsed stream.
        offset: usize,
        /// Checksum computed from the packet's ID, LEN, instruction/error and parameter bytes.
        expected: u8,
        /// Checksum byte found in the stream.
        found: u8,
    },

    /// Bytes that do not form a valid Dynamixel Protocol 1.0 packet.
    #[error("malformed packet at byte offset {offset}: {reason}")]
    MalformedPacket {
        /// Byte offset in the parsed stream where the problem was found.
        offset: usize,
        /// What is wrong.
        reason: String,
    },

    /// An instruction packet that cannot be built (bad ID, too long, inconsistent SYNC_WRITE, ...).
    #[error("invalid packet: {reason}")]
    InvalidPacket {
        /// What is wrong.
        reason: String,
    },

    /// A `.mtn` line that cannot be parsed.
    #[error("malformed .mtn file at line {line}: {reason}")]
    MalformedMtn {
        /// 1-based line number in the file (the byte-order mark does not count as a line).
        line: usize,
        /// What is wrong.
        reason: String,
    },

    /// A `.mtn` line that parses but holds an invalid value.
    #[error(".mtn file line {line}: {source}")]
    MtnValue {
        /// 1-based line number in the file.
        line: usize,
        /// The validation error for the value on that line.
        #[source]
        source: Box<HardwareError>,
    },

    /// A motion whose parts are individually valid but inconsistent with each other
    /// (a position for a disabled servo, a `next` page that does not exist, ...).
    #[error("invalid motion: {reason}")]
    InvalidMotion {
        /// What is wrong.
        reason: String,
    },

    /// A text export (schedule CSV, SYNC_WRITE hex dump) that cannot be parsed back.
    #[error("malformed {format} at line {line}: {reason}")]
    MalformedExport {
        /// Which export, e.g. `"schedule CSV"`.
        format: &'static str,
        /// 1-based line number in the text.
        line: usize,
        /// What is wrong.
        reason: String,
    },

    /// A schedule that cannot be built from the robot as configured (no drive, a suspension
    /// without strings, servo IDs that do not match the strings, ...).
    #[error("invalid schedule: {reason}")]
    InvalidSchedule {
        /// What is wrong, naming the configuration field or option.
        reason: String,
    },

    /// The model crate rejected a robot or a rollout failed (the closed-loop check).
    #[error("model: {0}")]
    Model(String),
}

impl From<polyroll_model::ModelError> for HardwareError {
    fn from(err: polyroll_model::ModelError) -> Self {
        Self::Model(err.to_string())
    }
}

impl HardwareError {
    /// Builds [`HardwareError::OutOfRange`]; `value`, `min` and `max` are in `unit`.
    pub fn out_of_range(
        field: impl Into<String>,
        value: f64,
        min: f64,
        max: f64,
        unit: &'static str,
    ) -> Self {
        Self::OutOfRange {
            field: field.into(),
            value,
            min,
            max,
            unit,
        }
    }

    /// Builds [`HardwareError::InvalidValue`]; `value` is in `unit`.
    pub fn invalid_value(
        field: impl Into<String>,
        value: f64,
        requirement: &'static str,
        unit: &'static str,
    ) -> Self {
        Self::InvalidValue {
            field: field.into(),
            value,
            requirement,
            unit,
        }
    }

    /// Attaches a 1-based `.mtn` line number to a value error.
    pub(crate) fn at_mtn_line(self, line: usize) -> Self {
        Self::MtnValue {
            line,
            source: Box::new(self),
        }
    }

    /// The name of the offending field, for the two value-error variants (looking through a
    /// `.mtn` line wrapper); `None` for structural errors.
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::OutOfRange { field, .. } | Self::InvalidValue { field, .. } => Some(field),
            Self::MtnValue { source, .. } => source.field(),
            _ => None,
        }
    }
}

/// Checks that `value` (in `unit`) is finite and lies in `min..=max`; the error names `field`.
pub(crate) fn check_range(
    field: &str,
    value: f64,
    min: f64,
    max: f64,
    unit: &'static str,
) -> Result<f64, HardwareError> {
    // `contains` is false for NaN, so NaN is reported as out of range with its value shown.
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(HardwareError::out_of_range(field, value, min, max, unit))
    }
}

/// Checks that `value` (in `unit`) is finite and strictly positive; the error names `field`.
pub(crate) fn check_positive(
    field: &str,
    value: f64,
    unit: &'static str,
) -> Result<f64, HardwareError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(HardwareError::invalid_value(
            field,
            value,
            "finite and > 0",
            unit,
        ))
    }
}

/// Checks that `value` (in `unit`) is finite; the error names `field`.
pub(crate) fn check_finite(
    field: &str,
    value: f64,
    unit: &'static str,
) -> Result<f64, HardwareError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(HardwareError::invalid_value(field, value, "finite", unit))
    }
}

/// Checks that `value` (in `unit`) is finite and >= 0; the error names `field`.
pub(crate) fn check_non_negative(
    field: &str,
    value: f64,
    unit: &'static str,
) -> Result<f64, HardwareError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(HardwareError::invalid_value(
            field,
            value,
            "finite and >= 0",
            unit,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_message_names_field_value_range_and_unit() {
        let err = check_range("goal_position_deg", 301.0, 0.0, 300.0, "deg").unwrap_err();
        let text = err.to_string();
        assert!(text.contains("goal_position_deg"), "{text}");
        assert!(text.contains("301"), "{text}");
        assert!(text.contains("0..=300"), "{text}");
        assert!(text.contains("deg"), "{text}");
        assert_eq!(err.field(), Some("goal_position_deg"));
    }

    #[test]
    fn nan_is_out_of_range() {
        assert!(check_range("x", f64::NAN, 0.0, 1.0, "m").is_err());
        assert!(check_positive("x", f64::NAN, "m").is_err());
        assert!(check_positive("x", 0.0, "m").is_err());
        assert!(check_positive("x", f64::INFINITY, "m").is_err());
        assert_eq!(check_positive("x", 2.0, "m"), Ok(2.0));
    }

    #[test]
    fn mtn_wrapper_keeps_the_field() {
        let err = HardwareError::out_of_range("time_s", 3.0, 0.072, 2.04, "s").at_mtn_line(7);
        assert_eq!(err.field(), Some("time_s"));
        assert!(err.to_string().starts_with(".mtn file line 7: time_s"));
    }
}
