//! The world: a [`Model`], its [`State`] and a [`Workspace`], and the step.
//!
//! The step follows the model's [`crate::Scheme`]; the scheme's equations are in
//! [`crate::scheme`]. Energy bookkeeping: every step reports the work of the contact impulses
//! and of the force callbacks, so that (T + V) after minus before, less those works, is the
//! integrator's own error ([`World::energy`], [`StepStats::contact_work`]).

use crate::body::BodyKind;
use crate::contact::{self, Contact, ContactRows, SolvePath, SolveStats};
use crate::error::{BuildError, StepError};
use crate::force::Wrench;
use crate::integrate;
use crate::model::Model;
use crate::scheme::Scheme;
use crate::state::{BodyState, ContactMemory, State};
use glam::{DMat3, DQuat, DVec3};
use std::sync::Arc;
use std::time::Instant;

/// Wall time of each stage of the last step, in ns, summed over its sub-steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StageTimes {
    /// Stage 0: state check.
    pub check_ns: u64,
    /// Forces and free velocities.
    pub forces_ns: u64,
    /// Contact detection.
    pub contacts_ns: u64,
    /// Assembly of J, N, r.
    pub assemble_ns: u64,
    /// Impulse solves.
    pub solve_ns: u64,
    /// Drifts and kicks.
    pub integrate_ns: u64,
    /// Impact localisation: the redone sub-steps and the impact solves.
    pub impacts_ns: u64,
}

/// Diagnostics of one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepStats {
    /// Contact points of the last solve of the step.
    pub contacts: usize,
    /// Deepest penetration among them, in m (>= 0).
    pub max_penetration: f64,
    /// The last impulse solve of the step; its `path` is the costliest path of the step
    /// (clarabel if any solve of the step needed it).
    pub solve: SolveStats,
    /// Impulse solves in the step (sub-steps with contact, trials and impacts included).
    pub solves: u32,
    /// Of those, solves that needed clarabel.
    pub clarabel_solves: u32,
    /// Of those, solves that the semismooth Newton iteration finished.
    pub newton_solves: u32,
    /// Of those, solves that the primal lagged-cone solver finished.
    pub primal_solves: u32,
    /// Lagged-cone QPs solved (by the primal solver or clarabel) over the step's solves.
    pub qp_solves: u32,
    /// Fast-path refusals by condition, in the order of [`crate::contact::Refusal::ALL`].
    pub refusals: [u32; 7],
    /// Clarabel solves whose lagged-cone fixed point stopped before its tolerance.
    pub not_converged: u32,
    /// Largest cone violation over the step's solves, N s.
    pub max_cone_violation: f64,
    /// Largest complementarity |lambda_n w_n| over the step's solves, N s m/s.
    pub max_complementarity: f64,
    /// Largest KKT (Alart-Curnier natural) residual of the step's answers, relative to the
    /// largest free contact velocity; 0 unless the world audits its solves
    /// ([`World::set_kkt_audit`]).
    pub max_kkt_residual: f64,
    /// Impacts localised inside the step.
    pub impacts: u32,
    /// Sub-steps integrated, including trials that were redone.
    pub substeps: u32,
    /// Work of the contact impulses on the bodies in this step, J (<= 0 without restitution).
    pub contact_work: f64,
    /// Of which the localised impacts, J.
    pub impact_work: f64,
    /// Work of the force callbacks' wrenches on the bodies in this step, J.
    pub applied_work: f64,
    /// The largest figure the force callbacks reported
    /// ([`crate::ForceCallback::apply_and_report`]) at the force evaluations of the step's
    /// sub-steps that were kept (a localisation's abandoned trials left out): the model's
    /// suspension reports its largest spring or string force, N.
    pub applied_peak: f64,
    /// Kinetic energy just before and just after the last localised impact of the step, J
    /// (zero without one): for a body turning about an edge, w+/w- = sqrt(after / before).
    pub impact_kinetic: [f64; 2],
    /// Stage timers: zero unless the world times its stages ([`World::set_stage_timing`]).
    pub times: StageTimes,
}

impl StepStats {
    fn add_solve(&mut self, s: &SolveStats, contacts: &[Contact]) {
        self.solves += 1;
        self.qp_solves += s.fixed_point_iterations;
        match s.path {
            SolvePath::Clarabel => self.clarabel_solves += 1,
            SolvePath::Newton => self.newton_solves += 1,
            SolvePath::Primal => self.primal_solves += 1,
            _ => {}
        }
        if !s.fixed_point_converged && matches!(s.path, SolvePath::Clarabel | SolvePath::Primal) {
            self.not_converged += 1;
        }
        if let Some(r) = s.fast_path_refusal {
            self.refusals[r as usize] += 1;
        }
        self.max_cone_violation = self.max_cone_violation.max(s.cone_violation);
        self.max_complementarity = self.max_complementarity.max(s.complementarity);
        // The costliest path of the step: clarabel > primal > Newton > fast path > none.
        let rank = |p: SolvePath| match p {
            SolvePath::NoContact => 0,
            SolvePath::FastPath => 1,
            SolvePath::Newton => 2,
            SolvePath::Primal => 3,
            SolvePath::Clarabel => 4,
        };
        let path = if rank(self.solve.path) > rank(s.path) {
            self.solve.path
        } else {
            s.path
        };
        self.solve = SolveStats { path, ..*s };
        self.contacts = contacts.len();
        self.max_penetration = contacts.iter().fold(0.0f64, |a, c| a.max(-c.gap));
    }
}

/// Mechanical energy of a state, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energy {
    /// Kinetic, 1/2 m v^2 + 1/2 w . I_w w summed over the bodies.
    pub kinetic: f64,
    /// Gravitational, -m g . x summed over the bodies.
    pub gravity: f64,
    /// Elastic, of the model's springs (force callbacks are not counted: their work is
    /// [`StepStats::applied_work`]).
    pub spring: f64,
}

impl Energy {
    /// kinetic + gravity + spring, J.
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravity + self.spring
    }
}

/// Scratch memory of the step, allocated once and reused (no allocation in `step` after the
/// first steps have grown every buffer to its working size).
#[derive(Default)]
pub struct Workspace {
    wrenches: Vec<Wrench>,
    applied: Vec<Wrench>,
    /// The largest figure the callbacks reported at the last force evaluation.
    applied_peak: f64,
    inv_inertia_world: Vec<DMat3>,
    inv_mass: Vec<f64>,
    positions: Vec<DVec3>,
    v_free: Vec<DVec3>,
    w_free: Vec<DVec3>,
    contacts: Vec<Contact>,
    rows: Vec<ContactRows>,
    n_mat: Vec<f64>,
    r: Vec<f64>,
    /// Free normal velocity of each contact (before its impulse), m/s.
    u_free: Vec<f64>,
    lambda: Vec<f64>,
    solve: contact::solve::SolveScratch,
    /// Scratch of the KKT audit (used only when the world audits its solves).
    audit: contact::kkt::AuditScratch,
    /// Per body: impulse-weighted sum of its sticking contact points (m N s) and the weight.
    pivot_sum: Vec<DVec3>,
    pivot_weight: Vec<f64>,
    /// Features found closing inside the current sub-step.
    closing: Vec<u64>,
    /// The state at the start of the step, and of the current sub-step.
    step_start: State,
    sub_start: State,
}

impl Workspace {
    /// Leaves the closing features (`closing`) out of the contacts, keeping the others' order.
    fn drop_closing_contacts(&mut self) {
        let closing = &self.closing;
        self.contacts.retain(|c| !closing.contains(&c.feature));
    }

    fn clear_pivots(&mut self) {
        self.pivot_sum.iter_mut().for_each(|p| *p = DVec3::ZERO);
        self.pivot_weight.iter_mut().for_each(|w| *w = 0.0);
    }

    /// The contacts of the last solve.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
    /// The impulses of the last solve (normal, t1, t2 per contact), N s.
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
    step_impulse: f64,
    sub_start_works: [f64; 4],
    /// While localising an impact: leave `workspace.closing` out of the contacts.
    excluding: bool,
    /// The length h of the step being taken, s.
    step_length: f64,
    /// Whether every solve's answer is audited against the KKT conditions.
    audit: bool,
    /// Whether the step times its stages ([`StepStats::times`]).
    timing: bool,
    /// Every solve's problem and warm start, when the world records them.
    recorded: Option<Vec<contact::RecordedSolve>>,
}

/// Contact counts whose clarabel solvers a world builds up front.
const PREPARED_CONTACTS: usize = 8;

/// The stage timer: the wall clock when the world times its stages, else nothing. Reading
/// the clock costs about 45 ns on this kind of VM, some 15 reads a step, which at the 4 us a
/// step the engine aims for would be a sixth of it: so only [`World::set_stage_timing`] turns
/// it on.
#[derive(Clone, Copy)]
struct Clock(Option<Instant>);

impl Clock {
    #[inline]
    fn start(on: bool) -> Self {
        Self(on.then(Instant::now))
    }

    /// ns since the last lap (0 when not timing).
    #[inline]
    fn lap(&mut self) -> u64 {
        match &mut self.0 {
            Some(t) => {
                let now = Instant::now();
                let ns = (now - *t).as_nanos() as u64;
                *t = now;
                ns
            }
            None => 0,
        }
    }
}

/// The earliest feature that closed inside a sub-step: its gap (m) and normal speed (m/s)
/// at the sub-step's start.
#[derive(Debug, Clone, Copy)]
struct Closing {
    gap_start: f64,
    speed_start: Option<f64>,
    /// Its gap at the sub-step's end in free flight from the midpoint, m: an estimate.
    gap_end: f64,
    /// Whether the state is already at the sub-step's end, taken without the closing
    /// features (the localisation's first trial done).
    end_done: bool,
}

impl Closing {
    /// Whether the localisation first takes the whole sub-step of `s` seconds (without the
    /// closing features): when the estimate g(s) does not close by the tolerance `tol`, or
    /// when the feature would not close at its present speed. Then only the free acceleration
    /// closes it, which the other contacts may carry (a frame pivoting on its edge toward its
    /// next face), and it often does not close in this sub-step.
    fn checks_end(&self, s: f64, tol: f64) -> bool {
        self.gap_end > -tol
            || self
                .speed_start
                .is_none_or(|v0| self.gap_start + v0 * s > 0.0)
    }
}

impl World {
    /// A world of `model` starting at `state` (which must have one entry per body).
    pub fn new(model: Arc<Model>, mut state: State) -> Result<Self, BuildError> {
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
        ws.applied.resize(nb, Wrench::default());
        ws.inv_inertia_world.resize(nb, DMat3::ZERO);
        ws.inv_mass = model.bodies.iter().map(|b| b.inv_mass).collect();
        ws.positions.resize(nb, DVec3::ZERO);
        ws.v_free.resize(nb, DVec3::ZERO);
        ws.w_free.resize(nb, DVec3::ZERO);
        ws.pivot_sum.resize(nb, DVec3::ZERO);
        ws.pivot_weight.resize(nb, 0.0);
        ws.step_start = state.clone();
        ws.sub_start = state.clone();
        // Every buffer grown for as many contacts as the pairs have features, and clarabel's
        // solvers built for the counts it meets most (it solves reduced problems of the
        // contacts that push or close): allocated now rather than in a step.
        let features: usize = model
            .pairs
            .iter()
            .map(
                |p| match (&model.bodies[p.a].shape, &model.bodies[p.b].shape) {
                    (Some(crate::shape::Shape::Polyhedron(poly)), _) => poly.vertices().len(),
                    (_, Some(crate::shape::Shape::Polyhedron(poly))) => poly.faces().len(),
                    _ => 1,
                },
            )
            .sum();
        let m = features;
        ws.solve
            .reserve(m, features.min(PREPARED_CONTACTS), &model.contact);
        ws.audit.reserve(m);
        ws.contacts.reserve(m);
        ws.rows.reserve(m);
        ws.n_mat.reserve(9 * m * m);
        ws.r.reserve(3 * m);
        ws.u_free.reserve(m);
        ws.lambda.reserve(3 * m);
        ws.closing.reserve(m);
        state.contacts.reserve(m);
        ws.step_start.contacts.reserve(m);
        ws.sub_start.contacts.reserve(m);
        Ok(Self {
            model,
            state,
            workspace: ws,
            stats: StepStats::default(),
            step_impulse: 0.0,
            sub_start_works: [0.0; 4],
            excluding: false,
            step_length: 0.0,
            audit: false,
            timing: false,
            recorded: None,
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

    /// The sum of the normal contact impulses of the last step over all its solves, N s: the
    /// impulse the ground gave in the step (weight h m g while resting, more at an impact).
    pub fn step_normal_impulse(&self) -> f64 {
        self.step_impulse
    }

    /// Mechanical energy of the current state.
    pub fn energy(&self) -> Energy {
        Energy {
            kinetic: self.model.kinetic_energy(&self.state),
            gravity: self.model.gravitational_energy(&self.state),
            spring: self.model.spring_energy(&self.state),
        }
    }

    /// The impulse problem the last solve of the last step solved (for benchmarks and solver
    /// studies).
    pub fn impulse_problem(&self) -> contact::ImpulseProblem {
        contact::ImpulseProblem {
            delassus: self.workspace.n_mat.clone(),
            free_velocity: self.workspace.r.clone(),
            contacts: self.workspace.contacts.clone(),
        }
    }

    /// Advances the state by `h` seconds. On error the state is left as it was.
    ///
    /// The stages, in order (the scheme's equations: [`crate::scheme`]):
    /// 0. check       (state) => ok, or the non-finite body
    /// 1. sub-step    (state, s) => state after s, by the model's scheme:
    ///    midpoint: drift s/2 | forces | contacts | assemble | solve | kick | drift s/2
    ///    euler:    forces | contacts | assemble | solve | kick | drift s
    ///    where
    ///    - drift    (x, q, v, w; sticking contacts) => pivot turn or free motion
    ///    - forces   (state, t) => wrenches, free velocities v*, w*
    ///    - contacts (poses, v*) => contact points, normals, gaps, feature ids
    ///    - assemble (contacts, M^-1, v*) => J, N = J M^-1 J^T, r = J v* + c
    ///    - solve    (N + R, r, mu, warm start) => lambda (fast path, else clarabel)
    ///    - kick     (v*, lambda) => v+ = v* + M^-1 J^T lambda
    /// 2. impacts     (midpoint) if a feature closed inside the sub-step: redo it up to the
    ///    instant t* its gap closes (Newton in a bracket), solve the impact there, and
    ///    sub-step the rest of the step from t* (back to 1)
    /// 3. statistics  (solves, residuals, contacts, penetration, works, stage times)
    pub fn step(&mut self, h: f64) -> Result<&StepStats, StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::BadTimeStep(h));
        }
        let mut clock = Clock::start(self.timing);
        self.stats = StepStats::default();
        self.step_impulse = 0.0;
        self.check_state()?;
        self.stats.times.check_ns = clock.lap();
        self.workspace.step_start.clone_from(&self.state);
        self.step_length = h;
        let (t0, step) = (self.state.time, self.state.step);
        let result = match self.model.stepping.scheme {
            Scheme::Euler => self.euler_substep(h),
            Scheme::Midpoint => self.midpoint_step(h),
        };
        if let Err(e) = result {
            self.state.clone_from(&self.workspace.step_start);
            return Err(e);
        }
        self.state.time = t0 + h;
        self.state.step = step + 1;
        Ok(&self.stats)
    }

    /// Audits every contact solve's answer from now on: its exact-Coulomb KKT residual reaches
    /// [`StepStats::max_kkt_residual`]. Off by default (it costs a Delassus product a solve).
    pub fn set_kkt_audit(&mut self, on: bool) {
        self.audit = on;
    }

    /// Times every step's stages from now on ([`StepStats::times`]; all zero while off, the
    /// default: reading the clock would cost the step a few per cent).
    pub fn set_stage_timing(&mut self, on: bool) {
        self.timing = on;
    }

    /// Records every contact solve from now on (`on`), or stops and forgets them. Recording
    /// allocates inside `step` (a copy of each problem); it is for solver studies, off by
    /// default.
    pub fn record_solves(&mut self, on: bool) {
        self.recorded = on.then(Vec::new);
    }

    /// The solves recorded since recording began or since the last call, oldest first.
    pub fn take_recorded_solves(&mut self) -> Vec<contact::RecordedSolve> {
        self.recorded
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }

    /// Runs `steps` steps of `h` seconds, stopping at the first error.
    pub fn run(&mut self, h: f64, steps: usize) -> Result<(), StepError> {
        for _ in 0..steps {
            self.step(h)?;
        }
        Ok(())
    }

    /// Stages 1-2 of the midpoint scheme: sub-steps to t0 + h with localised impacts.
    fn midpoint_step(&mut self, h: f64) -> Result<(), StepError> {
        let t_end = self.state.time + h;
        let stepping = self.model.stepping.clone();
        let mut impacts = 0;
        loop {
            let s = t_end - self.state.time;
            if s <= 1e-12 * h {
                return Ok(());
            }
            self.workspace.sub_start.clone_from(&self.state);
            self.sub_start_works = self.works();
            let probe = stepping.localize_impacts && impacts < stepping.max_impacts_per_step;
            let Some(closing) = self.midpoint_substep(s, probe)? else {
                return Ok(());
            };
            let mut clock = Clock::start(self.timing);
            let closes = self.localize(closing, s)?;
            if closes {
                self.impact()?;
                impacts += 1;
                self.stats.impacts += 1;
            }
            self.stats.times.impacts_ns += clock.lap();
            if !closes {
                return Ok(());
            }
        }
    }

    /// One midpoint sub-step of `s` seconds from the current state. With `probe`, a sub-step
    /// in which a feature closes (found from the midpoint's contacts, before the solve, which
    /// cannot change them) is abandoned there: the state goes back to the sub-step's start and
    /// the closing is returned, to be localised. Abandoning it before the solve changes no
    /// result (the contact memory that the solve would write is part of the state restored),
    /// and saves the solve of a sub-step that is redone anyway. When the localisation would
    /// first take the whole sub-step without the closing features ([`Closing::checks_end`]),
    /// the sub-step is finished that way instead and returned with the closing
    /// (`end_done`): the same state as that first trial, without its drift, forces and
    /// detection.
    fn midpoint_substep(&mut self, s: f64, probe: bool) -> Result<Option<Closing>, StepError> {
        let mut clock = Clock::start(self.timing);
        let t0 = self.state.time;
        self.stats.substeps += 1;
        self.pivots_from_memory();
        self.drift(0.5 * s, t0 + 0.5 * s);
        self.stats.times.integrate_ns += clock.lap();
        self.forces(s, t0 + 0.5 * s, false)?;
        self.stats.times.forces_ns += clock.lap();
        self.detect_contacts(s);
        self.stats.times.contacts_ns += clock.lap();
        self.assemble(0.5 * s);
        self.stats.times.assemble_ns += clock.lap();
        let mut found = None;
        if probe {
            if let Some(closing) = self.closing_features(s) {
                if !closing.checks_end(s, self.model.stepping.gap_tolerance) {
                    self.restart_substep();
                    return Ok(Some(closing));
                }
                // The localisation's first trial would be this very sub-step without the
                // closing features: the same drift, forces and detection from the same start,
                // so they are kept, the features dropped from the contacts (in order, as the
                // trial's detection drops them) and the rest assembled again.
                self.workspace.drop_closing_contacts();
                self.assemble(0.5 * s);
                self.stats.times.assemble_ns += clock.lap();
                found = Some(Closing {
                    end_done: true,
                    ..closing
                });
            }
        }
        self.solve()?;
        self.stats.times.solve_ns += clock.lap();
        self.kick(s);
        self.pivots_from_solve();
        self.drift(0.5 * s, t0 + s);
        self.state.time = t0 + s;
        self.remember_impulses();
        self.check_after()?;
        self.stats.times.integrate_ns += clock.lap();
        Ok(found)
    }

    /// The first-order velocity-level step: forces at the start, the impulse at the start
    /// configuration, x+ = x + h v+, q+ = exp(h w+ / 2) q.
    fn euler_substep(&mut self, h: f64) -> Result<(), StepError> {
        let mut clock = Clock::start(self.timing);
        let t0 = self.state.time;
        self.stats.substeps += 1;
        self.forces(h, t0, true)?;
        self.stats.times.forces_ns += clock.lap();
        self.detect_contacts(h);
        self.stats.times.contacts_ns += clock.lap();
        self.assemble(h);
        self.stats.times.assemble_ns += clock.lap();
        self.solve()?;
        self.stats.times.solve_ns += clock.lap();
        self.kick(h);
        let model = &*self.model;
        for (b, s) in model.bodies.iter().zip(self.state.bodies.iter_mut()) {
            match b.kind {
                BodyKind::Dynamic => {
                    s.position += h * s.velocity;
                    s.orientation =
                        integrate::advance_orientation(s.orientation, s.angular_velocity, h);
                }
                BodyKind::PointMass => s.position += h * s.velocity,
                BodyKind::Static => {}
                BodyKind::Kinematic => set_prescribed(b, s, t0 + h),
            }
        }
        self.state.time = t0 + h;
        self.remember_impulses();
        self.check_after()?;
        self.stats.times.integrate_ns += clock.lap();
        Ok(())
    }

    fn non_finite(&self, body: usize, quantity: &'static str) -> StepError {
        StepError::NonFinite {
            step: self.workspace.step_start.step,
            time: self.workspace.step_start.time,
            body: format!("{} '{}'", body, self.model.bodies[body].name),
            quantity,
        }
    }

    /// Stage 0: (state) => ok | the first non-finite body.
    fn check_state(&self) -> Result<(), StepError> {
        for (i, b) in self.state.bodies.iter().enumerate() {
            let bad = if !b.position.is_finite() {
                "position"
            } else if !b.orientation.is_finite() {
                "orientation"
            } else if !b.velocity.is_finite() {
                "velocity"
            } else if !b.angular_velocity.is_finite() {
                "angular velocity"
            } else {
                continue;
            };
            return Err(StepError::NonFinite {
                step: self.state.step,
                time: self.state.time,
                body: format!("{} '{}'", i, self.model.bodies[i].name),
                quantity: bad,
            });
        }
        Ok(())
    }

    /// After a sub-step: every body finite, or the error naming the first that is not.
    fn check_after(&self) -> Result<(), StepError> {
        for (i, n) in self.state.bodies.iter().enumerate() {
            if !(n.position.is_finite()
                && n.orientation.is_finite()
                && n.velocity.is_finite()
                && n.angular_velocity.is_finite())
            {
                return Err(StepError::NonFinite {
                    step: self.workspace.step_start.step,
                    time: self.workspace.step_start.time,
                    body: format!("{} '{}' (after integration)", i, self.model.bodies[i].name),
                    quantity: "state",
                });
            }
        }
        Ok(())
    }

    /// Forces: (state at time t, sub-step s) => wrenches, v*, w*, world inverse inertias.
    /// Midpoint: v* = v + s F/m, w* = w + s I_w^-1 tau (the gyroscopic term is in the drifts).
    /// Euler: the same with the implicit gyroscopic update of [`integrate`].
    fn forces(&mut self, s: f64, t: f64, euler: bool) -> Result<(), StepError> {
        let model = &*self.model;
        let ws = &mut self.workspace;
        for (b, st) in model.bodies.iter().zip(self.state.bodies.iter_mut()) {
            if b.kind == BodyKind::Kinematic {
                set_prescribed(b, st, t);
            }
        }
        for (i, (b, st)) in model.bodies.iter().zip(&self.state.bodies).enumerate() {
            ws.wrenches[i] = Wrench {
                force: if b.is_movable() {
                    model.gravity * b.mass
                } else {
                    DVec3::ZERO
                },
                torque: DVec3::ZERO,
            };
            ws.applied[i] = Wrench::default();
            ws.positions[i] = st.position;
            ws.inv_inertia_world[i] = if b.kind == BodyKind::Dynamic {
                integrate::world_inverse_inertia(st.orientation, b.inv_inertia)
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
        ws.applied_peak = 0.0;
        for cb in &model.callbacks {
            let peak = cb.apply_and_report(t, &self.state, &mut ws.applied);
            ws.applied_peak = ws.applied_peak.max(peak);
        }
        for (i, (b, st)) in model.bodies.iter().zip(&self.state.bodies).enumerate() {
            let ap = ws.applied[i];
            ws.wrenches[i].force += ap.force;
            ws.wrenches[i].torque += ap.torque;
            let wr = ws.wrenches[i];
            if !wr.force.is_finite() || !wr.torque.is_finite() {
                return Err(self.non_finite(i, "force"));
            }
            match b.kind {
                BodyKind::Dynamic => {
                    ws.v_free[i] = st.velocity + wr.force * (s * b.inv_mass);
                    ws.w_free[i] = if euler {
                        let r = DMat3::from_quat(st.orientation);
                        let l = r * b.inertia * r.transpose() * st.angular_velocity + wr.torque * s;
                        integrate::implicit_gyroscopic(
                            ws.inv_inertia_world[i],
                            l,
                            st.angular_velocity,
                            s,
                        )
                    } else {
                        st.angular_velocity + ws.inv_inertia_world[i] * (wr.torque * s)
                    };
                }
                BodyKind::PointMass => {
                    ws.v_free[i] = st.velocity + wr.force * (s * b.inv_mass);
                    ws.w_free[i] = DVec3::ZERO;
                }
                BodyKind::Static => {
                    ws.v_free[i] = DVec3::ZERO;
                    ws.w_free[i] = DVec3::ZERO;
                }
                BodyKind::Kinematic => {
                    ws.v_free[i] = st.velocity;
                    ws.w_free[i] = st.angular_velocity;
                }
            }
        }
        Ok(())
    }

    /// Contacts: (poses, v*) => contacts (margin grown by the approach over `s`).
    fn detect_contacts(&mut self, s: f64) {
        let ws = &mut self.workspace;
        contact::detect::detect(
            &self.model.pairs,
            &self.model.bodies,
            &self.state,
            &ws.v_free,
            &ws.w_free,
            s,
            self.model.contact.margin,
            &mut ws.contacts,
        );
        if self.excluding {
            ws.drop_closing_contacts();
        }
    }

    /// Assemble: (contacts, M^-1, v*) => rows, N, r; the gap term c_n = phi / `closing` lets
    /// an open contact close within the time left before positions are next read.
    fn assemble(&mut self, closing: f64) {
        let push_out_time = self.step_length;
        let ws = &mut self.workspace;
        contact::assemble::assemble(
            &ws.contacts,
            &ws.positions,
            &ws.inv_mass,
            &ws.inv_inertia_world,
            &ws.v_free,
            &ws.w_free,
            closing,
            push_out_time,
            &self.model.contact,
            &mut ws.rows,
            &mut ws.n_mat,
            &mut ws.r,
            &mut ws.u_free,
        );
    }

    /// Solve: (N, r, warm start) => lambda, counted in the step statistics.
    fn solve(&mut self) -> Result<(), StepError> {
        if self.recorded.is_some() && !self.workspace.contacts.is_empty() {
            let solve = contact::RecordedSolve {
                problem: self.impulse_problem(),
                warm_start: self.state.contacts.clone(),
            };
            if let Some(recorded) = &mut self.recorded {
                recorded.push(solve);
            }
        }
        let ws = &mut self.workspace;
        let solve = contact::solve::solve(
            &ws.n_mat,
            &ws.r,
            &ws.contacts,
            &self.state.contacts,
            &self.model.contact,
            &mut ws.solve,
            &mut ws.lambda,
        )
        .map_err(|(status, iterations)| StepError::ContactSolve {
            step: ws.step_start.step,
            time: self.state.time,
            status: status.into_owned(),
            contacts: ws.contacts.len(),
            iterations,
        })?;
        if !ws.contacts.is_empty() {
            self.stats.add_solve(&solve, &ws.contacts);
            if self.audit {
                let residual = contact::kkt::relative_residual(
                    &ws.n_mat,
                    &ws.r,
                    &ws.contacts,
                    self.model.contact.regularization,
                    &ws.lambda,
                    &mut ws.audit,
                );
                self.stats.max_kkt_residual = self.stats.max_kkt_residual.max(residual);
            }
            self.step_impulse += ws.lambda.iter().step_by(3).sum::<f64>();
        }
        Ok(())
    }

    /// Kick: (v*, lambda) => v+ = v* + M^-1 J^T lambda written to the state. The kick changes
    /// the kinetic energy by exactly (s F + J^T lambda) . (v + v+)/2 (v before the kick), so
    /// the impulses do the work lambda . (u + u+)/2 with u = J v, and the callbacks
    /// s F_cb . (v + v+)/2: zero for a sticking pivot, 1/2 lambda_n u_n < 0 for a plastic
    /// impact.
    fn kick(&mut self, s: f64) {
        let model = &*self.model;
        let ws = &mut self.workspace;
        if !ws.contacts.is_empty() {
            contact::assemble::apply_impulses(
                &ws.contacts,
                &ws.rows,
                &ws.lambda,
                &mut ws.v_free,
                &mut ws.w_free,
            );
        }
        let bodies = &self.state.bodies;
        let mean = |i: usize| -> (DVec3, DVec3) {
            (
                0.5 * (bodies[i].velocity + ws.v_free[i]),
                0.5 * (bodies[i].angular_velocity + ws.w_free[i]),
            )
        };
        let mut contact_work = 0.0;
        for (k, c) in ws.contacts.iter().enumerate() {
            let (va, wa) = mean(c.body_a);
            let (vb, wb) = mean(c.body_b);
            let du = va + wa.cross(c.point - ws.positions[c.body_a])
                - vb
                - wb.cross(c.point - ws.positions[c.body_b]);
            contact_work += ws.lambda[3 * k] * du.dot(c.normal)
                + ws.lambda[3 * k + 1] * du.dot(c.tangents[0])
                + ws.lambda[3 * k + 2] * du.dot(c.tangents[1]);
        }
        let mut applied_work = 0.0;
        for (i, b) in model.bodies.iter().enumerate() {
            if b.is_movable() && s > 0.0 {
                let (v, w) = mean(i);
                applied_work += s * (ws.applied[i].force.dot(v) + ws.applied[i].torque.dot(w));
            }
        }
        self.stats.contact_work += contact_work;
        self.stats.applied_work += applied_work;
        // An impact's kick (s = 0) applies no force: the last evaluation is not its own.
        if s > 0.0 {
            self.stats.applied_peak = self.stats.applied_peak.max(ws.applied_peak);
        }
        for (i, (b, st)) in model
            .bodies
            .iter()
            .zip(self.state.bodies.iter_mut())
            .enumerate()
        {
            if b.is_movable() {
                st.velocity = ws.v_free[i];
                st.angular_velocity = ws.w_free[i];
            }
        }
    }

    /// Drift: every body moves for `s` seconds with its velocity held, to time `t`: a body
    /// with a pivot turns about it, any other translates and turns freely.
    fn drift(&mut self, s: f64, t: f64) {
        let model = &*self.model;
        let ws = &self.workspace;
        for (i, (b, st)) in model
            .bodies
            .iter()
            .zip(self.state.bodies.iter_mut())
            .enumerate()
        {
            match b.kind {
                BodyKind::Dynamic => {
                    if ws.pivot_weight[i] > 0.0 {
                        let p = ws.pivot_sum[i] / ws.pivot_weight[i];
                        let (x, q, v) = integrate::turn_about(
                            p,
                            st.position,
                            st.orientation,
                            st.velocity,
                            st.angular_velocity,
                            s,
                        );
                        st.position = x;
                        st.orientation = q;
                        st.velocity = v;
                        continue;
                    }
                    st.position += s * st.velocity;
                    let (q, w) = integrate::free_rotation(
                        st.orientation,
                        st.angular_velocity,
                        b.inertia,
                        b.inv_inertia,
                        s,
                    );
                    st.orientation = q;
                    st.angular_velocity = w;
                }
                BodyKind::PointMass => st.position += s * st.velocity,
                BodyKind::Static => {}
                BodyKind::Kinematic => set_prescribed(b, st, t),
            }
        }
    }

    /// Stores the last solve's impulses as the warm start (and pivot record) of the next.
    fn remember_impulses(&mut self) {
        let ws = &self.workspace;
        self.state.contacts.clear();
        self.state
            .contacts
            .extend(ws.contacts.iter().enumerate().map(|(i, c)| ContactMemory {
                feature: c.feature,
                impulse: [ws.lambda[3 * i], ws.lambda[3 * i + 1], ws.lambda[3 * i + 2]],
            }));
    }

    /// Pivots from the contact memory: for each dynamic body, the impulse-weighted centre of
    /// its contacts that stuck (lambda_n > 0, strictly inside the cone) on a static body, at
    /// their positions in the current state.
    fn pivots_from_memory(&mut self) {
        let model = &*self.model;
        let ws = &mut self.workspace;
        ws.clear_pivots();
        for mem in &self.state.contacts {
            let Some(pair) = model.pairs.get((mem.feature >> 32) as usize) else {
                continue;
            };
            if !sticks_on_static(model, pair.a, pair.b, pair.friction, mem.impulse) {
                continue;
            }
            if let Some((p, _)) = contact::detect::feature_point_gap(
                &model.pairs,
                &model.bodies,
                &self.state,
                mem.feature,
            ) {
                ws.pivot_sum[pair.a] += mem.impulse[0] * p;
                ws.pivot_weight[pair.a] += mem.impulse[0];
            }
        }
    }

    /// Pivots from the solve just done (contact points at the midpoint configuration).
    fn pivots_from_solve(&mut self) {
        let model = &*self.model;
        let ws = &mut self.workspace;
        ws.clear_pivots();
        for (i, c) in ws.contacts.iter().enumerate() {
            let l = [ws.lambda[3 * i], ws.lambda[3 * i + 1], ws.lambda[3 * i + 2]];
            if sticks_on_static(model, c.body_a, c.body_b, c.friction, l) {
                ws.pivot_sum[c.body_a] += l[0] * c.point;
                ws.pivot_weight[c.body_a] += l[0];
            }
        }
    }

    /// At the midpoint of a sub-step of `s` seconds, from its contacts and free velocities:
    /// the features that were open at its start (gap above the tolerance) and close within it
    /// faster than the impact speed, into `workspace.closing`; and the earliest one's gap and
    /// normal speed at the start, and its gap at the end in free flight.
    fn closing_features(&mut self, s: f64) -> Option<Closing> {
        let model = &*self.model;
        let ws = &mut self.workspace;
        let tol = model.stepping.gap_tolerance;
        ws.closing.clear();
        let mut best: Option<(f64, f64, f64, Option<f64>)> = None;
        for (i, c) in ws.contacts.iter().enumerate() {
            // The cheap tests first: most contacts are resting or separating.
            let u_free = ws.u_free[i];
            let gap_end = c.gap + 0.5 * s * u_free;
            if u_free >= -model.stepping.impact_speed || gap_end > tol {
                continue;
            }
            let Some((_, gap_start)) = contact::detect::feature_point_gap(
                &model.pairs,
                &model.bodies,
                &ws.sub_start,
                c.feature,
            ) else {
                continue;
            };
            if gap_start <= tol {
                continue;
            }
            let speed_start = contact::detect::feature_normal_speed(
                &model.pairs,
                &model.bodies,
                &ws.sub_start,
                c.feature,
            );
            // Its speed when it touches, on g(t) = g0 + v0 t + a t^2 / 2 with the free
            // acceleration a = (u_free - v0) / s: v^2 = v0^2 - 2 a g0. Without the support of
            // the other contacts a is an overestimate, so v is too; a feature that touches
            // slower than the impact speed even so (a vertex rocking a few um above its face)
            // is left to the speculative contact, like one whose free speed is below it.
            if let Some(v0) = speed_start {
                let a = (u_free - v0) / s;
                let v2 = v0 * v0 - 2.0 * a * gap_start;
                let slow = model.stepping.impact_speed;
                if v2 < slow * slow {
                    continue;
                }
            }
            ws.closing.push(c.feature);
            // The fraction of the sub-step at which the gap closes, on the chord.
            let at = gap_start / (gap_start - gap_end);
            if best.is_none_or(|(b, ..)| at < b) {
                best = Some((at, gap_start, gap_end, speed_start));
            }
        }
        best.map(|(_, gap_start, gap_end, speed_start)| Closing {
            gap_start,
            gap_end,
            speed_start,
            end_done: false,
        })
    }

    /// Redoes the sub-step from its start up to the instant t* at which the first of the
    /// closing features touches: Newton on g(t) = the smallest gap of the closing features at
    /// the end of a sub-step of t seconds, with g'(t) their normal speed there, safeguarded by
    /// regula falsi (Illinois) in the bracket g(0) > 0 > g(s). The redone sub-steps leave the
    /// closing features out of the contact set, so g is the smooth motion's and Newton
    /// converges quadratically, usually in two trials.
    ///
    /// g(s) starts as the free-flight estimate of the midpoint (`Closing::gap_end`), and is
    /// computed (by a sub-step of the whole s) first if that estimate is doubtful, else only
    /// when the iteration needs it: when a trial is still open and Newton points beyond s, or
    /// the feature stopped approaching. False (and that sub-step taken whole, without the
    /// features) if they do not in fact close within it: the midpoint's straight-line
    /// estimate overshoots a vertex that approaches along an arc.
    fn localize(&mut self, closing: Closing, s: f64) -> Result<bool, StepError> {
        let tol = self.model.stepping.gap_tolerance;
        self.excluding = true;
        let result = (|| {
            let (mut t_lo, mut g_lo) = (0.0, closing.gap_start);
            let (mut t_hi, mut g_hi) = (s, closing.gap_end);
            let mut end_known = false;
            // g(s) first ([`Closing::checks_end`]); `midpoint_substep` may have computed it.
            let mut check_end = closing.checks_end(s, tol);
            let mut end_done = closing.end_done;
            let mut guess = (!check_end)
                .then(|| first_guess(g_lo, closing.speed_start, g_hi, s))
                .flatten();
            let mut side = 0i32;
            for _ in 0..8 {
                let t = if check_end {
                    s
                } else {
                    let t = guess
                        .take()
                        .unwrap_or_else(|| (t_lo * g_hi - t_hi * g_lo) / (g_hi - g_lo));
                    t.clamp(t_lo + 1e-4 * (t_hi - t_lo), t_hi - 1e-4 * (t_hi - t_lo))
                };
                if !std::mem::take(&mut end_done) {
                    self.restart_substep();
                    self.midpoint_substep(t, false)?;
                }
                let (g, speed) = self.closing_gap();
                if check_end {
                    (check_end, end_known) = (false, true);
                    if g > tol {
                        return Ok(false);
                    }
                    if side == 0 {
                        guess = first_guess(g_lo, closing.speed_start, g, s);
                    }
                }
                if g.abs() <= tol {
                    return Ok(true);
                }
                if g > 0.0 {
                    (t_lo, g_lo) = (t, g);
                    if side == 1 {
                        g_hi *= 0.5;
                    }
                    side = 1;
                } else {
                    (t_hi, g_hi) = (t, g);
                    end_known = true;
                    if side == -1 {
                        g_lo *= 0.5;
                    }
                    side = -1;
                }
                // Newton on t with the feature's normal speed g'(t), kept inside the bracket
                // (else regula falsi). After g(s) is first known, the quadratic through both
                // ends guesses better than Newton from the far end.
                match speed.filter(|v| *v < 0.0).map(|v| t - g / v) {
                    _ if guess.is_some() => {}
                    Some(next) if next > t_lo && next < t_hi => guess = Some(next),
                    // Still open, and Newton points past the estimated end, or the feature
                    // no longer approaches: does it close within s at all?
                    _ if g > 0.0 && !end_known => check_end = true,
                    _ => {}
                }
            }
            // Not within tolerance: end on the open side of the bracket, so that the feature
            // is caught by the impact (if within its reach) or by the next sub-step.
            if side < 0 && t_lo > 0.0 {
                self.restart_substep();
                self.midpoint_substep(t_lo, false)?;
            }
            Ok(true)
        })();
        self.excluding = false;
        result
    }

    /// The smallest gap of the closing features in the current state, m, and that feature's
    /// normal speed, m/s.
    fn closing_gap(&self) -> (f64, Option<f64>) {
        let (pairs, bodies) = (&self.model.pairs, &self.model.bodies);
        let mut best = (f64::INFINITY, None);
        for &f in &self.workspace.closing {
            if let Some((_, g)) = contact::detect::feature_point_gap(pairs, bodies, &self.state, f)
            {
                if g < best.0 {
                    best = (
                        g,
                        contact::detect::feature_normal_speed(pairs, bodies, &self.state, f),
                    );
                }
            }
        }
        best
    }

    /// (contact work, applied work, normal impulse, applied peak) of the step so far.
    fn works(&self) -> [f64; 4] {
        [
            self.stats.contact_work,
            self.stats.applied_work,
            self.step_impulse,
            self.stats.applied_peak,
        ]
    }

    /// Back to the start of the current sub-step, forgetting the works of the one redone.
    fn restart_substep(&mut self) {
        self.state.clone_from(&self.workspace.sub_start);
        [
            self.stats.contact_work,
            self.stats.applied_work,
            self.step_impulse,
            self.stats.applied_peak,
        ] = self.sub_start_works;
    }

    /// The impact at the current instant: contacts touching now (gap within ten tolerances)
    /// get the velocity jump of the plastic (or Newton) impact law, u+_n >= -e u-_n, solved as
    /// the same cone complementarity problem with no force and no gap term.
    fn impact(&mut self) -> Result<(), StepError> {
        let tol = self.model.stepping.gap_tolerance;
        let ws = &mut self.workspace;
        for (i, st) in self.state.bodies.iter().enumerate() {
            ws.v_free[i] = st.velocity;
            ws.w_free[i] = st.angular_velocity;
            ws.positions[i] = st.position;
            let b = &self.model.bodies[i];
            ws.inv_inertia_world[i] = if b.kind == BodyKind::Dynamic {
                integrate::world_inverse_inertia(st.orientation, b.inv_inertia)
            } else {
                DMat3::ZERO
            };
        }
        contact::detect::detect(
            &self.model.pairs,
            &self.model.bodies,
            &self.state,
            &ws.v_free,
            &ws.w_free,
            0.0,
            10.0 * tol,
            &mut ws.contacts,
        );
        for c in ws.contacts.iter_mut() {
            c.gap = 0.0;
        }
        self.assemble(1.0);
        let work_before = self.stats.contact_work;
        for a in self.workspace.applied.iter_mut() {
            *a = Wrench::default();
        }
        let before = self.model.kinetic_energy(&self.state);
        self.solve()?;
        self.kick(0.0);
        self.stats.impact_kinetic = [before, self.model.kinetic_energy(&self.state)];
        self.stats.impact_work += self.stats.contact_work - work_before;
        self.remember_impulses();
        Ok(())
    }
}

/// The first guess of the instant a gap closes within a sub-step of `s` seconds: the root in
/// (0, s) of the quadratic through g(0) = `g0`, g'(0) = `g1` (the feature's normal speed at
/// the start, m/s) and g(s) = `gs`.
fn first_guess(g0: f64, g1: Option<f64>, gs: f64, s: f64) -> Option<f64> {
    let g1 = g1?;
    let c = (gs - g0 - g1 * s) / (s * s);
    let t = if c.abs() < 1e-300 {
        -g0 / g1
    } else {
        let disc = g1 * g1 - 4.0 * c * g0;
        if disc < 0.0 {
            return None;
        }
        let q = -0.5 * (g1 - disc.sqrt());
        [q / c, g0 / q]
            .into_iter()
            .filter(|r| *r > 0.0 && *r < s)
            .fold(f64::INFINITY, f64::min)
    };
    (t.is_finite() && t > 0.0 && t < s).then_some(t)
}

/// Whether a contact impulse `l` (n, t1, t2) of body `a` on body `b` holds a pivot: `b` is
/// static, `a` dynamic, the contact pushes and sticks strictly inside its friction cone.
#[inline]
fn sticks_on_static(model: &Model, a: usize, b: usize, mu: f64, l: [f64; 3]) -> bool {
    model.bodies[b].kind == BodyKind::Static
        && model.bodies[a].kind == BodyKind::Dynamic
        && mu > 0.0
        && l[0] > 0.0
        && crate::math::planar_norm(l[1], l[2]) < mu * l[0] * (1.0 - 1e-6)
}

/// A kinematic body at its prescribed pose and velocity at time `t`.
#[inline]
fn set_prescribed(b: &crate::body::Body, st: &mut BodyState, t: f64) {
    if let Some(m) = &b.prescribed {
        let (x, q, v, w): (DVec3, DQuat, DVec3, DVec3) = m.at(t);
        *st = BodyState {
            position: x,
            orientation: q.normalize(),
            velocity: v,
            angular_velocity: w,
        };
    }
}
