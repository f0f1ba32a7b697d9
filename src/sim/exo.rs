//! The exogenous signals — reference `η_d, η̇_d, η̈_d` (eq 28) and external disturbance
//! `τ_do` (eq 29) — on a run's time grid, computed once per time point for every loop.
//!
//! They depend on time only, so the loops of a scenario never need them evaluated more than
//! once per point: a [`Simulation`](super::simulation::Simulation) fills [`ExoChunk`]s of the
//! next steps' mid-step (`t_k + dt/2`, RK4's two middle stages) and end-of-step (`t_{k+1}`)
//! values and hands them to each loop. Sweeps go further: grid points that share the
//! reference, the disturbance's shape and the time grid share one [`ExoTable`] of the whole
//! run. The table holds the disturbance **unscaled**; the scale `a` multiplies it at use,
//! `a · Σ` exactly as [`DisturbanceSignal::at`] computes it, so a sweep over
//! `disturbance.scale` still gets the same bits as single runs. Times are `k·dt` and
//! `(k + 0.5)·dt`, never accumulated.

use crate::config::Scenario;
use crate::disturbance::DisturbanceSignal;
use crate::reference::{RefSample, Reference};
use crate::sim::closed_loop::Exo;

/// Mid-step and end-of-step signals of one step: `[exo(t_k + dt/2), exo(t_{k+1})]`.
pub type ExoPair = [Exo; 2];

/// Most grid samples a shared table holds (2 per step): 2·10⁵ steps, 38 MB.
pub const MAX_TABLE_SAMPLES: usize = 400_001;

/// What the signals depend on: the reference, the disturbance before scaling, the grid.
#[derive(Clone, Debug, PartialEq)]
struct Key {
    reference: Reference,
    disturbance: DisturbanceSignal,
    dt: f64,
    n_steps: u64,
}

impl Key {
    fn of(s: &Scenario) -> Self {
        Self {
            reference: s.reference.clone(),
            disturbance: DisturbanceSignal::new(&s.disturbance).unscaled(),
            dt: s.integrator.dt,
            n_steps: s.integrator.steps() as u64,
        }
    }
}

/// The signals of a whole run at `t_k` (index `2k`) and `t_k + dt/2` (index `2k + 1`), the
/// disturbance unscaled; shareable between runs (`Arc`) that [`fit`](Self::fits) it.
#[derive(Clone, Debug)]
pub struct ExoTable {
    key: Key,
    reference: Vec<RefSample>,
    tau_base: Vec<[f64; 3]>,
}

impl ExoTable {
    /// The table for `s`'s reference, disturbance shape and grid, or `None` when the run is
    /// longer than [`MAX_TABLE_SAMPLES`] allows.
    pub fn new(s: &Scenario) -> Option<Self> {
        let key = Key::of(s);
        let len = 2 * key.n_steps as usize + 1;
        if len > MAX_TABLE_SAMPLES {
            return None;
        }
        let (mut reference, mut tau_base) = (Vec::with_capacity(len), Vec::with_capacity(len));
        for i in 0..len as u64 {
            let t = if i % 2 == 0 { (i / 2) as f64 * key.dt } else { ((i / 2) as f64 + 0.5) * key.dt };
            reference.push(key.reference.sample(t));
            let b = key.disturbance.at(t);
            tau_base.push([b.x, b.y, b.z]);
        }
        Some(Self { key, reference, tau_base })
    }

    /// Whether `s` has this table's reference, disturbance shape (any scale) and grid.
    pub fn fits(&self, s: &Scenario) -> bool {
        self.key == Key::of(s)
    }

    fn get(&self, i: usize, scale: f64) -> Exo {
        let b = self.tau_base[i];
        Exo { reference: self.reference[i], tau_do: [scale * b[0], scale * b[1], scale * b[2]].into() }
    }
}

/// Where a simulation takes its signals from: a shared table, or computed chunk by chunk.
pub(crate) struct ExoSource {
    reference: Reference,
    disturbance: DisturbanceSignal,
    dt: f64,
    mid: bool,
    table: Option<std::sync::Arc<ExoTable>>,
    buf: Vec<ExoPair>,
}

/// Steps per chunk: 256 pairs are 48 KiB, within a core's L2 cache.
pub(crate) const CHUNK: u64 = 256;

impl ExoSource {
    pub fn new(s: &Scenario, table: Option<std::sync::Arc<ExoTable>>) -> Self {
        Self {
            reference: s.reference.clone(),
            disturbance: DisturbanceSignal::new(&s.disturbance),
            dt: s.integrator.dt,
            mid: s.integrator.method == crate::sim::integrator::Method::Rk4,
            table: table.filter(|t| t.fits(s)),
            buf: Vec::with_capacity(CHUNK as usize),
        }
    }

    pub fn at(&self, t: f64) -> Exo {
        Exo { reference: self.reference.sample(t), tau_do: self.disturbance.at(t) }
    }

    /// The pairs of steps `k..k + n` (`n ≤ CHUNK`); the mid-step half is only filled for RK4.
    pub fn chunk(&mut self, k: u64, n: u64) -> &[ExoPair] {
        self.buf.clear();
        let dt = self.dt;
        for j in k..k + n {
            let pair = match &self.table {
                Some(tab) => {
                    let s = self.disturbance.scale();
                    [tab.get(2 * j as usize + 1, s), tab.get(2 * j as usize + 2, s)]
                }
                None => {
                    let end = self.at((j + 1) as f64 * dt);
                    let mid = if self.mid { self.at((j as f64 + 0.5) * dt) } else { end };
                    [mid, end]
                }
            };
            self.buf.push(pair);
        }
        &self.buf
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::disturbance::Disturbance;
    use crate::reference::Line;
    use crate::{SimOptions, Simulation};
    use std::sync::Arc;

    fn run(s: &Scenario, table: Option<Arc<ExoTable>>) -> Simulation {
        let mut sim = Simulation::with_exo(s.clone(), SimOptions::default(), table).unwrap();
        sim.run();
        sim
    }

    #[test]
    fn a_shared_table_gives_the_same_bits_at_any_scale() {
        let mut base = Scenario::paper_case(1);
        base.integrator.t_end = 2.0;
        let table = Arc::new(ExoTable::new(&base).unwrap());
        for scale in [0.0, 1.0, 2.5, -3.0] {
            let mut s = base.clone();
            s.disturbance = Disturbance::paper(scale);
            assert!(table.fits(&s));
            let (a, b) = (run(&s, Some(table.clone())), run(&s, None));
            for (la, lb) in a.loops().iter().zip(b.loops()) {
                let bits = |v: Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(la.state()), bits(lb.state()), "scale {scale}, {}", la.id());
                assert_eq!(format!("{:?}", la.metrics()), format!("{:?}", lb.metrics()));
                let (ra, rb) = (la.recorder().unwrap(), lb.recorder().unwrap());
                assert_eq!(ra.channel("taud_u"), rb.channel("taud_u"));
            }
        }
    }

    #[test]
    fn a_table_fits_only_its_reference_shape_and_grid() {
        let mut base = Scenario::paper_case(2);
        base.integrator.t_end = 1.0;
        let table = ExoTable::new(&base).unwrap();
        let mut s = base.clone();
        s.integrator.dt = 2e-3;
        assert!(!table.fits(&s));
        let mut s = base.clone();
        s.reference = Reference::Line(Line { start: [0.0, 0.0], velocity: [0.1, 0.0], heading_offset: 0.0 });
        assert!(!table.fits(&s));
        let mut s = base.clone();
        s.disturbance = Disturbance::Zero {};
        assert!(!table.fits(&s));
        // A table for a run longer than MAX_TABLE_SAMPLES allows is not built at all.
        let mut s = base;
        s.integrator.t_end = 1000.0;
        assert!(ExoTable::new(&s).is_none());
    }
}
