//! Helpers shared by the crate's unit tests.

/// xorshift64* (Vigna 2016): a small deterministic generator, so that randomised tests
/// reproduce exactly.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// Uniform in `0..n`.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Sign changes of a sequence, counting only swings from beyond `threshold` on one side to
/// beyond it on the other (as the flight report's chatter figure does).
pub fn sign_changes(values: &[f64], threshold: f64) -> usize {
    // The side of the last value beyond the threshold: none yet, below (false), above (true).
    let mut last: Option<bool> = None;
    let mut changes = 0;
    for &v in values {
        if v.abs() >= threshold {
            let above = v > 0.0;
            if last.is_some_and(|l| l != above) {
                changes += 1;
            }
            last = Some(above);
        }
    }
    changes
}
