//! The unit tests' reproducible pseudo-random numbers: Marsaglia's xorshift64 (shifts 13, 7,
//! 17), one generator for every module's tests instead of a copy in each.

pub struct Xorshift(u64);

impl Xorshift {
    /// A generator from a nonzero seed.
    pub fn new(seed: u64) -> Xorshift {
        Xorshift(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        let x = &mut self.0;
        *x ^= *x << 13;
        *x ^= *x >> 7;
        *x ^= *x << 17;
        *x
    }

    /// Uniform in [0, 1), from the top 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
