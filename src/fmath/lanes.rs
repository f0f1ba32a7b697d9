//! Two-lane [`exp`](super::exp) and [`ln`](super::ln) on [`wide::f64x2`]: SSE2 natively,
//! `simd128` in the wasm build, plain arrays elsewhere.
//!
//! Each lane gives **the same bits** as the scalar function: the floating-point steps are the
//! very same generic code (`exp_reduce`, `exp_tmp`, `ln_combine` in the parent module,
//! written once over [`Lane`]), lane-wise IEEE-754 additions and multiplications round
//! exactly as scalar ones, and the table look-ups and exponent bits are done per lane with the
//! scalar helpers. A lane outside the table range (or within `2^-7` of 1 for `ln`) sends the
//! pair to the scalar function, so special cases stay `libm`'s. The FTDO's `φ` (eq 7) needs
//! three logarithms and six exponentials per evaluation; pairing them halves the arithmetic.

use super::tables::{LOG_C_HI, LOG_C_LO, LOG_INVC};
use super::{exp, exp_reduce, exp_table, exp_tmp, ln, ln_combine, ln_in_table, ln_split};
use core::ops::{Add, Mul, Sub};
use wide::f64x2;

/// A number type the elementary functions' arithmetic is written over: `f64`, or `f64x2`
/// whose every operation is the `f64` one lane by lane.
pub trait Lane: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    fn splat(x: f64) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
}

impl Lane for f64x2 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        f64x2::splat(x)
    }
}

/// `[e^x0, e^x1]`, bit for bit `[exp(x0), exp(x1)]`.
#[inline]
pub fn exp_x2(x: f64x2) -> f64x2 {
    let [x0, x1] = x.to_array();
    if !(x0.abs() < 708.0 && x1.abs() < 708.0) {
        return f64x2::new([exp(x0), exp(x1)]);
    }
    let (shifted, r) = exp_reduce(x);
    let [s0, s1] = shifted.to_array();
    let ((scale0, tail0), (scale1, tail1)) = (exp_table(s0), exp_table(s1));
    let scale = f64x2::new([scale0, scale1]);
    let tmp = exp_tmp(f64x2::new([tail0, tail1]), r);
    scale + scale * tmp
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
