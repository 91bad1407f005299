//! Eight single-precision lanes with the few operations the sphere cover's bound takes
//! ([`super::spheres_obstacles`]), on two backends: `wide`'s [`f32x8`], which runs on every
//! target (two SSE2 halves on x86-64, two NEON halves on aarch64, one AVX register where the
//! build enables AVX), and on x86-64 [`Avx`], one AVX register, for CPUs that have AVX under
//! a build that does not assume it.
//!
//! # Behaviour
//! Both backends do the same IEEE single-precision operations in the same order (no fused
//! multiply-add on either: a multiply and an add round twice on every CPU), so a kernel
//! written once over [`Lanes`] gives the same bits on both; a test checks it. Which one runs
//! is decided per call by [`std::is_x86_feature_detected`], which caches the CPU's answer.
//!
//! # Cost
//! On this project's 2-core AMD EPYC VM the cover's bound took 95 M instructions with
//! `wide`'s SSE2 halves and 52 M with the AVX backend on 30 seeded 5-box plans, the whole
//! bench 704 M and 652 M (callgrind on `PLANNERS_QUICK=1 cargo bench --bench planners --
//! pipeline`, measured as the backend was added).

use std::ops::{Add, Mul, Sub};
use wide::f32x8;

/// Eight f32 lanes.
pub trait Lanes: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    fn splat(value: f32) -> Self;
    fn from_wide(value: f32x8) -> Self;
    fn sqrt(self) -> Self;
    /// The lesser lane of each pair, `other` where either is NaN (SSE's `minps`).
    fn min(self, other: Self) -> Self;
    /// The greater lane of each pair, `other` where either is NaN (SSE's `maxps`).
    fn max(self, other: Self) -> Self;
    fn abs(self) -> Self;
    /// Whether any lane is below `other`'s (false where either is NaN).
    fn any_below(self, other: Self) -> bool;
    fn to_array(self) -> [f32; 8];
}

impl Lanes for f32x8 {
    #[inline(always)]
    fn splat(value: f32) -> Self {
        f32x8::splat(value)
    }

    #[inline(always)]
    fn from_wide(value: f32x8) -> Self {
        value
    }

    #[inline(always)]
    fn sqrt(self) -> Self {
        f32x8::sqrt(self)
    }

    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.fast_min(other)
    }

    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.fast_max(other)
    }

    #[inline(always)]
    fn abs(self) -> Self {
        f32x8::abs(self)
    }

    #[inline(always)]
    fn any_below(self, other: Self) -> bool {
        self.simd_lt(other).any()
    }
    #[inline(always)]
    fn to_array(self) -> [f32; 8] {
        f32x8::to_array(self)
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::Avx;

#[cfg(target_arch = "x86_64")]
mod avx {
    //! The AVX backend. Its operations are only ever inlined into a function compiled with
    //! AVX enabled ([`super::super::spheres_obstacles`] calls it through one), which the
    //! safety comments rely on.
    use super::Lanes;
    use std::arch::x86_64::{
        __m256, _CMP_LT_OQ, _mm256_add_ps, _mm256_and_ps, _mm256_cmp_ps, _mm256_loadu_ps,
        _mm256_max_ps, _mm256_min_ps, _mm256_movemask_ps, _mm256_mul_ps, _mm256_set1_ps,
        _mm256_sqrt_ps, _mm256_storeu_ps, _mm256_sub_ps,
    };
    use std::ops::{Add, Mul, Sub};
    use wide::f32x8;

    /// Eight f32 lanes in one AVX register.
    #[derive(Debug, Clone, Copy)]
    pub struct Avx(__m256);

    // SAFETY (every `unsafe` block below): an `Avx` exists only inside a function compiled
    // with AVX enabled, called after `is_x86_feature_detected!("avx")`.
    impl Add for Avx {
        type Output = Avx;
        #[inline(always)]
        fn add(self, other: Avx) -> Avx {
            Avx(unsafe { _mm256_add_ps(self.0, other.0) })
        }
    }

    impl Sub for Avx {
        type Output = Avx;
        #[inline(always)]
        fn sub(self, other: Avx) -> Avx {
            Avx(unsafe { _mm256_sub_ps(self.0, other.0) })
        }
    }

    impl Mul for Avx {
        type Output = Avx;
        #[inline(always)]
        fn mul(self, other: Avx) -> Avx {
            Avx(unsafe { _mm256_mul_ps(self.0, other.0) })
        }
    }

    impl Lanes for Avx {
        #[inline(always)]
        fn splat(value: f32) -> Self {
            Avx(unsafe { _mm256_set1_ps(value) })
        }

        #[inline(always)]
        fn from_wide(value: f32x8) -> Self {
            let lanes = value.to_array();
            Avx(unsafe { _mm256_loadu_ps(lanes.as_ptr()) })
        }

        #[inline(always)]
        fn sqrt(self) -> Self {
            Avx(unsafe { _mm256_sqrt_ps(self.0) })
        }

        #[inline(always)]
        fn min(self, other: Self) -> Self {
            Avx(unsafe { _mm256_min_ps(self.0, other.0) })
        }

        #[inline(always)]
        fn max(self, other: Self) -> Self {
            Avx(unsafe { _mm256_max_ps(self.0, other.0) })
        }

        #[inline(always)]
        fn abs(self) -> Self {
            let magnitude = f32::from_bits(i32::MAX as u32);
            Avx(unsafe { _mm256_and_ps(self.0, _mm256_set1_ps(magnitude)) })
        }

        #[inline(always)]
        fn any_below(self, other: Self) -> bool {
            unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, other.0)) != 0 }
        }
        #[inline(always)]
        fn to_array(self) -> [f32; 8] {
            let mut lanes = [0.0; 8];
            unsafe { _mm256_storeu_ps(lanes.as_mut_ptr(), self.0) };
            lanes
        }
    }
}
