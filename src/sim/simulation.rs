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

use crate::config::{ConfigError, ConfigWarning, LoopConfig, Scenario};
use crate::control::{Bsmc, CfBsmc, Controller, ControllerConfig};
use crate::disturbance::DisturbanceSignal;
use crate::metrics::{LoopHead, LoopMetrics, MetricsAccumulator};
use crate::model::{Nominal, Plant, V3};
use crate::observer::{Ftdo, Hgdo, NoObserver, Observer, ObserverConfig};
use crate::sim::closed_loop::{self, ClosedLoop, Exo, StateVec};
use crate::sim::exo::{ExoPair, ExoSource, ExoTable, CHUNK};
use crate::sim::integrator::{euler, rk4, BlockRate, Method, Stage};
use crate::sim::recorder::{Recorder, BASE_CHANNELS, ESTIMATE_CHANNELS};
use crate::validate::{validate_with, Checks, Report};
use serde::{Deserialize, Serialize};
use std::collections::TryReserveError;

/// Where a loop's run stands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum Status {
    Running,
    Finished,
    /// Stopped at time `t` (s) because of `cause`; results before `t` are kept.
    Diverged {
        t: f64,
        cause: String,
    },
}

impl Status {
    pub fn is_running(&self) -> bool {
        matches!(self, Status::Running)
    }
}

/// One loop's run, type-erased so a scenario can mix observers and controllers.
pub trait LoopRun: Send {
    fn id(&self) -> &str;
    /// Advances one step per pair of exogenous signals (mid-step, end-of-step; see
    /// [`super::exo`]), from the step the loop is at; stops early when it diverges.
    fn advance(&mut self, exo: &[ExoPair]);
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
}

impl<O: Observer + Send, C: Controller + Send, const N: usize> Run<O, C, N> {
    fn new(
        s: &Scenario,
        l: &LoopConfig,
        observer: O,
        controller: C,
        n_steps: u64,
        record: bool,
    ) -> Result<Self, TryReserveError> {
        let plant = Plant { nominal: Nominal::new(&s.plant.nominal), mu: s.plant.model_error };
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
            bound: s.divergence_bound,
            status: Status::Running,
            recorder: None,
            metrics: MetricsAccumulator::new(&s.metrics, s.integrator.dt, n_steps, has_estimate),
            head,
            sys,
        };
        if record {
            run.recorder = Some(Recorder::try_new(run.names(), n_steps, s.recorder.every)?);
        }
        if run.observe(0, &exo0) && n_steps == 0 {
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
        v
    }

    /// Evaluates at `(t_k, x_k)` into `self.k1`, samples the controller if due, and records
    /// and measures step `k`. False (and the status says why) if the outputs diverged.
    fn observe(&mut self, k: u64, exo: &Exo) -> bool {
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
            if let Some(i) = (0..3).find(|&i| !out.tau[i].is_finite() || !out.tau_d_hat[i].is_finite()) {
                let what = if out.tau[i].is_finite() { "estimate τ̂_d" } else { "control τ" };
                self.status = Status::Diverged { t, cause: format!("{what} is not finite in {}", crate::DOF[i]) };
                return false;
            }
            let eta = closed_loop::eta(x);
            let nu = closed_loop::nu(x);
            let eta_e = eta - exo.reference.eta;
            self.metrics.push(k, t, &eta_e, &out.tau, &(out.tau_d - out.tau_d_hat));
            if let Some(rec) = &mut self.recorder {
                if rec.keeps(k, self.n_steps) {
                    let mut row = [0.0; 40];
                    row[0] = t;
                    let mut at = 1;
                    let mut put = |v: &V3| {
                        row[at..at + 3].copy_from_slice(v.as_slice());
                        at += 3;
                    };
                    for v in [&eta, &nu, &exo.reference.eta, &eta_e, &out.tau, &out.tau_d] {
                        put(v);
                    }
                    if self.sys.observer.has_estimate() {
                        put(&out.tau_d_hat);
                    }
                    for v in out.signals.iter().take(self.sys.controller.signal_names().len()) {
                        put(v);
                    }
                    rec.push(&row[..at]);
                }
            }
            true
        })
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
    /// stage. `mid` and `end` are the signals at `t_k + dt/2` and `t_{k+1}`.
    fn step_once(&mut self, [mid, end]: &ExoPair) {
        let k = self.k;
        let held = self.held;
        let dt = self.dt;
        let t1 = (k + 1) as f64 * dt;
        let [a, b] = &mut self.xs;
        let (x, next) = if self.cur == 0 { (&*a, b) } else { (&*b, a) };
        *next = match self.method {
            Method::Rk4 => {
                let sys = &self.sys;
                rk4(x, &self.k1, dt, |stage, xs| {
                    let e = if stage == Stage::Mid { mid } else { end };
                    sys.derivative(e, xs, held.as_ref())
                })
            }
            Method::Euler => euler(x, &self.k1, dt),
        };
        if let Some(cause) = self.divergence(&self.xs[1 - self.cur], end) {
            self.status = Status::Diverged { t: t1, cause };
            return;
        }
        self.cur = 1 - self.cur;
        self.k = k + 1;
        if self.observe(self.k, end) && self.k == self.n_steps {
            self.status = Status::Finished;
        }
    }
}

impl<O: Observer + Send, C: Controller + Send, const N: usize> LoopRun for Run<O, C, N> {
    fn id(&self) -> &str {
        &self.id
    }

    fn advance(&mut self, exo: &[ExoPair]) {
        for pair in exo {
            if !self.status.is_running() {
                break;
            }
            self.step_once(pair);
        }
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
/// the recorder's allocation can fail (never with `record = false`).
pub(crate) fn build_loop(
    s: &Scenario,
    l: &LoopConfig,
    n_steps: u64,
    record: bool,
) -> Result<Box<dyn LoopRun>, TryReserveError> {
    let nominal = Nominal::new(&s.plant.nominal);
    use ControllerConfig as C;
    use ObserverConfig as O;
    Ok(match (&l.observer, &l.controller) {
        (O::None {}, C::Traditional(g)) => {
            Box::new(Run::<_, _, 9>::new(s, l, NoObserver, Bsmc::new(g, &nominal), n_steps, record)?)
        }
        (O::Hgdo(o), C::Traditional(g)) => {
            Box::new(Run::<_, _, 12>::new(s, l, Hgdo::new(o, &nominal), Bsmc::new(g, &nominal), n_steps, record)?)
        }
        (O::Ftdo(o), C::Traditional(g)) => {
            Box::new(Run::<_, _, 15>::new(s, l, Ftdo::new(o, &nominal), Bsmc::new(g, &nominal), n_steps, record)?)
        }
        (O::None {}, C::Proposed(g)) => {
            Box::new(Run::<_, _, 18>::new(s, l, NoObserver, CfBsmc::new(g, &nominal), n_steps, record)?)
        }
        (O::Hgdo(o), C::Proposed(g)) => {
            Box::new(Run::<_, _, 21>::new(s, l, Hgdo::new(o, &nominal), CfBsmc::new(g, &nominal), n_steps, record)?)
        }
        (O::Ftdo(o), C::Proposed(g)) => {
            Box::new(Run::<_, _, 24>::new(s, l, Ftdo::new(o, &nominal), CfBsmc::new(g, &nominal), n_steps, record)?)
        }
    })
}

/// Options that do not change the numbers.
#[derive(Clone, Copy, Debug)]
pub struct SimOptions {
    /// Keep trajectories in recorders (false: metrics only, as sweeps do).
    pub record: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self { record: true }
    }
}

/// The error when the recorders' memory cannot be had: how much, and what to do about it.
fn no_room_for_recorder(s: &Scenario, n_steps: u64) -> ConfigError {
    let every = s.recorder.every;
    let values: u64 = s
        .loops
        .iter()
        .filter_map(|l| build_loop(s, l, n_steps, false).ok())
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
        let mut report = validate_with(scenario, Checks { record: opts.record, warnings: true, combined: true });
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
        let loops = scenario
            .loops
            .iter()
            .map(|l| build_loop(&scenario, l, n_steps, opts.record))
            .collect::<Result<_, _>>()
            .map_err(|_| no_room_for_recorder(&scenario, n_steps))?;
        let exo = exo(&scenario);
        Ok(Self { scenario, loops, n_steps, warnings: report.warnings, exo, opts })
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
            for l in self.loops.iter_mut().filter(|l| l.status().is_running()) {
                l.advance(pairs);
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

    pub fn warnings(&self) -> &[ConfigWarning] {
        &self.warnings
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
}
