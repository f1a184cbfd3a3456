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
}

/// The trajectory CSV header.
pub const TRAJECTORY_HEADER: &str =
    "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,mass_x,mass_y,mass_z,face,contacts";

/// A finished rollout.
#[derive(Debug, Clone)]
pub struct Rollout {
    /// The metrics.
    pub summary: Summary,
    /// Samples at the configured rate (empty unless requested).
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
    let mut world = World::new(robot.model.clone(), robot.state.clone())?;
    let steps = (duration / dt).round() as u64;
    let mut metrics = Metrics::new(robot, world.state());
    let every = (1.0 / (robot.config.sim.sample_rate * dt)).round().max(1.0) as u64;
    let mut trajectory = Vec::new();
    let start = std::time::Instant::now();
    for k in 0..steps {
        let stats = *world.step(dt)?;
        metrics.record(robot, world.state(), dt, &stats);
        if record && (k + 1) % every == 0 {
            let s = world.state();
            let f = &s.bodies[robot.frame.0];
            let mass = robot
                .mass
                .map(|m| s.bodies[m.0].position.to_array())
                .unwrap_or([f64::NAN; 3]);
            trajectory.push(Sample {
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
                roll_angle_rad: metrics.roll_angle(),
            });
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let summary = metrics.finish(robot, world.state(), dt, wall);
    Ok(Rollout {
        summary,
        trajectory,
    })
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
        out.push_str(&format!(",{},{}\n", s.face, s.contacts));
    }
    out
}
