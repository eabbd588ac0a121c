//! Totality of the seeded generator (`random`): `SplitMix64` matches the published reference
//! outputs of Vigna's `splitmix64.c`; its state advances by `SplitMix64::GOLDEN` per draw and
//! `from_state(state())` continues the stream; the float conversions are the exact 53-bit forms
//! their docs state (`next_f64` in [0, 1), `next_f64_nonzero` in (0, 1], `next_f64_open` in
//! (0, 1)); `SplitMix64::uniform` is in [lo, hi) for any finite lo < hi, also for bounds near
//! ±`MAX` whose width overflows, and for a sum that rounds up to hi.
//!
//! Entry points (properties in parentheses):
//!
//! - `SplitMix64` (`splitmix_reference`, `splitmix_state`, `splitmix_ranges`,
//!   `splitmix_uniform_extremes`): `SplitMix64::new`, `SplitMix64::mix`,
//!   `SplitMix64::from_state`, `SplitMix64::state`, `SplitMix64::next_u64`,
//!   `SplitMix64::next_f64`, `SplitMix64::next_f64_nonzero`, `SplitMix64::next_f64_open`,
//!   `SplitMix64::uniform`.

mod support_total;

use obscura_core::random::SplitMix64;
use proptest::prelude::*;
use support_total::*;

/// 2⁵³: the number of distinct 53-bit uniforms.
const TWO_POW_53: f64 = 9_007_199_254_740_992.0;

/// The published first outputs of SplitMix64 from seed 0 (Vigna's reference `splitmix64.c`);
/// the first is the finaliser of the first state, `GOLDEN`.
#[test]
fn splitmix_reference() {
    let mut r = SplitMix64::new(0);
    assert_eq!(r.next_u64(), 0xe220_a839_7b1d_cdaf);
    assert_eq!(r.next_u64(), 0x6e78_9e6a_a1b9_65f4);
    assert_eq!(r.next_u64(), 0x06c4_5d18_8009_454f);
    assert_eq!(SplitMix64::mix(SplitMix64::GOLDEN), 0xe220_a839_7b1d_cdaf);
}

#[test]
fn splitmix_uniform_extremes() {
    let mut r = SplitMix64::new(7);
    for (lo, hi) in [
        (-f64::MAX, f64::MAX),
        (1.0, 2.0),
        (-1.0, 1.0),
        (0.0, f64::from_bits(1)),
    ] {
        for _ in 0..1000 {
            let x = r.uniform(lo, hi);
            assert!(x >= lo && x < hi, "uniform({lo:e}, {hi:e}) = {x:e}");
        }
    }
    // A sum that rounds up to hi: 1 + ε·u rounds to 1 + ε for u > ½, which the correction
    // replaces by 1, the only float in [1, 1 + ε).
    let mut g = SplitMix64::new(0);
    for _ in 0..64 {
        let x = g.uniform(1.0, 1.0 + f64::EPSILON);
        assert!(x == 1.0, "uniform(1, 1 + ε) = {x:e}");
    }
}

/// The state after `n` draws is seed + n·GOLDEN (mod 2⁶⁴), and a generator rebuilt from it
/// continues the same stream.
fn splitmix_state(seed: u64, n: u8) {
    let mut r = SplitMix64::new(seed);
    assert_eq!(r.state(), SplitMix64::from_state(seed).state());
    for _ in 0..n {
        r.next_u64();
    }
    assert_eq!(
        r.state(),
        seed.wrapping_add(u64::from(n).wrapping_mul(SplitMix64::GOLDEN))
    );
    let mut twin = SplitMix64::from_state(r.state());
    for _ in 0..4 {
        assert_eq!(r.next_u64(), twin.next_u64());
    }
}

fn splitmix_ranges(seed: u64, lo: f64, hi: f64) {
    let mut r = SplitMix64::new(seed);
    let mut twin = SplitMix64::new(seed);
    for _ in 0..8 {
        let u = r.next_f64();
        assert!((0.0..1.0).contains(&u), "next_f64 = {u}");
        assert_eq!(u, (twin.next_u64() >> 11) as f64 / TWO_POW_53);
    }
    for _ in 0..8 {
        let u = r.next_f64_nonzero();
        assert!(u > 0.0 && u <= 1.0, "next_f64_nonzero = {u}");
        assert_eq!(u, ((twin.next_u64() >> 11) + 1) as f64 / TWO_POW_53);
    }
    for _ in 0..8 {
        let u = r.next_f64_open();
        assert!(u > 0.0 && u < 1.0, "next_f64_open = {u}");
        // (k + ½)/2⁵³: the midpoints of the 2⁵³ cells of [0, 1), a set symmetric about ½.
        let k = (twin.next_u64() >> 11) as f64;
        assert_eq!(u, (k + 0.5) / TWO_POW_53);
    }
    for _ in 0..8 {
        let x = r.uniform(lo, hi);
        if lo.is_finite() && hi.is_finite() {
            if lo < hi {
                assert!(x >= lo && x < hi, "uniform({lo:e}, {hi:e}) = {x:e}");
            } else if lo == hi {
                assert_eq!(x, lo);
            }
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn splitmix_state_prop(seed in any::<u64>(), n in any::<u8>()) {
        splitmix_state(seed, n);
    }

    #[test]
    fn splitmix_ranges_prop(seed in any::<u64>(), lo in f64::adv(), hi in f64::adv()) {
        splitmix_ranges(seed, lo, hi);
        splitmix_ranges(seed, hi, lo);
    }
}
