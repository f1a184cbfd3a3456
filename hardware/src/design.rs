//! A design's servo schedule as its request says: the configuration (any suspension: a design
//! without strings is given them for the kinematics) => its `Schedule` and `ScheduleReport`.
//! The one place the `schedule` and `play` commands and the Python module build them.
//!
//! (config, request) => (schedule, report, servo)

use polyroll_model::{Config, Robot};

use crate::error::HardwareError;
use crate::kinematics::{StringGeometry, with_string_suspension};
use crate::mapping::StringMapping;
use crate::report::{ClosedLoop, ScheduleReport};
use crate::schedule::{Schedule, ScheduleOptions, SpeedCommand};
use crate::servo::ServoSpec;
use crate::{DrivePath, ServoId};

/// How the schedule is cut from the design.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleRequest {
    /// Servo IDs in string order (default 1..=n).
    pub ids: Option<Vec<ServoId>>,
    /// The servo, a [`ServoSpec::named`] name (default: the design's `[servos]`, else "ax12").
    pub servo: Option<String>,
    /// Pulley radius at the string, m (default: the design's `[servos]`, else the report's
    /// Eq. 13, 0.09 m per 1023 ticks).
    pub pulley_radius_m: Option<f64>,
    /// Supply voltage, V (default: the design's `[servos]`, else 11.1).
    pub voltage_v: Option<f64>,
    /// Fraction of the no-load speed reachable under load, in (0, 1].
    pub load_derating: f64,
    /// K, steps per drive cycle (default: the design's `[servos]`, else the report's 2).
    pub steps_per_cycle: Option<usize>,
    /// C, drive cycles in the export (loops of a face sequence).
    pub cycles: usize,
    /// Exit radius of the strings on the moving mass, m (default: mass.strings.exit_radius, or
    /// the mass radius for a design without strings).
    pub exit_radius_m: Option<f64>,
    /// Write Moving Speed 0 (no speed control).
    pub no_speed_control: bool,
    /// Run the closed-loop rollouts (strings designs only).
    pub closed_loop: bool,
}

impl Default for ScheduleRequest {
    /// The design's `[servos]`, else the report's two poses a cycle, Eq. 13 and an AX-12+ at
    /// 11.1 V; one cycle, the closed loop.
    fn default() -> Self {
        Self {
            ids: None,
            servo: None,
            pulley_radius_m: None,
            voltage_v: None,
            load_derating: 1.0,
            steps_per_cycle: None,
            cycles: 1,
            exit_radius_m: None,
            no_speed_control: false,
            closed_loop: true,
        }
    }
}

/// The servos a schedule is cut for: each of a request's settings, else the design's
/// `[servos]`, else the report's (an AX-12+ at 11.1 V, Eq. 13, two poses a cycle).
#[derive(Debug, Clone, PartialEq)]
pub struct ServoSettings {
    /// The servo's [`ServoSpec::named`] name.
    pub name: String,
    /// The servo at its supply voltage, with the request's load derating.
    pub servo: ServoSpec,
    /// String length to horn angle.
    pub mapping: StringMapping,
    /// K, poses per drive cycle.
    pub steps_per_cycle: usize,
}

impl ServoSettings {
    /// The settings of `request` over `config`'s `[servos]` (see the type).
    pub fn of(config: &Config, request: &ScheduleRequest) -> Result<Self, HardwareError> {
        let hw = config.servos.as_ref();
        let name = request
            .servo
            .clone()
            .or_else(|| hw.map(|h| h.model.clone()))
            .unwrap_or_else(|| "ax12".into());
        let voltage = request
            .voltage_v
            .or_else(|| hw.map(|h| h.voltage))
            .unwrap_or(ServoSpec::RECOMMENDED_SUPPLY_VOLTAGE_V);
        let servo = ServoSpec::named(&name)?
            .with_supply_voltage(voltage)?
            .with_load_derating(request.load_derating)?;
        let mapping = match request
            .pulley_radius_m
            .or_else(|| hw.and_then(|h| h.pulley_radius))
        {
            Some(radius) => StringMapping::pulley(radius)?,
            None => StringMapping::ReportEq13,
        };
        let steps_per_cycle = request
            .steps_per_cycle
            .or_else(|| hw.map(|h| h.steps_per_cycle))
            .unwrap_or(2);
        Ok(Self {
            name,
            servo,
            mapping,
            steps_per_cycle,
        })
    }
}

/// A design's schedule, its report and the servo it was checked against.
pub struct DesignSchedule {
    /// The schedule.
    pub schedule: Schedule,
    /// Its feasibility (and closed-loop) report.
    pub report: ScheduleReport,
    /// The servo model.
    pub servo: ServoSpec,
    /// Its name as a [`ServoSpec::named`] name ("ax12", "ax18a", "mx28").
    pub servo_name: String,
    /// The robot the schedule was built for (with its strings).
    pub robot: Robot,
}

/// The strings (one servo each) `config` has, or is given for the kinematics with
/// `exit_radius_m`: cheap, to check a servo count before any work.
pub fn string_count(config: &Config, exit_radius_m: Option<f64>) -> Result<usize, HardwareError> {
    let config = with_string_suspension(config, exit_radius_m)?;
    Ok(StringGeometry::from_robot(&Robot::build(&config)?)?.string_count())
}

/// Builds `config`'s schedule as `request` says, and its report.
pub fn schedule_design(
    config: &Config,
    request: &ScheduleRequest,
) -> Result<DesignSchedule, HardwareError> {
    let has_strings = config
        .mass
        .as_ref()
        .is_some_and(|m| m.suspension == "strings");
    if has_strings {
        fixed_loop_reference(config)?;
    }
    let config = with_string_suspension(config, request.exit_radius_m)?;
    let robot = Robot::build(&config)?;
    let geometry = StringGeometry::from_robot(&robot)?;
    let mut options = ScheduleOptions::new(geometry.string_count())?;
    if let Some(ids) = &request.ids {
        options.servo_ids = ids.clone();
    }
    let hw = ServoSettings::of(&config, request)?;
    options.mapping = hw.mapping;
    options.servo = hw.servo;
    options.steps_per_cycle = hw.steps_per_cycle;
    options.cycles = request.cycles;
    if request.no_speed_control {
        options.speed_command = SpeedCommand::NoSpeedControl;
    }
    let path = DrivePath::from_robot(&robot)?;
    let schedule = Schedule::build(&geometry, &path, &options)?;
    let closed_loop = if !request.closed_loop {
        ClosedLoop::Skip("--no-closed-loop".into())
    } else if !has_strings {
        ClosedLoop::Skip(
            "the design's suspension is not \"strings\" (its anchors were used for the \
             kinematics only); set mass.suspension = \"strings\" and [mass.strings] to check it"
                .into(),
        )
    } else {
        ClosedLoop::Run
    };
    let report = ScheduleReport::build(&robot, &schedule, &closed_loop)?;
    Ok(DesignSchedule {
        schedule,
        report,
        servo: options.servo,
        servo_name: hw.name,
        robot,
    })
}

/// A strings design's servos play one fixed loop in the frame's axes: a drive turned by a
/// sensor (`drive.reference` face or heading) cannot be a schedule, and its closed loop would
/// not be the design's.
pub fn fixed_loop_reference(config: &Config) -> Result<(), HardwareError> {
    match sensed_reference(config) {
        Some(r) => Err(HardwareError::InvalidSchedule {
            reason: format!(
                "drive.reference = {r:?}: a servo schedule is one fixed loop in the frame's \
                 axes (allowed \"frame\" or the open-loop \"sequence\"); a face or heading \
                 reference needs a sensor and a controller that picks the poses by face"
            ),
        }),
        None => Ok(()),
    }
}

/// The drive's reference if a sensor turns it (`drive.reference` other than "frame" or the
/// open-loop "sequence"): such a drive is no fixed loop in the frame's axes.
pub fn sensed_reference(config: &Config) -> Option<&str> {
    config
        .drive
        .as_ref()
        .map(|d| d.reference.as_str())
        .filter(|r| *r != "frame" && *r != "sequence")
}
