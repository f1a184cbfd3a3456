//! Rollouts: a robot simulated for its configured duration, a pure function of its
//! configuration (bit for bit), with the metrics and an optional sampled trajectory.

use crate::error::ModelError;
use crate::metrics::{Metrics, Summary};
use crate::robot::Robot;
use polyroll_engine::World;

/// One sample of the trajectory (`trajectory.csv`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Frame centroid, m.
    pub position: [f64; 3],
    /// Frame orientation (w, x, y, z).
    pub orientation: [f64; 4],
    /// Frame velocity, m/s.
    pub velocity: [f64; 3],
    /// Frame angular velocity, rad/s.
    pub angular_velocity: [f64; 3],
    /// Moving-mass position, m (NaN without a moving mass).
    pub mass: [f64; 3],
    /// The face the frame rests on.
    pub face: usize,
    /// Contact points this step.
    pub contacts: usize,
    /// Roll angle so far (integrated from w), rad; not written to the CSV.
    pub roll_angle_rad: f64,
    /// The energy ledger at this sample, J.
    pub energy: Ledger,
}

/// The energy ledger of a rollout at one instant, J. Kinetic, gravitational and spring energy
/// (the engine's springs and the suspension's) now; the works are summed from the start:
/// `contact_work` of the contact impulses, `drive_work` of the moving rest point or strings
/// (the work of the suspension's forces less the change of its elastic energy), and
/// `remainder`, the change of the total energy that no work explains: the integrator's error.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ledger {
    /// 1/2 m v^2 + 1/2 w . I w over the bodies.
    pub kinetic: f64,
    /// -m g . x over the bodies.
    pub gravity: f64,
    /// Elastic energy of the springs and strings.
    pub spring: f64,
    /// Work of the contact impulses since the start.
    pub contact_work: f64,
    /// Work of the drive since the start.
    pub drive_work: f64,
    /// Unexplained change of the total energy since the start.
    pub remainder: f64,
}

/// The trajectory CSV header.
pub const TRAJECTORY_HEADER: &str = "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,mass_x,mass_y,mass_z,\
     face,contacts,kinetic_j,gravity_j,spring_j,contact_work_j,drive_work_j,remainder_j";

/// Accumulates the [`Ledger`] step by step.
struct LedgerAccount {
    start_total: f64,
    start_suspension: f64,
    contact_work: f64,
    applied_work: f64,
}

impl LedgerAccount {
    /// The suspension's elastic energy in `state`, J.
    fn suspension(robot: &Robot, state: &polyroll_engine::State) -> f64 {
        robot
            .drive
            .as_ref()
            .map_or(0.0, |d| d.forces(state.time, state).4)
    }

    fn new(robot: &Robot, world: &World) -> Self {
        let e = world.energy();
        let suspension = Self::suspension(robot, world.state());
        Self {
            start_total: e.total() + suspension,
            start_suspension: suspension,
            contact_work: 0.0,
            applied_work: 0.0,
        }
    }

    fn record(&mut self, stats: &polyroll_engine::StepStats) {
        self.contact_work += stats.contact_work;
        self.applied_work += stats.applied_work;
    }

    fn ledger(&self, robot: &Robot, world: &World) -> Ledger {
        let e = world.energy();
        let suspension = Self::suspension(robot, world.state());
        // The callbacks' work is the suspension's: its elastic part is -(change of its
        // energy), the rest the drive's.
        let drive_work = self.applied_work + (suspension - self.start_suspension);
        let total = e.total() + suspension;
        Ledger {
            kinetic: e.kinetic,
            gravity: e.gravity,
            spring: e.spring + suspension,
            contact_work: self.contact_work,
            drive_work,
            remainder: total - self.start_total - self.contact_work - drive_work,
        }
    }
}

/// A finished rollout.
#[derive(Debug, Clone)]
pub struct Rollout {
    /// The metrics.
    pub summary: Summary,
    /// The initial state at t = 0, then samples at the configured rate (empty unless requested).
    pub trajectory: Vec<Sample>,
}

/// Runs `robot` with its configuration's step, duration and sample rate.
pub fn run(robot: &Robot, record: bool) -> Result<Rollout, ModelError> {
    run_with(
        robot,
        robot.config.sim.dt,
        robot.config.sim.duration,
        record,
    )
}

/// Runs `robot` with step `dt` (s) for `duration` (s).
pub fn run_with(
    robot: &Robot,
    dt: f64,
    duration: f64,
    record: bool,
) -> Result<Rollout, ModelError> {
    run_watched(robot, dt, duration, record, &mut Watch::default())
}

/// A body speed (m/s) and spin (rad/s) that no rolling robot reaches, by four orders: a state
/// beyond them is a run-away integration, not motion.
const RUNAWAY_SPEED: f64 = 1e3;
const RUNAWAY_SPIN: f64 = 1e4;

/// The error of a state that ran away, if it did (a finite state blows up exponentially when
/// the step is above the suspension's stability limit; the midpoint scheme usually reaches
/// non-finite values first, the Euler scheme not always), with the stability limit when the
/// step is near or above it.
fn diverged(robot: &Robot, state: &polyroll_engine::State, dt: f64) -> Option<ModelError> {
    let bodies = [
        Some((robot.frame, "frame")),
        robot.mass.map(|m| (m, "moving mass")),
    ];
    let (b, name) = bodies
        .into_iter()
        .flatten()
        .map(|(id, name)| (&state.bodies[id.0], name))
        .find(|(b, _)| runs_away(b))?;
    Some(ModelError::Diverged {
        time_s: state.time,
        what: format!(
            "the {name} moves at {:.3e} m/s, turning at {:.3e} rad/s",
            b.velocity.length(),
            b.angular_velocity.length()
        ),
        hint: stability_hint(robot, dt),
    })
}

/// Whether a body moves or turns faster than [`RUNAWAY_SPEED`] or [`RUNAWAY_SPIN`].
fn runs_away(b: &polyroll_engine::BodyState) -> bool {
    b.velocity.length_squared() > RUNAWAY_SPEED * RUNAWAY_SPEED
        || b.angular_velocity.length_squared() > RUNAWAY_SPIN * RUNAWAY_SPIN
}

/// The suspension's stability limit beside the step `dt` (s), when the step is above half of
/// it (where the frame's turning and the damping can make it unstable); empty otherwise.
fn stability_hint(robot: &Robot, dt: f64) -> String {
    let (Some(d), Some((m_m, _))) = (&robot.drive, robot.moving_mass) else {
        return String::new();
    };
    let limit = d.stability_limit_s(m_m, robot.frame_mass);
    if dt > 0.5 * limit {
        format!(
            "; sim.dt = {dt} s against the suspension's stability limit 2 / w = {limit:.4} s \
             (w^2 = k (1/m_m + 1/m_f)): lower sim.dt or the stiffness"
        )
    } else {
        String::new()
    }
}

/// A wall-clock budget and a progress callback for a long rollout.
#[derive(Default)]
pub struct Watch<'a> {
    /// Stop with [`ModelError::WallBudget`] once this many wall seconds have passed.
    pub max_wall_s: Option<f64>,
    /// Called about every 0.1 s of wall time with (fraction simulated, wall s so far).
    pub progress: Option<&'a mut dyn FnMut(f64, f64)>,
}

/// [`run_with`] under a [`Watch`]: the wall clock is read every 256 steps.
pub fn run_watched(
    robot: &Robot,
    dt: f64,
    duration: f64,
    record: bool,
    watch: &mut Watch<'_>,
) -> Result<Rollout, ModelError> {
    let mut world = World::new(robot.model.clone(), robot.state.clone())?;
    let steps = (duration / dt).round() as u64;
    // A rollout of no step would report a summary of nothing as if it had run.
    if steps == 0 {
        return Err(ModelError::range(
            "sim.duration",
            format!("{duration} s"),
            format!(
                "[{}, 100000] s (at least half a step of sim.dt = {dt} s)",
                0.5 * dt
            ),
        ));
    }
    let mut metrics = Metrics::new(robot, world.state());
    let every = (1.0 / (robot.config.sim.sample_rate * dt)).round().max(1.0) as u64;
    let mut trajectory = Vec::new();
    let mut ledger = LedgerAccount::new(robot, &world);
    // The initial state first, at t = 0 (no step yet: no contact points, no work).
    if record {
        trajectory.push(sample(robot, &world, 0.0, &ledger));
    }
    let start = std::time::Instant::now();
    let mut last_report = 0.0;
    // A state that runs away grows exponentially: looked for with the wall clock, every 256
    // steps (it overflows to a non-finite value, which the engine reports, or is caught at the
    // next look), and at the end, at no cost to the step.
    let check = |world: &World| diverged(robot, world.state(), dt).map_or(Ok(()), Err);
    for k in 0..steps {
        if k % 256 == 255 {
            check(&world)?;
            let wall = start.elapsed().as_secs_f64();
            let done = (k + 1) as f64 / steps as f64;
            if let Some(budget) = watch.max_wall_s
                && wall > budget
            {
                return Err(ModelError::WallBudget {
                    budget_s: budget,
                    simulated_s: (k + 1) as f64 * dt,
                    duration_s: duration,
                    estimate_s: wall / done,
                });
            }
            if let Some(p) = watch.progress.as_mut()
                && wall - last_report >= 0.1
            {
                last_report = wall;
                p(done, wall);
            }
        }
        let stats = match world.step(dt) {
            Ok(stats) => *stats,
            // A step above the suspension's stability limit ends in non-finite values: said so.
            Err(e) => {
                let hint = stability_hint(robot, dt);
                return Err(if hint.is_empty() {
                    ModelError::from(e)
                } else {
                    ModelError::Diverged {
                        time_s: world.state().time,
                        what: format!("the engine stopped: {e}"),
                        hint,
                    }
                });
            }
        };
        metrics.record(robot, world.state(), dt, &stats);
        ledger.record(&stats);
        if record && (k + 1) % every == 0 {
            trajectory.push(sample(robot, &world, metrics.roll_angle(), &ledger));
        }
    }
    check(&world)?;
    let wall = start.elapsed().as_secs_f64();
    let summary = metrics.finish(robot, world.state(), dt, wall);
    Ok(Rollout {
        summary,
        trajectory,
    })
}

/// The sample of `world`'s state now, with the roll angle so far (rad) and the ledger.
fn sample(robot: &Robot, world: &World, roll_angle_rad: f64, ledger: &LedgerAccount) -> Sample {
    let s = world.state();
    let f = &s.bodies[robot.frame.0];
    let mass = robot
        .mass
        .map(|m| s.bodies[m.0].position.to_array())
        .unwrap_or([f64::NAN; 3]);
    Sample {
        t: s.time,
        position: f.position.to_array(),
        orientation: [
            f.orientation.w,
            f.orientation.x,
            f.orientation.y,
            f.orientation.z,
        ],
        velocity: f.velocity.to_array(),
        angular_velocity: f.angular_velocity.to_array(),
        mass,
        face: robot
            .geometry
            .face_index(f.orientation, robot.ground_normal),
        contacts: world.stats().contacts,
        roll_angle_rad,
        energy: ledger.ledger(robot, world),
    }
}

/// The trajectory as CSV text.
pub fn trajectory_csv(samples: &[Sample]) -> String {
    let mut out = String::with_capacity(samples.len() * 200 + 100);
    out.push_str(TRAJECTORY_HEADER);
    out.push('\n');
    for s in samples {
        let nums: Vec<String> = std::iter::once(s.t)
            .chain(s.position)
            .chain(s.orientation)
            .chain(s.velocity)
            .chain(s.angular_velocity)
            .chain(s.mass)
            .map(|x| format!("{x}"))
            .collect();
        out.push_str(&nums.join(","));
        let e = &s.energy;
        out.push_str(&format!(
            ",{},{},{},{},{},{},{},{}\n",
            s.face,
            s.contacts,
            e.kinetic,
            e.gravity,
            e.spring,
            e.contact_work,
            e.drive_work,
            e.remainder
        ));
    }
    out
}
