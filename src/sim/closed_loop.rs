//! One closed loop — plant, observer, controller — as a single ODE `x' = f(t, x)` over the
//! state vector `x = [η, υ, observer state, controller state]` (24 numbers; unused slots of a
//! simpler loop stay zero). The derivative is a pure function of the exogenous signals at `t`
//! and `x`, so any integrator stage can call it.

use crate::control::{Controller, StageCtx};
use crate::model::{Plant, Rotation, V3};
use crate::observer::Observer;
use crate::reference::RefSample;
use nalgebra::SVector;

/// Length of the closed-loop state.
pub const STATE_LEN: usize = 24;
/// The closed-loop state: `η` at 0..3, `υ` at 3..6, observer at 6..12, controller at 12..24.
pub type StateVec = SVector<f64, STATE_LEN>;

const ETA: usize = 0;
const NU: usize = 3;
const OBS: usize = 6;
const CTRL: usize = 12;

/// Signals that depend on time only: the reference and the external disturbance.
#[derive(Clone, Copy, Debug)]
pub struct Exo {
    pub reference: RefSample,
    pub tau_do: V3,
}

/// Everything worth recording at one evaluation.
#[derive(Clone, Copy, Debug)]
pub struct StageOut {
    /// Control applied to the plant (the held value under a sampled controller).
    pub tau: V3,
    /// Control the law computes from this state.
    pub tau_law: V3,
    /// True total disturbance `τ_d = (τ_do − μτ)/(1 + μ)` (eq 4).
    pub tau_d: V3,
    pub tau_d_hat: V3,
    pub signals: [V3; 4],
}

#[inline]
fn v3(x: &StateVec, at: usize) -> V3 {
    V3::new(x[at], x[at + 1], x[at + 2])
}

#[inline]
fn put(x: &mut StateVec, at: usize, v: &V3) {
    x[at] = v.x;
    x[at + 1] = v.y;
    x[at + 2] = v.z;
}

/// The controller's `k`-th state vector.
pub fn ctrl(x: &StateVec, k: usize) -> V3 {
    v3(x, CTRL + 3 * k)
}

pub fn eta(x: &StateVec) -> V3 {
    v3(x, ETA)
}
pub fn nu(x: &StateVec) -> V3 {
    v3(x, NU)
}

/// Name of state component `i` for divergence messages, e.g. `nu.r`, `observer.xi.u`.
pub fn component_name(i: usize, obs: [&str; 2], ctrl: [&str; 4]) -> String {
    const POSE: [&str; 3] = ["x", "y", "psi"];
    const BODY: [&str; 3] = ["u", "v", "r"];
    match i {
        0..=2 => format!("eta.{}", POSE[i]),
        3..=5 => format!("nu.{}", BODY[i - 3]),
        6..=11 => format!("observer.{}.{}", obs[(i - 6) / 3], BODY[i % 3]),
        _ => {
            let name = ctrl[(i - 12) / 3];
            let axes = if name == "int_eta_e" { POSE } else { BODY };
            format!("controller.{}.{}", name, axes[i % 3])
        }
    }
}

pub struct ClosedLoop<O, C> {
    pub plant: Plant,
    pub observer: O,
    pub controller: C,
}

impl<O: Observer, C: Controller> ClosedLoop<O, C> {
    /// The stage context at `x`, for tests of single blocks inside a loop.
    pub fn stage_ctx<'a>(&'a self, exo: &'a Exo, x: &StateVec) -> StageCtx<'a> {
        self.ctx(exo, x)
    }

    #[inline(always)]
    fn ctx<'a>(&'a self, exo: &'a Exo, x: &StateVec) -> StageCtx<'a> {
        let eta = v3(x, ETA);
        let nu = v3(x, NU);
        let n = &self.plant.nominal;
        StageCtx {
            eta,
            nu,
            j: Rotation::new(eta.z),
            cd: n.coriolis(&nu) + n.damping(&nu),
            reference: &exo.reference,
            nominal: n,
        }
    }

    pub fn initial_state(&self, eta0: &V3, nu0: &V3, exo0: &Exo) -> StateVec {
        let mut x = StateVec::zeros();
        put(&mut x, ETA, eta0);
        put(&mut x, NU, nu0);
        let c = self.ctx(exo0, &x);
        for (k, v) in self.observer.initial_state(nu0).iter().enumerate() {
            put(&mut x, OBS + 3 * k, v);
        }
        for (k, v) in self.controller.initial_state(&c).iter().enumerate() {
            put(&mut x, CTRL + 3 * k, v);
        }
        x
    }

    /// `x'` and the recorded signals. `held` is the sampled controller's output, if any.
    #[inline(always)]
    pub fn eval(&self, exo: &Exo, x: &StateVec, held: Option<&V3>) -> (StateVec, StageOut) {
        let mut dx = StateVec::zeros();
        let out = self.eval_into(exo, x, held, &mut dx);
        (dx, out)
    }

    /// `x'` alone, for the later RK4 stages.
    #[inline(always)]
    pub fn derivative(&self, exo: &Exo, x: &StateVec, held: Option<&V3>) -> StateVec {
        let mut dx = StateVec::zeros();
        self.eval_into(exo, x, held, &mut dx);
        dx
    }

    #[inline(always)]
    fn eval_into(&self, exo: &Exo, x: &StateVec, held: Option<&V3>, dx: &mut StateVec) -> StageOut {
        let c = self.ctx(exo, x);
        let obs = [v3(x, OBS), v3(x, OBS + 3)];
        let ctrl = [v3(x, CTRL), v3(x, CTRL + 3), v3(x, CTRL + 6), v3(x, CTRL + 9)];
        let tau_d_hat = self.observer.estimate(&obs, &c.nu);
        let out = self.controller.evaluate(&c, &ctrl, &tau_d_hat);
        let tau = held.copied().unwrap_or(out.tau);
        put(dx, ETA, &c.j.apply(&c.nu));
        put(dx, NU, &self.plant.nu_dot(&c.cd, &tau, &exo.tau_do));
        let dobs = self.observer.derivative(&obs, &c.nu, &c.cd, &tau);
        put(dx, OBS, &dobs[0]);
        put(dx, OBS + 3, &dobs[1]);
        for (k, v) in out.dx.iter().enumerate() {
            put(dx, CTRL + 3 * k, v);
        }
        StageOut {
            tau,
            tau_law: out.tau,
            tau_d: self.plant.total_disturbance(&tau, &exo.tau_do),
            tau_d_hat,
            signals: out.signals,
        }
    }
}
