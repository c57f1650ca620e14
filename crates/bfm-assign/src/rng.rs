//! A 64-bit linear congruential generator (Knuth's MMIX constants): deterministic numbers
//! for the exact assignment's random edges and the unit tests.

/// The generator's state; every call advances it by one step.
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// The next state.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0
    }

    /// A number in `0..n` (`n ≥ 1`), from the state's high 31 bits.
    pub(crate) fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() >> 33) % n as u64) as usize
    }
}
