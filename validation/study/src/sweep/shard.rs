//! `--shard i/n`: a deterministic partition of a sweep's work units.
//!
//! Shard `i` of `n` (1-based, as Slurm's `SLURM_ARRAY_TASK_ID` with
//! `--array=1-n`) takes the units whose index `u` has `u mod n = i − 1`.
//! A unit is one case, or with `--continuation` one chain of cases (a chain
//! never spans shards, since each case starts from its predecessor). The
//! round-robin spreads big and small cases over all shards; the `n` shards
//! together cover every unit exactly once.

use std::str::FromStr;

use crate::StudyError;

/// Shard `index` of `count`, `1 ≤ index ≤ count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// The whole sweep as one shard.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Whether unit `unit` (0-based) belongs to this shard.
    pub fn contains(self, unit: usize) -> bool {
        unit % self.count == self.index - 1
    }

    /// Whether this shard is the whole sweep.
    pub fn is_all(self) -> bool {
        self.count == 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = StudyError;

    /// Parses `i/n` ([`StudyError::Shard`] names the part that is wrong).
    fn from_str(s: &str) -> Result<Self, StudyError> {
        let err = |why: &'static str| StudyError::Shard {
            input: s.to_string(),
            why,
        };
        let (i, n) = s.split_once('/').ok_or_else(|| err("no `/`"))?;
        let i: usize = i
            .trim()
            .parse()
            .map_err(|_| err("i is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| err("n is not a whole number"))?;
        if n == 0 {
            return Err(err("n must be at least 1"));
        }
        if i == 0 || i > n {
            return Err(err("i must lie in 1..=n"));
        }
        Ok(Shard { index: i, count: n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects() {
        assert_eq!(
            "2/4".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 4 }
        );
        assert_eq!("1/1".parse::<Shard>().unwrap(), Shard::ALL);
        for bad in ["0/3", "4/3", "3", "a/3", "1/0", "-1/3", "1/3/5", ""] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.contains("1 ≤ i ≤ n"), "{bad}: {e}");
        }
    }

    #[test]
    fn shards_partition_the_units() {
        for n in 1..=7 {
            let shards: Vec<Shard> = (1..=n).map(|i| Shard { index: i, count: n }).collect();
            for u in 0..50 {
                let owners = shards.iter().filter(|s| s.contains(u)).count();
                assert_eq!(owners, 1, "unit {u} of {n} shards");
            }
        }
        let s = Shard { index: 2, count: 3 };
        let mine: Vec<usize> = (0..10).filter(|&u| s.contains(u)).collect();
        assert_eq!(mine, [1, 4, 7]);
    }
}
