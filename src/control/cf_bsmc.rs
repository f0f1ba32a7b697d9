//! The paper's command-filtered backstepping sliding-mode controller, eq 14–24 (docs/model.md#section-3).
//!
//! ```text
//! η_e = η − η_d,   s1 = η_e + k1 ∫η_e dt                                   (14–15)
//! υ_d = J⁻¹ (η̇_d − k1 η_e − k2 s1 + ρ1 φ)                                 (19)
//! υ_df'' = −2λωn υ_df' − ωn² (υ_df − υ_d)                                  (16)
//! e_f = υ_df − υ_d,  υ_e = υ − υ_df,  s2 = M̂ υ_e
//! φ' = −ρ2 φ − φ/‖φ‖² (|s1ᵀ J e_f| + ½ e_fᵀ e_f) + e_f   if ‖φ‖ ≥ δ          (20)
//! τ  = Ĉυ + D̂υ − τ̂_d + M̂ υ_df' − M̂⁻ᵀ Jᵀ s1 − k3 s2 − k4 tanh(s2)           (24)
//! ```
//!
//! `φ` is the filter-compensation state. Below `‖φ‖ < δ` eq 20 sets `φ' = 0`, so from
//! `φ(0) = 0` compensation never starts and `ρ1 φ` vanishes from eq 19 (docs/model.md#reading-7-4): that literal
//! reading is the default ([`Compensation::Literal`]); [`Compensation::Active`] replaces the
//! inner branch by `φ' = −ρ2 φ + e_f` so the compensator can leave zero.
//!
//! State: `[∫η_e, υ_df, υ_df', φ]`, initially `[0, υ_d(0), 0, 0]` (docs/model.md#reading-7-5).

use super::{tanh3, CommandFilter, ControlOutput, Controller, CtrlState, StageCtx};
use crate::integrator::BlockRate;
use crate::model::V3;
use serde::{Deserialize, Serialize};

/// The two readings of eq 20 below `‖φ‖ < δ` (docs/model.md#reading-7-4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(rename_all = "snake_case")]
pub enum Compensation {
    /// `φ' = 0` while `‖φ‖ < δ`, as printed: from `φ(0) = 0` the compensator stays at 0.
    #[default]
    Literal,
    /// `φ' = −ρ2 φ + e_f` while `‖φ‖ < δ`, so compensation acts.
    Active,
}

/// Gains of the proposed controller. Paper (section 3, both cases): `k1 = 0.1 I`,
/// `k2 = k3 = k4 = 3 I`, `ρ1 = 0.005 I`, `ρ2 = 2 I`, `δ = 0.01`, `λ = 0.95`, `ωn = 15 rad/s`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct CfBsmcGains {
    /// Integral weight in `s1` (1/s), each ≥ 0. Paper: 0.1.
    pub k1: [f64; 3],
    /// Virtual-control gain (1/s), each ≥ 0; eq 26 needs > 1. Paper: 3.
    pub k2: [f64; 3],
    /// Linear sliding gain on `s2` (1/s), each ≥ 0; eq 26 needs > 1. Paper: 3.
    pub k3: [f64; 3],
    /// Switching gain on `tanh(s2)` (N, N, N·m), each ≥ 0. Paper: 3.
    pub k4: [f64; 3],
    /// Compensation weight in eq 19 (1/s), each ≥ 0. Paper: 0.005.
    pub rho1: [f64; 3],
    /// Compensation decay in eq 20 (1/s), each ≥ 0. Paper: 2.
    pub rho2: [f64; 3],
    /// Dead zone `δ` of eq 20 (m/s), > 0. Paper: 0.01.
    pub delta: f64,
    /// Filter damping `λ` of eq 16, in (0, 1). Paper: 0.95.
    pub lambda: f64,
    /// Filter natural frequency `ωn` of eq 16 (rad/s), > 0. Paper: 15.
    pub omega_n: f64,
    /// Reading of eq 20 below `δ` (docs/model.md#reading-7-4). Default `literal`.
    #[serde(default)]
    pub compensation: Compensation,
}

impl Default for CfBsmcGains {
    fn default() -> Self {
        Self {
            k1: [0.1; 3],
            k2: [3.0; 3],
            k3: [3.0; 3],
            k4: [3.0; 3],
            rho1: [0.005; 3],
            rho2: [2.0; 3],
            delta: 0.01,
            lambda: 0.95,
            omega_n: 15.0,
            compensation: Compensation::Literal,
        }
    }
}

/// Eq 26's sufficient conditions for the chosen gains: each term must be > 0; `κ1` is their
/// minimum, the rate in `V4(t) ≤ V4(0) e^{−2κ1 t} + κ2/(2κ1)` (eq 27).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
pub struct StabilityConditions {
    /// `λmin(k2) − 1`.
    pub k2_term: f64,
    /// `λmin(ρ2 − ¼ ρ1ᵀρ1 − ½ I)`.
    pub rho_term: f64,
    /// `λmin(k3) − 1`.
    pub k3_term: f64,
    /// `κ1 = min` of the three.
    pub kappa1: f64,
    /// `κ1 > 0`.
    pub holds: bool,
}

impl StabilityConditions {
    pub fn of(g: &CfBsmcGains) -> Self {
        let min = |v: [f64; 3]| v.into_iter().fold(f64::INFINITY, f64::min);
        // Diagonal gains: the eigenvalues are the diagonal entries.
        let rho = [0, 1, 2].map(|i| g.rho2[i] - 0.25 * g.rho1[i] * g.rho1[i] - 0.5);
        let k2_term = min(g.k2) - 1.0;
        let rho_term = min(rho);
        let k3_term = min(g.k3) - 1.0;
        let kappa1 = k2_term.min(rho_term).min(k3_term);
        Self { k2_term, rho_term, k3_term, kappa1, holds: kappa1 > 0.0 }
    }
}

#[derive(Clone, Debug)]
pub struct CfBsmc {
    gains: CfBsmcGains,
    k1: V3,
    k2: V3,
    k3: V3,
    k4: V3,
    rho1: V3,
    rho2: V3,
    filter: CommandFilter,
    m: V3,
    m_inv: V3,
}

impl CfBsmc {
    pub fn new(g: &CfBsmcGains, nominal: &crate::model::Nominal) -> Self {
        Self {
            gains: g.clone(),
            k1: V3::from(g.k1),
            k2: V3::from(g.k2),
            k3: V3::from(g.k3),
            k4: V3::from(g.k4),
            rho1: V3::from(g.rho1),
            rho2: V3::from(g.rho2),
            filter: CommandFilter { lambda: g.lambda, omega_n: g.omega_n },
            m: nominal.m,
            m_inv: nominal.m_inv,
        }
    }

    /// The state derivative `[η_e, υ_df', υ_df'', φ']` (eq 14–20), with `s1` and `e_f`.
    #[inline(always)]
    fn states(&self, c: &StageCtx, x: &CtrlState) -> (CtrlState, V3, V3) {
        let [z, nu_df, nu_df_dot, phi] = *x;
        let (eta_e, s1, nu_d) = self.virtual_control(c, &z, &phi);
        let nu_df_ddot = self.filter.accel(&nu_df, &nu_df_dot, &nu_d);
        let e_f = nu_df - nu_d;
        let phi_dot = self.compensation_rate(c, &phi, &s1, &e_f);
        ([eta_e, nu_df_dot, nu_df_ddot, phi_dot], s1, e_f)
    }

    /// `(η_e, s1, υ_d)` of eq 14–19.
    #[inline]
    fn virtual_control(&self, c: &StageCtx, z: &V3, phi: &V3) -> (V3, V3, V3) {
        let eta_e = c.eta - c.reference.eta;
        let s1 = eta_e + self.k1.component_mul(z);
        let w = c.reference.eta_dot - self.k1.component_mul(&eta_e) - self.k2.component_mul(&s1)
            + self.rho1.component_mul(phi);
        (eta_e, s1, c.j.apply_t(&w))
    }

    /// `φ'` of eq 20 under the chosen reading.
    #[inline]
    fn compensation_rate(&self, c: &StageCtx, phi: &V3, s1: &V3, e_f: &V3) -> V3 {
        let n2 = phi.norm_squared();
        if n2.sqrt() >= self.gains.delta {
            let push = (s1.dot(&c.j.apply(e_f))).abs() + 0.5 * e_f.norm_squared();
            -self.rho2.component_mul(phi) - phi * (push / n2) + e_f
        } else {
            match self.gains.compensation {
                Compensation::Literal => V3::zeros(),
                Compensation::Active => -self.rho2.component_mul(phi) + e_f,
            }
        }
    }
}

impl Controller for CfBsmc {
    const DIM: usize = 12;
    fn initial_state(&self, c: &StageCtx) -> CtrlState {
        let (_, _, nu_d) = self.virtual_control(c, &V3::zeros(), &V3::zeros());
        [V3::zeros(), nu_d, V3::zeros(), V3::zeros()]
    }

    #[inline]
    fn evaluate(&self, c: &StageCtx, x: &CtrlState, tau_d_hat: &V3) -> ControlOutput {
        let [_, nu_df, nu_df_dot, phi] = *x;
        let (dx, s1, e_f) = self.states(c, x);
        let s2 = self.m.component_mul(&(c.nu - nu_df));
        let tau = c.cd - tau_d_hat + self.m.component_mul(&nu_df_dot)
            - self.m_inv.component_mul(&c.j.apply_t(&s1))
            - self.k3.component_mul(&s2)
            - self.k4.component_mul(&tanh3(&s2));
        ControlOutput { tau, dx, signals: [phi, e_f, s1, s2] }
    }

    #[inline]
    fn derivative(&self, c: &StageCtx, x: &CtrlState) -> CtrlState {
        self.states(c, x).0
    }

    fn state_names(&self) -> [&'static str; 4] {
        ["int_eta_e", "nu_df", "nu_df_dot", "phi"]
    }

    fn signal_names(&self) -> &'static [[&'static str; 3]] {
        &[["phi_u", "phi_v", "phi_r"], ["ef_u", "ef_v", "ef_r"], ["s1_x", "s1_y", "s1_psi"], ["s2_u", "s2_v", "s2_r"]]
    }

    fn rates(&self) -> Vec<BlockRate> {
        let (re, im) = self.filter.poles();
        let mut v = vec![BlockRate::complex(
            format!("command filter (ωn = {} rad/s, λ = {})", self.filter.omega_n, self.filter.lambda),
            re,
            im,
        )];
        for i in 0..3 {
            // Linearised s2 loop: s2' = −(k3 + k4) s2 − …
            v.push(BlockRate::real(
                format!("proposed controller s2 {} loop (k3 + k4)", crate::model::DOF[i]),
                -(self.k3[i] + self.k4[i]),
            ));
            v.push(BlockRate::real(format!("proposed controller s1 {} loop (k2)", crate::model::DOF[i]), -self.k2[i]));
        }
        v
    }

    fn stability(&self) -> Option<StabilityConditions> {
        Some(StabilityConditions::of(&self.gains))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_gains_satisfy_eq26() {
        let s = StabilityConditions::of(&CfBsmcGains::default());
        assert_eq!(s.k2_term, 2.0);
        assert_eq!(s.k3_term, 2.0);
        // ρ2 − ρ1²/4 − ½ = 2 − 6.25e-6 − 0.5
        assert!((s.rho_term - (1.5 - 0.25 * 0.005 * 0.005)).abs() < 1e-15);
        assert_eq!(s.kappa1, s.rho_term);
        assert!(s.holds);
        let weak = CfBsmcGains { k2: [3.0, 0.5, 3.0], ..CfBsmcGains::default() };
        let s = StabilityConditions::of(&weak);
        assert_eq!(s.k2_term, -0.5);
        assert!(!s.holds);
    }
}
