//! Trajectory-tracking controllers: compute the control `τ` (N, N, N·m) from the pose `η`,
//! velocity `υ`, reference and the observer's estimate `τ̂_d`.
//!
//! A controller's state is at most four 3-vectors ([`CtrlState`]): integrals, filter states,
//! compensation. [`Controller::evaluate`] is a pure function of (stage context, state,
//! estimate), returning `τ`, the state derivative and the signals worth recording.

pub mod bsmc;
pub mod cf_bsmc;
pub mod command_filter;
pub mod filter_check;

use crate::fmath;
use crate::integrator::BlockRate;
use crate::model::{Nominal, Rotation, V3};
use crate::reference::RefSample;
use serde::{Deserialize, Serialize};

pub use bsmc::{Bsmc, BsmcGains};
pub use cf_bsmc::{CfBsmc, CfBsmcGains, Compensation, StabilityConditions};
pub use command_filter::CommandFilter;

/// Controller state: up to four 3-vectors (unused ones stay zero).
pub type CtrlState = [V3; 4];

/// Everything a block may read at one integrator stage, computed once per stage.
pub struct StageCtx<'a> {
    pub eta: V3,
    pub nu: V3,
    /// `J(ψ)` (eq 2).
    pub j: Rotation,
    /// `Ĉ(υ)υ + D̂(υ)υ`.
    pub cd: V3,
    pub reference: &'a RefSample,
    pub nominal: &'a Nominal,
}

/// What [`Controller::evaluate`] returns.
pub struct ControlOutput {
    pub tau: V3,
    pub dx: CtrlState,
    /// Controller-specific signals, named by [`Controller::signal_names`].
    pub signals: [V3; 4],
}

pub trait Controller {
    /// Numbers of state this controller adds to the loop: a multiple of 3, at most 12.
    const DIM: usize;
    fn initial_state(&self, ctx: &StageCtx) -> CtrlState;
    fn evaluate(&self, ctx: &StageCtx, x: &CtrlState, tau_d_hat: &V3) -> ControlOutput;
    /// The state derivative alone, bit for bit [`Controller::evaluate`]'s `dx`: for the RK4
    /// stages of a sampled control, whose `τ` is the one held from the sample's start, so the
    /// law's `τ` (its `tanh` above all) is not formed for nothing.
    #[inline(always)]
    fn derivative(&self, ctx: &StageCtx, x: &CtrlState) -> CtrlState {
        self.evaluate(ctx, x, &V3::zeros()).dx
    }
    /// Names of the state vectors, for divergence messages.
    fn state_names(&self) -> [&'static str; 4];
    /// Channel names (three per vector) of the recorded `signals`, in order; may be shorter
    /// than four vectors.
    fn signal_names(&self) -> &'static [[&'static str; 3]];
    /// Fastest linear rates, for the step-size warning.
    fn rates(&self) -> Vec<BlockRate>;
    /// Whether `τ` contains `−τ̂_d` (the observer's estimate is fed back), which changes the
    /// observer's closed-loop rate (see [`crate::observer::Observer::rates`]).
    fn subtracts_estimate(&self) -> bool {
        true
    }
    /// Eq 26's sufficient stability conditions, where the controller has them.
    fn stability(&self) -> Option<StabilityConditions> {
        None
    }
}

/// Which controller a loop uses, with its gains. `"type"` selects it.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "wasm", derive(tsify::Tsify))]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerConfig {
    /// The paper's command-filtered backstepping sliding-mode controller, eq 14–24.
    Proposed(CfBsmcGains),
    /// Traditional backstepping sliding-mode control, eq 31.
    Traditional(BsmcGains),
}

// Deserialize by hand (crate::tagged): the payloads share the instantiation `config::refine` uses.
impl<'de> Deserialize<'de> for ControllerConfig {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(variant_identifier, rename_all = "snake_case")]
        enum Tag {
            Proposed,
            Traditional,
        }
        let (tag, b) = crate::tagged::read::<D, Tag>(d, "internally tagged enum ControllerConfig")?;
        match tag {
            Tag::Proposed => crate::tagged::payload(b).map(ControllerConfig::Proposed),
            Tag::Traditional => crate::tagged::payload(b).map(ControllerConfig::Traditional),
        }
    }
}

impl ControllerConfig {
    pub fn label(&self) -> &'static str {
        match self {
            ControllerConfig::Proposed(_) => "command-filtered BSMC",
            ControllerConfig::Traditional(_) => "traditional BSMC",
        }
    }
}

/// `tanh` element-wise, with [`crate::fmath`] (deterministic: native and wasm agree bit for
/// bit): `x` and `y` as a pair ([`fmath::tanh_x2`]), `z` alone.
// Always inlined, with `fmath::tanh`: in wasm a call costs more than natively, and these two
// calls per evaluation were 2.4 % of a map point's instructions in Node (callgrind; natively
// 0.1 %), for 100 bytes of gzipped module.
#[inline(always)]
pub(crate) fn tanh3(v: &V3) -> V3 {
    let [x, y] = fmath::tanh_x2(wide::f64x2::new([v.x, v.y])).to_array();
    V3::new(x, y, fmath::tanh(v.z))
}
