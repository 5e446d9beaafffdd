//! Sharding long runs over many machines (Slurm array jobs, Downward Lab runs): shard K of N
//! takes the sequences (or datagen's chunks) whose offset from the first is K-1 modulo N.
//!
//! Interleaving rather than contiguous blocks keeps the shards' work alike (late seeds are no
//! slower than early ones, but a row's cost varies along the seeds less than between blocks)
//! and, because the offset alone decides a sequence's shard, a shard's sequences for 100
//! sequences are among its sequences for 200: a shard resumes into a longer run as an unsharded
//! run does.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Shard `index` (from 1) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Shard {
    /// Which shard, from 1.
    pub index: usize,
    /// How many shards the run is cut into.
    pub count: usize,
}

impl Shard {
    /// Whether the item `offset` places after the first (a sequence's seed minus the first seed,
    /// a chunk's number) is this shard's.
    pub fn holds(self, offset: u64) -> bool {
        offset % self.count as u64 == (self.index - 1) as u64
    }

    /// How many of `items` items (offsets `0..items`) this shard holds.
    pub fn share_of(self, items: u64) -> u64 {
        (0..items).filter(|&o| self.holds(o)).count() as u64
    }

    /// The shard that holds `offset` among `count` shards.
    pub fn of(offset: u64, count: usize) -> Shard {
        Shard { index: (offset % count as u64) as usize + 1, count }
    }

    /// The part of a results file's name that says which shard it holds: `shard-2-of-8`.
    pub fn file_tag(self) -> String {
        format!("shard-{}-of-{}", self.index, self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let usage = "write it K/N: shard K (from 1) of N, e.g. 3/8";
        let (k, n) = s.split_once('/').ok_or_else(|| format!("`{s}` is not a shard: {usage}"))?;
        let number = |part: &str, what: &str| -> Result<usize, String> {
            part.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{s}`: {what} `{part}` is not a whole number; {usage}"))
        };
        let (index, count) = (number(k, "K")?, number(n, "N")?);
        if count == 0 {
            return Err(format!("`{s}`: a run is cut into at least 1 shard (N = 0)"));
        }
        if index == 0 || index > count {
            return Err(format!(
                "`{s}`: K counts the shards from 1 to N = {count}, so {index} is none of them"
            ));
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_part_every_offset_between_them_once() {
        for count in 1..=7 {
            for offset in 0..50u64 {
                let holders: Vec<usize> =
                    (1..=count).filter(|&index| Shard { index, count }.holds(offset)).collect();
                assert_eq!(holders, vec![Shard::of(offset, count).index], "offset {offset} of {count}");
            }
            let shares: u64 = (1..=count).map(|index| Shard { index, count }.share_of(23)).sum();
            assert_eq!(shares, 23);
        }
    }

    #[test]
    fn a_shard_of_a_shorter_run_is_part_of_the_same_shard_of_a_longer_one() {
        let s = Shard { index: 3, count: 4 };
        let short: Vec<u64> = (0..10).filter(|&o| s.holds(o)).collect();
        let long: Vec<u64> = (0..20).filter(|&o| s.holds(o)).collect();
        assert_eq!(short, [2, 6]);
        assert!(long.starts_with(&short));
    }

    #[test]
    fn shards_are_written_k_of_n_from_one() {
        assert_eq!("3/8".parse::<Shard>(), Ok(Shard { index: 3, count: 8 }));
        assert_eq!("1/1".parse::<Shard>().map(|s| s.to_string()), Ok("1/1".into()));
        assert_eq!(Shard { index: 2, count: 8 }.file_tag(), "shard-2-of-8");
        for (bad, says) in [
            ("0/4", "from 1 to N = 4"),
            ("5/4", "so 5 is none"),
            ("1/0", "at least 1 shard"),
            ("a/4", "K `a` is not a whole number"),
            ("1/x", "N `x` is not a whole number"),
            ("-1/4", "not a whole number"),
            ("3", "is not a shard"),
            ("", "is not a shard"),
        ] {
            let e = bad.parse::<Shard>().expect_err(bad);
            assert!(e.contains(says), "{bad}: {e}");
        }
    }
}
