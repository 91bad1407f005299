//! The statistics of a setting's cells: the reach rate with its Wilson score interval,
//! nearest-rank percentiles, and the convergence curve's median and quartiles over cells.
//!
//! # Behaviour
//! All functions are pure and total: empty inputs give `None` (or an empty curve) rather
//! than NaN, and NaN values are never produced from finite ones.
//!
//! # Cost
//! Percentiles sort a copy of their input, O(n log n); the convergence bands evaluate every
//! curve at every common row, O(curves × rows × log points).

/// z for a two-sided 95 % interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of `successes` in `trials` at `z` (Wilson 1927): unlike the
/// normal approximation it stays inside [0, 1] and is honest at 0 and at `trials`.
/// `None` for no trials.
pub fn wilson_interval(successes: usize, trials: usize, z: f64) -> Option<(f64, f64)> {
    if trials == 0 {
        return None;
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

/// The nearest-rank `p`-th percentile (0 < p ≤ 100): the smallest value with at least p %
/// of the values at or below it. `None` for no values.
pub fn percentile(values: &[f64], p: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    Some(sorted[rank.clamp(1, sorted.len()) - 1])
}

/// The median: the mean of the two middle values for an even count. `None` for no values.
pub fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mid = sorted.len() / 2;
    Some(if sorted.len() % 2 == 1 {
        sorted[mid]
    } else {
        (sorted[mid - 1] + sorted[mid]) / 2.0
    })
}

/// The median and quartiles of several curves on common rows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConvergenceBands {
    pub rows: Vec<usize>,
    pub median: Vec<f64>,
    pub q1: Vec<f64>,
    pub q3: Vec<f64>,
}

/// Puts every curve (`(row, value)` pairs, rows increasing) on at most `points` common rows
/// from 0 to the last row of the longest curve, each curve holding its value at the latest
/// row at or before the common one (and its last value after it ends), and gives the
/// median and quartiles (the medians of the lower and upper halves' nearest ranks: the 25th
/// and 75th nearest-rank percentiles) at each row.
pub fn convergence_bands(curves: &[&[(usize, f64)]], points: usize) -> ConvergenceBands {
    let curves: Vec<&[(usize, f64)]> = curves.iter().copied().filter(|c| !c.is_empty()).collect();
    let Some(last) = curves.iter().filter_map(|c| c.last().map(|p| p.0)).max() else {
        return ConvergenceBands::default();
    };
    let rows = super::cell::downsampled_rows(last + 1, points);
    let mut bands = ConvergenceBands {
        rows: rows.clone(),
        ..ConvergenceBands::default()
    };
    for row in rows {
        let values: Vec<f64> = curves.iter().map(|c| value_at(c, row)).collect();
        bands.median.push(median(&values).unwrap_or(f64::NAN));
        bands.q1.push(percentile(&values, 25.0).unwrap_or(f64::NAN));
        bands.q3.push(percentile(&values, 75.0).unwrap_or(f64::NAN));
    }
    bands
}

/// The curve's value at the latest point at or before `row` (its first before it starts).
fn value_at(curve: &[(usize, f64)], row: usize) -> f64 {
    let after = curve.partition_point(|p| p.0 <= row);
    curve[after.saturating_sub(1)].1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 5e-4
    }

    #[test]
    fn wilson_matches_published_values_and_stays_in_the_unit_range() {
        // Newcombe (1998), table I: 81 of 263 gives 0.2553 to 0.3662.
        let (low, high) = wilson_interval(81, 263, Z_95).unwrap();
        assert!(close(low, 0.2553) && close(high, 0.3662), "{low} {high}");
        // 0 of 10: 0 to 0.2775; 10 of 10: 0.7225 to 1.
        let (low, high) = wilson_interval(0, 10, Z_95).unwrap();
        assert!(low == 0.0 && close(high, 0.2775), "{low} {high}");
        let (low, high) = wilson_interval(10, 10, Z_95).unwrap();
        assert!(
            close(low, 0.7225) && close(high, 1.0) && high <= 1.0,
            "{low} {high}"
        );
        assert_eq!(wilson_interval(0, 0, Z_95), None);
    }

    #[test]
    fn percentiles_use_the_nearest_rank() {
        let values = [15.0, 20.0, 35.0, 40.0, 50.0];
        assert_eq!(percentile(&values, 5.0), Some(15.0));
        assert_eq!(percentile(&values, 30.0), Some(20.0));
        assert_eq!(percentile(&values, 40.0), Some(20.0));
        assert_eq!(percentile(&values, 50.0), Some(35.0));
        assert_eq!(percentile(&values, 95.0), Some(50.0));
        assert_eq!(percentile(&values, 100.0), Some(50.0));
        assert_eq!(percentile(&[], 50.0), None);
    }

    #[test]
    fn the_median_averages_the_middle_pair_of_an_even_count() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&[]), None);
    }

    #[test]
    fn bands_hold_each_curve_after_it_ends_and_order_the_quartiles() {
        let short: &[(usize, f64)] = &[(0, 3.0), (2, 1.0)];
        let long: &[(usize, f64)] = &[(0, 4.0), (5, 2.0), (10, 0.5)];
        let flat: &[(usize, f64)] = &[(0, 2.0), (10, 2.0)];
        let bands = convergence_bands(&[short, long, flat], 32);
        assert_eq!(bands.rows, (0..=10).collect::<Vec<_>>());
        assert_eq!(bands.median[0], 3.0);
        // Row 3: short holds 1.0, long is still at 4.0, flat 2.0.
        assert_eq!(bands.median[3], 2.0);
        assert_eq!((bands.q1[3], bands.q3[3]), (1.0, 4.0));
        // Row 10: 1.0, 0.5, 2.0.
        assert_eq!(bands.median[10], 1.0);
        for i in 0..bands.rows.len() {
            assert!(bands.q1[i] <= bands.median[i] && bands.median[i] <= bands.q3[i]);
        }
        assert_eq!(convergence_bands(&[], 32), ConvergenceBands::default());
    }
}
