//! Shards of an experiment: `--shard i/N` names part `i` of a deterministic partition of the
//! cell indices into `N` parts, so that `N` processes (the pods of an Indexed Job) can each
//! run one and their outputs merge into the whole experiment.
//!
//! # Behaviour
//! Shard `i` of `N` is the contiguous range `⌊i·total/N⌋ .. ⌊(i+1)·total/N⌋`: the shards
//! cover every cell once, in index order, and their sizes differ by at most one (a shard is
//! empty when `N` exceeds the cells). Contiguous ranges let a shard run as `from_cell` /
//! `to_cell` streams; the balance between pods of unequal cells is left to the service's
//! replicas, which the shards' streams share.

use std::fmt;
use std::ops::Range;
use std::str::FromStr;

/// Most shards an experiment may be split into.
pub const MAX_SHARDS: usize = 10_000;

/// Shard `index` of `count`, as `--shard index/count` gives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// The whole experiment as one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// This shard's cells of an experiment of `total` cells.
    pub fn cells(&self, total: usize) -> Range<usize> {
        let bound = |part: usize| {
            let exact = total as u128 * part as u128 / self.count as u128;
            usize::try_from(exact).expect("a bound is at most total")
        };
        bound(self.index)..bound(self.index + 1)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `i/N` with `0 <= i < N <= MAX_SHARDS`; the error says which rule `text` breaks.
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let (index, count) = text
            .split_once('/')
            .ok_or_else(|| format!("expected i/N (shard i of N, e.g. 0/4), got {text:?}"))?;
        let number = |part: &str, name: &str| {
            part.trim().parse::<usize>().map_err(|_| {
                format!("{name} = {part:?}: expected a whole number >= 0 (i/N, e.g. 0/4)")
            })
        };
        let index = number(index, "i")?;
        let count = number(count, "N")?;
        if count == 0 || count > MAX_SHARDS {
            return Err(format!("N = {count}: must be between 1 and {MAX_SHARDS}"));
        }
        if index >= count {
            return Err(format!(
                "i = {index}: must be less than N = {count} (shards are numbered 0 to N - 1)"
            ));
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shards_cover_every_cell_once_in_order_with_sizes_within_one() {
        for total in [0, 1, 7, 24, 1000] {
            for count in [1, 2, 3, 5, 24, 31] {
                let ranges: Vec<Range<usize>> = (0..count)
                    .map(|index| Shard { index, count }.cells(total))
                    .collect();
                let all: Vec<usize> = ranges.iter().cloned().flatten().collect();
                assert_eq!(
                    all,
                    (0..total).collect::<Vec<_>>(),
                    "{total} cells, {count} shards"
                );
                let sizes: Vec<usize> = ranges.iter().map(ExactSizeIterator::len).collect();
                let (least, most) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(
                    most - least <= 1,
                    "{total} cells, {count} shards: {sizes:?}"
                );
            }
        }
    }

    #[test]
    fn a_shard_is_the_same_range_every_time() {
        let shard: Shard = "2/5".parse().unwrap();
        assert_eq!(shard, Shard { index: 2, count: 5 });
        assert_eq!(shard.cells(24), 9..14);
        assert_eq!(shard.to_string(), "2/5");
        assert_eq!(Shard::WHOLE.cells(24), 0..24);
    }

    #[test]
    fn bad_shard_specs_say_the_rule_they_break() {
        for (text, message) in [
            ("3", "expected i/N (shard i of N, e.g. 0/4), got \"3\""),
            (
                "a/4",
                "i = \"a\": expected a whole number >= 0 (i/N, e.g. 0/4)",
            ),
            (
                "-1/4",
                "i = \"-1\": expected a whole number >= 0 (i/N, e.g. 0/4)",
            ),
            (
                "1/x",
                "N = \"x\": expected a whole number >= 0 (i/N, e.g. 0/4)",
            ),
            ("0/0", "N = 0: must be between 1 and 10000"),
            ("0/10001", "N = 10001: must be between 1 and 10000"),
            (
                "4/4",
                "i = 4: must be less than N = 4 (shards are numbered 0 to N - 1)",
            ),
        ] {
            assert_eq!(text.parse::<Shard>().unwrap_err(), message, "{text}");
        }
    }
}
