//! The seeded order in which parameter sets are tried: every combination of the varied
//! parameters' values is a tuple of indices, one per varied parameter (in file order).
//!
//! The generator is ChaCha8 seeded by `seed_from_u64` (a fixed, portable algorithm), and every
//! integer draw is written out here (`below`) instead of relying on a library's distribution,
//! whose values may change between versions: the same file, count and seed give the same
//! variants on every platform and with every later build.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use std::collections::BTreeSet;

/// Up to this many combinations, all of them are shuffled and tried in that order, so that a
/// range too small for the count is found out exactly (and says how many it can give).
pub const SHUFFLE_LIMIT: u128 = 1 << 18;

/// How the next combination is chosen.
enum Mode {
    /// Every combination, in a shuffled order.
    Shuffled { order: Vec<u64>, next: usize },
    /// Independent draws, skipping combinations drawn before, at most `left` more.
    Random { seen: BTreeSet<Vec<u64>>, left: u64 },
}

/// The combinations to try, in the seeded order.
pub struct Sampler {
    counts: Vec<u64>,
    rng: ChaCha8Rng,
    mode: Mode,
    total: u128,
}

/// A uniform draw from `0..n` (`n > 0`) by rejection: exact, and fixed by the generator's
/// output alone.
fn below(rng: &mut ChaCha8Rng, n: u64) -> u64 {
    let zone = n * (u64::MAX / n);
    loop {
        let x = rng.next_u64();
        if x < zone {
            return x % n;
        }
    }
}

impl Sampler {
    /// A sampler over `counts[i]` values of each varied parameter (each at least 1), for a
    /// run that needs `wanted` variants.
    pub fn new(counts: Vec<u64>, seed: u64, wanted: usize) -> Sampler {
        let total = counts
            .iter()
            .fold(1u128, |acc, &c| acc.saturating_mul(u128::from(c)));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mode = if total <= SHUFFLE_LIMIT {
            let n = total as u64;
            let mut order: Vec<u64> = (0..n).collect();
            // Fisher-Yates, from the end.
            for i in (1..order.len()).rev() {
                let j = below(&mut rng, i as u64 + 1) as usize;
                order.swap(i, j);
            }
            Mode::Shuffled { order, next: 0 }
        } else {
            Mode::Random {
                seen: BTreeSet::new(),
                left: 20 * wanted as u64 + 1000,
            }
        };
        Sampler {
            counts,
            rng,
            mode,
            total,
        }
    }

    /// The number of combinations (saturating).
    pub fn total(&self) -> u128 {
        self.total
    }

    /// True when every combination is tried before the sampler runs out.
    pub fn exhaustive(&self) -> bool {
        matches!(self.mode, Mode::Shuffled { .. })
    }

    /// Combination number `index` in mixed radix (the first varied parameter most
    /// significant).
    fn decode(&self, mut index: u64) -> Vec<u64> {
        let mut out = vec![0; self.counts.len()];
        for (slot, &c) in out.iter_mut().zip(&self.counts).rev() {
            *slot = index % c;
            index /= c;
        }
        out
    }

    /// The next combination to try, or `None` when there are no more.
    pub fn next_choice(&mut self) -> Option<Vec<u64>> {
        match &mut self.mode {
            Mode::Shuffled { order, next } => {
                let index = *order.get(*next)?;
                *next += 1;
                Some(self.decode(index))
            }
            Mode::Random { seen, left } => {
                while *left > 0 {
                    *left -= 1;
                    let choice: Vec<u64> = self
                        .counts
                        .iter()
                        .map(|&c| below(&mut self.rng, c))
                        .collect();
                    if seen.insert(choice.clone()) {
                        return Some(choice);
                    }
                }
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shuffled_order_visits_every_combination_once() {
        let mut s = Sampler::new(vec![3, 4, 2], 7, 5);
        assert!(s.exhaustive());
        let mut seen = BTreeSet::new();
        while let Some(c) = s.next_choice() {
            assert!(c[0] < 3 && c[1] < 4 && c[2] < 2);
            assert!(seen.insert(c));
        }
        assert_eq!(seen.len(), 24);
    }

    #[test]
    fn the_seed_fixes_the_order() {
        let take = |seed| {
            let mut s = Sampler::new(vec![1000, 1000], seed, 10);
            (0..10)
                .map(|_| s.next_choice().unwrap())
                .collect::<Vec<_>>()
        };
        assert!(!Sampler::new(vec![1000, 1000], 1, 10).exhaustive());
        assert_eq!(take(1), take(1));
        assert_ne!(take(1), take(2));
        let mut a = Sampler::new(vec![5, 6], 3, 1);
        let mut b = Sampler::new(vec![5, 6], 3, 1);
        for _ in 0..30 {
            assert_eq!(a.next_choice(), b.next_choice());
        }
    }

    /// `below` is uniform: every residue of a small range turns up about equally often.
    #[test]
    fn below_is_uniform() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut hits = [0u32; 7];
        for _ in 0..70_000 {
            hits[below(&mut rng, 7) as usize] += 1;
        }
        for h in hits {
            assert!((9_400..10_600).contains(&h), "{hits:?}");
        }
    }
}
