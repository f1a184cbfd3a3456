//! polyroll-hardware: Dynamixel AX-12+ units, servo limits, Protocol 1.0 packets and RoboPlus
//! `.mtn` motions for the polyroll prototype.
//!
//! The prototype of the source report hangs a moving mass on strings wound on AX-12+ servo
//! pulleys, driven from a Robotis CM-5 (report, "Control"). This crate turns servo commands into
//! what that hardware accepts, and checks them against what it can do:
//!
//! | module | owns |
//! |---|---|
//! | [`error`] | [`HardwareError`]: every rejection names the field, the value and the allowed range |
//! | [`units`] | [`Ticks`] (Goal Position) and [`SpeedUnits`] (Moving Speed), checked conversions |
//! | [`servo`] | [`ServoSpec`]: ratings, supply voltage, load derating, the real speed ceiling |
//! | [`control_table`] | AX-12+ register addresses |
//! | [`protocol`] | Dynamixel Protocol 1.0 packets: encode, parse, checksums, bus time |
//! | [`mtn`] | RoboPlus `.mtn` motions: pages of at most 7 steps, writer, reader, cycle splitting |
//!
//! A later `schedule` module will map the model's string lengths `L_i(t)` (in m) to positions
//! with the report's Eq. 13, `p_i(t) = 1023 - (1023 / 0.09 m) (L_i(t) - min L)`, through
//! [`Ticks::from_ticks_f64`], and pick speeds with [`ServoSpec::speed_for_move`].
//!
//! # Symbols and units
//!
//! | symbol | meaning | unit |
//! |---|---|---|
//! | `p` | position register (Goal / Present Position), 0..=1023 | ticks |
//! | `theta` | horn angle `p * 300/1023`, 0..=300 (300..360 is a dead zone) | deg |
//! | `u` | Moving Speed register, 1..=1023 (0 = no speed control) | 0.111 rpm |
//! | `K` | speed units per tick/s, `(300/1023)/360 * 60 / 0.111 = 0.4403` | units s/tick |
//! | `D`, `T` | a move's distance and duration; `u = ceil(K D / T)` | ticks, s |
//! | `omega_0` | no-load speed at the rated voltage (AX-12+: 59 rpm at 12 V) | rpm |
//! | `V` | supply voltage, 9..=12 (11.1 recommended) | V |
//! | `eta` | load derating, fraction of the no-load speed reachable, in (0, 1] | - |
//! | `omega_max` | speed ceiling `omega_0 V / V_rated * eta` (DC-motor approximation) | rpm |
//! | `tau_s` | stall torque (AX-12+: 1.5 N m at 12 V) | N m |
//! | `L_i(t)` | string length of servo `i` (report Eq. 13) | m |
//! | baud | bus bit rate, 10 bits per byte | bit/s |
//! | Pause, Time | `.mtn` step times, multiples of 8 ms | s |
//!
//! # Example
//!
//! ```
//! use polyroll_hardware::{ServoId, ServoSpec, SpeedUnits, Ticks, sync_write_goal_position_and_speed};
//!
//! // Move servo 1 from the centre to 240 deg in 0.5 s.
//! let start = Ticks::CENTER;
//! let goal = Ticks::from_degrees(240.0)?;
//! let servo = ServoSpec::ax12(); // 11.1 V, unloaded
//! let speed = servo.speed_for_move(goal.abs_diff(start), 0.5)?;
//! assert_eq!(speed, SpeedUnits::new(270)?); // 240 deg = tick 818: ceil(0.4403 * 306 / 0.5)
//!
//! let packet = sync_write_goal_position_and_speed(&[(ServoId::new(1)?, goal, speed)])?;
//! assert_eq!(packet.encode().len(), 13);
//! # Ok::<(), polyroll_hardware::HardwareError>(())
//! ```

#![warn(missing_docs)]

pub mod control_table;
pub mod error;
pub mod mtn;
pub mod protocol;
pub mod servo;
pub mod units;

pub use error::HardwareError;
pub use mtn::{Motion, Page, PauseTime, Step, StepTime, split_cycle_into_pages};
pub use protocol::{
    Frame, Instruction, InstructionPacket, ServoId, StatusError, StatusErrors, StatusPacket,
    SyncWriteEntry, bus_time_s, checksum, parse_instruction_packets, parse_status_packets,
    split_frames, sync_write_goal_position_and_speed,
};
pub use servo::{ServoParams, ServoSpec};
pub use units::{SpeedUnits, Ticks};
