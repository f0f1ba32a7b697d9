//! One closed loop — plant, observer, controller — as a single ODE `x' = f(t, x)` over the
//! state vector `x = [η, υ, observer state, controller state]`. Its length `N` is exactly what
//! the pairing needs (9 for the traditional controller alone, 24 for the proposed controller
//! with the FTDO), so the integrator does no work on padding. The derivative is a pure function
//! of the exogenous signals at `t` and `x`, so any integrator stage can call it.

use crate::control::{Controller, CtrlState, StageCtx};
use crate::model::{Plant, Rotation, V3};
use crate::observer::{ObsState, Observer};
use crate::reference::RefSample;
use crate::sim::world::Meas;
use nalgebra::SVector;

/// The closed-loop state: `η` at 0..3, `υ` at 3..6, then the observer's `O::DIM` numbers,
/// then the controller's `C::DIM`.
pub type StateVec<const N: usize> = SVector<f64, N>;

const ETA: usize = 0;
const NU: usize = 3;
const OBS: usize = 6;

/// Signals that depend on time only: the reference and the external disturbance.
#[derive(Clone, Copy, Debug)]
pub struct Exo {
    pub reference: RefSample,
    /// `τ_do / a`: the external disturbance (eq 29) without its scale `a`, which the loop
    /// applies ([`ClosedLoop::disturbance_scale`]), so that one sample serves every scale of a
    /// sweep (see [`super::exo`]).
    pub tau_do: V3,
}

/// Everything worth recording at one evaluation. The controller's signals are borrowed from
/// where its evaluation left them ([`ClosedLoop::eval_with`]).
#[derive(Clone, Copy, Debug)]
pub struct StageOut<'a> {
    /// Control applied to the plant (the held value under a sampled controller).
    pub tau: V3,
    /// Control the law computes from this state.
    pub tau_law: V3,
    /// True total disturbance `τ_d = (τ_do − μτ)/(1 + μ)` (eq 4).
    pub tau_d: V3,
    pub tau_d_hat: V3,
    pub signals: &'a [V3; 4],
}

/// How the `τ` of a world-path evaluation reaches the plant and the observer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    /// The `τ` the plant receives (the actuators' output).
    pub plant: V3,
    /// The `τ` the observer is given (applied or commanded, [`crate::actuators::ObserverInput`]).
    pub observer: V3,
    /// The `τ` commanded (the control law's, or the held sample's).
    pub cmd: V3,
}

/// What the world path records beside [`StageOut`].
#[derive(Clone, Copy, Debug)]
pub struct WorldOut {
    /// The `η`, `υ` the blocks read.
    pub eta_m: V3,
    pub nu_m: V3,
    pub drive: Drive,
}

/// The world's inputs to one step's evaluations (held over the step).
#[derive(Clone, Copy, Debug)]
pub struct WorldIn<'a> {
    pub meas: &'a Meas,
    /// Earth-frame current velocity (m/s).
    pub current: Option<&'a V3>,
}

#[inline(always)]
fn v3<const N: usize>(x: &StateVec<N>, at: usize) -> V3 {
    V3::new(x[at], x[at + 1], x[at + 2])
}

#[inline(always)]
fn put<const N: usize>(x: &mut StateVec<N>, at: usize, v: &V3) {
    x[at] = v.x;
    x[at + 1] = v.y;
    x[at + 2] = v.z;
}

pub fn eta<const N: usize>(x: &StateVec<N>) -> V3 {
    v3(x, ETA)
}

pub fn nu<const N: usize>(x: &StateVec<N>) -> V3 {
    v3(x, NU)
}

pub struct ClosedLoop<O, C, const N: usize> {
    pub plant: Plant,
    pub observer: O,
    pub controller: C,
    /// The disturbance's scale `a` (eq 29; 1 for a disturbance without one): `τ_do` is
    /// `a · exo.tau_do`, the product [`crate::disturbance::DisturbanceSignal::at`] forms.
    pub disturbance_scale: f64,
    /// The earth-frame push over the current step ([`crate::push`]), added to `τ_do` as `J(ψ)ᵀ F`.
    pub push: Option<V3>,
}

impl<O: Observer, C: Controller, const N: usize> ClosedLoop<O, C, N> {
    const CTRL: usize = OBS + O::DIM;
    const LEN_MATCHES: () = assert!(N == 6 + O::DIM + C::DIM, "state length must be 6 + observer + controller");

    pub fn new(plant: Plant, observer: O, controller: C) -> Self {
        #[allow(clippy::let_unit_value)]
        let () = Self::LEN_MATCHES;
        Self { plant, observer, controller, disturbance_scale: 1.0, push: None }
    }

    /// Name of state component `i` for divergence messages, e.g. `nu.r`, `observer.xi.u`.
    pub fn component_name(&self, i: usize) -> String {
        const POSE: [&str; 3] = ["x", "y", "psi"];
        const BODY: [&str; 3] = ["u", "v", "r"];
        if i < 3 {
            format!("eta.{}", POSE[i])
        } else if i < OBS {
            format!("nu.{}", BODY[i - 3])
        } else if i < Self::CTRL {
            format!("observer.{}.{}", self.observer.state_names()[(i - OBS) / 3], BODY[(i - OBS) % 3])
        } else {
            let name = self.controller.state_names()[(i - Self::CTRL) / 3];
            let axes = if name == "int_eta_e" { POSE } else { BODY };
            format!("controller.{}.{}", name, axes[(i - Self::CTRL) % 3])
        }
    }

    /// The controller's `k`-th state vector.
    pub fn ctrl(&self, x: &StateVec<N>, k: usize) -> V3 {
        v3(x, Self::CTRL + 3 * k)
    }

    /// The stage context at `x`, for tests of single blocks inside a loop.
    pub fn stage_ctx<'a>(&'a self, exo: &'a Exo, x: &StateVec<N>) -> StageCtx<'a> {
        self.ctx(exo, x)
    }

    #[inline(always)]
    fn ctx<'a>(&'a self, exo: &'a Exo, x: &StateVec<N>) -> StageCtx<'a> {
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

    /// The observer's and the controller's blocks of `x`. The entries past a block's `DIM` are
    /// NaN: never read (a block that did would show at once), and, not being zero, filled by
    /// plain stores, where zeros became a `memory.fill` per evaluation in wasm, a call into
    /// V8's `memset` (1.4 % of a map point's instructions in Node).
    #[inline(always)]
    fn blocks(x: &StateVec<N>) -> ([V3; 2], [V3; 4]) {
        const UNUSED: V3 = V3::new(f64::NAN, f64::NAN, f64::NAN);
        let mut obs = [UNUSED; 2];
        for (k, v) in obs.iter_mut().enumerate().take(O::DIM / 3) {
            *v = v3(x, OBS + 3 * k);
        }
        let mut ctrl = [UNUSED; 4];
        for (k, v) in ctrl.iter_mut().enumerate().take(C::DIM / 3) {
            *v = v3(x, Self::CTRL + 3 * k);
        }
        (obs, ctrl)
    }

    pub fn initial_state(&self, eta0: &V3, nu0: &V3, exo0: &Exo) -> StateVec<N> {
        let mut x = StateVec::<N>::zeros();
        put(&mut x, ETA, eta0);
        put(&mut x, NU, nu0);
        let c = self.ctx(exo0, &x);
        for (k, v) in self.observer.initial_state(nu0).iter().enumerate().take(O::DIM / 3) {
            put(&mut x, OBS + 3 * k, v);
        }
        for (k, v) in self.controller.initial_state(&c).iter().enumerate().take(C::DIM / 3) {
            put(&mut x, Self::CTRL + 3 * k, v);
        }
        x
    }

    /// `x'` alone, for the later RK4 stages. With `held` (a sampled control's `τ`), the law's
    /// `τ` is not formed: only what the controller's states need ([`Controller::derivative`]).
    #[inline(always)]
    pub fn derivative(&self, exo: &Exo, x: &StateVec<N>, held: Option<&V3>) -> StateVec<N> {
        let mut dx = StateVec::<N>::zeros();
        match held {
            Some(tau) => {
                let c = self.ctx(exo, x);
                let (obs, ctrl) = Self::blocks(x);
                put(&mut dx, ETA, &c.j.apply(&c.nu));
                let mut tau_do = exo.tau_do * self.disturbance_scale;
                if let Some(f) = &self.push {
                    tau_do += c.j.apply_t(f);
                }
                put(&mut dx, NU, &self.plant.nu_dot(&c.cd, tau, &tau_do));
                self.put_blocks(&mut dx, &obs, &c.nu, &c.cd, tau, &self.controller.derivative(&c, &ctrl));
            }
            None => self.eval_with(exo, x, None, &mut dx, |_| ()),
        }
        dx
    }

    /// The observer's derivative (fed `tau`) and the controller's `ctrl_dx` into `dx`.
    #[inline(always)]
    fn put_blocks(&self, dx: &mut StateVec<N>, obs: &ObsState, nu: &V3, cd: &V3, tau: &V3, ctrl_dx: &CtrlState) {
        let dobs = self.observer.derivative(obs, nu, cd, tau);
        for (k, v) in dobs.iter().enumerate().take(O::DIM / 3) {
            put(dx, OBS + 3 * k, v);
        }
        for (k, v) in ctrl_dx.iter().enumerate().take(C::DIM / 3) {
            put(dx, Self::CTRL + 3 * k, v);
        }
    }

    /// Writes `x'` into `dx` (every component) and hands `then` what is recorded. A callback
    /// and not a return value, so that the controller's signals are read where its evaluation
    /// left them: returning them moved 96 bytes per step, in wasm a `memory.copy`, a call into
    /// V8's `memmove` (1.7 % of a map point's instructions in Node).
    #[inline(always)]
    pub fn eval_with<R>(
        &self,
        exo: &Exo,
        x: &StateVec<N>,
        held: Option<&V3>,
        dx: &mut StateVec<N>,
        then: impl FnOnce(&StageOut) -> R,
    ) -> R {
        let c = self.ctx(exo, x);
        let (obs, ctrl) = Self::blocks(x);
        let tau_d_hat = self.observer.estimate(&obs, &c.nu);
        let out = self.controller.evaluate(&c, &ctrl, &tau_d_hat);
        let tau = held.copied().unwrap_or(out.tau);
        put(dx, ETA, &c.j.apply(&c.nu));
        let mut tau_do = exo.tau_do * self.disturbance_scale;
        if let Some(f) = &self.push {
            tau_do += c.j.apply_t(f);
        }
        put(dx, NU, &self.plant.nu_dot(&c.cd, &tau, &tau_do));
        let dobs = self.observer.derivative(&obs, &c.nu, &c.cd, &tau);
        for (k, v) in dobs.iter().enumerate().take(O::DIM / 3) {
            put(dx, OBS + 3 * k, v);
        }
        for (k, v) in out.dx.iter().enumerate().take(C::DIM / 3) {
            put(dx, Self::CTRL + 3 * k, v);
        }
        then(&StageOut {
            tau,
            tau_law: out.tau,
            tau_d: self.plant.total_disturbance(&tau, &tau_do),
            tau_d_hat,
            signals: &out.signals,
        })
    }

    /// `x'` alone on the world path, for the later RK4 stages.
    #[inline(always)]
    pub fn derivative_world(
        &self,
        exo: &Exo,
        x: &StateVec<N>,
        w: WorldIn,
        drive: impl FnOnce(&V3) -> Drive,
    ) -> StateVec<N> {
        let mut dx = StateVec::<N>::zeros();
        self.eval_world(exo, x, w, &mut dx, drive, |_, _| ());
        dx
    }

    /// [`ClosedLoop::eval_with`] in the world outside the paper's ([`crate::sim::world`]): the
    /// blocks read the measured `η`, `υ` of `w.meas`, the plant the true ones in the current of
    /// `w.current` with its dispersed coefficients, and `drive` turns the law's `τ` into what
    /// the plant and the observer receive. With an exact measurement, no current, no
    /// dispersion and `drive` passing the law's `τ` through, every number is the one
    /// [`ClosedLoop::eval_with`] computes.
    #[inline(always)]
    pub fn eval_world<R>(
        &self,
        exo: &Exo,
        x: &StateVec<N>,
        w: WorldIn,
        dx: &mut StateVec<N>,
        drive: impl FnOnce(&V3) -> Drive,
        then: impl FnOnce(&StageOut, &WorldOut) -> R,
    ) -> R {
        let (c, truth) = self.world_ctx(exo, x, &w);
        let (obs, ctrl) = Self::blocks(x);
        let tau_d_hat = self.observer.estimate(&obs, &c.nu);
        let out = self.controller.evaluate(&c, &ctrl, &tau_d_hat);
        let d = drive(&out.tau);
        let (nu_dot, cd_true, tau_do) = self.world_plant(exo, &truth, &c, w.current, &d, dx);
        self.put_blocks(dx, &obs, &c.nu, &c.cd, &d.observer, &out.dx);
        // The disturbance that closes the nominal model with the observer's τ at the true υ:
        // in still water with the nominal coefficients, eq 4's closed form.
        let tau_d = if w.current.is_none() && self.plant.true_model.is_none() {
            if d.observer == d.plant {
                self.plant.total_disturbance(&d.plant, &tau_do)
            } else {
                (d.plant + tau_do) / (1.0 + self.plant.mu) - d.observer
            }
        } else {
            c.nominal.m.component_mul(&nu_dot) + cd_true - d.observer
        };
        then(
            &StageOut { tau: d.plant, tau_law: out.tau, tau_d, tau_d_hat, signals: &out.signals },
            &WorldOut { eta_m: c.eta, nu_m: c.nu, drive: d },
        )
    }

    /// `x'` on the world path at a stage whose drive `d` is held (sampled control, or an
    /// actuator's state held over the step): the law's `τ` is not formed.
    #[inline(always)]
    pub fn derivative_world_held(&self, exo: &Exo, x: &StateVec<N>, w: WorldIn, d: &Drive) -> StateVec<N> {
        let mut dx = StateVec::<N>::zeros();
        let (c, truth) = self.world_ctx(exo, x, &w);
        let (obs, ctrl) = Self::blocks(x);
        self.world_plant(exo, &truth, &c, w.current, d, &mut dx);
        self.put_blocks(&mut dx, &obs, &c.nu, &c.cd, &d.observer, &self.controller.derivative(&c, &ctrl));
        dx
    }

    /// The blocks' stage context on the world path (at the measured `η`, `υ` of `w.meas`),
    /// and the true state the plant moves with.
    #[inline(always)]
    fn world_ctx<'a>(&'a self, exo: &'a Exo, x: &StateVec<N>, w: &WorldIn) -> (StageCtx<'a>, Truth) {
        let eta = v3(x, ETA);
        let nu = v3(x, NU);
        let j = Rotation::new(eta.z);
        let n = &self.plant.nominal;
        let exact = matches!(w.meas, Meas::Exact);
        let (eta_m, nu_m, j_m, cd_m) = match w.meas {
            Meas::Exact => (eta, nu, j, n.coriolis(&nu) + n.damping(&nu)),
            Meas::Offset(o) => {
                let (s, c) = o.psi_sc;
                // J(ψ + δψ) by the angle-addition formulas: no second sincos per stage.
                let jm = Rotation { sin: j.sin * c + j.cos * s, cos: j.cos * c - j.sin * s };
                let num = nu + o.nu;
                (eta + o.eta, num, jm, n.coriolis(&num) + n.damping(&num))
            }
            Meas::Held { eta, nu, j, cd } => (*eta, *nu, *j, *cd),
        };
        let c = StageCtx { eta: eta_m, nu: nu_m, j: j_m, cd: cd_m, reference: &exo.reference, nominal: n };
        (c, Truth { nu, j, exact })
    }

    /// `τ_do` of the step (scaled, with any push, in the body frame at the true heading `j`).
    #[inline(always)]
    fn tau_do(&self, exo: &Exo, j: &Rotation) -> V3 {
        let mut tau_do = exo.tau_do * self.disturbance_scale;
        if let Some(f) = &self.push {
            tau_do += j.apply_t(f);
        }
        tau_do
    }

    /// The plant's `η'` and `υ'` into `dx` on the world path, driven by `d.plant`; returns
    /// `υ'`, the nominal `Ĉ(υ)υ + D̂(υ)υ` at the true `υ`, and `τ_do`.
    #[inline(always)]
    fn world_plant(
        &self,
        exo: &Exo,
        t: &Truth,
        c: &StageCtx,
        current: Option<&V3>,
        d: &Drive,
        dx: &mut StateVec<N>,
    ) -> (V3, V3, V3) {
        put(dx, ETA, &t.j.apply(&t.nu));
        let tau_do = self.tau_do(exo, &t.j);
        let n = c.nominal;
        let cd_true = if t.exact { c.cd } else { n.coriolis(&t.nu) + n.damping(&t.nu) };
        let nu_dot = self.plant.nu_dot_world(&t.nu, &t.j, current, &d.plant, &tau_do, Some(&cd_true));
        put(dx, NU, &nu_dot);
        (nu_dot, cd_true, tau_do)
    }
}

/// The true state a world-path stage moves the plant with: `υ`, `J(ψ)`, and whether the
/// blocks read it exactly.
#[derive(Clone, Copy)]
struct Truth {
    nu: V3,
    j: Rotation,
    exact: bool,
}

// Here rather than beside eq 31 in control/bsmc.rs: it integrates the closed loop, which sits
// above the blocks.
#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Bsmc, BsmcGains};
    use crate::disturbance::{Disturbance, DisturbanceSignal};
    use crate::integrator::{rk4, Stage};
    use crate::model::{Nominal, VehicleParams};
    use crate::observer::NoObserver;
    use crate::reference::Reference;

    #[test]
    fn analytic_derivative_of_virtual_control_matches_finite_difference() {
        // Along a closed-loop trajectory of eq 31 (paper case 1), the central difference of
        // υ_dbs over ±h must equal the analytic υ̇_dbs up to the difference's truncation error
        // h²/6·|υ'''| and RK4's state error, far smaller. In the initial transient |υ'''|
        // reaches ~1e2 (rates up to k5 = 10 1/s on O(1) errors), so truncation reaches ~2e-7 at
        // h = 1e-4. A missing term (e.g. r·dJᵀ/dψ·w, of size ~0.25·|w|) would be off by > 1e-2.
        let nominal = Nominal::new(&VehicleParams::default());
        let sys: ClosedLoop<_, _, 9> =
            ClosedLoop::new(Plant::new(nominal.clone(), 0.1), NoObserver, Bsmc::new(&BsmcGains::default(), &nominal));
        let reference = Reference::paper();
        let dist = DisturbanceSignal::new(&Disturbance::paper(1.0));
        let exo = |t: f64| Exo { reference: reference.sample(t), tau_do: dist.at(t) };
        let virt = |x: &StateVec<9>, t: f64| {
            let e = exo(t);
            let c = sys.stage_ctx(&e, x);
            let (_, _, v, v_dot) = sys.controller.virtual_control(&c, &sys.ctrl(x, 0));
            (v, v_dot)
        };
        let h = 1e-4;
        let mut x = sys.initial_state(&V3::new(1.8, 0.2, 0.0), &V3::zeros(), &exo(0.0));
        let mut v_prev: Option<V3> = None;
        let (mut worst, mut scale, mut checked) = (0.0_f64, 0.0_f64, 0);
        for k in 0..60_000u64 {
            let t = k as f64 * h;
            let (v, v_dot) = virt(&x, t);
            let k1 = sys.derivative(&exo(t), &x, None);
            let (mid, end) = (exo((k as f64 + 0.5) * h), exo((k + 1) as f64 * h));
            let x1 = rk4(&x, &k1, h, |st, xs| sys.derivative(if st == Stage::Mid { &mid } else { &end }, xs, None));
            if let (Some(v_minus), 0) = (v_prev, k % 500) {
                let v_plus = virt(&x1, t + h).0;
                let fd = (v_plus - v_minus) / (2.0 * h);
                worst = worst.max((fd - v_dot).amax());
                scale = scale.max(v_dot.amax());
                checked += 1;
            }
            v_prev = Some(v);
            x = x1;
        }
        assert!(checked > 100);
        assert!(scale > 0.01, "the test must exercise a moving virtual control");
        assert!(worst < 1e-6, "|FD − analytic| = {worst}");
    }

    /// A sampled control's later RK4 stages skip the law's `τ` (`derivative` with `held`): the
    /// derivative must be, bit for bit, what the full evaluation with the held `τ` gives, for
    /// both controllers (and both readings of eq 20), along a trajectory whose errors go from
    /// the initial offset to the steady state (so `tanh`'s every branch and eq 20's switch are
    /// crossed).
    #[test]
    fn held_stages_skip_the_law_and_give_the_same_bits() {
        use crate::control::{CfBsmc, CfBsmcGains, Compensation};
        use crate::observer::{Ftdo, FtdoGains};
        fn check<O: Observer, C: Controller, const N: usize>(sys: &ClosedLoop<O, C, N>) {
            let reference = Reference::paper();
            let dist = DisturbanceSignal::new(&Disturbance::paper(1.0));
            let exo = |t: f64| Exo { reference: reference.sample(t), tau_do: dist.at(t) };
            let h = 1e-3;
            let mut x = sys.initial_state(&V3::new(1.8, 0.2, 0.3), &V3::zeros(), &exo(0.0));
            let mut held = V3::zeros();
            for k in 0..20_000u64 {
                let t = k as f64 * h;
                let e = exo(t);
                let mut full = StateVec::<N>::zeros();
                let law = sys.eval_with(&e, &x, None, &mut full, |o| o.tau_law);
                if k % 10 == 0 {
                    held = law;
                }
                let mut want = StateVec::<N>::zeros();
                sys.eval_with(&e, &x, Some(&held), &mut want, |_| ());
                let got = sys.derivative(&e, &x, Some(&held));
                let bits = |v: &StateVec<N>| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "step {k}");
                x = rk4(&x, &want, h, |st, xs| {
                    sys.derivative(&exo(t + if st == Stage::Mid { h / 2.0 } else { h }), xs, Some(&held))
                });
            }
        }
        let nominal = Nominal::new(&VehicleParams::default());
        let plant = || Plant::new(nominal.clone(), 0.1);
        let ftdo = || Ftdo::new(&FtdoGains::default(), &nominal);
        for compensation in [Compensation::Literal, Compensation::Active] {
            let g = CfBsmcGains { compensation, ..CfBsmcGains::default() };
            let sys: ClosedLoop<_, _, 24> = ClosedLoop::new(plant(), ftdo(), CfBsmc::new(&g, &nominal));
            check(&sys);
        }
        let sys: ClosedLoop<_, _, 15> = ClosedLoop::new(plant(), ftdo(), Bsmc::new(&BsmcGains::default(), &nominal));
        check(&sys);
    }
}
