//! Accuracy of `fmath` against double-double references (≈ 100 correct bits), beside `libm`'s
//! accuracy on the same arguments; identity of the trigonometric functions with `libm`.
//!
//! Bounds: the module notes derive ≤ 0.5 ulp (final rounding) + ≤ 0.02 ulp (truncation,
//! table and intermediate roundings) for `exp` and `ln`, so the tests assert 0.52 ulp. For
//! `tanh` the derivation gives ≲ 1.6 ulp (as `libm`'s own, whose source states "up to 2ulp
//! error in [0.1, 0.2554]"); the test asserts ≤ 2 ulp **and** no more than `libm`'s largest
//! error on the same arguments.

use super::tables::{EXP_HI, EXP_TAIL, LOG_C_HI, LOG_C_LO, LOG_INVC};
use super::*;

// ---------- double-double arithmetic (exact transformations, no FMA needed) ----------

#[derive(Clone, Copy, Debug)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a; // 2^27 + 1
    let hi = c - (c - a);
    (hi, a - hi)
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    Dd(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

impl Dd {
    fn from(x: f64) -> Self {
        Dd(x, 0.0)
    }
    fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.0, o.0);
        let t = two_sum(self.1, o.1);
        let s = two_sum(s.0, s.1 + t.0);
        two_sum(s.0, s.1 + t.1)
    }
    fn neg(self) -> Dd {
        Dd(-self.0, -self.1)
    }
    fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }
    fn mul(self, o: Dd) -> Dd {
        let p = two_prod(self.0, o.0);
        two_sum(p.0, p.1 + (self.0 * o.1 + self.1 * o.0))
    }
    fn mul_f(self, x: f64) -> Dd {
        self.mul(Dd::from(x))
    }
    fn div(self, o: Dd) -> Dd {
        let q1 = self.0 / o.0;
        let r = self.sub(o.mul_f(q1));
        let q2 = r.0 / o.0;
        let r = r.sub(o.mul_f(q2));
        let q3 = r.0 / o.0;
        two_sum(q1, q2).add(Dd::from(q3))
    }
}

/// ln 2 to ~160 bits in three doubles.
const LN2_3: [f64; 3] = [std::f64::consts::LN_2, 2.3190468138462996e-17, 5.707708438416212e-34];

/// `e^y − 1` by its Taylor series, for `|y| ≤ 1` (40 terms: `1/40! < 2^-159`).
fn dd_expm1_series(y: Dd) -> Dd {
    let mut term = y;
    let mut sum = y;
    for n in 2..40 {
        term = term.mul(y).div(Dd::from(n as f64));
        sum = sum.add(term);
    }
    sum
}

/// `e^x` in double-double: `x = k ln2 + r`, `e^r = (e^{r/2^10})^(2^10)`.
fn dd_exp(x: Dd) -> Dd {
    let k = (x.0 / LN2_3[0]).round();
    let r = x.sub(two_prod(k, LN2_3[0])).sub(two_prod(k, LN2_3[1])).sub(Dd::from(k * LN2_3[2]));
    let small = Dd(r.0 / 1024.0, r.1 / 1024.0);
    let mut e = dd_expm1_series(small).add(Dd::from(1.0));
    for _ in 0..10 {
        e = e.mul(e);
    }
    let s = 2f64.powi(k as i32 / 2);
    let s2 = 2f64.powi(k as i32 - k as i32 / 2);
    Dd(e.0 * s * s2, e.1 * s * s2)
}

/// `ln x` in double-double: the series of `ln(1 + d)` near 1, else one Newton step on `exp`.
fn dd_ln(x: f64) -> Dd {
    let d = x - 1.0;
    if d.abs() < 1.0 / 64.0 && (0.5..=2.0).contains(&x) {
        let d = Dd::from(d);
        let mut pow = d;
        let mut sum = d;
        for n in 2..40 {
            pow = pow.mul(d);
            let t = pow.div(Dd::from(n as f64));
            sum = if n % 2 == 0 { sum.sub(t) } else { sum.add(t) };
        }
        return sum;
    }
    let y0 = libm::log(x);
    // y = y0 + (x e^{−y0} − 1) − (x e^{−y0} − 1)²/2: error O(ε³).
    let t = dd_exp(Dd::from(-y0)).mul_f(x).sub(Dd::from(1.0));
    Dd::from(y0).add(t).sub(t.mul(t).mul_f(0.5))
}

fn dd_tanh(x: f64) -> Dd {
    let a = x.abs();
    let y = if a < 0.5 {
        let t = dd_expm1_series(Dd::from(2.0 * a));
        t.div(t.add(Dd::from(2.0)))
    } else {
        let e = dd_exp(Dd::from(2.0 * a));
        e.sub(Dd::from(1.0)).div(e.add(Dd::from(1.0)))
    };
    if x < 0.0 {
        y.neg()
    } else {
        y
    }
}

/// `|got − want|` in units of the last place of `want`'s high part.
fn ulps(got: f64, want: Dd) -> f64 {
    let e = ((got - want.0) - want.1).abs();
    // ulp = 2^(exponent − 52) for a normal high part, 2^-1074 for a subnormal one.
    let top = want.0.abs().to_bits() & 0x7FF0_0000_0000_0000;
    let ulp = if top == 0 { f64::from_bits(1) } else { f64::from_bits(top) * f64::EPSILON };
    e / ulp
}

/// A deterministic sequence in [lo, hi): a 64-bit LCG.
fn samples(lo: f64, hi: f64, n: usize, seed: u64) -> impl Iterator<Item = f64> {
    let mut s = seed;
    (0..n).map(move |_| {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
    })
}

/// Largest ulp error of `f` and of `g` (the `libm` counterpart) over `xs`.
fn worst(
    xs: impl Iterator<Item = f64>,
    f: impl Fn(f64) -> f64,
    g: impl Fn(f64) -> f64,
    r: impl Fn(f64) -> Dd,
) -> (f64, f64, f64) {
    let (mut wf, mut wg, mut at) = (0.0f64, 0.0f64, 0.0);
    for x in xs {
        let want = r(x);
        let ef = ulps(f(x), want);
        if ef > wf {
            wf = ef;
            at = x;
        }
        wg = wg.max(ulps(g(x), want));
    }
    eprintln!("largest error: {wf:.3} ulp at {at:e}; libm {wg:.3} ulp");
    (wf, wg, at)
}

#[test]
fn tables_are_what_they_claim() {
    for i in 0..128 {
        // (HI (1 + TAIL))^128 = 2^i to the accuracy of double-double powering (≈ 2^-99).
        let v = Dd::from(EXP_HI[i]).add(Dd::from(EXP_HI[i]).mul_f(EXP_TAIL[i]));
        let mut p = v;
        for _ in 0..7 {
            p = p.mul(p);
        }
        let rel = (p.0 - 2f64.powi(i as i32)) / 2f64.powi(i as i32) + p.1 / 2f64.powi(i as i32);
        assert!(rel.abs() < 2f64.powi(-95), "EXP table {i}: {rel:e}");
        // HI is the nearest double: the remainder is at most half an ulp.
        assert!(EXP_TAIL[i].abs() * EXP_HI[i] <= 0.5 * f64::EPSILON * EXP_HI[i] * 1.0000001);
        // INVC has ≤ 10 significant bits, and e^{C_HI + C_LO} · INVC = 1.
        assert_eq!(LOG_INVC[i].to_bits() & ((1 << 43) - 1), 0, "LOG_INVC[{i}] has too many bits");
        let e = dd_exp(Dd(LOG_C_HI[i], LOG_C_LO[i])).mul_f(LOG_INVC[i]).sub(Dd::from(1.0));
        // dd_exp is good to ≈ 2^-94 (ten squarings of a 2^-104 series); the table must be too.
        assert!(e.0.abs() < 2f64.powi(-90), "LOG table {i}: {:e}", e.0);
        // Every z of piece i has |z·INVC − 1| < 2^-7, the range log1p_tail is good for.
        let lo = f64::from_bits(0x3FE6_0000_0000_0000 + ((i as u64) << 45));
        let hi = f64::from_bits(0x3FE6_0000_0000_0000 + ((i as u64 + 1) << 45));
        for z in [lo, hi] {
            assert!((z * LOG_INVC[i] - 1.0).abs() <= 0.0078125, "piece {i}: {}", z * LOG_INVC[i] - 1.0);
        }
    }
}

#[test]
fn exp_is_within_0_52_ulp() {
    // The ranges that occur — the FTDO's |σ̃1|^(β−1) = e^{(β−1) ln|σ̃1|} with
    // ln|σ̃1| ∈ [−745, 70] and β − 1 ∈ (−0.5, 1), tanh's e^{2|s|} up to e^44 — and all of
    // the fast range, densest near 0.
    let ranges = [(-708.0, 708.0), (-50.0, 50.0), (-1.0, 1.0), (-1e-3, 1e-3), (-1e-12, 1e-12)];
    for (k, (lo, hi)) in ranges.into_iter().enumerate() {
        let (wf, wg, at) = worst(samples(lo, hi, 200_000, 7 + k as u64), exp, libm::exp, |x| dd_exp(Dd::from(x)));
        assert!(wf <= 0.52, "exp on [{lo}, {hi}]: {wf} ulp at {at} (libm: {wg})");
    }
    assert_eq!(exp(0.0), 1.0);
    for x in [708.0, 709.7, 710.0, -708.0, -745.0, -746.0, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(exp(x).to_bits(), libm::exp(x).to_bits(), "x = {x}");
    }
    assert!(exp(f64::NAN).is_nan());
}

#[test]
fn ln_is_within_0_52_ulp() {
    let mut xs: Vec<f64> = samples(0.5, 2.0, 200_000, 1).collect();
    xs.extend(samples(1.0 - 1e-2, 1.0 + 1e-2, 100_000, 2));
    xs.extend(samples(1.0 - 1e-9, 1.0 + 1e-9, 20_000, 3));
    // Logarithmically spread over every normal exponent (σ̃1 from 1e-300 to 1e30 and beyond).
    xs.extend(samples(-1022.0, 1023.0, 200_000, 4).map(|e| 2f64.powf(e)));
    let (wf, wg, at) = worst(xs.into_iter(), ln, libm::log, dd_ln);
    assert!(wf <= 0.52, "ln: {wf} ulp at {at} (libm: {wg})");
    assert_eq!(ln(1.0), 0.0);
    for x in [0.0, -0.0, -1.0, 5e-324, 1e-310, f64::INFINITY] {
        assert_eq!(ln(x).to_bits(), libm::log(x).to_bits(), "x = {x}");
    }
    assert!(ln(f64::NAN).is_nan() && ln(-2.0).is_nan());
}

#[test]
fn tanh_is_no_worse_than_libm() {
    // The controllers' s2 and s3 are mostly below 1e-2 in steady state and reach a few
    // units in transients; (0.02, 0.04) straddles the switch between the short and long
    // series, (0.1, 0.6) the switches between the series and the two exponential forms.
    let ranges = [(-22.0, 22.0), (-3.0, 3.0), (0.1, 0.6), (0.02, 0.04), (-1e-3, 1e-3), (-1e-300, 1e-300)];
    for (k, (lo, hi)) in ranges.into_iter().enumerate() {
        let (wf, wg, at) = worst(samples(lo, hi, 200_000, 11 + k as u64), tanh, libm::tanh, dd_tanh);
        assert!(wf <= 2.0 && wf <= wg.max(0.52), "tanh on [{lo}, {hi}]: {wf} ulp at {at}, libm {wg}");
    }
    for x in [0.0, -0.0, 22.0, -30.0, f64::INFINITY, f64::NEG_INFINITY, 5e-324, -5e-324] {
        assert_eq!(tanh(x).to_bits(), libm::tanh(x).to_bits(), "x = {x}");
    }
    assert!(tanh(f64::NAN).is_nan());
}

#[test]
fn trig_equals_libm_bit_for_bit() {
    // Headings reach ~25 rad in 100 s, disturbance phases ~70 rad; cover the small and
    // medium reductions, the points next to multiples of π/2 and the libm fallback.
    let mut xs: Vec<f64> = samples(-100.0, 100.0, 300_000, 5).collect();
    xs.extend(samples(-8.0, 8.0, 200_000, 6));
    xs.extend(samples(-3e6, 3e6, 50_000, 8));
    for k in -200..=200 {
        let m = k as f64 * std::f64::consts::FRAC_PI_2;
        let b = m.to_bits();
        xs.extend((0..8).map(|d| f64::from_bits(b.wrapping_add(d).wrapping_sub(4))));
    }
    xs.extend([0.0, -0.0, 1e-300, 5e-324, 1e-8, 2f64.powi(-27), 1e300, f64::INFINITY, f64::NAN]);
    for x in xs {
        let (s, c) = sincos(x);
        let want = (libm::sin(x), libm::cos(x));
        assert_eq!(s.to_bits(), want.0.to_bits(), "sincos({x}).0");
        assert_eq!(c.to_bits(), want.1.to_bits(), "sincos({x}).1");
        assert_eq!(sin(x).to_bits(), want.0.to_bits(), "sin({x})");
        assert_eq!(cos(x).to_bits(), want.1.to_bits(), "cos({x})");
    }
}

#[test]
fn two_lane_functions_equal_the_scalar_ones_bit_for_bit() {
    use wide::f64x2;
    // Arguments of every kind the scalar functions branch on: the table ranges, the points
    // next to 1 (ln's series) and to ±708 (exp's limit), subnormals, zeros, infinities and
    // NaN, paired with each other so that a lane that falls back shares its pair with one
    // that does not.
    let mut xs: Vec<f64> = samples(-750.0, 750.0, 40_000, 21).collect();
    xs.extend(samples(-2.0, 2.0, 40_000, 22));
    xs.extend(samples(-1022.0, 1023.0, 40_000, 23).map(|e| 2f64.powf(e)));
    xs.extend(samples(0.98, 1.02, 20_000, 24));
    xs.extend(samples(-0.7, 0.7, 40_000, 25));
    xs.extend(samples(-0.05, 0.05, 20_000, 26));
    #[rustfmt::skip]
    let edges = [
        708.0f64, -708.0, 1.0 - 0.0078125, 1.0 + 0.0078125, 1.0, f64::MIN_POSITIVE,
        super::TANH_EXP_ABOVE, -super::TANH_EXP_ABOVE, super::TANH_ONE_MINUS_ABOVE, super::TANH_SHORT_BELOW, 22.0, -22.0,
    ];
    for edge in edges {
        let b = edge.to_bits();
        xs.extend((0..8).map(|d| f64::from_bits(b.wrapping_add(d).wrapping_sub(4))));
    }
    xs.extend([0.0, -0.0, 5e-324, -5e-324, 1e-310, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN]);
    let n = xs.len();
    for (j, &x0) in xs.iter().enumerate() {
        // Each argument beside its neighbour and beside one far off in the list.
        for x1 in [xs[(j + 1) % n], xs[(j * 7919 + 13) % n]] {
            let v = f64x2::new([x0, x1]);
            let [e0, e1] = exp_x2(v).to_array();
            assert_eq!(
                (e0.to_bits(), e1.to_bits()),
                (exp(x0).to_bits(), exp(x1).to_bits()),
                "exp_x2([{x0:e}, {x1:e}])"
            );
            let [l0, l1] = ln_x2(v).to_array();
            assert_eq!((l0.to_bits(), l1.to_bits()), (ln(x0).to_bits(), ln(x1).to_bits()), "ln_x2([{x0:e}, {x1:e}])");
            let [t0, t1] = tanh_x2(v).to_array();
            assert_eq!(
                (t0.to_bits(), t1.to_bits()),
                (tanh(x0).to_bits(), tanh(x1).to_bits()),
                "tanh_x2([{x0:e}, {x1:e}])"
            );
        }
    }
}

#[test]
fn two_lane_sin_and_cos_equal_the_scalar_ones_bit_for_bit() {
    use wide::f64x2;
    // Every path of the scalar reduction, paired with each other: the kernels alone, the
    // fixed multiples of π/2 up to 9π/4 (and their high-word exceptions), the medium case
    // with and without refinement next to multiples of π/2, the libm fallback, tiny, zero,
    // infinite and NaN arguments.
    let mut xs: Vec<f64> = samples(-100.0, 100.0, 60_000, 31).collect();
    xs.extend(samples(-8.0, 8.0, 60_000, 32));
    xs.extend(samples(-1.0, 1.0, 20_000, 33));
    xs.extend(samples(-3e6, 3e6, 10_000, 34));
    for k in -40..=40 {
        let b = (k as f64 * std::f64::consts::FRAC_PI_4).to_bits();
        xs.extend((0..8).map(|d| f64::from_bits(b.wrapping_add(d).wrapping_sub(4))));
    }
    for ix in
        [0x3e46a09e_u32, 0x3fe921fb, 0x4002d97c, 0x400f6a7a, 0x4012d97c, 0x4015fdbc, 0x401921fb, 0x401c463b, 0x413921fb]
    {
        for hi in [ix - 1, ix, ix + 1] {
            for lo in [0u32, 0x5444_2d18, u32::MAX] {
                let v = f64::from_bits((hi as u64) << 32 | lo as u64);
                xs.extend([v, -v]);
            }
        }
    }
    xs.extend([0.0, -0.0, 1e-300, 5e-324, 1e-8, 1e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN]);
    let n = xs.len();
    for (j, &x0) in xs.iter().enumerate() {
        // Beside its neighbour, one far off in the list, and a point a millisecond on (the
        // pairs the exogenous signals take: two instants of one sinusoid).
        for x1 in [xs[(j + 1) % n], xs[(j * 7919 + 13) % n], x0 + 1e-3] {
            let (s, c) = sincos_x2(f64x2::new([x0, x1]));
            let bits = |v: f64x2| v.to_array().map(f64::to_bits);
            let want = |x: f64| (sincos(x).0.to_bits(), sincos(x).1.to_bits());
            let (w0, w1) = (want(x0), want(x1));
            assert_eq!(bits(s), [w0.0, w1.0], "sin of [{x0:e}, {x1:e}]");
            assert_eq!(bits(c), [w0.1, w1.1], "cos of [{x0:e}, {x1:e}]");
            let v = f64x2::new([x0, x1]);
            // Against `sin` and `cos` themselves (their tiny-argument cut differs from sincos's).
            let each = |f: fn(f64) -> f64| [f(x0).to_bits(), f(x1).to_bits()];
            assert_eq!(bits(sin_or_cos_x2(v, false)), each(sin), "sin_or_cos_x2([{x0:e}, {x1:e}], false)");
            assert_eq!(bits(sin_or_cos_x2(v, true)), each(cos), "sin_or_cos_x2([{x0:e}, {x1:e}], true)");
        }
    }
}
