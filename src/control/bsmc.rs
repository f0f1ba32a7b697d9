//! Traditional backstepping sliding-mode control, eq 31 (docs/model.md#section-4), the paper's comparator.
//!
//! ```text
//! υ_dbs = J⁻¹ (η̇_d − k1 η_e − k2 s1),   s3 = M̂ (υ − υ_dbs)
//! τ_bs  = Ĉυ + D̂υ + M̂ υ̇_dbs − k5 tanh(s3)   [− τ̂_d when an observer is attached]
//! ```
//!
//! No command filter: `υ̇_dbs` is differentiated analytically — the "explosion of terms" the
//! proposed design avoids. With `w = η̇_d − k1 η_e − k2 s1`,
//! `ẇ = η̈_d − k1 η̇_e − k2 (η̇_e + k1 η_e)`, `η̇_e = J υ − η̇_d` and `d(Jᵀ)/dt = r dJᵀ/dψ`:
//! `υ̇_dbs = r (dJᵀ/dψ) w + Jᵀ ẇ`. State: `[∫η_e]`, starting at 0.

use super::{tanh3, ControlOutput, Controller, CtrlState, StageCtx};
use crate::integrator::BlockRate;
use crate::model::V3;
use serde::{Deserialize, Serialize};

/// Gains of eq 31. Paper: `k1 = 0.1 I`, `k2 = 3 I` (shared with the proposed design), `k5 = 10 I`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct BsmcGains {
    /// Integral weight in `s1` (1/s), each ≥ 0. Paper: 0.1.
    pub k1: [f64; 3],
    /// Virtual-control gain (1/s), each ≥ 0. Paper: 3.
    pub k2: [f64; 3],
    /// Switching gain on `tanh(s3)` (N, N, N·m), each ≥ 0. Paper: 10.
    pub k5: [f64; 3],
    /// Subtract the observer's `τ̂_d` from `τ_bs` when the loop has an observer (the paper's
    /// comparator has none, so it makes no difference there). Default true.
    #[serde(default = "yes")]
    pub subtract_estimate: bool,
}

fn yes() -> bool {
    true
}

impl Default for BsmcGains {
    fn default() -> Self {
        Self { k1: [0.1; 3], k2: [3.0; 3], k5: [10.0; 3], subtract_estimate: true }
    }
}

#[derive(Clone, Debug)]
pub struct Bsmc {
    k1: V3,
    k2: V3,
    k5: V3,
    subtract_estimate: bool,
    m: V3,
}

impl Bsmc {
    pub fn new(g: &BsmcGains, nominal: &crate::model::Nominal) -> Self {
        Self {
            k1: V3::from(g.k1),
            k2: V3::from(g.k2),
            k5: V3::from(g.k5),
            subtract_estimate: g.subtract_estimate,
            m: nominal.m,
        }
    }

    /// `(η_e, s1, υ_dbs, υ̇_dbs)` given the integral state `z = ∫η_e`.
    #[inline]
    pub fn virtual_control(&self, c: &StageCtx, z: &V3) -> (V3, V3, V3, V3) {
        let r = c.reference;
        let eta_e = c.eta - r.eta;
        let s1 = eta_e + self.k1.component_mul(z);
        let w = r.eta_dot - self.k1.component_mul(&eta_e) - self.k2.component_mul(&s1);
        let nu_dbs = c.j.apply_t(&w);
        let eta_e_dot = c.j.apply(&c.nu) - r.eta_dot;
        let w_dot = r.eta_ddot
            - self.k1.component_mul(&eta_e_dot)
            - self.k2.component_mul(&(eta_e_dot + self.k1.component_mul(&eta_e)));
        let nu_dbs_dot = c.j.apply_t_dpsi(&w) * c.nu.z + c.j.apply_t(&w_dot);
        (eta_e, s1, nu_dbs, nu_dbs_dot)
    }
}

impl Controller for Bsmc {
    const DIM: usize = 3;
    fn initial_state(&self, _: &StageCtx) -> CtrlState {
        [V3::zeros(); 4]
    }

    #[inline]
    fn evaluate(&self, c: &StageCtx, x: &CtrlState, tau_d_hat: &V3) -> ControlOutput {
        let (eta_e, s1, nu_dbs, nu_dbs_dot) = self.virtual_control(c, &x[0]);
        let s3 = self.m.component_mul(&(c.nu - nu_dbs));
        let mut tau = c.cd + self.m.component_mul(&nu_dbs_dot) - self.k5.component_mul(&tanh3(&s3));
        if self.subtract_estimate {
            tau -= tau_d_hat;
        }
        ControlOutput {
            tau,
            dx: [eta_e, V3::zeros(), V3::zeros(), V3::zeros()],
            signals: [s1, s3, V3::zeros(), V3::zeros()],
        }
    }

    #[inline]
    fn derivative(&self, c: &StageCtx, _: &CtrlState) -> CtrlState {
        [c.eta - c.reference.eta, V3::zeros(), V3::zeros(), V3::zeros()]
    }

    fn state_names(&self) -> [&'static str; 4] {
        ["int_eta_e", "unused", "unused", "unused"]
    }

    fn signal_names(&self) -> &'static [[&'static str; 3]] {
        &[["s1_x", "s1_y", "s1_psi"], ["s3_u", "s3_v", "s3_r"]]
    }

    fn subtracts_estimate(&self) -> bool {
        self.subtract_estimate
    }

    fn rates(&self) -> Vec<BlockRate> {
        let mut v = Vec::new();
        for i in 0..3 {
            // Linearised: s3' = −k5 s3 − …, s1' = −k2 s1 − …
            v.push(BlockRate::real(format!("traditional BSMC s3 {} loop (k5)", crate::model::DOF[i]), -self.k5[i]));
            v.push(BlockRate::real(format!("traditional BSMC s1 {} loop (k2)", crate::model::DOF[i]), -self.k2[i]));
        }
        v
    }
}
