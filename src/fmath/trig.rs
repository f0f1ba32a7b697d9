//! `sin`, `cos` and `sincos` with the same bits as `libm`'s, inlined and with the argument
//! reduction done once for both values.
//!
//! This is the `libm` crate's port of FreeBSD's msun (`e_rem_pio2.c`, `k_sin.c`, `k_cos.c`),
//! restricted to `|x| < 2^20·π/2` — the small cases (`|x| ≤ 9π/4`, fixed multiples of `π/2`)
//! and the medium case (Cody–Waite with `π/2` in three 33-bit pieces, refined near multiples
//! of `π/2`) — with the operations in the same order, so the results are identical; larger,
//! infinite and NaN arguments go to `libm` itself.
//!
//! ```text
//! Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//! Developed at SunPro, a Sun Microsystems, Inc. business.
//! Permission to use, copy, modify, and distribute this software is freely granted,
//! provided that this notice is preserved.
//! ```

// fdlibm's constants, digit for digit.
#![allow(clippy::approx_constant, clippy::excessive_precision)]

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

/// `sin(x + y)` for `|x + y| ≤ π/4`, `y` the tail of a reduced argument.
#[inline(always)]
fn k_sin(x: f64, y: f64, has_tail: bool) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    if has_tail {
        x - ((z * (0.5 * y - v * r) - y) - v * S1)
    } else {
        x + v * (S1 + z * r)
    }
}

/// `cos(x + y)` for `|x + y| ≤ π/4`.
#[inline(always)]
fn k_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[inline(always)]
fn medium(x: f64, ix: u32) -> (i32, f64, f64) {
    let tmp = x * INV_PIO2 + TO_INT;
    let f_n = tmp - TO_INT;
    let n = f_n as i32;
    let mut r = x - f_n * PIO2_1;
    let mut w = f_n * PIO2_1T;
    let mut y0 = r - w;
    let ey = (y0.to_bits() >> 52) as i32 & 0x7ff;
    let ex = (ix >> 20) as i32;
    if ex - ey > 16 {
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
    let neg = x.is_sign_negative();
    let fixed = |m: f64, n: i32| {
        if neg {
            let z = x + m * PIO2_1;
            let y0 = z + m * PIO2_1T;
            (-n, y0, (z - y0) + m * PIO2_1T)
        } else {
            let z = x - m * PIO2_1;
            let y0 = z - m * PIO2_1T;
            (n, y0, (z - y0) - m * PIO2_1T)
        }
    };
    if ix <= 0x400f6a7a {
        if (ix & 0xfffff) == 0x921fb {
            return medium(x, ix);
        }
        return if ix <= 0x4002d97c { fixed(1.0, 1) } else { fixed(2.0, 2) };
    }
    if ix <= 0x401c463b {
        if ix <= 0x4015fdbc {
            if ix == 0x4012d97c {
                return medium(x, ix);
            }
            return fixed(3.0, 3);
        }
        if ix == 0x401921fb {
            return medium(x, ix);
        }
        return fixed(4.0, 4);
    }
    medium(x, ix)
}

/// `(sin x, cos x)`, the same bits as `libm::sincos`.
#[inline]
pub fn sincos(x: f64) -> (f64, f64) {
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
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
    let s = k_sin(y0, y1, true);
    let c = k_cos(y0, y1);
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `sin x`, the same bits as `libm::sin`.
#[inline]
pub fn sin(x: f64) -> f64 {
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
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
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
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
