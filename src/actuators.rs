//! Actuators: what the plant receives of the controller's `τ` once thrust is limited. Per DOF
//! (surge and sway force in N, yaw moment in N·m):
//!
//! * saturation at `limit` forward and `reverse_limit` backwards (asymmetric allowed),
//! * a rate limit `|τ̇| ≤ rate_limit`,
//! * a first-order lag `T τ̇ = τ_c − τ` of time constant `lag`.
//!
//! Saturation alone is a static map, applied wherever the control law is evaluated (at every
//! RK4 stage under continuous control). The rate limit and the lag are dynamics, updated once
//! per integration step from the command at the step's start and held over the step (the
//! sampled update a thruster's controller makes): `τ_k = clamp(τ_{k−1} + clamp(α (sat(τ_c) −
//! τ_{k−1}), ±R dt))` with `α = 1 − e^{−dt/T}`, the lag's exact discretisation, and `R` the rate
//! limit; the actuator starts at rest, `τ_{−1} = 0`. So the applied `τ` never leaves its limits
//! and never changes faster than its rate limit, at every step.
//!
//! The observers are given the applied `τ` by default (a thrust estimate, as a vehicle with
//! thruster feedback or a thruster model would have), or the commanded one
//! ([`ObserverInput`]); the true disturbance they are measured against is then the one that
//! closes the nominal model with that `τ`, so that the shortfall of a saturated thruster counts
//! as disturbance for an observer fed the command.

use crate::model::V3;
use serde::{Deserialize, Serialize};

/// Which `τ` the disturbance observers are given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(rename_all = "snake_case")]
pub enum ObserverInput {
    /// The `τ` the plant receives (the actuators' output).
    #[default]
    Applied,
    /// The `τ` the controller asks for.
    Commanded,
}

/// The actuators of a scenario. All zero (the default) is the paper's ideal actuator.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorsConfig {
    /// Largest forward `τ` per DOF (N, N, N·m), each ≥ 0; 0 for no limit. Default 0.
    pub limit: [f64; 3],
    /// Largest reverse `|τ|` per DOF, each ≥ 0; 0 for the same as `limit`. Default 0.
    pub reverse_limit: [f64; 3],
    /// Largest `|τ̇|` per DOF (N/s, N/s, N·m/s), each ≥ 0; 0 for none. Default 0.
    pub rate_limit: [f64; 3],
    /// Time constant of the first-order lag per DOF (s), each ≥ 0; 0 for none. Default 0.
    pub lag: [f64; 3],
    /// The `τ` the observers are given. Default `applied`.
    pub observer_input: ObserverInput,
}

impl ActuatorsConfig {
    pub fn is_off(&self) -> bool {
        *self == Self::default()
    }

    /// The lower and upper limits per DOF, `∓∞` where there is none.
    pub fn bounds(&self) -> (V3, V3) {
        let hi = V3::from(self.limit.map(|l| if l > 0.0 { l } else { f64::INFINITY }));
        let lo = V3::from(std::array::from_fn(|i| {
            let r = if self.reverse_limit[i] > 0.0 { self.reverse_limit[i] } else { self.limit[i] };
            if r > 0.0 {
                -r
            } else {
                f64::NEG_INFINITY
            }
        }));
        (lo, hi)
    }

    /// Whether a rate limit or a lag is set: the actuator then has a state of its own.
    pub fn is_dynamic(&self) -> bool {
        self.rate_limit.iter().chain(&self.lag).any(|x| *x > 0.0)
    }
}

/// Standard gravity (m/s²), to turn kgf into N.
const G0: f64 = 9.80665;
/// Blue Robotics T200 at 12 V, largest forward and reverse thrust (kgf): "T200 Public
/// Performance Data 10–20 V, September 2019", the 12 V series at 1900 µs and 1104 µs.
pub const T200_12V_KGF: (f64, f64) = (3.71, 2.92);
/// The horizontal thrusters' yaw lever arm of the BlueROV2's vectored layout (m):
/// `0.156 · cos 45° + 0.111 · cos 45°`, thrusters at (±0.156, ±0.111) m (von Benzon et al.,
/// J. Mar. Sci. Eng. 10(12) 1898, 2022, Table A1; C.-J. Wu, Flinders University 2018, Table 4.2).
pub const VECTORED_LEVER: f64 = (0.156 + 0.111) * std::f64::consts::FRAC_1_SQRT_2;
/// A first-order lag equivalent to von Benzon et al.'s identified thruster dynamics (eq 19,
/// `K(s) = (6136 s + 108700)/(s³ + 89 s² + 9258 s + 108700)`), by matching the first moment:
/// `a1/a0 − b1/b0 = (9258 − 6136)/108700` s.
pub const T200_LAG: f64 = (9258.0 - 6136.0) / 108_700.0;

impl ActuatorsConfig {
    /// Four T200 thrusters at 12 V in the BlueROV2's vectored layout (at 45°), as limits per
    /// DOF with the other two at rest (docs/world.md#realistic-thrusters): surge and sway
    /// `4 · cos 45° · F`, forward and reverse; yaw `2 · (F_fwd + F_rev) · lever`; and the lag
    /// [`T200_LAG`]. The limits of one DOF do not shrink when another one pushes (the
    /// allocation that couples them is the vehicle presets').
    pub fn t200_vectored_12v() -> Self {
        let (fwd, rev) = (T200_12V_KGF.0 * G0, T200_12V_KGF.1 * G0);
        let axial = 4.0 * std::f64::consts::FRAC_1_SQRT_2;
        let yaw = 2.0 * (fwd + rev) * VECTORED_LEVER;
        Self {
            limit: [axial * fwd, axial * fwd, yaw],
            reverse_limit: [axial * rev, axial * rev, yaw],
            lag: [T200_LAG; 3],
            ..Self::default()
        }
    }
}

/// The actuators of one loop as it runs.
#[derive(Clone, Debug)]
pub struct Actuator {
    lo: V3,
    hi: V3,
    /// `R dt` per DOF, `None` for no rate limit.
    step_rate: [Option<f64>; 3],
    /// `1 − e^{−dt/T}` per DOF, `None` for no lag.
    alpha: [Option<f64>; 3],
    dynamic: bool,
    /// The applied `τ` of the current step (dynamic actuators only).
    pub tau: V3,
}

impl Actuator {
    pub fn new(cfg: &ActuatorsConfig, dt: f64) -> Self {
        let (lo, hi) = cfg.bounds();
        Self {
            lo,
            hi,
            step_rate: cfg.rate_limit.map(|r| (r > 0.0).then_some(r * dt)),
            alpha: cfg.lag.map(|t| (t > 0.0).then(|| 1.0 - crate::fmath::exp(-dt / t))),
            dynamic: cfg.is_dynamic(),
            tau: V3::zeros(),
        }
    }

    pub fn is_dynamic(&self) -> bool {
        self.dynamic
    }

    /// `τ_c` clamped to the limits.
    #[inline(always)]
    pub fn saturate(&self, tau_c: &V3) -> V3 {
        V3::new(
            clamp(tau_c.x, self.lo.x, self.hi.x),
            clamp(tau_c.y, self.lo.y, self.hi.y),
            clamp(tau_c.z, self.lo.z, self.hi.z),
        )
    }

    /// Per DOF, whether `τ_c` lies outside the limits (the command saturates).
    /// What the plant gets for the command `tau_c` this step (the actuator's state moved on
    /// when it has dynamics), and which DOF the command saturates ([`Actuator::saturates`]).
    #[inline(always)]
    pub fn apply(&mut self, tau_c: &V3) -> (V3, [bool; 3]) {
        let sat = self.saturates(tau_c);
        let target = self.saturate(tau_c);
        let plant = if self.dynamic { self.follow(&target) } else { target };
        (plant, sat)
    }

    pub fn saturates(&self, tau_c: &V3) -> [bool; 3] {
        std::array::from_fn(|i| tau_c[i] > self.hi[i] || tau_c[i] < self.lo[i])
    }

    /// One step of the rate limit and lag towards `sat(τ_c)`; returns the `τ` applied over
    /// the step.
    #[inline]
    pub fn update(&mut self, tau_c: &V3) -> V3 {
        let target = self.saturate(tau_c);
        self.follow(&target)
    }

    /// One step of the lag and the rate limit towards `target`, already saturated.
    #[inline]
    fn follow(&mut self, target: &V3) -> V3 {
        for i in 0..3 {
            let prev = self.tau[i];
            let mut next = match self.alpha[i] {
                Some(a) => prev + a * (target[i] - prev),
                None => target[i],
            };
            if let Some(r) = self.step_rate[i] {
                next = prev + clamp(next - prev, -r, r);
            }
            self.tau[i] = clamp(next, self.lo[i], self.hi[i]);
        }
        self.tau
    }
}

/// `f64::clamp` without its `min <= max` assertion (the bounds were checked once, when the
/// scenario was validated): the same result for every `x`, NaN included, without a compare
/// and a panic branch per bound on every step.
#[inline(always)]
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let mut y = x;
    if y < lo {
        y = lo;
    }
    if y > hi {
        y = hi;
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_default_to_none_and_reverse_to_forward() {
        let mut c = ActuatorsConfig { limit: [10.0, 0.0, 2.0], reverse_limit: [0.0, 5.0, 1.0], ..Default::default() };
        let (lo, hi) = c.bounds();
        assert_eq!((lo, hi), (V3::new(-10.0, -5.0, -1.0), V3::new(10.0, f64::INFINITY, 2.0)));
        c = ActuatorsConfig::default();
        assert!(c.is_off() && !c.is_dynamic());
        assert_eq!(c.bounds().0, V3::repeat(f64::NEG_INFINITY));
    }

    #[test]
    fn a_lag_alone_is_the_exact_discrete_first_order_response() {
        // A step of 1 through T τ̇ = 1 − τ, sampled every dt: τ_k = 1 − e^{−(k+1)dt/T} exactly
        // (up to the rounding of k products: k ulps).
        let (t, dt) = (0.2, 1e-3);
        let mut a = Actuator::new(&ActuatorsConfig { lag: [t; 3], ..Default::default() }, dt);
        for k in 0..1000 {
            let y = a.update(&V3::repeat(1.0)).x;
            let want = 1.0 - (-((k + 1) as f64) * dt / t).exp();
            assert!((y - want).abs() <= (k + 2) as f64 * f64::EPSILON, "step {k}: {y} vs {want}");
        }
    }

    #[test]
    fn the_rate_limit_ramps_and_the_limits_hold() {
        let dt = 1e-2;
        let cfg =
            ActuatorsConfig { limit: [3.0; 3], reverse_limit: [1.0; 3], rate_limit: [10.0; 3], ..Default::default() };
        let mut a = Actuator::new(&cfg, dt);
        // Commanded 100: ramps at 10·dt = 0.1 per step to the limit 3, reached at step 30.
        for k in 0..40 {
            let y = a.update(&V3::repeat(100.0)).x;
            let want = (0.1 * (k + 1) as f64).min(3.0);
            assert!((y - want).abs() < 1e-12, "step {k}: {y}");
        }
        // Then −100: down by 0.1 per step to −1.
        let mut prev = 3.0;
        for _ in 0..60 {
            let y = a.update(&V3::repeat(-100.0)).x;
            assert!(y >= -1.0 && (prev - y) <= 0.1 + 4.0 * f64::EPSILON, "{prev} -> {y}");
            prev = y;
        }
        assert_eq!(prev, -1.0);
        assert_eq!(a.saturates(&V3::new(3.5, -0.5, -1.5)), [true, false, true]);
    }
}
