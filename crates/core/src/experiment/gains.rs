//! The gain shapes of the report's §3.1: one scalar strength for every control point, a
//! strength increasing with the joint index, or strengths drawn from a Gaussian between 0
//! and 1.
//!
//! # Behaviour
//! With base strength `b` and control points `i = 0..10`: `Scalar` is `b` everywhere;
//! `Increasing` is `b (i + 1) / 10`; `Gaussian` is `b x_i` with each `x_i` drawn from
//! N(0.5, 0.25²), redrawn until it lies in [0, 1]. The draws come from a ChaCha8 stream
//! seeded by the cell's seed and the gain it is for, so ζ and η of one cell differ and the
//! same seed always draws the same gains.
//!
//! # Cost
//! Ten draws (a few more when one is redrawn); no allocation.

use crate::planner::apf::Gain;
use crate::robot::CONTROL_POINT_COUNT;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How a strength is spread over the control points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainShape {
    Scalar,
    Increasing,
    Gaussian,
}

impl GainShape {
    pub const ALL: [GainShape; 3] = [
        GainShape::Scalar,
        GainShape::Increasing,
        GainShape::Gaussian,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            GainShape::Scalar => "scalar",
            GainShape::Increasing => "increasing",
            GainShape::Gaussian => "gaussian",
        }
    }
}

/// Which gain a Gaussian draw is for, so ζ and η of one seed are drawn apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainStream {
    Attractive,
    Repulsive,
}

/// The Gaussian's mean and standard deviation before truncation to [0, 1].
const GAUSSIAN_MEAN: f64 = 0.5;
const GAUSSIAN_DEVIATION: f64 = 0.25;

/// The gain of `shape` with base strength `base`, drawn (for `Gaussian`) from `seed`.
pub fn shaped_gain(shape: GainShape, base: f64, seed: u64, stream: GainStream) -> Gain {
    match shape {
        GainShape::Scalar => Gain::Uniform(base),
        GainShape::Increasing => Gain::PerPoint(std::array::from_fn(|i| {
            base * (i + 1) as f64 / CONTROL_POINT_COUNT as f64
        })),
        GainShape::Gaussian => {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(stream as u64 + 1);
            Gain::PerPoint(std::array::from_fn(|_| base * unit_gaussian(&mut rng)))
        }
    }
}

/// One draw of N(0.5, 0.25²) truncated to [0, 1] by redrawing (Box–Muller).
fn unit_gaussian(rng: &mut ChaCha8Rng) -> f64 {
    loop {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        let normal = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        let x = GAUSSIAN_MEAN + GAUSSIAN_DEVIATION * normal;
        if (0.0..=1.0).contains(&x) {
            return x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn per_point(gain: Gain) -> [f64; CONTROL_POINT_COUNT] {
        std::array::from_fn(|i| gain.at(i))
    }

    #[test]
    fn scalar_is_the_base_everywhere() {
        assert_eq!(
            shaped_gain(GainShape::Scalar, 2.0, 9, GainStream::Attractive),
            Gain::Uniform(2.0)
        );
    }

    #[test]
    fn increasing_rises_with_the_joint_index_to_the_base() {
        let g = per_point(shaped_gain(
            GainShape::Increasing,
            2.0,
            0,
            GainStream::Attractive,
        ));
        assert!((g[0] - 0.2).abs() < 1e-12);
        assert!((g[9] - 2.0).abs() < 1e-12);
        assert!(g.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn gaussian_draws_lie_in_the_unit_range_scaled_and_follow_the_seed() {
        let draw = |seed, stream| per_point(shaped_gain(GainShape::Gaussian, 3.0, seed, stream));
        let a = draw(1, GainStream::Attractive);
        assert_eq!(
            a,
            draw(1, GainStream::Attractive),
            "the same seed draws the same"
        );
        assert_ne!(
            a,
            draw(2, GainStream::Attractive),
            "another seed draws others"
        );
        assert_ne!(a, draw(1, GainStream::Repulsive), "ζ and η are drawn apart");
        assert!(a.iter().all(|g| (0.0..=3.0).contains(g)), "{a:?}");
    }

    #[test]
    fn gaussian_draws_centre_on_half_with_the_stated_spread() {
        let draws: Vec<f64> = (0..2000)
            .flat_map(|seed| {
                per_point(shaped_gain(
                    GainShape::Gaussian,
                    1.0,
                    seed,
                    GainStream::Attractive,
                ))
            })
            .collect();
        let n = draws.len() as f64;
        let mean = draws.iter().sum::<f64>() / n;
        let deviation = (draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        assert!((mean - 0.5).abs() < 0.01, "mean {mean}");
        // Truncating N(0.5, 0.25²) at ±2σ leaves a deviation of about 0.22.
        assert!((0.2..0.24).contains(&deviation), "deviation {deviation}");
    }
}
