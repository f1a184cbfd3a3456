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
//! | [`kinematics`] | [`StringGeometry`]: anchors A_i, exit points E_i, anchor-to-exit lengths |
//! | [`drive_path`] | [`DrivePath`]: the mass centre's intended path c(t) in frame coordinates |
//! | [`mapping`] | [`StringMapping`], [`TickMap`]: Eq. 13 and the pulley map, length <-> ticks |
//! | [`schedule`] | [`Schedule`]: K steps per cycle, a goal and a synchronised speed per servo |
//! | [`feasibility`] | [`Feasibility`]: needed speed against the ceiling, per step and servo |
//! | [`sizing`] | largest feasible amplitude, pulley radius needed |
//! | [`export_csv`], [`export_mtn`], [`export_syncwrite`] | the three exports and their readers |
//! | [`playback`] | [`ServoPlayback`]: string lengths as speed-limited, quantised servos make them |
//! | [`tracking`] | [`Tracking`]: RMS, offset, phase lag and amplitude ratio of two mass motions |
//! | [`closed_loop`] | the `strings` model driven by the playback against the intended drive |
//! | [`design`] | a design's schedule and report as a request says (the CLI's and Python's one path) |
//! | [`cosim`] | the two-way co-simulation: horns moved by the servo model under the strings' tension |
//! | [`report`] | [`ScheduleReport`]: everything `polyroll schedule` prints |
//!
//! From a robot to commands: [`StringGeometry::from_robot`] and [`DrivePath::from_robot`] give
//! `D_i(t) = |A_i - c(t) - r_e u_i|`; [`Schedule::build`] samples it at `t_j = j T / K` and maps
//! it with the report's Eq. 13, `p_i(t) = 1023 - (1023 / 0.09 m) (D_i(t) - min D)`, or a pulley
//! of radius `r_p`, `p = 1023 - (D - min D) / (r_p dtheta)`; speeds are `ceil(K D / dt)`.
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
//! | `A_i`, `E_i`, `u_i` | anchor on the frame, exit point on the mass, exit direction | m, m, - |
//! | `r_e`, `r_p` | exit radius of the moving mass, pulley radius | m |
//! | `c(t)` | the mass centre's intended path `p0 + q(t)`, frame coordinates | m |
//! | `T`, `K`, `C`, `dt` | drive period, steps per cycle, cycles, step time `T / K` | s, -, -, s |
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

//! The report's prototype, two poses per cycle at 2.25 Hz with Eq. 13, is too fast for its
//! servos; a 30 mm pulley makes it feasible:
//!
//! ```
//! use polyroll_hardware::{
//!     DrivePath, Feasibility, Schedule, ScheduleOptions, StringGeometry, StringMapping,
//!     schedule_to_csv,
//! };
//! use polyroll_model::{Robot, presets};
//!
//! let robot = Robot::build(&presets::preset("prototype-icosahedron", &[])?)?;
//! let strings = StringGeometry::from_robot(&robot)?;
//! let path = DrivePath::from_robot(&robot)?;
//! let mut options = ScheduleOptions::new(strings.string_count())?; // K = 2, Eq. 13, 11.1 V
//! let schedule = Schedule::build(&strings, &path, &options)?;
//! let report = Feasibility::of(&schedule);
//! assert!(!report.feasible && report.max_speed_units_needed > report.speed_ceiling_units);
//!
//! options.mapping = StringMapping::pulley(0.030)?;
//! let schedule = Schedule::build(&strings, &path, &options)?;
//! assert!(Feasibility::of(&schedule).feasible);
//! assert!(schedule_to_csv(&schedule).starts_with("t_s,goal_1,speed_1,"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod bus;
pub mod closed_loop;
pub mod control_table;
pub mod cosim;
pub mod design;
pub mod drive_path;
pub mod emulator;
pub mod error;
pub mod export_csv;
pub mod export_mtn;
pub mod export_syncwrite;
pub mod feasibility;
pub mod kinematics;
pub mod mapping;
pub mod mtn;
pub mod play;
pub mod playback;
pub mod protocol;
pub mod report;
pub mod schedule;
pub mod servo;
pub mod servo_model;
pub mod sizing;
pub mod tracking;
pub mod units;

pub use closed_loop::{ClosedLoopReport, RunOutcome, closed_loop_check, robot_with_string_lengths};
pub use cosim::{CoSimReport, co_simulate, executed_cycle};
pub use design::{DesignSchedule, ScheduleRequest, ServoSettings, schedule_design, string_count};
pub use drive_path::DrivePath;
pub use error::HardwareError;
pub use export_csv::{CsvSchedule, parse_schedule_csv, schedule_to_csv};
pub use export_mtn::{MtnTiming, motion_poses, mtn_timing, schedule_to_motion};
pub use export_syncwrite::{
    HexDump, parse_hex_dump, read_syncwrite_bytes, schedule_to_hex_dump, schedule_to_packets,
    schedule_to_syncwrite_bytes,
};
pub use feasibility::{Feasibility, ServoUsage, SpeedViolation};
pub use kinematics::{StringGeometry, with_string_suspension};
pub use mapping::{StringMapping, TickMap};
pub use mtn::{Motion, Page, PauseTime, Step, StepTime, split_cycle_into_pages};
pub use playback::ServoPlayback;
pub use protocol::{
    Frame, Instruction, InstructionPacket, ServoId, StatusError, StatusErrors, StatusPacket,
    SyncWriteEntry, bus_time_s, checksum, parse_instruction_packets, parse_status_packets,
    split_frames, sync_write_goal_position_and_speed,
};
pub use report::{ClosedLoop, ScheduleReport};
pub use schedule::{Schedule, ScheduleOptions, ScheduleStep, SpeedCommand};
pub use servo::{ServoParams, ServoSpec};
pub use sizing::{
    AmplitudeSearch, Limit, PulleySizing, max_feasible_amplitude, pulley_radius_needed,
};
pub use tracking::Tracking;
pub use units::{SpeedUnits, Ticks};
