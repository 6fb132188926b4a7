//! Reproducible random streams.
//!
//! Every random draw in spurlab comes from a ChaCha8 stream whose key is derived from
//! (study seed, stage, path), where the path names the task (case index, generation,
//! individual, sample …). A task therefore draws the same numbers whichever thread runs it and
//! in whatever order: results do not depend on the thread count.
//!
//! The key is the BLAKE3 hash of the little-endian seed, the stage name and the path words, so
//! distinct tasks get unrelated streams (no overlapping counters as with `set_stream` offsets).

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;

/// Stage names that take part in the key, so stages never share streams.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    Ga,
    Cmaes,
    De,
    MonteCarlo,
    Dynamics,
    /// The tolerance samples of a robust objective ([`crate::tolerance::robust`]).
    Robust,
}

impl Stage {
    fn name(self) -> &'static str {
        match self {
            Stage::Ga => "ga",
            Stage::Cmaes => "cmaes",
            Stage::De => "de",
            Stage::MonteCarlo => "monte-carlo",
            Stage::Dynamics => "dynamics",
            Stage::Robust => "robust",
        }
    }
}

/// The stream word of a named task (a case): its name's hash, so that adding, removing or
/// reordering other cases does not change the numbers this one draws.
pub fn name_word(name: &str) -> u64 {
    let hash = blake3::hash(name.as_bytes());
    u64::from_le_bytes(hash.as_bytes()[..8].try_into().expect("8 bytes"))
}

/// The stream of task `path` of `stage` under study seed `seed`.
pub fn stream(seed: u64, stage: Stage, path: &[u64]) -> ChaCha8Rng {
    let mut hasher = blake3::Hasher::new();
    hasher.update(b"spurlab-stream-v1");
    hasher.update(&seed.to_le_bytes());
    hasher.update(stage.name().as_bytes());
    for word in path {
        hasher.update(&word.to_le_bytes());
    }
    ChaCha8Rng::from_seed(*hasher.finalize().as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn same_task_same_numbers_other_task_other_numbers() {
        let draw = |path: &[u64]| {
            let mut rng = stream(7, Stage::Ga, path);
            (0..4).map(|_| rng.random::<u64>()).collect::<Vec<_>>()
        };
        assert_eq!(draw(&[1, 2]), draw(&[1, 2]));
        assert_ne!(draw(&[1, 2]), draw(&[2, 1]));
        let mut other = stream(7, Stage::MonteCarlo, &[1, 2]);
        assert_ne!(other.random::<u64>(), draw(&[1, 2])[0]);
    }
}
