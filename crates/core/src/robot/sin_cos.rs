//! The sines and cosines of eight angles, four at a time, which forward kinematics takes for
//! the joints: `wide`'s [`f64x4::sin_cos`] on every target, and on x86-64 CPUs with AVX2 the
//! same algorithm in one AVX register, for a build that does not assume AVX (the service's,
//! which runs on any x86-64; there `wide` runs two SSE2 halves and has no SSE2 instruction
//! for rounding or for 64-bit integer lanes, so it builds them from several).
//!
//! # Behaviour
//! `wide`'s algorithm, from Agner Fog's vector class library: the angle less the nearest
//! multiple of π/2 (in three parts, for precision), one polynomial of degree 5 in x² for the
//! sine and one for the cosine, then the quadrant's swap and signs. The AVX2 kernel does the
//! same IEEE operations in the same order, with no fused multiply-add (as `wide` does on a
//! build without FMA: a multiply and an add round twice), so it gives the same bits; a test
//! checks it. It takes angles of magnitude below [`AVX2_RANGE`], far beyond any joint
//! angle, where the quadrant's number fits the mantissa of `2⁵² + quadrant`; eight angles of
//! which any is larger, infinite or NaN go to `wide`. Which one runs is decided per call by
//! [`std::is_x86_feature_detected`], which caches the CPU's answer.
//!
//! # Cost
//! On this project's 2-core AMD EPYC VM, over the 57,466 forward kinematics of 30 seeded
//! 5-box plans (callgrind, `PLANNERS_QUICK=1 cargo bench --bench planners -- pipeline`), the
//! seven joints' sines and cosines took 35.2 M instructions with `wide`'s SSE2 halves (612 a
//! call) and 12.2 M with the AVX2 kernel (213 a call, 65 of them the range check, the CPU
//! test and the copies in and out).

use wide::f64x4;

/// The magnitude below which the AVX2 kernel takes an angle, rad (2⁵⁰).
pub const AVX2_RANGE: f64 = 1_125_899_906_842_624.0;

/// The sines and the cosines of `angles`, lane by lane, four at a time: the bits of
/// [`f64x4::sin_cos`] in this build (on x86-64 one that does not assume FMA).
pub fn sin_cos8(angles: [f64; 8]) -> ([f64; 8], [f64; 8]) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && angles.iter().all(|a| a.abs() < AVX2_RANGE) {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { avx2::sin_cos8(angles) };
    }
    with_wide(angles)
}

/// [`sin_cos8`] for a caller compiled for AVX2, which the CPU has: the AVX2 kernel for
/// angles in its range without the CPU test, inlined into such a caller. (`sin_cos8` keeps
/// its own range test: calling this from it left this a call in the forward kinematics too,
/// 9.9 M instructions on the 30 quick 5-box problems.)
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
pub unsafe fn sin_cos8_with_avx2(angles: [f64; 8]) -> ([f64; 8], [f64; 8]) {
    if angles.iter().all(|a| a.abs() < AVX2_RANGE) {
        // SAFETY: the caller guarantees AVX2.
        return unsafe { avx2::sin_cos8(angles) };
    }
    with_wide(angles)
}

/// [`sin_cos8`] by `wide`'s [`f64x4::sin_cos`], on every target.
fn with_wide(angles: [f64; 8]) -> ([f64; 8], [f64; 8]) {
    let half = |lanes: [f64; 4]| {
        let (sines, cosines) = f64x4::from(lanes).sin_cos();
        (sines.to_array(), cosines.to_array())
    };
    let [low, high] = halves(angles);
    joined(half(low), half(high))
}

/// Eight angles as their two halves of four.
fn halves(angles: [f64; 8]) -> [[f64; 4]; 2] {
    let [a, b, c, d, e, f, g, h] = angles;
    [[a, b, c, d], [e, f, g, h]]
}

/// Two halves' sines and cosines as one eight's.
fn joined(
    (low_sines, low_cosines): ([f64; 4], [f64; 4]),
    (high_sines, high_cosines): ([f64; 4], [f64; 4]),
) -> ([f64; 8], [f64; 8]) {
    let join = |low: [f64; 4], high: [f64; 4]| {
        std::array::from_fn(|i| if i < 4 { low[i] } else { high[i - 4] })
    };
    (join(low_sines, high_sines), join(low_cosines, high_cosines))
}

#[cfg(target_arch = "x86_64")]
// The constants are written as `wide` writes them, digit for digit, so that they can be
// compared with its source; the compiler rounds them to the same doubles.
#[allow(clippy::excessive_precision)]
mod avx2 {
    //! `wide`'s `f64x4::sin_cos` for angles below [`super::AVX2_RANGE`], in AVX2. Each step
    //! names the line of `wide` it follows.
    use std::arch::x86_64::{
        __m256d, _MM_FROUND_NO_EXC, _MM_FROUND_TO_NEAREST_INT, _mm256_add_epi64, _mm256_add_pd,
        _mm256_and_pd, _mm256_and_si256, _mm256_andnot_pd, _mm256_blendv_pd, _mm256_castpd_si256,
        _mm256_castsi256_pd, _mm256_cmpeq_epi64, _mm256_loadu_pd, _mm256_mul_pd, _mm256_round_pd,
        _mm256_set1_epi64x, _mm256_set1_pd, _mm256_setzero_si256, _mm256_slli_epi64,
        _mm256_storeu_pd, _mm256_sub_pd, _mm256_xor_pd, _mm256_xor_si256,
    };

    // wide 1.7's constants of `f64x4::sin_cos`.
    const P0_SIN: f64 = -1.666_666_666_666_663_072_95E-1;
    const P1_SIN: f64 = 8.333_333_333_322_118_588_78E-3;
    const P2_SIN: f64 = -1.984_126_982_958_953_859_96E-4;
    const P3_SIN: f64 = 2.755_731_362_138_572_452_13E-6;
    const P4_SIN: f64 = -2.505_074_776_285_780_728_66E-8;
    const P5_SIN: f64 = 1.589_623_015_765_465_680_60E-10;
    const P0_COS: f64 = 4.166_666_666_666_659_292_18E-2;
    const P1_COS: f64 = -1.388_888_888_887_305_641_16E-3;
    const P2_COS: f64 = 2.480_158_728_885_170_453_48E-5;
    const P3_COS: f64 = -2.755_731_417_929_673_881_12E-7;
    const P4_COS: f64 = 2.087_570_084_197_473_167_78E-9;
    const P5_COS: f64 = -1.135_853_652_138_768_173_00E-11;
    const DP1: f64 = 7.853_981_554_508_209_228_515_625E-1 * 2.0;
    const DP2: f64 = 7.946_627_356_147_928_367_14E-9 * 2.0;
    const DP3: f64 = 3.061_616_997_868_382_943_07E-17 * 2.0;
    const TWO_OVER_PI: f64 = 2.0 / std::f64::consts::PI;
    /// 2⁵²: added to a whole number below it, the sum's low mantissa bits are that number.
    const MANTISSA_SHIFT: f64 = 4_503_599_627_370_496.0;

    /// `c.mul_add(x, a)` of `wide` without FMA: `c · x + a`, rounded twice.
    #[inline(always)]
    unsafe fn mul_add(c: __m256d, x: __m256d, a: __m256d) -> __m256d {
        unsafe { _mm256_add_pd(_mm256_mul_pd(c, x), a) }
    }

    /// `a − y · dp`, as `y.mul_neg_add(dp, a)` of `wide` without FMA.
    #[inline(always)]
    unsafe fn less_multiple(a: __m256d, y: __m256d, dp: f64) -> __m256d {
        unsafe { _mm256_sub_pd(a, _mm256_mul_pd(y, _mm256_set1_pd(dp))) }
    }

    /// `wide`'s `polynomial_5!` (Estrin's scheme) in `x` with coefficients `c`.
    #[inline(always)]
    unsafe fn polynomial_5(x: __m256d, c: [f64; 6]) -> __m256d {
        unsafe {
            let [c0, c1, c2, c3, c4, c5] = c.map(|v| _mm256_set1_pd(v));
            let x2 = _mm256_mul_pd(x, x);
            let x4 = _mm256_mul_pd(x2, x2);
            let low = mul_add(c1, x, c0);
            let high = mul_add(mul_add(c5, x, c4), x4, low);
            mul_add(mul_add(c3, x, c2), x2, high)
        }
    }

    /// [`super::sin_cos8`] in two AVX registers.
    ///
    /// # Safety
    /// The CPU has AVX2, and every angle's magnitude is below [`super::AVX2_RANGE`].
    #[target_feature(enable = "avx2")]
    pub unsafe fn sin_cos8(angles: [f64; 8]) -> ([f64; 8], [f64; 8]) {
        let [low, high] = super::halves(angles);
        // SAFETY: as this function's.
        unsafe { super::joined(sin_cos4(low), sin_cos4(high)) }
    }

    /// Four of them.
    #[inline(always)]
    unsafe fn sin_cos4(angles: [f64; 4]) -> ([f64; 4], [f64; 4]) {
        unsafe {
            let angle = _mm256_loadu_pd(angles.as_ptr());
            let sign_bit = _mm256_set1_pd(-0.0);
            // let xa = self.abs();
            let xa = _mm256_andnot_pd(sign_bit, angle);
            // let y = (xa * TWO_OVER_PI).round_ties_even();
            let y = _mm256_round_pd::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(
                _mm256_mul_pd(xa, _mm256_set1_pd(TWO_OVER_PI)),
            );
            // let q = y.round_int(); only q's two lowest bits are used below, and y is a
            // whole number in [0, 2⁵²), so 2⁵² + y carries them in its lowest bits.
            let q = _mm256_castpd_si256(_mm256_add_pd(y, _mm256_set1_pd(MANTISSA_SHIFT)));
            // let x = y.mul_neg_add(DP3, y.mul_neg_add(DP2, y.mul_neg_add(DP1, xa)));
            let x = less_multiple(less_multiple(less_multiple(xa, y, DP1), y, DP2), y, DP3);
            let x2 = _mm256_mul_pd(x, x);
            let s = polynomial_5(x2, [P0_SIN, P1_SIN, P2_SIN, P3_SIN, P4_SIN, P5_SIN]);
            let c = polynomial_5(x2, [P0_COS, P1_COS, P2_COS, P3_COS, P4_COS, P5_COS]);
            // s = (x * x2).mul_add(s, x);
            let s = mul_add(_mm256_mul_pd(x, x2), s, x);
            // c = (x2 * x2).mul_add(c, x2.mul_neg_add(0.5, 1.0));
            let one_less_half_x2 =
                _mm256_sub_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(x2, _mm256_set1_pd(0.5)));
            let c = mul_add(_mm256_mul_pd(x2, x2), c, one_less_half_x2);
            // The overflow case (q > 2⁵⁵) cannot arise below AVX2_RANGE.
            // let swap = !((q & 1).simd_eq(0)); as a blend mask, where q is even.
            let one = _mm256_set1_epi64x(1);
            let even = _mm256_castsi256_pd(_mm256_cmpeq_epi64(
                _mm256_and_si256(q, one),
                _mm256_setzero_si256(),
            ));
            // sin1 = swap.select(c, s); sin1.flip_signs((q << 62) ^ self)
            let sin_sign = _mm256_xor_si256(_mm256_slli_epi64::<62>(q), _mm256_castpd_si256(angle));
            let sine = _mm256_xor_pd(
                _mm256_blendv_pd(c, s, even),
                _mm256_and_pd(_mm256_castsi256_pd(sin_sign), sign_bit),
            );
            // cos1 = swap.select(s, c) ^ (((q + 1) & 2) << 62)
            let cos_sign = _mm256_slli_epi64::<62>(_mm256_and_si256(
                _mm256_add_epi64(q, one),
                _mm256_set1_epi64x(2),
            ));
            let cosine = _mm256_xor_pd(_mm256_blendv_pd(s, c, even), _mm256_castsi256_pd(cos_sign));
            // Finite angles only: wide's NaN for infinities does not arise.
            let (mut sines, mut cosines) = ([0.0; 4], [0.0; 4]);
            _mm256_storeu_pd(sines.as_mut_ptr(), sine);
            _mm256_storeu_pd(cosines.as_mut_ptr(), cosine);
            (sines, cosines)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// `wide`'s sines and cosines of `angles`, as bits.
    fn wide_bits(angles: [f64; 8]) -> [[u64; 8]; 2] {
        let (s, c) = with_wide(angles);
        [s.map(f64::to_bits), c.map(f64::to_bits)]
    }

    /// Random joint angles, angles within 1e-15 of the odd multiples of π/4 (where the
    /// quadrant changes), angles spread over the whole range, and a few special ones.
    fn cases() -> Vec<[f64; 8]> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        let quarter = std::f64::consts::FRAC_PI_4;
        let mut cases: Vec<[f64; 8]> = Vec::new();
        for _ in 0..20_000 {
            cases.push(std::array::from_fn(|_| rng.random_range(-7.0..=7.0)));
            cases.push(std::array::from_fn(|_| {
                let k = rng.random_range(-40..=40) * 2 + 1;
                f64::from(k) * quarter * (1.0 + rng.random_range(-1e-15..=1e-15))
            }));
            cases.push(std::array::from_fn(|_| {
                let spread = rng.random_range(0.0..=1.0_f64).powi(8);
                rng.random_range(-AVX2_RANGE..AVX2_RANGE) * spread
            }));
        }
        cases.push([
            0.0,
            -0.0,
            1e-300,
            -5e-324,
            -AVX2_RANGE * 0.999,
            3.0,
            -3.0,
            1e-8,
        ]);
        cases
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_kernel_gives_wides_bits() {
        if !std::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: the kernel cannot run here");
            return;
        }
        for angles in cases() {
            // SAFETY: AVX2 is detected above, and every case is below AVX2_RANGE.
            let (s, c) = unsafe { avx2::sin_cos8(angles) };
            let bits = [s.map(f64::to_bits), c.map(f64::to_bits)];
            assert_eq!(bits, wide_bits(angles), "{angles:?}");
        }
    }

    #[test]
    fn angles_out_of_the_kernels_range_get_wides_answer() {
        for angles in [
            [AVX2_RANGE, 1.0, 2.0, 3.0, 0.1, 0.2, 0.3, 0.4],
            [0.1, 0.2, 0.3, 0.4, f64::NAN, 1.0, 2.0, 3.0],
            [
                0.5,
                f64::INFINITY,
                f64::NEG_INFINITY,
                -1e300,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        ] {
            let (s, c) = sin_cos8(angles);
            let bits = [s.map(f64::to_bits), c.map(f64::to_bits)];
            assert_eq!(bits, wide_bits(angles), "{angles:?}");
        }
    }

    #[test]
    fn sines_and_cosines_are_those_of_the_angles() {
        for angles in cases().into_iter().step_by(3).take(5_000) {
            let (s, c) = sin_cos8(angles);
            for k in 0..8 {
                let a = angles[k];
                assert!((s[k] - a.sin()).abs() <= 2.0 * f64::EPSILON, "{a}");
                assert!((c[k] - a.cos()).abs() <= 2.0 * f64::EPSILON, "{a}");
            }
        }
    }
}
