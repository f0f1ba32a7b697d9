//! The world outside the paper's ideal one, as a run steps through it: the sensors' noise and
//! delay ([`crate::sensors`]), the actuators ([`crate::actuators`]), the ocean current
//! ([`crate::current`]) and per-coefficient model errors ([`crate::dispersion`]).
//!
//! A scenario with all of them off never comes here: its loops step exactly as the paper's
//! (bit for bit what they did before these existed). With any of them on, every loop of the
//! scenario runs the world path of [`ClosedLoop::eval_world`](super::closed_loop::ClosedLoop::eval_world):
//!
//! * [`WorldSource`] (one per scenario) draws the noise and the current once per control
//!   sample and holds them, for every loop alike (common random numbers);
//! * [`LoopWorld`] (one per loop) keeps what depends on the loop's own trajectory: the delayed
//!   measurements, the actuators' state and the held command.
//!
//! A control sample is `integrator.control_period` long, or one integration step when no
//! period is set (the control law is then still evaluated at every RK4 stage: only the noise
//! and the current are held over the step).

use crate::actuators::{Actuator, ObserverInput};
use crate::config::Scenario;
use crate::current::CurrentSource;
use crate::model::{Nominal, Rotation, V3};
use crate::sensors::{Offsets, SensorNoise};

/// What the world holds over one step, from its start `t_k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldStep {
    /// The measurement offsets (bias + drift + noise) of the sample the step is in.
    pub offsets: Option<Offsets>,
    /// The current's earth-frame velocity `[V_c cos β_c, V_c sin β_c, 0]` (m/s).
    pub current: Option<V3>,
    /// Whether a control sample starts at `t_k`.
    pub sample: bool,
}

/// Whether `s` leaves the paper's ideal world.
pub fn is_on(s: &Scenario) -> bool {
    !s.sensors.is_off() || !s.actuators.is_off() || !s.current.is_off() || !s.dispersion.is_off()
}

/// The control sample of `s`, in steps: the control period's, else one step.
pub fn sample_steps(s: &Scenario) -> u64 {
    s.integrator.control_every().unwrap_or(1)
}

/// The noise and current of a scenario, sampled for every loop alike.
#[derive(Clone, Debug)]
pub struct WorldSource {
    every: u64,
    noise: Option<SensorNoise>,
    current: Option<CurrentSource>,
    /// The world at the step the next chunk starts after.
    last: WorldStep,
    buf: Vec<WorldStep>,
}

impl WorldSource {
    /// `None` for a scenario in the ideal world.
    pub fn new(s: &Scenario) -> Option<Self> {
        if !is_on(s) {
            return None;
        }
        let every = sample_steps(s);
        let h = every as f64 * s.integrator.dt;
        let seed = crate::random::seed_bits(s.seed);
        let mut noise = (!s.sensors.is_off()).then(|| SensorNoise::new(&s.sensors, seed, h));
        let mut current = (!s.current.is_off()).then(|| CurrentSource::new(&s.current, seed, h));
        let last = WorldStep {
            offsets: noise.as_mut().map(|n| n.sample(true)),
            current: current.as_mut().map(|c| {
                let [x, y] = c.sample(true);
                V3::new(x, y, 0.0)
            }),
            sample: true,
        };
        Some(Self { every, noise, current, last, buf: Vec::new() })
    }

    /// The world at t = 0.
    pub fn first(&self) -> WorldStep {
        self.last
    }

    /// The world at the ends of steps `k..k + n`, i.e. at `t_{k+1} … t_{k+n}`, which must
    /// follow the last chunk (the samples are drawn in order). Only the steps where a sample
    /// starts carry anything ([`WorldChunk::walk`]): the others hold what the loops took at the
    /// sample before, so they are not stored (a copy of the world per step cost 7 % of a
    /// realistic run's instructions).
    pub fn chunk(&mut self, k: u64, n: u64) -> WorldChunk<'_> {
        self.buf.clear();
        let first = (k + 1).div_ceil(self.every) * self.every;
        let mut j = first;
        while j <= k + n {
            if let Some(noise) = &mut self.noise {
                self.last.offsets = Some(noise.sample(false));
            }
            if let Some(c) = &mut self.current {
                let [x, y] = c.sample(false);
                self.last.current = Some(V3::new(x, y, 0.0));
            }
            self.last.sample = true;
            self.buf.push(self.last);
            j += self.every;
        }
        WorldChunk { first: first - (k + 1), every: self.every, samples: &self.buf }
    }
}

/// A step's end where no sample starts: the loops hold what they took at the last sample.
pub const HELD: WorldStep = WorldStep { offsets: None, current: None, sample: false };

/// The world over a chunk of steps ([`WorldSource::chunk`]): the samples starting in it, the
/// first at the end of its step `first`, then every `every` steps.
#[derive(Clone, Copy, Debug)]
pub struct WorldChunk<'a> {
    first: u64,
    every: u64,
    samples: &'a [WorldStep],
}

impl<'a> WorldChunk<'a> {
    /// A walk over the chunk's steps in order, handing out each step end's world.
    pub fn walk(self) -> WorldWalk<'a> {
        WorldWalk { next: self.first, every: self.every, j: 0, samples: self.samples.iter() }
    }
}

/// See [`WorldChunk::walk`].
#[derive(Clone, Debug)]
pub struct WorldWalk<'a> {
    next: u64,
    every: u64,
    j: u64,
    samples: std::slice::Iter<'a, WorldStep>,
}

impl<'a> WorldWalk<'a> {
    /// The world at the end of the next step of the chunk.
    #[inline]
    pub fn step(&mut self) -> &'a WorldStep {
        let j = self.j;
        self.j += 1;
        if j != self.next {
            return &HELD;
        }
        self.next += self.every;
        self.samples.next().unwrap_or(&HELD)
    }
}

/// What the observers and controllers read in place of the true `η`, `υ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Meas {
    /// The true state (no sensor model).
    Exact,
    /// The true state at each stage plus held offsets.
    Offset(Offsets),
    /// A delayed sample with its offsets, held over the sample, with `J` at its heading and
    /// `Ĉ(υ)υ + D̂(υ)υ` at its velocity (constant over the sample, so computed once).
    Held { eta: V3, nu: V3, j: Rotation, cd: V3 },
}

/// The per-loop part of the world.
#[derive(Clone, Debug)]
pub struct LoopWorld {
    pub actuator: Option<Actuator>,
    pub observer_input: ObserverInput,
    /// `(η, υ)` at the last `delay + 1` samples, oldest first (sensors with a delay only).
    delayed: Option<(usize, std::collections::VecDeque<(V3, V3)>)>,
    /// Held over the current step.
    pub meas: Meas,
    pub current: Option<V3>,
    /// The command of the current sample (sampled control).
    pub cmd: V3,
}

impl LoopWorld {
    pub fn new(s: &Scenario) -> Self {
        let d = s.sensors.delay_samples();
        Self {
            actuator: (!s.actuators.is_off()).then(|| Actuator::new(&s.actuators, s.integrator.dt)),
            observer_input: s.actuators.observer_input,
            delayed: (d > 0).then(|| (d, std::collections::VecDeque::with_capacity(d + 1))),
            meas: Meas::Exact,
            current: None,
            cmd: V3::zeros(),
        }
    }

    /// Takes the world of a sample starting at `t_k` with the true state `(η, υ)` there;
    /// `nominal` is the model the blocks know. Between samples nothing it holds changes.
    #[inline]
    pub fn enter(&mut self, w: &WorldStep, eta: &V3, nu: &V3, nominal: &Nominal) {
        self.current = w.current;
        match &mut self.delayed {
            Some((d, buf)) => {
                if buf.len() == *d + 1 {
                    buf.pop_front();
                }
                buf.push_back((*eta, *nu));
                // Before `delay` samples exist, the oldest held is the initial state.
                let (e, n) = buf[0];
                let (e, n) = match &w.offsets {
                    Some(o) => (e + o.eta, n + o.nu),
                    None => (e, n),
                };
                let cd = nominal.coriolis(&n) + nominal.damping(&n);
                self.meas = Meas::Held { eta: e, nu: n, j: Rotation::new(e.z), cd };
            }
            None => self.meas = w.offsets.map_or(Meas::Exact, Meas::Offset),
        }
    }
}
