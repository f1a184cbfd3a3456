//! The world: a [`Model`], its [`State`] and a [`Workspace`], and the step.

use crate::body::BodyKind;
use crate::contact::{self, Contact, ContactRows, SolveStats};
use crate::error::{BuildError, StepError};
use crate::force::Wrench;
use crate::integrate;
use crate::model::Model;
use crate::state::{BodyState, ContactMemory, State};
use glam::{DMat3, DQuat, DVec3};
use std::sync::Arc;
use std::time::Instant;

/// Wall time of each stage of the last step, in ns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StageTimes {
    /// Stage 0: state check.
    pub check_ns: u64,
    /// Stage 1: forces and free velocities.
    pub forces_ns: u64,
    /// Stage 2: contact detection.
    pub contacts_ns: u64,
    /// Stage 3: assembly of J, N, r.
    pub assemble_ns: u64,
    /// Stage 4: impulse solve.
    pub solve_ns: u64,
    /// Stage 5: integration.
    pub integrate_ns: u64,
}

/// Diagnostics of one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepStats {
    /// Contact points this step.
    pub contacts: usize,
    /// Deepest penetration among them, in m (>= 0).
    pub max_penetration: f64,
    /// The impulse solve: path, clarabel status and iterations, residuals.
    pub solve: SolveStats,
    /// Stage timers.
    pub times: StageTimes,
}

/// Scratch memory of the step, allocated once and reused (no allocation in `step` after the
/// first steps have grown every buffer to its working size).
#[derive(Default)]
pub struct Workspace {
    wrenches: Vec<Wrench>,
    inv_inertia_world: Vec<DMat3>,
    inv_mass: Vec<f64>,
    positions: Vec<DVec3>,
    v_free: Vec<DVec3>,
    w_free: Vec<DVec3>,
    next: Vec<BodyState>,
    contacts: Vec<Contact>,
    rows: Vec<ContactRows>,
    n_mat: Vec<f64>,
    r: Vec<f64>,
    lambda: Vec<f64>,
    solve: contact::solve::SolveScratch,
}

impl Workspace {
    /// The contacts of the last step.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
    /// The impulses of the last step (normal, t1, t2 per contact), N s.
    pub fn impulses(&self) -> &[f64] {
        &self.lambda
    }
}

/// A simulation: model, state and scratch.
pub struct World {
    model: Arc<Model>,
    state: State,
    workspace: Workspace,
    stats: StepStats,
}

#[inline]
fn elapsed_ns(t: &mut Instant) -> u64 {
    let now = Instant::now();
    let ns = (now - *t).as_nanos() as u64;
    *t = now;
    ns
}

impl World {
    /// A world of `model` starting at `state` (which must have one entry per body).
    pub fn new(model: Arc<Model>, state: State) -> Result<Self, BuildError> {
        if state.bodies.len() != model.bodies.len() {
            return Err(BuildError::BadReference {
                field: "state.bodies".into(),
                reason: format!(
                    "{} body states for {} bodies",
                    state.bodies.len(),
                    model.bodies.len()
                ),
            });
        }
        let mut ws = Workspace::default();
        let nb = model.bodies.len();
        ws.wrenches.resize(nb, Wrench::default());
        ws.inv_inertia_world.resize(nb, DMat3::ZERO);
        ws.inv_mass = model.bodies.iter().map(|b| b.inv_mass).collect();
        ws.positions.resize(nb, DVec3::ZERO);
        ws.v_free.resize(nb, DVec3::ZERO);
        ws.w_free.resize(nb, DVec3::ZERO);
        ws.next = state.bodies.clone();
        Ok(Self {
            model,
            state,
            workspace: ws,
            stats: StepStats::default(),
        })
    }

    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }
    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }
    /// Replace the state (e.g. with a clone taken earlier). Must match the model's bodies.
    pub fn set_state(&mut self, state: State) -> Result<(), BuildError> {
        if state.bodies.len() != self.model.bodies.len() {
            return Err(BuildError::BadReference {
                field: "state.bodies".into(),
                reason: "body count differs from the model".into(),
            });
        }
        self.state = state;
        Ok(())
    }
    /// Mutable access to the state (to set velocities between steps).
    pub fn state_mut(&mut self) -> &mut State {
        &mut self.state
    }
    /// The scratch of the last step (contacts and impulses).
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }
    /// Statistics of the last step.
    pub fn stats(&self) -> &StepStats {
        &self.stats
    }

    /// The impulse problem the last step solved (for benchmarks and solver studies).
    pub fn impulse_problem(&self) -> contact::ImpulseProblem {
        contact::ImpulseProblem {
            delassus: self.workspace.n_mat.clone(),
            free_velocity: self.workspace.r.clone(),
            contacts: self.workspace.contacts.clone(),
        }
    }

    /// Advances the state by `h` seconds. On error the state is left as it was.
    ///
    /// The stages, in order:
    /// 0. check      (state) => ok, or the non-finite body
    /// 1. forces     (state, t) => wrenches, free velocities v*, w* (gravity, springs,
    ///    callbacks, implicit gyroscopic term)
    /// 2. contacts   (poses, v*) => contact points, normals, gaps, feature ids
    /// 3. assemble   (contacts, M^-1, v*) => J, N = J M^-1 J^T, r = J v* + c
    /// 4. solve      (N + R, r, mu, warm start) => lambda (fast path, else clarabel)
    /// 5. integrate  (v*, lambda) => v+ = v* + M^-1 J^T lambda, x+ = x + h v+, q+ = exp(h w+/2) q
    /// 6. statistics (solver, residuals, contacts, penetration, stage times)
    pub fn step(&mut self, h: f64) -> Result<&StepStats, StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::BadTimeStep(h));
        }
        let mut clock = Instant::now();
        let mut times = StageTimes::default();
        self.check_state()?;
        times.check_ns = elapsed_ns(&mut clock);
        self.forces(h)?;
        times.forces_ns = elapsed_ns(&mut clock);
        self.detect_contacts(h);
        times.contacts_ns = elapsed_ns(&mut clock);
        self.assemble(h);
        times.assemble_ns = elapsed_ns(&mut clock);
        let solve = self.solve()?;
        times.solve_ns = elapsed_ns(&mut clock);
        self.integrate(h)?;
        times.integrate_ns = elapsed_ns(&mut clock);
        self.stats = StepStats {
            contacts: self.workspace.contacts.len(),
            max_penetration: self
                .workspace
                .contacts
                .iter()
                .fold(0.0f64, |a, c| a.max(-c.gap)),
            solve,
            times,
        };
        Ok(&self.stats)
    }

    /// Runs `steps` steps of `h` seconds, stopping at the first error.
    pub fn run(&mut self, h: f64, steps: usize) -> Result<(), StepError> {
        for _ in 0..steps {
            self.step(h)?;
        }
        Ok(())
    }

    fn non_finite(&self, body: usize, quantity: &'static str) -> StepError {
        StepError::NonFinite {
            step: self.state.step,
            time: self.state.time,
            body: format!("{} '{}'", body, self.model.bodies[body].name),
            quantity,
        }
    }

    /// Stage 0: (state) => ok | the first non-finite body.
    fn check_state(&self) -> Result<(), StepError> {
        for (i, b) in self.state.bodies.iter().enumerate() {
            if !b.position.is_finite() {
                return Err(self.non_finite(i, "position"));
            }
            if !b.orientation.is_finite() {
                return Err(self.non_finite(i, "orientation"));
            }
            if !b.velocity.is_finite() {
                return Err(self.non_finite(i, "velocity"));
            }
            if !b.angular_velocity.is_finite() {
                return Err(self.non_finite(i, "angular velocity"));
            }
        }
        Ok(())
    }

    /// Stage 1: (state, t) => wrenches, v*, w*, world inverse inertias.
    fn forces(&mut self, h: f64) -> Result<(), StepError> {
        let t = self.state.time;
        let model = &*self.model;
        let ws = &mut self.workspace;
        // Kinematic bodies take their prescribed pose and velocity at t.
        for (b, s) in model.bodies.iter().zip(self.state.bodies.iter_mut()) {
            if let Some(m) = &b.prescribed {
                let (x, q, v, w) = m.at(t);
                *s = BodyState {
                    position: x,
                    orientation: q.normalize(),
                    velocity: v,
                    angular_velocity: w,
                };
            }
        }
        for (i, (b, s)) in model.bodies.iter().zip(&self.state.bodies).enumerate() {
            ws.wrenches[i] = Wrench {
                force: if b.is_movable() {
                    model.gravity * b.mass
                } else {
                    DVec3::ZERO
                },
                torque: DVec3::ZERO,
            };
            ws.positions[i] = s.position;
            ws.inv_inertia_world[i] = if b.kind == BodyKind::Dynamic {
                integrate::world_inverse_inertia(s.orientation, b.inv_inertia)
            } else {
                DMat3::ZERO
            };
        }
        for sp in &model.springs {
            let (f, arm_a, arm_b) = sp.evaluate(t, &self.state);
            if let Some(a) = sp.a.body {
                ws.wrenches[a.0].add_at(f, arm_a);
            }
            if let Some(b) = sp.b.body {
                ws.wrenches[b.0].add_at(-f, arm_b);
            }
        }
        for cb in &model.callbacks {
            cb.apply(t, &self.state, &mut ws.wrenches);
        }
        for (i, (b, s)) in model.bodies.iter().zip(&self.state.bodies).enumerate() {
            let wr = ws.wrenches[i];
            if !wr.force.is_finite() || !wr.torque.is_finite() {
                return Err(self.non_finite_force(i));
            }
            match b.kind {
                BodyKind::Dynamic => {
                    ws.v_free[i] = s.velocity + wr.force * (h * b.inv_mass);
                    let r = DMat3::from_quat(s.orientation);
                    let l = r * b.inertia * r.transpose() * s.angular_velocity + wr.torque * h;
                    ws.w_free[i] = integrate::implicit_gyroscopic(
                        ws.inv_inertia_world[i],
                        l,
                        s.angular_velocity,
                        h,
                    );
                }
                BodyKind::PointMass => {
                    ws.v_free[i] = s.velocity + wr.force * (h * b.inv_mass);
                    ws.w_free[i] = DVec3::ZERO;
                }
                BodyKind::Static => {
                    ws.v_free[i] = DVec3::ZERO;
                    ws.w_free[i] = DVec3::ZERO;
                }
                BodyKind::Kinematic => {
                    ws.v_free[i] = s.velocity;
                    ws.w_free[i] = s.angular_velocity;
                }
            }
        }
        Ok(())
    }

    fn non_finite_force(&self, body: usize) -> StepError {
        self.non_finite(body, "force")
    }

    /// Stage 2: (poses, v*) => contacts.
    fn detect_contacts(&mut self, h: f64) {
        let ws = &mut self.workspace;
        contact::detect::detect(
            &self.model.pairs,
            &self.model.bodies,
            &self.state,
            &ws.v_free,
            &ws.w_free,
            h,
            self.model.contact.margin,
            &mut ws.contacts,
        );
    }

    /// Stage 3: (contacts, M^-1, v*) => rows, N, r.
    fn assemble(&mut self, h: f64) {
        let ws = &mut self.workspace;
        contact::assemble::assemble(
            &ws.contacts,
            &ws.positions,
            &ws.inv_mass,
            &ws.inv_inertia_world,
            &ws.v_free,
            &ws.w_free,
            h,
            &self.model.contact,
            &mut ws.rows,
            &mut ws.n_mat,
            &mut ws.r,
        );
    }

    /// Stage 4: (N, r, warm start) => lambda.
    fn solve(&mut self) -> Result<SolveStats, StepError> {
        let ws = &mut self.workspace;
        contact::solve::solve(
            &ws.n_mat,
            &ws.r,
            &ws.contacts,
            &self.state.contacts,
            &self.model.contact,
            &mut ws.solve,
            &mut ws.lambda,
        )
        .map_err(|(status, iterations)| StepError::ContactSolve {
            step: self.state.step,
            time: self.state.time,
            status,
            contacts: ws.contacts.len(),
            iterations,
        })
    }

    /// Stage 5: (v*, lambda) => v+, x+, q+; commits the state if everything is finite.
    fn integrate(&mut self, h: f64) -> Result<(), StepError> {
        let model = &*self.model;
        let ws = &mut self.workspace;
        contact::assemble::apply_impulses(
            &ws.contacts,
            &ws.rows,
            &ws.lambda,
            &mut ws.v_free,
            &mut ws.w_free,
        );
        let t_next = self.state.time + h;
        for (i, (b, s)) in model.bodies.iter().zip(&self.state.bodies).enumerate() {
            let n = &mut ws.next[i];
            match b.kind {
                BodyKind::Dynamic => {
                    n.velocity = ws.v_free[i];
                    n.angular_velocity = ws.w_free[i];
                    n.position = s.position + h * n.velocity;
                    n.orientation =
                        integrate::advance_orientation(s.orientation, n.angular_velocity, h);
                }
                BodyKind::PointMass => {
                    n.velocity = ws.v_free[i];
                    n.angular_velocity = DVec3::ZERO;
                    n.position = s.position + h * n.velocity;
                    n.orientation = DQuat::IDENTITY;
                }
                BodyKind::Static => *n = *s,
                BodyKind::Kinematic => {
                    let (x, q, v, w) = b.prescribed.as_ref().map(|m| m.at(t_next)).unwrap_or((
                        s.position,
                        s.orientation,
                        s.velocity,
                        s.angular_velocity,
                    ));
                    *n = BodyState {
                        position: x,
                        orientation: q.normalize(),
                        velocity: v,
                        angular_velocity: w,
                    };
                }
            }
        }
        for (i, n) in ws.next.iter().enumerate() {
            if !(n.position.is_finite()
                && n.orientation.is_finite()
                && n.velocity.is_finite()
                && n.angular_velocity.is_finite())
            {
                return Err(self.non_finite_after(i));
            }
        }
        self.state.bodies.copy_from_slice(&ws.next);
        self.state.time = t_next;
        self.state.step += 1;
        self.state.contacts.clear();
        self.state
            .contacts
            .extend(ws.contacts.iter().enumerate().map(|(i, c)| ContactMemory {
                feature: c.feature,
                impulse: [ws.lambda[3 * i], ws.lambda[3 * i + 1], ws.lambda[3 * i + 2]],
            }));
        Ok(())
    }

    fn non_finite_after(&self, body: usize) -> StepError {
        StepError::NonFinite {
            step: self.state.step,
            time: self.state.time,
            body: format!(
                "{} '{}' (after integration)",
                body, self.model.bodies[body].name
            ),
            quantity: "state",
        }
    }
}
