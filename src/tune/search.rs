//! One loop's search: argmin's particle swarm (SPSO 2011, Zambrano-Bigiarini et al. 2013),
//! driven as ask/tell so that a generation's runs can be evaluated anywhere, in parallel.
//!
//! argmin's solvers call the cost function themselves (`Solver::next_iter` calls
//! `bulk_cost` on the whole swarm). We step the solver by hand: [`Oracle`] answers `bulk_cost`
//! with the costs told for that generation, and when it has none it records the positions asked
//! and fails. So a generation is asked by running `next_iter` on a *copy* of the solver and its
//! state (the copy's random stream advances, the real one's does not) and told by running it on
//! the real ones with the costs: the solver computes exactly the same positions both times, which
//! is checked.
//!
//! Determinism: the random streams are Xoshiro256++ seeded from the spec's seed, one per loop
//! (jumped 2ℓ and 2ℓ+1 times for loop ℓ's initial swarm and its solver); particle updates are
//! plain IEEE arithmetic; nothing depends on threads or the order results arrive in. The swarm's
//! weights are set to SPSO's constants explicitly rather than computed with the platform's `ln`.

use super::evaluate::{RunEnd, RunOutcome};
use super::spec::TuneSpec;
use argmin::core::{CostFunction, Error, PopulationState, Problem, Solver, State, SyncAlias};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use argmin_math::ArgminRandom;
use rand_xoshiro::rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use std::sync::Mutex;

/// SPSO 2011's inertia `1/(2 ln 2)`.
const INERTIA: f64 = 0.721_347_520_444_481_7;
/// SPSO 2011's cognitive and social weights `1/2 + ln 2`.
const ACCELERATION: f64 = 1.193_147_180_559_945_3;

/// Ranking of infeasible points, far above any feasible objective: a tier per kind of failure
/// (worst last), graded inside the tier so the swarm is pulled towards feasibility.
const PENALTY: f64 = 1e15;

type Swarm = ParticleSwarm<Vec<f64>, f64, Xoshiro256PlusPlus>;
type SwarmState = PopulationState<Particle<Vec<f64>, f64>, f64>;

/// Answers `bulk_cost` with told costs, or records what was asked and fails.
struct Oracle {
    costs: Option<Vec<f64>>,
    asked: Mutex<Option<Vec<Vec<f64>>>>,
}

impl CostFunction for Oracle {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, _: &Vec<f64>) -> Result<f64, Error> {
        Err(Error::msg("the swarm evaluates whole generations"))
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, Error>
    where
        P: std::borrow::Borrow<Vec<f64>> + SyncAlias,
        f64: argmin::core::SendAlias,
        Self: SyncAlias,
    {
        *self.asked.lock().expect("not poisoned") = Some(params.iter().map(|p| p.borrow().clone()).collect());
        match &self.costs {
            Some(c) if c.len() == params.len() => Ok(c.clone()),
            _ => Err(Error::msg("costs needed")),
        }
    }
}

/// Whether a run meets every constraint: finished, and within `limit` when one is known.
pub(crate) fn feasible(o: &RunOutcome, limit: f64) -> bool {
    matches!(o.end, RunEnd::Finished) && o.objective.is_some() && o.energy.is_some_and(|e| e <= limit)
}

/// The cost the swarm ranks a run by: its objective when feasible, else a penalty.
pub(crate) fn rank(o: &RunOutcome, limit: f64, t_end: f64) -> f64 {
    let frac = |a: f64| if a.is_finite() && a > 0.0 { a / (1.0 + a) } else { 0.0 };
    match &o.end {
        _ if feasible(o, limit) => o.objective.expect("feasible runs have one"),
        // Over budget: graded by the energy extrapolated to the whole run.
        RunEnd::Finished | RunEnd::OverBudget { .. } => {
            let t = match o.end {
                RunEnd::OverBudget { t } => t,
                _ => t_end,
            };
            let e = o.energy.unwrap_or(f64::INFINITY) * (t_end / t.max(1e-300));
            PENALTY * (1.0 + frac(e / limit - 1.0))
        }
        RunEnd::Diverged { t, .. } => PENALTY * (2.0 + frac(t_end / t.max(1e-300) - 1.0)),
        RunEnd::Unstable { kappa1 } => PENALTY * (3.0 + frac(-kappa1)),
        RunEnd::StepLimit { .. } => PENALTY * 4.0,
        RunEnd::Invalid { .. } => PENALTY * 5.0,
    }
}

/// Where a loop's search stands.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(rename_all = "snake_case")]
pub enum SearchStop {
    /// Still searching.
    Running,
    /// Used all its evaluations.
    Evaluations,
    /// The swarm converged (every particle within the tolerance of the best).
    Converged,
    /// Stopped on request; the best so far is kept.
    Stopped,
}

enum Phase {
    /// The given gains must be run first.
    Given,
    /// The initial swarm (particle 0 at the given gains).
    Init {
        positions: Vec<Vec<f64>>,
        velocities: Vec<Vec<f64>>,
    },
    Iterate,
    Done,
}

/// A generation handed out, waiting for its results.
struct Pending {
    positions: Vec<Vec<f64>>,
    results: Vec<Option<RunOutcome>>,
}

/// One loop's search.
pub(crate) struct LoopSearch {
    lower: Vec<f64>,
    upper: Vec<f64>,
    swarm_size: usize,
    max_evaluations: u32,
    tolerance: f64,
    t_end: f64,
    phase: Phase,
    init_rng: Xoshiro256PlusPlus,
    solver: Swarm,
    state: Option<SwarmState>,
    pending: Option<Pending>,
    pub evaluations: u32,
    pub history: Vec<Option<f64>>,
    pub given: Option<RunOutcome>,
    /// The best feasible point: coordinates, its run, and the evaluation that found it (1-based).
    pub best: Option<(Vec<f64>, RunOutcome, u32)>,
    /// The lowest energy of any run that finished or was stopped over budget.
    pub min_energy: Option<f64>,
    pub stop: SearchStop,
}

fn stream(seed: u64, jumps: u64) -> Xoshiro256PlusPlus {
    let mut r = Xoshiro256PlusPlus::seed_from_u64(seed);
    for _ in 0..jumps {
        r.jump();
    }
    r
}

impl LoopSearch {
    /// Loop `index`'s search over the box `[lower, upper]`, with the spec's swarm size,
    /// evaluations, tolerance and seed; `t_end` grades runs that stop early.
    pub fn new(index: usize, lower: Vec<f64>, upper: Vec<f64>, spec: &TuneSpec, t_end: f64) -> Self {
        let (particles, seed) = (spec.particles, spec.seed);
        let d = lower.len();
        // SPSO 2006's swarm size 10 + ⌊2√D⌋.
        let swarm_size = particles.map_or(10 + (2.0 * (d as f64).sqrt()) as usize, |p| p as usize);
        let solver = ParticleSwarm::new((lower.clone(), upper.clone()), swarm_size)
            .with_rng_generator(stream(seed, 2 * index as u64 + 1))
            .with_inertia_factor(INERTIA)
            .and_then(|s| s.with_cognitive_factor(ACCELERATION))
            .and_then(|s| s.with_social_factor(ACCELERATION))
            .expect("the weights are positive");
        Self {
            lower,
            upper,
            swarm_size,
            max_evaluations: spec.evaluations,
            tolerance: spec.tolerance,
            t_end,
            phase: Phase::Given,
            init_rng: stream(seed, 2 * index as u64),
            solver,
            state: None,
            pending: None,
            evaluations: 0,
            history: Vec::new(),
            given: None,
            best: None,
            min_energy: None,
            stop: SearchStop::Running,
        }
    }

    pub fn is_done(&self) -> bool {
        matches!(self.phase, Phase::Done)
    }

    /// The next generation to evaluate, if one is due: `None` while one is out, when done, or
    /// (after the given run) while the energy limit is unknown. The first is the given gains.
    pub fn ask(&mut self, limit: Option<f64>) -> Option<Vec<Vec<f64>>> {
        if self.pending.is_some() {
            return None;
        }
        let d = self.lower.len();
        let remaining = (self.max_evaluations - self.evaluations) as usize;
        let (positions, evaluate) = match &self.phase {
            Phase::Done => return None,
            // Run; the swarm starts in set_limit, once the budget is known.
            Phase::Given if self.given.is_some() => return None,
            Phase::Given => (vec![vec![0.0; d]], 1),
            _ if limit.is_none() => return None,
            Phase::Init { positions, .. } => (positions[1..].to_vec(), remaining.min(positions.len() - 1)),
            Phase::Iterate => {
                let oracle = Oracle { costs: None, asked: Mutex::new(None) };
                let mut problem = Problem::new(oracle);
                let mut solver = self.solver.clone();
                let state = self.state.clone().expect("initialised");
                // Fails by design, after asking for the generation's positions.
                let _ = solver.next_iter(&mut problem, state);
                let oracle = problem.take_problem().expect("the problem is still there");
                let asked = oracle.asked.into_inner().expect("not poisoned").expect("the swarm asks for costs");
                let n = asked.len();
                (asked, remaining.min(n))
            }
        };
        let out = positions[..evaluate].to_vec();
        let results = vec![None; evaluate];
        // Past the evaluation budget the rest are not run: they rank +∞ when told.
        self.pending = Some(Pending { positions, results });
        Some(out)
    }

    /// Stores the result of candidate `i` of the generation out; true once all are in.
    pub fn tell(&mut self, i: usize, outcome: RunOutcome) -> bool {
        let p = self.pending.as_mut().expect("a generation is out");
        p.results[i] = Some(outcome);
        p.results.iter().all(Option::is_some)
    }

    fn record(&mut self, x: &[f64], o: &RunOutcome, limit: Option<f64>) {
        self.evaluations += 1;
        if matches!(o.end, RunEnd::Finished | RunEnd::OverBudget { .. }) {
            if let Some(e) = o.energy {
                self.min_energy = Some(self.min_energy.map_or(e, |m: f64| m.min(e)));
            }
        }
        let improves = |o: &RunOutcome, best: &Option<(Vec<f64>, RunOutcome, u32)>| {
            limit.is_some_and(|l| feasible(o, l))
                && best.as_ref().is_none_or(|b| o.objective.unwrap() < b.1.objective.unwrap())
        };
        if improves(o, &self.best) {
            self.best = Some((x.to_vec(), o.clone(), self.evaluations));
        }
        self.history.push(self.best.as_ref().and_then(|b| b.1.objective));
    }

    /// Re-ranks the given run once the limit is known (it ran before the budget was set).
    fn record_given(&mut self, limit: f64) {
        let o = self.given.clone().expect("the given run is in");
        let x = vec![0.0; self.lower.len()];
        self.record(&x, &o, Some(limit));
    }

    /// Takes in a complete generation (see [`tell`](Self::tell)) and moves the swarm on.
    /// `limit` is the energy limit, known for every generation after the given one (whose
    /// ranking waits for it: call [`set_limit`](Self::set_limit)).
    pub fn complete(&mut self, limit: Option<f64>) -> Result<(), String> {
        let p = self.pending.take().expect("a generation is out");
        let results: Vec<RunOutcome> = p.results.into_iter().map(|r| r.expect("complete")).collect();
        match std::mem::replace(&mut self.phase, Phase::Iterate) {
            Phase::Given => {
                self.given = Some(results.into_iter().next().expect("one run"));
                self.phase = Phase::Given;
                // Ranked in set_limit, once the budget is known.
            }
            Phase::Init { positions, velocities } => {
                let limit = limit.expect("asked with a limit");
                let given_cost = rank(self.given.as_ref().expect("given first"), limit, self.t_end);
                for (x, o) in positions[1..].iter().zip(&results) {
                    self.record(x, o, Some(limit));
                }
                let mut costs = vec![given_cost];
                costs.extend(results.iter().map(|o| rank(o, limit, self.t_end)));
                costs.resize(positions.len(), f64::INFINITY);
                let particles: Vec<_> = positions
                    .into_iter()
                    .zip(velocities)
                    .zip(costs)
                    .map(|((x, v), c)| Particle::new(x, c, v))
                    .collect();
                let state = SwarmState::new().population(particles);
                let mut problem = Problem::new(Oracle { costs: None, asked: Mutex::new(None) });
                let (state, _) = self.solver.init(&mut problem, state).map_err(|e| e.to_string())?;
                self.state = Some(state);
                self.finish_generation();
            }
            Phase::Iterate => {
                let limit = limit.expect("asked with a limit");
                for (x, o) in p.positions.iter().zip(&results) {
                    self.record(x, o, Some(limit));
                }
                let mut costs: Vec<f64> = results.iter().map(|o| rank(o, limit, self.t_end)).collect();
                costs.resize(p.positions.len(), f64::INFINITY);
                let mut problem = Problem::new(Oracle { costs: Some(costs), asked: Mutex::new(None) });
                let state = self.state.take().expect("initialised");
                let (state, _) = self.solver.next_iter(&mut problem, state).map_err(|e| e.to_string())?;
                let oracle = problem.take_problem().expect("the problem is still there");
                let asked = oracle.asked.into_inner().expect("not poisoned");
                if asked.as_deref() != Some(&p.positions[..]) {
                    return Err("the swarm asked for different positions when told: not deterministic".into());
                }
                self.state = Some(state);
                if self.converged() {
                    self.stop = SearchStop::Converged;
                    self.phase = Phase::Done;
                    return Ok(());
                }
                self.finish_generation();
            }
            Phase::Done => unreachable!("nothing is asked when done"),
        }
        Ok(())
    }

    /// Once the energy limit is known: ranks the given run and prepares the initial swarm.
    pub fn set_limit(&mut self, limit: f64) {
        if !matches!(self.phase, Phase::Given) || self.given.is_none() {
            return;
        }
        self.record_given(limit);
        let d = self.lower.len();
        let mut positions = vec![vec![0.0; d]];
        let mut velocities = Vec::new();
        for i in 0..self.swarm_size {
            if i > 0 {
                positions.push(if d == 0 {
                    vec![]
                } else {
                    Vec::rand_from_range(&self.lower, &self.upper, &mut self.init_rng)
                });
            }
            // SPSO 2011: each velocity component uniform in [lower − x, upper − x].
            let x = &positions[i];
            let lo: Vec<f64> = self.lower.iter().zip(x).map(|(l, x)| l - x).collect();
            let hi: Vec<f64> = self.upper.iter().zip(x).map(|(u, x)| u - x).collect();
            velocities.push(if d == 0 { vec![] } else { Vec::rand_from_range(&lo, &hi, &mut self.init_rng) });
        }
        self.phase = Phase::Init { positions, velocities };
        if d == 0 {
            // Nothing to search: the given gains are the answer.
            self.stop = SearchStop::Evaluations;
            self.phase = Phase::Done;
        } else {
            self.finish_generation();
        }
    }

    fn finish_generation(&mut self) {
        if self.evaluations >= self.max_evaluations {
            self.stop = SearchStop::Evaluations;
            self.phase = Phase::Done;
        }
    }

    fn converged(&self) -> bool {
        let Some(state) = &self.state else { return false };
        let (Some(best), Some(pop)) = (&state.individual, &state.population) else { return false };
        pop.iter().all(|p| p.position.iter().zip(&best.position).all(|(a, b)| (a - b).abs() <= self.tolerance))
    }

    /// Ends the search now; a generation out is dropped.
    pub fn stop(&mut self) {
        if !self.is_done() {
            self.pending = None;
            self.stop = SearchStop::Stopped;
            self.phase = Phase::Done;
        }
    }
}
