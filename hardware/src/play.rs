//! Playing a schedule on the servos: the goals checked against each servo's angle limits, a slow
//! approach to the first pose, then one SYNC_WRITE per step on a drift-free clock, with present
//! position, speed and load read back between packets, and a safe stop on any error or request.
//!
//! ```text
//! step k:  wait until t0 + k h  ->  SYNC_WRITE goals_k, speeds_k  ->  READ 36..41 of servos in
//!          turn while t < t0 + (k + 1) h - reserve  ->  one log row per servo
//! stop:    goal = present position for every servo (they hold where they are), then torque off
//!          if asked
//! ```
//!
//! The clock is absolute (t0 + k h), so a late step does not delay the next ones; a packet sent
//! more than half a step after its time is a deadline miss, counted. The packets are exactly the
//! schedule export's (`schedule --format syncwrite`).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::bus::{Bus, BusStats, Link};
use crate::control_table as ct;
use crate::export_csv::CsvSchedule;
use crate::protocol::{InstructionPacket, ServoId, sync_write_goal_position_and_speed};
use crate::schedule::Schedule;
use crate::servo::ServoSpec;
use crate::units::{SPEED_UNITS_PER_TICK_PER_S, SpeedUnits, Ticks};

/// What is played: servo IDs, the step time, and each step's (goal, speed) per servo.
#[derive(Debug, Clone, PartialEq)]
pub struct Playlist {
    /// Servo IDs, in column order.
    pub servo_ids: Vec<ServoId>,
    /// Step time h, in s.
    pub step_s: f64,
    /// Per step, per servo: Goal Position and Moving Speed.
    pub steps: Vec<Vec<(Ticks, SpeedUnits)>>,
}

impl Playlist {
    /// Every step of `schedule` (its cycles included).
    pub fn from_schedule(schedule: &Schedule) -> Self {
        Self {
            servo_ids: schedule.servo_ids().to_vec(),
            step_s: schedule.step_s(),
            steps: schedule
                .steps()
                .iter()
                .map(|s| {
                    s.goals
                        .iter()
                        .copied()
                        .zip(s.speeds.iter().copied())
                        .collect()
                })
                .collect(),
        }
    }

    /// A schedule CSV's rows, `cycles` times; its rows must be evenly spaced in time.
    pub fn from_csv(csv: &CsvSchedule, cycles: u32) -> Result<Self, String> {
        if csv.rows.len() < 2 {
            return Err(format!(
                "--schedule: {} rows; a schedule needs at least 2",
                csv.rows.len()
            ));
        }
        if let Some((i, r)) = csv
            .rows
            .iter()
            .enumerate()
            .find(|(_, r)| !r.time_s.is_finite())
        {
            return Err(format!(
                "--schedule: row {}: t_s = {} is not a finite time",
                i + 2,
                r.time_s
            ));
        }
        if csv.rows[0].time_s < 0.0 {
            return Err(format!(
                "--schedule: row 2: t_s = {} s is out of range: a schedule starts at t_s >= 0",
                csv.rows[0].time_s
            ));
        }
        let step_s = csv.rows[1].time_s - csv.rows[0].time_s;
        for (i, w) in csv.rows.windows(2).enumerate() {
            let h = w[1].time_s - w[0].time_s;
            if !(h > 0.0 && (h - step_s).abs() <= 1e-5) {
                return Err(format!(
                    "--schedule: row {} is {h:.6} s after the previous one, the first step is \
                     {step_s:.6} s: rows must be evenly spaced",
                    i + 3
                ));
            }
        }
        let one: Vec<Vec<(Ticks, SpeedUnits)>> =
            csv.rows.iter().map(|r| r.commands.clone()).collect();
        Ok(Self {
            servo_ids: csv.servo_ids.clone(),
            step_s,
            steps: (0..cycles).flat_map(|_| one.iter().cloned()).collect(),
        })
    }

    /// The first move that `servo` certainly cannot make in its step: (step, servo, the speed it
    /// needs, the usable ceiling), in speed units, from the change of the goals between
    /// consecutive steps (a loop's wrap from its last step to its first included when it plays
    /// more than once). A goal is a whole tick, within half a tick of the position it stands
    /// for, so the move needs at least K_u (|dp| - 1) / dt (the unrounded rule of
    /// [`crate::feasibility`]): a schedule that `schedule` found feasible is never refused.
    pub fn first_too_fast(&self, servo: &ServoSpec) -> Option<(usize, ServoId, f64, f64)> {
        let ceiling = crate::feasibility::usable_ceiling_units(servo);
        for (k, w) in self.steps.windows(2).enumerate() {
            for (j, id) in self.servo_ids.iter().enumerate() {
                let dp = (f64::from(w[1][j].0.get()) - f64::from(w[0][j].0.get())).abs();
                let need = SPEED_UNITS_PER_TICK_PER_S * (dp - 1.0).max(0.0) / self.step_s;
                if need > ceiling {
                    return Some((k + 1, *id, need, ceiling));
                }
            }
        }
        None
    }

    /// Refuses a goal outside a servo's [CW, CCW] angle limits and a Moving Speed of 0 (which
    /// means "as fast as possible" on the AX-12+, never what a schedule intends), naming the
    /// step and the servo.
    pub fn check(&self, limits: &BTreeMap<u8, (u16, u16)>) -> Result<(), String> {
        for (k, step) in self.steps.iter().enumerate() {
            for (id, (goal, speed)) in self.servo_ids.iter().zip(step) {
                let (cw, ccw) = limits.get(&id.get()).copied().unwrap_or((0, 1023));
                if goal.get() < cw || goal.get() > ccw {
                    return Err(format!(
                        "step {k}, servo {id}: goal {} is outside its angle limits {cw}..={ccw}",
                        goal.get()
                    ));
                }
                if speed.get() == 0 {
                    return Err(format!(
                        "step {k}, servo {id}: Moving Speed 0 (no speed control) is refused; \
                         give a speed 1..=1023"
                    ));
                }
            }
        }
        Ok(())
    }

    /// The SYNC_WRITE of step `k`.
    pub fn packet(&self, k: usize) -> InstructionPacket {
        let commands: Vec<(ServoId, Ticks, SpeedUnits)> = self
            .servo_ids
            .iter()
            .zip(&self.steps[k])
            .map(|(&id, &(g, s))| (id, g, s))
            .collect();
        sync_write_goal_position_and_speed(&commands)
            .expect("a playlist's commands make a valid SYNC_WRITE")
    }
}

/// How to play.
#[derive(Debug, Clone, PartialEq)]
pub struct PlayOptions {
    /// Moving Speed of the approach to the first pose, in speed units (default 60: 6.7 rpm).
    pub approach_speed: u16,
    /// Within this many ticks of every goal the approach is done (default 8).
    pub approach_tolerance: u16,
    /// Turn the torque off after a stop (default false: the servos hold).
    pub torque_off_at_stop: bool,
}

impl Default for PlayOptions {
    fn default() -> Self {
        Self {
            approach_speed: 60,
            approach_tolerance: 8,
            torque_off_at_stop: false,
        }
    }
}

/// One log row: a servo at one step.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRow {
    /// Step time from the start of streaming, in s.
    pub t_s: f64,
    /// The servo.
    pub id: u8,
    /// Goal Position sent at this step, in ticks.
    pub goal: u16,
    /// Present position last read, in ticks.
    pub present_position: u16,
    /// Present speed register last read.
    pub present_speed: u16,
    /// Present load register last read.
    pub present_load: u16,
    /// Supply voltage read at the start, in V.
    pub voltage_v: f64,
    /// Temperature read at the start, in deg C.
    pub temperature_c: u8,
    /// When the present values were read, in s from the start of streaming.
    pub read_t_s: f64,
}

/// How a play went.
#[derive(Debug, Clone, PartialEq)]
pub struct PlayReport {
    /// Steps streamed.
    pub steps: usize,
    /// Packets sent more than half a step late.
    pub deadline_misses: usize,
    /// Largest lateness of a packet, in s.
    pub max_lateness_s: f64,
    /// Present-state reads done.
    pub reads: usize,
    /// Why the play stopped early, if it did (the servos were then left holding).
    pub stopped: Option<String>,
    /// The bus's counters.
    pub bus: BusStats,
}

/// Plays `playlist` on `bus`; `log` receives one row per servo per step. Returns the report;
/// errors before streaming (a missing servo, a goal outside the limits) move nothing.
pub fn play<L: Link>(
    bus: &mut Bus<L>,
    playlist: &Playlist,
    options: &PlayOptions,
    stop: &AtomicBool,
    log: &mut dyn FnMut(&LogRow),
) -> Result<PlayReport, String> {
    let ids = &playlist.servo_ids;
    let mut info = BTreeMap::new();
    for &id in ids {
        let i = bus.identify(id).map_err(|e| e.to_string())?;
        info.insert(id.get(), i);
    }
    let limits = info
        .iter()
        .map(|(&id, i)| (id, (i.cw_limit, i.ccw_limit)))
        .collect();
    playlist.check(&limits)?;
    let mut report = PlayReport {
        steps: 0,
        deadline_misses: 0,
        max_lateness_s: 0.0,
        reads: 0,
        stopped: None,
        bus: BusStats::default(),
    };
    let outcome = stream(bus, playlist, options, stop, log, &info, &mut report);
    if let Err(reason) = outcome {
        hold(bus, ids, options.torque_off_at_stop);
        report.stopped = Some(reason);
    }
    report.bus = bus.stats();
    Ok(report)
}

fn stream<L: Link>(
    bus: &mut Bus<L>,
    playlist: &Playlist,
    options: &PlayOptions,
    stop: &AtomicBool,
    log: &mut dyn FnMut(&LogRow),
    info: &BTreeMap<u8, crate::bus::ServoInfo>,
    report: &mut PlayReport,
) -> Result<(), String> {
    let ids = &playlist.servo_ids;
    let first = &playlist.steps[0];
    // Approach the first pose slowly.
    for (&id, &(goal, _)) in ids.iter().zip(first) {
        let [g0, g1] = goal.get().to_le_bytes();
        let [s0, s1] = options.approach_speed.max(1).to_le_bytes();
        bus.write(id, ct::GOAL_POSITION, &[g0, g1, s0, s1])
            .map_err(|e| e.to_string())?;
    }
    let mut present: BTreeMap<u8, (crate::bus::Present, f64)> = BTreeMap::new();
    let approach_deadline = Instant::now() + Duration::from_secs(30);
    loop {
        if stop.load(Ordering::Relaxed) {
            return Err("interrupted".into());
        }
        let mut far = 0;
        for (&id, &(goal, _)) in ids.iter().zip(first) {
            let p = bus.present(id).map_err(|e| e.to_string())?;
            report.reads += 1;
            present.insert(id.get(), (p, 0.0));
            if p.position.abs_diff(goal.get()) > options.approach_tolerance {
                far += 1;
            }
        }
        if far == 0 {
            break;
        }
        if Instant::now() > approach_deadline {
            return Err(format!(
                "{far} servos did not reach the first pose within 30 s"
            ));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    // Stream on an absolute clock.
    let h = playlist.step_s;
    let t0 = Instant::now() + Duration::from_secs_f64(h);
    let mut next_read = 0usize;
    for k in 0..playlist.steps.len() {
        if stop.load(Ordering::Relaxed) {
            return Err("interrupted".into());
        }
        let due = t0 + Duration::from_secs_f64(k as f64 * h);
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        }
        let lateness = Instant::now().saturating_duration_since(due).as_secs_f64();
        report.max_lateness_s = report.max_lateness_s.max(lateness);
        if lateness > h / 2.0 {
            report.deadline_misses += 1;
        }
        bus.send(&playlist.packet(k)).map_err(|e| e.to_string())?;
        report.steps += 1;
        // Read back servos in turn until the reserve before the next step.
        let end = t0 + Duration::from_secs_f64((k as f64 + 1.0) * h);
        let reserve = Duration::from_secs_f64((bus.config().timeout_s(8, 12)).min(h / 2.0));
        for _ in 0..ids.len() {
            if Instant::now() + reserve >= end {
                break;
            }
            let id = ids[next_read % ids.len()];
            next_read += 1;
            match bus.present(id) {
                Ok(p) => {
                    report.reads += 1;
                    let t = Instant::now().saturating_duration_since(t0).as_secs_f64();
                    present.insert(id.get(), (p, t));
                }
                Err(e) => return Err(e.to_string()),
            }
        }
        for (&id, &(goal, _)) in ids.iter().zip(&playlist.steps[k]) {
            let (p, read_t) = present[&id.get()];
            let i = &info[&id.get()];
            log(&LogRow {
                t_s: k as f64 * h,
                id: id.get(),
                goal: goal.get(),
                present_position: p.position,
                present_speed: p.speed,
                present_load: p.load,
                voltage_v: i.voltage_v,
                temperature_c: i.temperature_c,
                read_t_s: read_t,
            });
        }
    }
    Ok(())
}

/// Leaves every servo holding where it is (goal = present position), then torque off if asked.
/// Best effort: a servo that does not answer is skipped.
pub fn hold<L: Link>(bus: &mut Bus<L>, ids: &[ServoId], torque_off: bool) {
    for &id in ids {
        if let Ok(p) = bus.present(id) {
            let [a, b] = p.position.to_le_bytes();
            let _ = bus.write(id, ct::GOAL_POSITION, &[a, b]);
        }
        if torque_off {
            let _ = bus.write(id, ct::TORQUE_ENABLE, &[0]);
        }
    }
}
