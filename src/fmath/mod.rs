//! Deterministic elementary functions for the inner loop: `exp`, `ln`, `tanh` and `sincos`.
//!
//! Why not `libm` directly: a Case 1 step spends most of its time in `libm`'s fdlibm
//! routines (a rational `exp` and `log` with a division each, `tanh` through a full `expm1`),
//! called out of line. The ones here are table-driven, division-free where possible and
//! inlined, yet still **plain IEEE-754 `f64` arithmetic** — additions, multiplications,
//! divisions and bit manipulation, no fused multiply-add (Rust never contracts `a * b + c`),
//! and in the two-lane versions only SIMD additions, multiplications and divisions, which
//! round lane by lane as the scalar ones do — so they give the same bits on x86_64 and
//! wasm32, which the Node parity tests check value by value.
//!
//! Accuracy (measured by `tests` against double-double references, and against `libm`):
//!
//! * [`exp`]: `2^(k + i/128) · (1 + tail_i + p(r))`, `|r| ≤ ln2/256`, `p` the Taylor
//!   polynomial of `e^r − 1` to degree 5 (truncation `r⁶/720 < 2^-60`); ≤ 0.52 ulp.
//! * [`ln`]: `k ln2 + ln c_i + ln(1 + r)` with a 10-bit `1/c_i` that makes `r = z/c_i − 1`
//!   exact, the sum in double-double; near 1 (`|x − 1| < 2^-7`) the series in `x − 1`.
//!   Degree-9 Taylor series (truncation `< 2^-66` relative); ≤ 0.52 ulp.
//! * [`tanh`]: for `|x| > ln(5/3)/2` `libm`'s formulas `t/(t + 2)`, `1 − 2/(t + 2)` with
//!   `t = e^{2|x|} − 1` from the same table as `exp` (one lookup, instead of a full `expm1`);
//!   below, its odd Taylor series to `x^25`. No worse than `libm::tanh` (up to 2 ulp), and
//!   ≈ 0.5 ulp for small `|x|`, where `libm` is worst.
//! * [`sincos`], [`sin`], [`cos`]: `libm`'s own argument reduction (fdlibm `rem_pio2`, small
//!   and medium cases) and kernels, inlined, computing the reduction once for both values;
//!   the **same bits** as `libm::sin`/`libm::cos` for every input.
//! * [`sincos_x2`], [`sin_or_cos_x2`]: `sincos`, and `sin` or `cos`, on two lanes, for the
//!   exogenous signals' sinusoids at two instants; each lane gives the scalar function's bits.
//!
//! * [`exp_x2`], [`ln_x2`], [`tanh_x2`]: the same functions on two lanes (`wide::f64x2`), for
//!   the FTDO's `φ` and the controllers' switching terms; each lane gives the scalar
//!   function's bits (the float steps are the same generic code, see `lanes.rs`).
//!
//! Outside the fast ranges (`|x| ≥ 708` for `exp`, non-normal or non-positive `x` for `ln`,
//! `|x| ≥ 22` for `tanh`, `|x| ≥ 2^20·π/2` for the trigonometric ones, and every NaN or
//! infinity) each function returns `libm`'s value, so special cases behave exactly as before.

#[rustfmt::skip]
mod tables;
mod lanes;
mod trig;

pub use lanes::Lane;
pub use lanes::{exp_x2, ln_x2, tanh_x2};
pub use trig::{cos, sin, sin_or_cos_x2, sincos, sincos_x2};

use tables::{EXP_HI, EXP_TAIL, LOG_C_HI, LOG_C_LO, LOG_INVC};

/// `128/ln 2`, rounded.
const INV_LN2_N: f64 = 184.6649652337873;
/// `ln2/128` split: the high part has 36 significant bits, so `k · LN2_HI_N` is exact for
/// `|k| < 2^17`.
const LN2_HI_N: f64 = 0.005415212348111709;
const LN2_LO_N: f64 = 1.2864023111638346e-14;
/// `1.5 · 2^52`: adding it rounds to an integer held in the low mantissa bits.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// fdlibm's split of `ln 2`: 32 significant bits in the high part (so `k · LN2_HI` is exact
/// for every binary exponent `k`), the rest rounded.
const LN2_HI: f64 = 0.6931471803691238;
const LN2_LO: f64 = 1.9082149292705877e-10;

/// `x` reduced for the table: `(shifted, r)` with `n = round(128 x / ln 2)` in the low
/// mantissa bits of `shifted` (see [`exp_table`]) and `x = n ln2/128 + r`, `|r| ≤ ln2/256`.
/// Generic over [`Lane`] so that the scalar and the two-lane paths share every operation.
#[inline(always)]
fn exp_reduce<T: Lane>(x: T) -> (T, T) {
    let z = T::splat(INV_LN2_N) * x;
    // n = round(z): the low mantissa bits of z + SHIFT hold it (two's complement), which
    // spares a float-to-integer conversion on the critical path.
    let shifted = z + T::splat(SHIFT);
    let kd = shifted - T::splat(SHIFT);
    // x − kd·ln2/128: the first difference is exact (kd·LN2_HI_N is exact and close to x).
    let r = (x - kd * T::splat(LN2_HI_N)) - kd * T::splat(LN2_LO_N);
    (shifted, r)
}

/// `(2^(k + i/128), tail_i)` for the `n = 128 k + i` that [`exp_reduce`] left in `shifted`.
#[inline(always)]
fn exp_table(shifted: f64) -> (f64, f64) {
    let n = shifted.to_bits().wrapping_sub(SHIFT.to_bits()) as i64;
    let i = (n & 127) as usize;
    let k = n >> 7;
    (f64::from_bits(EXP_HI[i].to_bits().wrapping_add((k as u64) << 52)), EXP_TAIL[i])
}

/// `tmp` with `e^x = scale · (1 + tmp)`: the table's tail plus `e^r − 1`.
#[inline(always)]
fn exp_tmp<T: Lane>(tail: T, r: T) -> T {
    let r2 = r * r;
    // The small terms first, so that r enters with a single rounding.
    tail + r
        + (r2 * (T::splat(0.5) + r * T::splat(1.0 / 6.0))
            + r2 * r2 * (T::splat(1.0 / 24.0) + r * T::splat(1.0 / 120.0)))
}

/// `(scale, tmp)` with `e^x = scale · (1 + tmp)`, `scale = 2^(k + i/128)` (a normal double)
/// and `|tmp| < 0.0028`; for `|x| < 708`.
#[inline(always)]
fn exp_parts(x: f64) -> (f64, f64) {
    let (shifted, r) = exp_reduce(x);
    let (scale, tail) = exp_table(shifted);
    (scale, exp_tmp(tail, r))
}

/// `e^x`, ≤ 0.52 ulp (see the module notes); `libm::exp` outside `|x| < 708`.
#[inline]
pub fn exp(x: f64) -> f64 {
    // Written so that NaN takes the libm branch too.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(x.abs() < 708.0) {
        return libm::exp(x);
    }
    let (scale, tmp) = exp_parts(x);
    scale + scale * tmp
}

/// `ln(1 + r) − r` for `|r| < 2^-7`: the Taylor series to `r⁹` (remainder `< |r|^10/10`).
#[inline(always)]
fn log1p_tail<T: Lane>(r: T) -> T {
    let r2 = r * r;
    let odd = T::splat(1.0 / 3.0) + r2 * (T::splat(1.0 / 5.0) + r2 * (T::splat(1.0 / 7.0) + r2 * T::splat(1.0 / 9.0)));
    let even = T::splat(-0.5) + r2 * (T::splat(-0.25) + r2 * (T::splat(-1.0 / 6.0) + r2 * T::splat(-1.0 / 8.0)));
    r2 * (even + r * odd)
}

/// Whether [`ln`] takes its table path: `x` positive, normal, finite and not within `2^-7`
/// of 1.
#[inline(always)]
fn ln_in_table(x: f64) -> bool {
    positive_normal(x) && (x - 1.0).abs() >= 0.0078125
}

/// `x` positive, normal and finite: its bits lie in `[MIN_POSITIVE, +inf)`.
#[inline(always)]
fn positive_normal(x: f64) -> bool {
    x.to_bits().wrapping_sub(0x0010_0000_0000_0000) < 0x7FF0_0000_0000_0000 - 0x0010_0000_0000_0000
}

/// The table inputs for `x = 2^k z`, `z ∈ [0x1.6p-1, 0x1.6p0)`: `(i, k, z, z_hi)`, piece `i`
/// from the top 7 bits of `bits(z) − OFF`, `z_hi` the top 43 bits of `z`.
#[inline(always)]
fn ln_split(x: f64) -> (usize, f64, f64, f64) {
    const OFF: u64 = 0x3FE6_0000_0000_0000;
    let ix = x.to_bits();
    let tmp = ix.wrapping_sub(OFF);
    let i = ((tmp >> 45) & 127) as usize;
    let k = (tmp as i64) >> 52;
    let iz = ix.wrapping_sub(tmp & (0xFFF << 52));
    (i, k as f64, f64::from_bits(iz), f64::from_bits(iz & !0x3FF))
}

/// `k ln2 + ln c_i + ln(z/c_i)` from [`ln_split`]'s pieces and the table row `i`.
#[inline(always)]
fn ln_combine<T: Lane>(kd: T, z: T, z_hi: T, invc: T, c_hi: T, c_lo: T) -> T {
    // z_hi·invc (≤ 53 bits) and z_hi·invc − 1 (close to 1, Sterbenz) are exact, so
    // r = a + b is known to ~2^-100.
    let a = z_hi * invc - T::splat(1.0);
    let b = (z - z_hi) * invc;
    // s + e1 = k·LN2_HI + LOG_C_HI exactly (Fast2Sum: |k ln2| ≥ 0.69 > |ln c| or k = 0).
    let t1 = kd * T::splat(LN2_HI);
    let s = t1 + c_hi;
    let e1 = (t1 - s) + c_hi;
    // hi + e2 = s + a exactly (TwoSum: no order between |s| and |a|).
    let hi = s + a;
    let bb = hi - s;
    let e2 = (s - (hi - bb)) + (a - bb);
    let lo = e1 + e2 + kd * T::splat(LN2_LO) + c_lo + b + log1p_tail(a + b);
    hi + lo
}

/// Natural logarithm, ≤ 0.52 ulp (see the module notes); `libm::log` for zero, negative,
/// subnormal, infinite and NaN arguments.
#[inline]
pub fn ln(x: f64) -> f64 {
    if ln_in_table(x) {
        let (i, kd, z, z_hi) = ln_split(x);
        return ln_combine(kd, z, z_hi, LOG_INVC[i], LOG_C_HI[i], LOG_C_LO[i]);
    }
    if !positive_normal(x) {
        return libm::log(x);
    }
    // Within 2^-7 of 1: the difference is exact (x ∈ [1/2, 2]) and the result is
    // d + (small) with one rounding.
    let d = x - 1.0;
    d + log1p_tail(d)
}

/// Taylor coefficients of `tanh` for `x^3, x^5, …, x^25`:
/// `2^(2n)(2^(2n) − 1) B_2n / (2n)!` for `x^(2n−1)` (B the Bernoulli numbers), rounded.
const TANH_C: [f64; 12] = [
    -0.3333333333333333,
    0.13333333333333333,
    -0.05396825396825397,
    0.021869488536155203,
    -0.008863235529902197,
    0.003592128036572481,
    -0.0014558343870513183,
    0.000590027440945586,
    -0.00023912911424355248,
    9.691537956929451e-05,
    -3.927832388331683e-05,
    1.5918905069328964e-05,
];

/// `ln(5/3)/2`: above this `|x|` [`tanh`] uses `t = e^{2|x|} − 1`, below it the series.
const TANH_EXP_ABOVE: f64 = 0.255_412_811_882_995_3;
/// `ln 3 / 2`: above this `|x|` the form `1 − 2/(t + 2)`, below it `t/(t + 2)`.
const TANH_ONE_MINUS_ABOVE: f64 = 0.549_306_144_334_054_8;
/// Below this `|x|` the series' first six terms suffice.
const TANH_SHORT_BELOW: f64 = 0.03125;

/// `e^x − 1` from [`exp_parts`]'s `(scale, tmp)`, accurate for small `x` too: `scale − 1`
/// is exact while `scale ∈ [1/2, 2]`, and at `x ≈ 0` `scale = 1` and the result is `tmp`,
/// whose leading term is `r = x` exactly.
#[inline(always)]
fn expm1_combine<T: Lane>(scale: T, tmp: T) -> T {
    (scale - T::splat(1.0)) + scale * tmp
}

/// The numerator of `tanh |x|` over `t + 2`: `t/(t + 2)`, or the `2` of `1 − 2/(t + 2)`.
#[inline(always)]
fn tanh_numerator(a: f64, t: f64) -> f64 {
    if a > TANH_ONE_MINUS_ABOVE {
        2.0
    } else {
        t
    }
}

/// `tanh |x|` from the quotient `q` = numerator / `(t + 2)`.
#[inline(always)]
fn tanh_from_quotient(a: f64, q: f64) -> f64 {
    if a > TANH_ONE_MINUS_ABOVE {
        1.0 - q
    } else {
        q
    }
}

// The series `x + x·z·p(z)`, `z = x²`, `p = Σ c_k z^(k−1)`. The terms fall by (x/(π/2))²
// each: ≤ 0.0265 for x ≤ ln(5/3)/2, where 12 terms (to x^25) leave a remainder below 2^-62
// relative; ≤ 4e-4 for x < 1/32, where 6 terms (to x^13) leave one below 2^-58 relative
// (0.03 ulp). Estrin's scheme keeps the dependency chain short; its rounding only touches the
// tail x·z·p (≤ x/30), not x.

/// `tanh |x|` from the series: `a + a·z·p` with `a = |x|`, `z = a²`.
#[inline(always)]
fn tanh_series<T: Lane>(a: T, z: T, p: T) -> T {
    a + (a * z) * p
}

/// `p(z)` to `x^13`, for `|x| < 1/32`.
#[inline(always)]
fn tanh_p_short<T: Lane>(z: T, z2: T) -> T {
    let c = TANH_C.map(T::splat);
    (c[0] + c[1] * z) + z2 * ((c[2] + c[3] * z) + z2 * (c[4] + c[5] * z))
}

/// `p(z)` to `x^25`, for `1/32 ≤ |x| ≤ ln(5/3)/2`.
#[inline(always)]
fn tanh_p_long<T: Lane>(z: T, z2: T) -> T {
    let c = TANH_C.map(T::splat);
    let z4 = z2 * z2;
    let q0 = (c[0] + c[1] * z) + z2 * (c[2] + c[3] * z);
    let q1 = (c[4] + c[5] * z) + z2 * (c[6] + c[7] * z);
    let q2 = (c[8] + c[9] * z) + z2 * (c[10] + c[11] * z);
    q0 + z4 * (q1 + z4 * q2)
}

/// `tanh x` with one table exponential; `libm::tanh` for `|x| ≥ 22` (where it is ±1) and NaN.
#[inline(always)]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(a < 22.0) {
        return libm::tanh(x);
    }
    // Above ln(5/3)/2, libm's two forms with a more accurate t = e^{2|x|} − 1 (near 1,
    // 1 − 2/(t + 2) keeps the small 2/(t + 2) accurate); below, where libm loses up to
    // 2 ulp, the odd Taylor series (no division, ≈ 0.5 ulp).
    let y = if a > TANH_EXP_ABOVE {
        let (scale, tmp) = exp_parts(2.0 * a);
        let t = expm1_combine(scale, tmp);
        tanh_from_quotient(a, tanh_numerator(a, t) / (t + 2.0))
    } else {
        let z = a * a;
        let z2 = z * z;
        let p = if a < TANH_SHORT_BELOW { tanh_p_short(z, z2) } else { tanh_p_long(z, z2) };
        tanh_series(a, z, p)
    };
    if x.is_sign_negative() {
        -y
    } else {
        y
    }
}

#[cfg(test)]
mod tests;
