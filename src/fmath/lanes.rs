//! Two-lane [`exp`](super::exp), [`ln`](super::ln) and [`tanh`](super::tanh) (and, in
//! `trig.rs`, [`sincos`](super::sincos)) on
//! [`wide::f64x2`]: SSE2 natively, `simd128` in the wasm build, plain arrays elsewhere.
//!
//! Each lane gives **the same bits** as the scalar function: the floating-point steps are the
//! very same generic code (`exp_reduce`, `exp_tmp`, `ln_combine`, the `tanh` series in the
//! parent module, written once over [`Lane`]); lane-wise IEEE-754 additions, multiplications
//! and divisions round exactly as scalar ones; and the table look-ups and exponent bits are
//! done per lane with the scalar helpers. A lane outside the table range (or within `2^-7` of
//! 1 for `ln`) sends the pair to the scalar function, so special cases stay `libm`'s; so does
//! a pair whose lanes take different branches of `tanh` (the exponential and the series).
//! The FTDO's `φ` (eq 7) needs three logarithms and six exponentials per evaluation, each
//! controller's switching term (eqs 17, 26) three `tanh`: they go through here in pairs.

use super::tables::{LOG_C_HI, LOG_C_LO, LOG_INVC};
use super::{
    exp, exp_reduce, exp_table, exp_tmp, expm1_combine, ln, ln_combine, ln_in_table, ln_split, tanh,
    tanh_from_quotient, tanh_numerator, tanh_p_long, tanh_p_short, tanh_series, TANH_EXP_ABOVE, TANH_SHORT_BELOW,
};
use core::ops::{Add, Mul, Sub};
use wide::f64x2;

/// A number type the elementary functions' arithmetic is written over: `f64`, or `f64x2`
/// whose every operation is the `f64` one lane by lane.
/// Its [`lane_sin_or_cos`](Lane::lane_sin_or_cos) is this module's `sin` or `cos`, lane by
/// lane, so that code over time — the disturbance's sinusoids — is written once for one
/// instant or two.
pub trait Lane: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    fn splat(x: f64) -> Self;
    /// [`cos`](super::cos) if `cosine`, else [`sin`](super::sin), of each lane.
    fn lane_sin_or_cos(self, cosine: bool) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn lane_sin_or_cos(self, cosine: bool) -> Self {
        if cosine {
            super::cos(self)
        } else {
            super::sin(self)
        }
    }
}

impl Lane for f64x2 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        f64x2::splat(x)
    }
    #[inline(always)]
    fn lane_sin_or_cos(self, cosine: bool) -> Self {
        super::sin_or_cos_x2(self, cosine)
    }
}

/// `[e^x0, e^x1]`, bit for bit `[exp(x0), exp(x1)]`.
#[inline]
pub fn exp_x2(x: f64x2) -> f64x2 {
    let [x0, x1] = x.to_array();
    if !(x0.abs() < 708.0 && x1.abs() < 708.0) {
        return f64x2::new([exp(x0), exp(x1)]);
    }
    let (scale, tmp) = exp_parts_x2(x);
    scale + scale * tmp
}

/// The parent module's `exp_parts` on two lanes: `(scale, tmp)` with `e^x = scale · (1 + tmp)`,
/// for `|x| < 708` in both.
#[inline(always)]
fn exp_parts_x2(x: f64x2) -> (f64x2, f64x2) {
    let (shifted, r) = exp_reduce(x);
    let [s0, s1] = shifted.to_array();
    let ((scale0, tail0), (scale1, tail1)) = (exp_table(s0), exp_table(s1));
    (f64x2::new([scale0, scale1]), exp_tmp(f64x2::new([tail0, tail1]), r))
}

/// `[ln x0, ln x1]`, bit for bit `[ln(x0), ln(x1)]`.
#[inline]
pub fn ln_x2(x: f64x2) -> f64x2 {
    let [x0, x1] = x.to_array();
    if !(ln_in_table(x0) && ln_in_table(x1)) {
        return f64x2::new([ln(x0), ln(x1)]);
    }
    let (i0, k0, z0, zh0) = ln_split(x0);
    let (i1, k1, z1, zh1) = ln_split(x1);
    ln_combine(
        f64x2::new([k0, k1]),
        f64x2::new([z0, z1]),
        f64x2::new([zh0, zh1]),
        f64x2::new([LOG_INVC[i0], LOG_INVC[i1]]),
        f64x2::new([LOG_C_HI[i0], LOG_C_HI[i1]]),
        f64x2::new([LOG_C_LO[i0], LOG_C_LO[i1]]),
    )
}

/// `[tanh x0, tanh x1]`, bit for bit `[tanh(x0), tanh(x1)]`.
#[inline]
pub fn tanh_x2(x: f64x2) -> f64x2 {
    let [x0, x1] = x.to_array();
    let a = x.abs();
    let [a0, a1] = a.to_array();
    let y = if a0 > TANH_EXP_ABOVE && a1 > TANH_EXP_ABOVE && a0 < 22.0 && a1 < 22.0 {
        let (scale, tmp) = exp_parts_x2(f64x2::splat(2.0) * a);
        let t = expm1_combine(scale, tmp);
        let [t0, t1] = t.to_array();
        let num = f64x2::new([tanh_numerator(a0, t0), tanh_numerator(a1, t1)]);
        let [q0, q1] = (num / (t + f64x2::splat(2.0))).to_array();
        [tanh_from_quotient(a0, q0), tanh_from_quotient(a1, q1)]
    } else if a0 <= TANH_EXP_ABOVE && a1 <= TANH_EXP_ABOVE {
        let z = a * a;
        let z2 = z * z;
        let p = match (a0 < TANH_SHORT_BELOW, a1 < TANH_SHORT_BELOW) {
            (true, true) => tanh_p_short(z, z2),
            (false, false) => tanh_p_long(z, z2),
            (short0, short1) => {
                let [s0, s1] = tanh_p_short(z, z2).to_array();
                let [l0, l1] = tanh_p_long(z, z2).to_array();
                f64x2::new([if short0 { s0 } else { l0 }, if short1 { s1 } else { l1 }])
            }
        };
        tanh_series(a, z, p).to_array()
    } else {
        return f64x2::new([tanh(x0), tanh(x1)]);
    };
    let signed = |x: f64, y: f64| if x.is_sign_negative() { -y } else { y };
    f64x2::new([signed(x0, y[0]), signed(x1, y[1])])
}
