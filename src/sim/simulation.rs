//! The step/run API: a [`Simulation`] runs every loop of a [`Scenario`] on the same time grid,
//! each loop with its own state, recorder, metrics and [`Status`].
//!
//! One step integrates the loop's whole state once (RK4 or Euler). The first RK4 stage is the
//! evaluation at `(t_k, x_k)`, so the signals recorded and measured at step `k` come from it at
//! no extra cost; the reference and the disturbance are evaluated once per time point for all
//! loops (see [`super::exo`]): once for the two mid-step stages, and the end-of-step values
//! are reused by the next step. The loops advance chunk by chunk, `CHUNK` (256) steps at a time. Time is `t_k = k·dt`, never
//! accumulated, and every transcendental function comes from [`crate::fmath`] (or `libm`), plain `f64` arithmetic: the same scenario gives
//! the same bits on every platform, natively and in wasm.

use crate::actuators::ObserverInput;
use crate::config::check::{Checks, Report};
use crate::config::{ConfigError, ConfigWarning, LoopConfig, Scenario};
use crate::control::{Bsmc, CfBsmc, Controller, ControllerConfig};
use crate::disturbance::DisturbanceSignal;
use crate::integrator::{euler, rk4, BlockRate, Method, Stage};
use crate::metrics::{LoopHead, LoopMetrics, MetricsAccumulator};
use crate::model::{Nominal, Plant, VehicleParams, V3};
use crate::observer::{Ftdo, Hgdo, NoObserver, Observer, ObserverConfig};
use crate::push::{Push, PushSchedule};
use crate::recorder::{Recorder, BASE_CHANNELS, ESTIMATE_CHANNELS, WORLD_CHANNELS};
use crate::sim::closed_loop::{self, ClosedLoop, Drive, Exo, StageOut, StateVec, WorldIn};
use crate::sim::exo::{ExoPair, ExoSource, ExoTable, CHUNK};
use crate::sim::world::{self, LoopWorld, WorldChunk, WorldSource, WorldStep};
use std::collections::TryReserveError;

// Status lives on the ground (metrics reports it too); `sim::simulation::Status` still names it.
pub use crate::status::Status;

/// One loop's run, type-erased so a scenario can mix observers and controllers.
pub trait LoopRun: Send {
    fn id(&self) -> &str;
    /// Advances one step per pair of exogenous signals (mid-step, end-of-step; see
    /// [`super::exo`]), from the step the loop is at; stops early when it diverges. `world`
    /// holds the world at each step's end, for a scenario outside the ideal one.
    fn advance(&mut self, exo: &[ExoPair], world: Option<WorldChunk>);
    /// Adds a push from the next step on ([`Simulation::push`]).
    fn add_push(&mut self, p: &Push);
    fn status(&self) -> &Status;
    fn steps_done(&self) -> u64;
    fn recorder(&self) -> Option<&Recorder>;
    fn metrics(&self) -> LoopMetrics;
    /// Recorded channel names, in CSV column order.
    fn channel_names(&self) -> Vec<&'static str>;
    /// Fastest linear rates of the loop's blocks, for the step-size warning.
    fn rates(&self) -> Vec<BlockRate>;
    /// The closed-loop state now.
    fn state(&self) -> Vec<f64>;
}

struct Run<O, C, const N: usize> {
    id: String,
    sys: ClosedLoop<O, C, N>,
    method: Method,
    dt: f64,
    n_steps: u64,
    k: u64,
    /// The state `x_k` is `xs[cur]`. A step writes `x_{k+1}` into the other buffer and flips
    /// `cur` only if it did not diverge, so a diverged run keeps `x_k` and no step copies the
    /// state: `x = x1` was a 192-byte `memory.copy` per step in wasm, a call into V8's
    /// `memmove` (2.9 % of a map point's instructions in Node).
    xs: [StateVec<N>; 2],
    cur: usize,
    control_every: Option<u64>,
    held: Option<V3>,
    /// `x'` at `(t_k, x_k)`, already recorded: the next step's first RK4 stage.
    k1: StateVec<N>,
    bound: f64,
    status: Status,
    recorder: Option<Recorder>,
    metrics: MetricsAccumulator,
    head: LoopHead,
    /// The world outside the paper's, when the scenario leaves it ([`super::world`]).
    world: Option<Box<LoopWorld>>,
    /// How the current step's `τ` reaches the plant on the world path.
    drive: StepDrive,
    pushes: PushSchedule,
    /// Which of [`WORLD_CHANNELS`] this loop records.
    world_channels: [bool; 3],
}

/// Which of [`WORLD_CHANNELS`] a loop of `s` records: the measurements, the commanded `τ`, the
/// current.
fn world_channels(s: &Scenario) -> [bool; 3] {
    [!s.sensors.is_off(), !s.actuators.is_off(), !s.current.is_off()]
}

/// One recorded sample, filled channel by channel.
struct Row {
    values: [f64; 48],
    at: usize,
}

impl Row {
    #[inline(always)]
    fn new(t: f64) -> Self {
        let mut values = [0.0; 48];
        values[0] = t;
        Self { values, at: 1 }
    }

    #[inline(always)]
    fn put(&mut self, v: &V3) {
        self.put_slice(v.as_slice());
    }

    #[inline(always)]
    fn put_slice(&mut self, v: &[f64]) {
        self.values[self.at..self.at + v.len()].copy_from_slice(v);
        self.at += v.len();
    }

    fn values(&self) -> &[f64] {
        &self.values[..self.at]
    }
}

/// How the `τ` of a step's later RK4 stages is formed on the world path.
#[derive(Clone, Copy, Debug)]
enum StepDrive {
    /// The law's `τ` at every stage, saturated where limits are set (continuous control
    /// through static actuators).
    Law,
    /// The same at every stage of the step (a sampled controller or dynamic actuators).
    Held(Drive),
}

/// What building a loop's run needs besides its scenario and blocks.
#[derive(Clone, Copy)]
pub(crate) struct LoopBuild<'a> {
    pub n_steps: u64,
    /// Keep trajectories (a recorder, whose allocation can fail).
    pub record: bool,
    /// The true plant's dispersed coefficients, if any ([`super::replication::realise`]).
    pub true_model: Option<&'a VehicleParams>,
    /// The world at t = 0 ([`WorldSource::first`]; `None` for a loop built only to read its
    /// channels and rates).
    pub w0: Option<&'a WorldStep>,
}

impl LoopBuild<'_> {
    /// A loop built only to read its channels and rates.
    pub fn probe(n_steps: u64) -> Self {
        Self { n_steps, record: false, true_model: None, w0: None }
    }
}

impl<O: Observer + Send, C: Controller + Send, const N: usize> Run<O, C, N> {
    fn new(s: &Scenario, l: &LoopConfig, observer: O, controller: C, b: LoopBuild) -> Result<Self, TryReserveError> {
        let LoopBuild { n_steps, record, true_model, w0 } = b;
        let mut plant = Plant::new(Nominal::new(&s.plant.nominal), s.plant.model_error);
        plant.true_model = true_model.map(Nominal::new);
        let disturbance = DisturbanceSignal::new(&s.disturbance);
        let sys = ClosedLoop { disturbance_scale: disturbance.scale(), ..ClosedLoop::new(plant, observer, controller) };
        let exo0 = Exo { reference: s.reference.sample(0.0), tau_do: disturbance.unscaled().at(0.0) };
        let x = sys.initial_state(&V3::from(s.initial.eta), &V3::from(s.initial.nu), &exo0);
        let has_estimate = sys.observer.has_estimate();
        let head = LoopHead {
            id: l.id.clone(),
            observer: l.observer.label().into(),
            controller: l.controller.label().into(),
            compensation: match &l.controller {
                ControllerConfig::Proposed(g) => Some(g.compensation),
                ControllerConfig::Traditional(_) => None,
            },
            stability: sys.controller.stability(),
        };
        let mut run = Self {
            id: l.id.clone(),
            method: s.integrator.method,
            dt: s.integrator.dt,
            n_steps,
            k: 0,
            xs: [x, x],
            cur: 0,
            control_every: s.integrator.control_every(),
            held: None,
            k1: StateVec::<N>::zeros(),
            world_channels: world_channels(s),
            bound: s.divergence_bound,
            status: Status::Running,
            recorder: None,
            metrics: MetricsAccumulator::new(&s.metrics, s.integrator.dt, n_steps, has_estimate),
            head,
            sys,
            world: world::is_on(s).then(|| Box::new(LoopWorld::new(s))),
            drive: StepDrive::Law,
            pushes: PushSchedule::new(&s.pushes, s.integrator.dt),
        };
        if record {
            run.recorder = Some(Recorder::try_new(run.names(), n_steps, s.recorder.every)?);
        }
        if run.observe(0, &exo0, w0) && n_steps == 0 {
            run.status = Status::Finished;
        }
        Ok(run)
    }

    fn names(&self) -> Vec<&'static str> {
        let mut v: Vec<&'static str> = BASE_CHANNELS.to_vec();
        if self.sys.observer.has_estimate() {
            v.extend(ESTIMATE_CHANNELS);
        }
        for group in self.sys.controller.signal_names() {
            v.extend(group);
        }
        for (on, group) in self.world_channels.iter().zip(WORLD_CHANNELS) {
            if *on {
                v.extend(group);
            }
        }
        v
    }

    /// Evaluates at `(t_k, x_k)` into `self.k1`, samples the controller if due, and records
    /// and measures step `k`. False (and the status says why) if the outputs diverged. `w` is
    /// the world over step `k`, for a scenario outside the ideal one.
    fn observe(&mut self, k: u64, exo: &Exo, w: Option<&WorldStep>) -> bool {
        if !self.pushes.is_empty() {
            self.sys.push = self.pushes.at(k);
        }
        match w {
            Some(w) => self.observe_world(k, exo, w),
            None => self.observe_ideal(k, exo),
        }
    }

    fn observe_ideal(&mut self, k: u64, exo: &Exo) -> bool {
        let t = k as f64 * self.dt;
        let held = match self.control_every {
            Some(m) if !k.is_multiple_of(m) => self.held,
            _ => None,
        };
        let x = &self.xs[self.cur];
        self.sys.eval_with(exo, x, held.as_ref(), &mut self.k1, |out| {
            if self.control_every.is_some() && held.is_none() {
                self.held = Some(out.tau_law);
            }
            if !Self::finite_outputs(&mut self.status, t, out) {
                return false;
            }
            let eta_e = closed_loop::eta(x) - exo.reference.eta;
            self.metrics.push(k, t, &eta_e, &out.tau, &(out.tau_d - out.tau_d_hat));
            if let Some(rec) = &mut self.recorder {
                if rec.keeps(k, self.n_steps) {
                    let mut row = Row::new(t);
                    Self::base_row(&mut row, &self.sys, x, exo, out);
                    rec.push(row.values());
                }
            }
            true
        })
    }

    /// [`Run::observe`] on the world path: the world of the step is entered (measurements,
    /// current), the command sampled when a sample starts, the actuators stepped, and what the
    /// step's later stages apply is kept in `self.drive`.
    fn observe_world(&mut self, k: u64, exo: &Exo, w: &WorldStep) -> bool {
        let t = k as f64 * self.dt;
        let x = &self.xs[self.cur];
        let lw = self.world.as_mut().expect("a world-path run has its world");
        if w.sample {
            // Everything the world holds changes only when a sample starts.
            lw.enter(w, &closed_loop::eta(x), &closed_loop::nu(x), &self.sys.plant.nominal);
        }
        let LoopWorld { actuator, observer_input, meas, current, cmd, .. } = &mut **lw;
        let sampled = self.control_every.is_some();
        let (held_cmd, input) = (*cmd, *observer_input);
        let mut saturated = None;
        let mut step_drive = StepDrive::Law;
        let wi = WorldIn { meas, current: current.as_ref() };
        let drive = |law: &V3| {
            let c = if sampled && !w.sample { held_cmd } else { *law };
            let plant = match actuator.as_mut() {
                Some(a) => {
                    let (plant, sat) = a.apply(&c);
                    saturated = Some(sat);
                    plant
                }
                None => c,
            };
            let d = Drive { plant, observer: if input == ObserverInput::Commanded { c } else { plant }, cmd: c };
            if sampled || actuator.as_ref().is_some_and(|a| a.is_dynamic()) {
                step_drive = StepDrive::Held(d);
            }
            d
        };
        let (status, metrics, recorder, n_steps) =
            (&mut self.status, &mut self.metrics, &mut self.recorder, self.n_steps);
        let channels = self.world_channels;
        let ok = self.sys.eval_world(exo, x, wi, &mut self.k1, drive, |out, wo| {
            if !Self::finite_outputs(status, t, out) {
                return false;
            }
            let eta_e = closed_loop::eta(x) - exo.reference.eta;
            metrics.push(k, t, &eta_e, &out.tau, &(out.tau_d - out.tau_d_hat));
            if let Some(rec) = recorder {
                if rec.keeps(k, n_steps) {
                    let mut row = Row::new(t);
                    Self::base_row(&mut row, &self.sys, x, exo, out);
                    if channels[0] {
                        row.put(&wo.eta_m);
                        row.put(&wo.nu_m);
                    }
                    if channels[1] {
                        row.put(&wo.drive.cmd);
                    }
                    if channels[2] {
                        let c = wi.current.copied().unwrap_or_default();
                        row.put_slice(&[c.x, c.y]);
                    }
                    rec.push(row.values());
                }
            }
            true
        });
        if let Some(sat) = saturated {
            self.metrics.push_saturation(&sat);
        }
        if let StepDrive::Held(d) = step_drive {
            lw.cmd = d.cmd;
        }
        self.drive = step_drive;
        ok
    }

    /// False, with the status saying why, when the control or the estimate is not finite.
    fn finite_outputs(status: &mut Status, t: f64, out: &StageOut) -> bool {
        if let Some(i) = (0..3).find(|&i| !out.tau[i].is_finite() || !out.tau_d_hat[i].is_finite()) {
            let what = if out.tau[i].is_finite() { "estimate τ̂_d" } else { "control τ" };
            *status = Status::Diverged { t, cause: format!("{what} is not finite in {}", crate::model::DOF[i]) };
            return false;
        }
        true
    }

    /// The channels every loop records ([`BASE_CHANNELS`], the estimate, the controller's
    /// signals), in CSV order.
    #[inline(always)]
    fn base_row(row: &mut Row, sys: &ClosedLoop<O, C, N>, x: &StateVec<N>, exo: &Exo, out: &StageOut) {
        let eta = closed_loop::eta(x);
        let eta_e = eta - exo.reference.eta;
        for v in [&eta, &closed_loop::nu(x), &exo.reference.eta, &eta_e, &out.tau, &out.tau_d] {
            row.put(v);
        }
        if sys.observer.has_estimate() {
            row.put(&out.tau_d_hat);
        }
        for v in out.signals.iter().take(sys.controller.signal_names().len()) {
            row.put(v);
        }
    }

    /// Why `x` (at `exo`'s time) counts as diverged, if it does.
    fn divergence(&self, x: &StateVec<N>, exo: &Exo) -> Option<String> {
        let name = |i| self.sys.component_name(i);
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Some(format!("state {} is {}", name(i), x[i]));
        }
        let eta_e = closed_loop::eta(x) - exo.reference.eta;
        let nu = closed_loop::nu(x);
        const E: [&str; 3] = ["e_x", "e_y", "e_psi"];
        const N: [&str; 3] = ["u", "v", "r"];
        for i in 0..3 {
            if eta_e[i].abs() > self.bound {
                return Some(format!(
                    "|{}| = {:.3e} exceeds the divergence bound {}",
                    E[i],
                    eta_e[i].abs(),
                    self.bound
                ));
            }
            if nu[i].abs() > self.bound {
                return Some(format!("|{}| = {:.3e} exceeds the divergence bound {}", N[i], nu[i].abs(), self.bound));
            }
        }
        None
    }

    /// One step from `(t_k, x_k)`, whose first-stage derivative was computed (and its signals
    /// recorded) when the run reached `t_k`. Ends by evaluating at `t_{k+1}`, so what is
    /// recorded always reaches the current time, and that evaluation is the next step's first
    /// stage. `mid` and `end` are the signals at `t_k + dt/2` and `t_{k+1}`; `w_end` the world
    /// from `t_{k+1}`.
    fn step_once(&mut self, [mid, end]: &ExoPair, w_end: Option<&WorldStep>) {
        let k = self.k;
        let held = self.held;
        let dt = self.dt;
        let t1 = (k + 1) as f64 * dt;
        let [a, b] = &mut self.xs;
        let (x, next) = if self.cur == 0 { (&*a, b) } else { (&*b, a) };
        *next = match (self.method, &self.world) {
            (Method::Rk4, None) => {
                let sys = &self.sys;
                rk4(x, &self.k1, dt, |stage, xs| {
                    let e = if stage == Stage::Mid { mid } else { end };
                    sys.derivative(e, xs, held.as_ref())
                })
            }
            (Method::Rk4, Some(lw)) => {
                let (sys, drive) = (&self.sys, self.drive);
                let wi = WorldIn { meas: &lw.meas, current: lw.current.as_ref() };
                let (actuator, input) = (lw.actuator.as_ref(), lw.observer_input);
                rk4(x, &self.k1, dt, |stage, xs| {
                    let e = if stage == Stage::Mid { mid } else { end };
                    match drive {
                        StepDrive::Held(d) => sys.derivative_world_held(e, xs, wi, &d),
                        StepDrive::Law => sys.derivative_world(e, xs, wi, |law| {
                            let plant = actuator.map_or(*law, |a| a.saturate(law));
                            Drive {
                                plant,
                                observer: if input == ObserverInput::Commanded { *law } else { plant },
                                cmd: *law,
                            }
                        }),
                    }
                })
            }
            (Method::Euler, _) => euler(x, &self.k1, dt),
        };
        if let Some(cause) = self.divergence(&self.xs[1 - self.cur], end) {
            self.status = Status::Diverged { t: t1, cause };
            return;
        }
        self.cur = 1 - self.cur;
        self.k = k + 1;
        if self.observe(self.k, end, w_end) && self.k == self.n_steps {
            self.status = Status::Finished;
        }
    }
}

impl<O: Observer + Send, C: Controller + Send, const N: usize> LoopRun for Run<O, C, N> {
    fn id(&self) -> &str {
        &self.id
    }

    fn advance(&mut self, exo: &[ExoPair], world: Option<WorldChunk>) {
        let mut walk = world.map(WorldChunk::walk);
        for pair in exo {
            if !self.status.is_running() {
                break;
            }
            self.step_once(pair, walk.as_mut().map(|w| w.step()));
        }
    }

    fn add_push(&mut self, p: &Push) {
        self.pushes.add(p, self.dt);
    }

    fn status(&self) -> &Status {
        &self.status
    }

    fn steps_done(&self) -> u64 {
        self.k
    }

    fn recorder(&self) -> Option<&Recorder> {
        self.recorder.as_ref()
    }

    fn metrics(&self) -> LoopMetrics {
        self.metrics.finish(self.head.clone(), self.status.clone())
    }

    fn channel_names(&self) -> Vec<&'static str> {
        self.names()
    }

    fn rates(&self) -> Vec<BlockRate> {
        let mu = if self.sys.controller.subtracts_estimate() { self.sys.plant.mu } else { 0.0 };
        let mut r = self.sys.observer.rates(mu);
        r.extend(self.sys.controller.rates());
        r
    }

    fn state(&self) -> Vec<f64> {
        self.xs[self.cur].as_slice().to_vec()
    }
}

/// Builds one loop's run: the six observer × controller pairings, each monomorphised (with a
/// state of exactly the length it needs) so the derivative inlines into the integrator. Only
/// the recorder's allocation can fail (never with `record = false`). `s` is the scenario as
/// the run realises it ([`super::replication::realise`]).
pub(crate) fn build_loop(s: &Scenario, l: &LoopConfig, b: LoopBuild) -> Result<Box<dyn LoopRun>, TryReserveError> {
    let nominal = Nominal::new(&s.plant.nominal);
    use ControllerConfig as C;
    use ObserverConfig as O;
    let b = LoopBuild { w0: b.w0.filter(|_| world::is_on(s)), ..b };
    Ok(match (&l.observer, &l.controller) {
        (O::None {}, C::Traditional(g)) => Box::new(Run::<_, _, 9>::new(s, l, NoObserver, Bsmc::new(g, &nominal), b)?),
        (O::Hgdo(o), C::Traditional(g)) => {
            Box::new(Run::<_, _, 12>::new(s, l, Hgdo::new(o, &nominal), Bsmc::new(g, &nominal), b)?)
        }
        (O::Ftdo(o), C::Traditional(g)) => {
            Box::new(Run::<_, _, 15>::new(s, l, Ftdo::new(o, &nominal), Bsmc::new(g, &nominal), b)?)
        }
        (O::None {}, C::Proposed(g)) => Box::new(Run::<_, _, 18>::new(s, l, NoObserver, CfBsmc::new(g, &nominal), b)?),
        (O::Hgdo(o), C::Proposed(g)) => {
            Box::new(Run::<_, _, 21>::new(s, l, Hgdo::new(o, &nominal), CfBsmc::new(g, &nominal), b)?)
        }
        (O::Ftdo(o), C::Proposed(g)) => {
            Box::new(Run::<_, _, 24>::new(s, l, Ftdo::new(o, &nominal), CfBsmc::new(g, &nominal), b)?)
        }
    })
}

/// Options that do not change the numbers.
#[derive(Clone, Copy, Debug)]
pub struct SimOptions {
    /// Keep trajectories in recorders (false: metrics only, as sweeps do).
    pub record: bool,
    /// Refuse actuators too weak to hold the vehicle at rest
    /// ([`crate::config::check::holding_errors`]); sweeps run such points instead.
    pub check_holding: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self { record: true, check_holding: true }
    }
}

/// The error when the recorders' memory cannot be had: how much, and what to do about it.
fn no_room_for_recorder(s: &Scenario, n_steps: u64) -> ConfigError {
    let every = s.recorder.every;
    let values: u64 = s
        .loops
        .iter()
        .filter_map(|l| build_loop(s, l, LoopBuild::probe(n_steps)).ok())
        .map(|l| Recorder::samples_for(n_steps, every) * l.channel_names().len() as u64)
        .sum();
    let why = if cfg!(target_arch = "wasm32") {
        "the wasm memory (at most 4 GiB for every live simulation of this module; memory freed is reused, never returned) has no room left for them"
    } else {
        "the allocation failed"
    };
    ConfigError {
        path: "recorder.every".into(),
        message: format!(
            "the recorded channels need {} MiB ({values} values) and {why}: free() simulations no longer needed, keep fewer samples (recorder.every = {} halves it) or run metrics only",
            values * 8 / (1 << 20),
            every.saturating_mul(2)
        ),
    }
}

/// All loops of a scenario, stepped together.
pub struct Simulation {
    scenario: Scenario,
    loops: Vec<Box<dyn LoopRun>>,
    n_steps: u64,
    warnings: Vec<ConfigWarning>,
    exo: ExoSource,
    /// The noise and current, for a scenario outside the ideal world ([`super::world`]).
    world: Option<WorldSource>,
    opts: SimOptions,
}

impl Simulation {
    /// Validates `scenario` and sets every loop at t = 0; the error names the first bad field.
    pub fn new(scenario: Scenario) -> Result<Self, ConfigError> {
        Self::with_options(scenario, SimOptions::default())
    }

    pub fn with_options(scenario: Scenario, opts: SimOptions) -> Result<Self, ConfigError> {
        Self::with_exo(scenario, opts, None)
    }

    /// Like [`Simulation::with_options`], taking the reference and disturbance from a shared
    /// [`ExoTable`] when it [fits](ExoTable::fits) the scenario (sweeps share one between grid
    /// points); the numbers are the same either way.
    pub fn with_exo(
        scenario: Scenario,
        opts: SimOptions,
        table: Option<std::sync::Arc<ExoTable>>,
    ) -> Result<Self, ConfigError> {
        let report = Self::check(&scenario, opts)?;
        Self::build(scenario, opts, report, |s| ExoSource::new(s, table))
    }

    /// Like [`Simulation::with_options`], filling an [`ExoTable`] of the reference and
    /// disturbance as the run goes so that the next run of the same signals need not compute
    /// them again: the one in `signals` when it fits the scenario, else a new one. It leaves
    /// `signals` only when the scenario is valid; [`Simulation::take_signals`] hands it back
    /// (at any step: a table the next run has not got to yet is filled by that run). The
    /// numbers are the same either way.
    pub fn with_signals(
        scenario: Scenario,
        opts: SimOptions,
        signals: &mut Option<ExoTable>,
    ) -> Result<Self, ConfigError> {
        let report = Self::check(&scenario, opts)?;
        Self::build(scenario, opts, report, |s| ExoSource::filling(s, signals.take()))
    }

    /// The table this simulation fills (see [`Simulation::with_signals`]), with every sample
    /// its steps so far needed; from here on it computes its signals itself.
    pub fn take_signals(&mut self) -> Option<ExoTable> {
        self.exo.take_table()
    }

    /// Time points of the signal table this simulation keeps for the next run (0 without one).
    pub fn signals_kept(&self) -> usize {
        self.exo.own_table().map_or(0, ExoTable::len)
    }

    /// Starts over with `scenario`, with the same options, reading the reference and
    /// disturbance from what this simulation computed of them so far where they are the same
    /// signals on the same grid (see [`Simulation::with_signals`]): what a page worker does for
    /// each edit. A scenario that does not validate leaves the simulation as it was. The old
    /// recorders are freed before the new ones are allocated, so a recorder that does not fit
    /// even then leaves the simulation with no loops (and says so).
    pub fn restart(&mut self, scenario: Scenario) -> Result<(), ConfigError> {
        let opts = self.opts;
        let report = Self::check(&scenario, opts)?;
        let mut signals = self.take_signals();
        self.loops.clear();
        self.n_steps = 0;
        match Self::build(scenario, opts, report, |s| ExoSource::filling(s, signals.take())) {
            Ok(next) => {
                *self = next;
                Ok(())
            }
            Err(e) => {
                if let Some(t) = signals {
                    self.exo.keep_table(t);
                }
                Err(e)
            }
        }
    }

    /// Validates `scenario` for `opts` (a metrics-only run allocates no recorder: its memory
    /// limit does not apply): the first error, or the report with its warnings.
    fn check(scenario: &Scenario, opts: SimOptions) -> Result<Report, ConfigError> {
        let mut report = super::check::scenario(
            scenario,
            Checks { record: opts.record, warnings: true, combined: true, holding: opts.check_holding },
        );
        if report.errors.is_empty() {
            Ok(report)
        } else {
            Err(report.errors.swap_remove(0))
        }
    }

    fn build(
        scenario: Scenario,
        opts: SimOptions,
        report: Report,
        exo: impl FnOnce(&Scenario) -> ExoSource,
    ) -> Result<Self, ConfigError> {
        let n_steps = scenario.integrator.steps() as u64;
        let real = super::replication::realise(&scenario);
        let world = WorldSource::new(&real.scenario);
        let w0 = world.as_ref().map(WorldSource::first);
        let loops = real
            .scenario
            .loops
            .iter()
            .map(|l| {
                let b =
                    LoopBuild { n_steps, record: opts.record, true_model: real.true_model.as_ref(), w0: w0.as_ref() };
                build_loop(&real.scenario, l, b)
            })
            .collect::<Result<_, _>>()
            .map_err(|_| no_room_for_recorder(&scenario, n_steps))?;
        let exo = exo(&real.scenario);
        Ok(Self { scenario, loops, n_steps, warnings: report.warnings, exo, world, opts })
    }

    /// Advances every running loop by up to `n` steps.
    pub fn step(&mut self, n: u64) -> Status {
        let mut left = n;
        while left > 0 {
            // Running loops are all at the same step: they start together and only stop.
            let Some(k) = self.loops.iter().filter(|l| l.status().is_running()).map(|l| l.steps_done()).min() else {
                break;
            };
            let c = left.min(CHUNK).min(self.n_steps - k);
            if c == 0 {
                break;
            }
            let pairs = self.exo.chunk(k, c);
            let world = self.world.as_mut().map(|w| w.chunk(k, c));
            for l in self.loops.iter_mut().filter(|l| l.status().is_running()) {
                l.advance(pairs, world);
            }
            left -= c;
        }
        self.status()
    }

    /// Runs to the end (or until every loop has diverged).
    pub fn run(&mut self) -> Status {
        self.step(self.n_steps)
    }

    /// Simulated time reached (s): the furthest any loop has got.
    pub fn time(&self) -> f64 {
        self.steps_done() as f64 * self.scenario.integrator.dt
    }

    pub fn steps_done(&self) -> u64 {
        self.loops.iter().map(|l| l.steps_done()).max().unwrap_or(0)
    }

    pub fn total_steps(&self) -> u64 {
        self.n_steps
    }

    /// Running while any loop runs; then diverged if any loop diverged (the first one's time
    /// and cause, prefixed by its id), else finished.
    pub fn status(&self) -> Status {
        if self.loops.iter().any(|l| l.status().is_running()) {
            return Status::Running;
        }
        for l in &self.loops {
            if let Status::Diverged { t, cause } = l.status() {
                return Status::Diverged { t: *t, cause: format!("loop {}: {cause}", l.id()) };
            }
        }
        Status::Finished
    }

    pub fn loops(&self) -> &[Box<dyn LoopRun>] {
        &self.loops
    }

    pub fn get(&self, id: &str) -> Option<&dyn LoopRun> {
        self.loops.iter().find(|l| l.id() == id).map(|b| b.as_ref())
    }

    pub fn metrics(&self) -> Vec<LoopMetrics> {
        self.loops.iter().map(|l| l.metrics()).collect()
    }

    /// Pushes the vehicle with the earth-frame force `force` (N, N, N·m) for `duration` seconds
    /// from the next step on (the present one's first stage is already evaluated), and records
    /// the push in the scenario, so that [`Simulation::scenario`] replays this run bit for bit.
    pub fn push(&mut self, force: [f64; 3], duration: f64) -> Result<Push, ConfigError> {
        let dt = self.scenario.integrator.dt;
        let err = |path: &str, message: String| ConfigError { path: path.into(), message };
        if let Some(i) = (0..3).find(|&i| !force[i].is_finite()) {
            return Err(err(&format!("force[{i}]"), format!("must be a finite number (N, N, N·m), got {}", force[i])));
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(err("duration", format!("must be a finite number > 0 (s), got {duration}")));
        }
        if self.scenario.pushes.len() >= crate::push::MAX_PUSHES {
            return Err(err("pushes", format!("at most {} pushes per run", crate::push::MAX_PUSHES)));
        }
        let k = self.steps_done() + 1;
        if k > self.n_steps {
            return Err(err("", "the run has ended: start it again to push".into()));
        }
        let n = (duration / dt).round().max(1.0);
        let p = Push { start: k as f64 * dt, duration: n * dt, force };
        for l in &mut self.loops {
            l.add_push(&p);
        }
        self.scenario.pushes.push(p.clone());
        Ok(p)
    }

    pub fn warnings(&self) -> &[ConfigWarning] {
        &self.warnings
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
}
