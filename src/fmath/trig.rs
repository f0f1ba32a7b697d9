//! `sin`, `cos` and `sincos` with the same bits as `libm`'s, inlined and with the argument
//! reduction done once for both values.
//!
//! This is the `libm` crate's port of FreeBSD's msun (`e_rem_pio2.c`, `k_sin.c`, `k_cos.c`),
//! restricted to `|x| < 2^20·π/2` — the small cases (`|x| ≤ 9π/4`, fixed multiples of `π/2`)
//! and the medium case (Cody–Waite with `π/2` in three 33-bit pieces, refined near multiples
//! of `π/2`) — with the operations in the same order, so the results are identical; larger,
//! infinite and NaN arguments go to `libm` itself.
//!
//! [`sincos_x2`] and [`sin_or_cos_x2`] run the same reduction and kernels on two lanes
//! (`wide::f64x2`) for the exogenous signals, which need sinusoids at two instants per step:
//! a lane's `n` comes from the scalar code's own branches, the floating-point steps are the
//! same generic code, and a pair whose lanes would take different paths goes to the scalar
//! functions, so each lane has the scalar bits.
//!
//! ```text
//! Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//! Developed at SunPro, a Sun Microsystems, Inc. business.
//! Permission to use, copy, modify, and distribute this software is freely granted,
//! provided that this notice is preserved.
//! ```

// fdlibm's constants, digit for digit.
#![allow(clippy::approx_constant, clippy::excessive_precision)]

use super::lanes::Lane;
use wide::f64x2;

const TO_INT: f64 = 1.5 / f64::EPSILON;
const INV_PIO2: f64 = 6.36619772367581382433e-01;
const PIO2_1: f64 = 1.57079632673412561417e+00;
const PIO2_1T: f64 = 6.07710050650619224932e-11;
const PIO2_2: f64 = 6.07710050630396597660e-11;
const PIO2_2T: f64 = 2.02226624879595063154e-21;
const PIO2_3: f64 = 2.02226624871116645580e-21;
const PIO2_3T: f64 = 8.47842766036889956997e-32;

const S1: f64 = -1.66666666666666324348e-01;
const S2: f64 = 8.33333333332248946124e-03;
const S3: f64 = -1.98412698298579493134e-04;
const S4: f64 = 2.75573137070700676789e-06;
const S5: f64 = -2.50507602534068634195e-08;
const S6: f64 = 1.58969099521155010221e-10;

const C1: f64 = 4.16666666666666019037e-02;
const C2: f64 = -1.38888888888741095749e-03;
const C3: f64 = 2.48015872894767294178e-05;
const C4: f64 = -2.75573143513906633035e-07;
const C5: f64 = 2.08757232129817482790e-09;
const C6: f64 = -1.13596475577881948265e-11;

/// `sin(x + y)` for `|x + y| ≤ π/4`, `y` the tail of a reduced argument. Generic over
/// [`Lane`] so that the two-lane functions run the very same operations on each lane.
#[inline(always)]
fn k_sin<L: Lane>(x: L, y: L, has_tail: bool) -> L {
    let c = L::splat;
    let z = x * x;
    let w = z * z;
    let r = c(S2) + z * (c(S3) + z * c(S4)) + z * w * (c(S5) + z * c(S6));
    let v = z * x;
    if has_tail {
        x - ((z * (c(0.5) * y - v * r) - y) - v * c(S1))
    } else {
        x + v * (c(S1) + z * r)
    }
}

/// `cos(x + y)` for `|x + y| ≤ π/4`.
#[inline(always)]
fn k_cos<L: Lane>(x: L, y: L) -> L {
    let c = L::splat;
    let z = x * x;
    let w = z * z;
    let r = z * (c(C1) + z * (c(C2) + z * c(C3))) + w * w * (c(C4) + z * (c(C5) + z * c(C6)));
    let hz = c(0.5) * z;
    let w = c(1.0) - hz;
    w + (((c(1.0) - w) - hz) + (z * r - x * y))
}

/// How `rem_pio2` reduces `x` (`π/4 < |x| < 2^20·π/2`, `ix` its high word without the sign):
/// by a fixed multiple `n` of `π/2` (the small cases, `|x| ≤ 9π/4`), or by the rounded
/// quotient, refined near multiples of `π/2` (the medium case, also taken by the few small
/// arguments whose high word matches `π/2`'s multiples).
#[derive(Clone, Copy)]
enum Plan {
    Fixed(i32),
    Medium,
}

#[inline(always)]
fn plan(ix: u32, neg: bool) -> Plan {
    let fixed = |n: i32| Plan::Fixed(if neg { -n } else { n });
    if ix <= 0x400f6a7a {
        if (ix & 0xfffff) == 0x921fb {
            return Plan::Medium;
        }
        return if ix <= 0x4002d97c { fixed(1) } else { fixed(2) };
    }
    if ix <= 0x401c463b {
        if ix <= 0x4015fdbc {
            if ix == 0x4012d97c {
                return Plan::Medium;
            }
            return fixed(3);
        }
        if ix == 0x401921fb {
            return Plan::Medium;
        }
        return fixed(4);
    }
    Plan::Medium
}

/// The medium case's `n = round(x · 2/π)`: `(tmp, n)`, `n` as a float and in `tmp`'s low
/// mantissa bits ([`medium_low_bits`]).
#[inline(always)]
fn medium_n<L: Lane>(x: L) -> (L, L) {
    let tmp = x * L::splat(INV_PIO2) + L::splat(TO_INT);
    (tmp, tmp - L::splat(TO_INT))
}

/// `n` from `tmp = n + 1.5·2^52` (`|n| < 2^31`): its low 32 bits, two's complement — the same
/// integer as `n as i32`, without the float-to-integer conversion.
#[inline(always)]
fn medium_low_bits(tmp: f64) -> u32 {
    tmp.to_bits() as u32
}

/// The first Cody–Waite step `x − n·π/2`: `(r, w, y0)` with `y0 = r − w` its head. fdlibm's
/// small cases compute `x ∓ m·π/2` with `m = |n|` and the signs written out; `x − (−m)·p` is
/// the same IEEE operation as `x + m·p`, so one formula serves both.
#[inline(always)]
fn first_step<L: Lane>(x: L, f_n: L) -> (L, L, L) {
    let r = x - f_n * L::splat(PIO2_1);
    let w = f_n * L::splat(PIO2_1T);
    (r, w, r - w)
}

/// Whether the medium case must refine `y0` (it lost more than 16 bits to cancellation).
#[inline(always)]
fn needs_refining(ix: u32, y0: f64) -> bool {
    let ey = (y0.to_bits() >> 52) as i32 & 0x7ff;
    (ix >> 20) as i32 - ey > 16
}

#[inline(always)]
fn medium(x: f64, ix: u32) -> (i32, f64, f64) {
    let (tmp, f_n) = medium_n(x);
    let n = medium_low_bits(tmp) as i32;
    let (mut r, mut w, mut y0) = first_step(x, f_n);
    let ex = (ix >> 20) as i32;
    if needs_refining(ix, y0) {
        let t = r;
        w = f_n * PIO2_2;
        r = t - w;
        w = f_n * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        let ey = (y0.to_bits() >> 52) as i32 & 0x7ff;
        if ex - ey > 49 {
            let t = r;
            w = f_n * PIO2_3;
            r = t - w;
            w = f_n * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n, y0, y1)
}

/// `x − n·π/2 = y0 + y1` for `π/4 < |x| < 2^20·π/2`, exactly as `libm`'s `rem_pio2`.
#[inline(always)]
fn rem_pio2(x: f64, ix: u32) -> (i32, f64, f64) {
    match plan(ix, x.is_sign_negative()) {
        Plan::Fixed(n) => {
            let (r, w, y0) = first_step(x, n as f64);
            (n, y0, (r - y0) - w)
        }
        Plan::Medium => medium(x, ix),
    }
}

/// `|x|`'s high word.
#[inline(always)]
fn high(x: f64) -> u32 {
    (x.to_bits() >> 32) as u32 & 0x7fff_ffff
}

/// `(sin, cos)` of `x + n·π/2` from those of the reduced `x`.
#[inline(always)]
fn quadrant(n: i32, s: f64, c: f64) -> (f64, f64) {
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `quadrant` without branches, for the lanes: the swap and the two sign flips are chosen
/// by `n`'s low bits (negation flips the sign bit, so this is the same `±s`, `±c`).
#[inline(always)]
fn quadrant_bits(n: u32, s: f64, c: f64) -> (f64, f64) {
    let (a, b) = if n & 1 == 0 { (s, c) } else { (c, s) };
    let flip_a = ((n & 2) as u64) << 62;
    let flip_b = ((n.wrapping_add(1) & 2) as u64) << 62;
    (f64::from_bits(a.to_bits() ^ flip_a), f64::from_bits(b.to_bits() ^ flip_b))
}

/// Two lanes reduced alike: `x = n·π/2 + y0 + y1`, each lane exactly as [`rem_pio2`] (or,
/// with `tail` false, not reduced: `n = 0`, `y0 = x`, `y1 = 0`).
struct Reduced2 {
    n: [u32; 2],
    y0: f64x2,
    y1: f64x2,
    tail: bool,
}

/// Both lanes' reduction, when they take the same path — the kernels alone (`|x| ≤ π/4`), or
/// one Cody–Waite step (`π/4 < |x| < 2^20·π/2`, no refinement) — else `None` (the scalar
/// functions then take each lane). Each lane's `n` is chosen by the scalar code's own
/// branches; both lanes beyond `9π/4`, the common case, are medium without asking.
#[inline(always)]
fn reduce_x2(x: f64x2) -> Option<Reduced2> {
    let [x0, x1] = x.to_array();
    let (ix0, ix1) = (high(x0), high(x1));
    let beyond_fixed = |ix: u32| (0x401c463c..0x413921fb).contains(&ix);
    let (tmp, f_m) = medium_n(x);
    let (plans, f_n) = if beyond_fixed(ix0) && beyond_fixed(ix1) {
        ([Plan::Medium; 2], f_m)
    } else {
        let kernel_only = |ix: u32| (0x3e46a09e..=0x3fe921fb).contains(&ix);
        if kernel_only(ix0) && kernel_only(ix1) {
            return Some(Reduced2 { n: [0; 2], y0: x, y1: f64x2::splat(0.0), tail: false });
        }
        let reduced = |ix: u32| (0x3fe921fc..0x413921fb).contains(&ix);
        if !(reduced(ix0) && reduced(ix1)) {
            return None;
        }
        let plans = [plan(ix0, x0.is_sign_negative()), plan(ix1, x1.is_sign_negative())];
        let [m0, m1] = f_m.to_array();
        let f = |p: Plan, m: f64| if let Plan::Fixed(n) = p { n as f64 } else { m };
        (plans, f64x2::new([f(plans[0], m0), f(plans[1], m1)]))
    };
    let (r, w, y0) = first_step(x, f_n);
    let [h0, h1] = y0.to_array();
    let refines = |p: Plan, ix: u32, h: f64| matches!(p, Plan::Medium) && needs_refining(ix, h);
    if refines(plans[0], ix0, h0) || refines(plans[1], ix1, h1) {
        return None;
    }
    let [t0, t1] = tmp.to_array();
    let n = |p: Plan, t: f64| if let Plan::Fixed(n) = p { n as u32 } else { medium_low_bits(t) };
    Some(Reduced2 { n: [n(plans[0], t0), n(plans[1], t1)], y0, y1: (r - y0) - w, tail: true })
}

/// `([sin x0, sin x1], [cos x0, cos x1])`, bit for bit [`sincos`] of each lane (the circle
/// reference at two instants): both kernels on both lanes, each lane keeping the pair its
/// quadrant needs.
#[inline]
pub fn sincos_x2(x: f64x2) -> (f64x2, f64x2) {
    let Some(Reduced2 { n, y0, y1, tail }) = reduce_x2(x) else {
        let [x0, x1] = x.to_array();
        let ((s0, c0), (s1, c1)) = (sincos(x0), sincos(x1));
        return (f64x2::new([s0, s1]), f64x2::new([c0, c1]));
    };
    let ([s0, s1], [c0, c1]) = (k_sin(y0, y1, tail).to_array(), k_cos(y0, y1).to_array());
    let ((s0, c0), (s1, c1)) = (quadrant_bits(n[0], s0, c0), quadrant_bits(n[1], s1, c1));
    (f64x2::new([s0, s1]), f64x2::new([c0, c1]))
}

/// `[cos x0, cos x1]` if `cosine`, else `[sin x0, sin x1]`, bit for bit [`cos`] or [`sin`] of
/// each lane (a disturbance sinusoid at two instants). `cos x` is the sine of quadrant
/// `n + 1`, so lane `i` needs `±k_sin` for even `m_i = n_i + cosine`, `±k_cos` for odd, with the
/// sign of `m_i & 2`. Two nearby instants nearly always share the kernel, and then only that
/// one runs.
#[inline(always)]
pub fn sin_or_cos_x2(x: f64x2, cosine: bool) -> f64x2 {
    let Some(Reduced2 { n, y0, y1, tail }) = reduce_x2(x) else {
        let f = if cosine { cos } else { sin };
        let [x0, x1] = x.to_array();
        return f64x2::new([f(x0), f(x1)]);
    };
    let m = n.map(|n| n.wrapping_add(cosine as u32));
    let [v0, v1] = if m[0] & 1 == m[1] & 1 {
        if m[0] & 1 == 0 { k_sin(y0, y1, tail) } else { k_cos(y0, y1) }.to_array()
    } else {
        let ([s0, s1], [c0, c1]) = (k_sin(y0, y1, tail).to_array(), k_cos(y0, y1).to_array());
        [if m[0] & 1 == 0 { s0 } else { c0 }, if m[1] & 1 == 0 { s1 } else { c1 }]
    };
    let signed = |m: u32, v: f64| f64::from_bits(v.to_bits() ^ (((m & 2) as u64) << 62));
    f64x2::new([signed(m[0], v0), signed(m[1], v1)])
}

/// `(sin x, cos x)`, the same bits as `libm::sincos`.
#[inline]
pub fn sincos(x: f64) -> (f64, f64) {
    let ix = high(x);
    if ix <= 0x3fe921fb {
        if ix < 0x3e46a09e {
            return (x, 1.0);
        }
        return (k_sin(x, 0.0, false), k_cos(x, 0.0));
    }
    if ix >= 0x413921fb {
        return libm::sincos(x);
    }
    let (n, y0, y1) = rem_pio2(x, ix);
    quadrant(n, k_sin(y0, y1, true), k_cos(y0, y1))
}

/// `sin x`, the same bits as `libm::sin`.
#[inline]
pub fn sin(x: f64) -> f64 {
    let ix = high(x);
    if ix <= 0x3fe921fb {
        return if ix < 0x3e500000 { x } else { k_sin(x, 0.0, false) };
    }
    if ix >= 0x413921fb {
        return libm::sin(x);
    }
    let (n, y0, y1) = rem_pio2(x, ix);
    match n & 3 {
        0 => k_sin(y0, y1, true),
        1 => k_cos(y0, y1),
        2 => -k_sin(y0, y1, true),
        _ => -k_cos(y0, y1),
    }
}

/// `cos x`, the same bits as `libm::cos`.
#[inline]
pub fn cos(x: f64) -> f64 {
    let ix = high(x);
    if ix <= 0x3fe921fb {
        return if ix < 0x3e46a09e { 1.0 } else { k_cos(x, 0.0) };
    }
    if ix >= 0x413921fb {
        return libm::cos(x);
    }
    let (n, y0, y1) = rem_pio2(x, ix);
    match n & 3 {
        0 => k_cos(y0, y1),
        1 => -k_sin(y0, y1, true),
        2 => -k_cos(y0, y1),
        _ => k_sin(y0, y1, true),
    }
}
