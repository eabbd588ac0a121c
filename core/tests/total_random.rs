//! Totality suite of `obscura_core::random`: the one seeded generator of the workspace.
//!
//! - `SplitMix64` (`reference_outputs`): `SplitMix64::new`, `SplitMix64::next_u64` and
//!   `SplitMix64::mix` reproduce the published outputs of Vigna's `splitmix64.c` (seed 1234567)
//!   computed independently here from the definition with Python's big integers.
//! - `SplitMix64` (`state_round_trip`): `SplitMix64::from_state` and `SplitMix64::state`: a
//!   generator rebuilt from its state continues the same stream; `from_state(s)` is `new(s)`.
//! - `SplitMix64` (`mix_is_a_bijection_on_a_sample`): `mix` sends distinct inputs to distinct
//!   outputs (it is invertible: each step is an xor-shift or an odd multiplication) and 0 to 0.
//! - `SplitMix64` (`unit_intervals`): `SplitMix64::next_f64` in [0, 1),
//!   `SplitMix64::next_f64_nonzero` in (0, 1] and `SplitMix64::next_f64_open` in (0, 1): the
//!   exact values k·2⁻⁵³, (k + 1)·2⁻⁵³ and (k + ½)·2⁻⁵³ rounded, of the top 53 bits k of
//!   `next_u64`, also at the extremes k = 0 and k = 2⁵³ − 1, where the open interval's
//!   (k + ½)·2⁻⁵³ rounds to 1 and must be replaced by the largest float below 1.
//! - `SplitMix64` (`uniform_ranges`, `splitmix_uniform_extremes`): `SplitMix64::uniform` stays
//!   in [lo, hi) for finite bounds, also for bounds of opposite signs near ±MAX whose width
//!   overflows and for a sum that rounds up to hi.
//! - `SplitMix64` (`splitmix_reference`): the published outputs from seed 0.

use obscura_core::random::SplitMix64;

#[test]
fn reference_outputs() {
    // python3: s = (s + 0x9e3779b97f4a7c15) % 2**64; z = s; z = ((z ^ z >> 30) * 0xbf58476d1ce4e5b9)
    // % 2**64; z = ((z ^ z >> 27) * 0x94d049bb133111eb) % 2**64; z ^ z >> 31
    let mut r = SplitMix64::new(1_234_567);
    let want = [
        6_457_827_717_110_365_317_u64,
        3_203_168_211_198_807_973,
        9_817_491_932_198_370_423,
        4_593_380_528_125_082_431,
        16_408_922_859_458_223_821,
    ];
    for w in want {
        assert_eq!(r.next_u64(), w);
    }
    assert_eq!(
        SplitMix64::mix(1_234_567_u64.wrapping_add(SplitMix64::GOLDEN)),
        want[0]
    );
}

#[test]
fn state_round_trip() {
    let mut a = SplitMix64::new(42);
    for _ in 0..17 {
        a.next_u64();
    }
    let mut b = SplitMix64::from_state(a.state());
    for _ in 0..100 {
        assert_eq!(a.next_u64(), b.next_u64());
    }
    let (mut c, mut d) = (SplitMix64::from_state(9), SplitMix64::new(9));
    assert_eq!(c.next_u64(), d.next_u64());
}

#[test]
fn mix_is_a_bijection_on_a_sample() {
    assert_eq!(SplitMix64::mix(0), 0);
    let mut seen = std::collections::HashSet::new();
    for k in 0..100_000_u64 {
        // Dense small inputs and inputs that differ in one high bit.
        assert!(seen.insert(SplitMix64::mix(k)));
        assert!(seen.insert(SplitMix64::mix(k | 1 << 63)));
    }
}

#[test]
fn unit_intervals() {
    let scale = 1.0 / (1u64 << 53) as f64;
    let mut bits = SplitMix64::new(5);
    let (mut a, mut b, mut c) = (SplitMix64::new(5), SplitMix64::new(5), SplitMix64::new(5));
    for _ in 0..100_000 {
        let k = bits.next_u64() >> 11;
        let (x, y, z) = (a.next_f64(), b.next_f64_nonzero(), c.next_f64_open());
        assert_eq!(x, k as f64 * scale);
        assert_eq!(y, (k + 1) as f64 * scale);
        assert_eq!(z, (k as f64 + 0.5) * scale);
        assert!((0.0..1.0).contains(&x));
        assert!(y > 0.0 && y <= 1.0);
        assert!(z > 0.0 && z < 1.0);
    }
    // The extremes, which a random stream reaches with probability 2⁻⁵³: states whose next
    // output has all top bits set (k = 2⁵³ − 1) or none (k = 0), built by inverting mix.
    for (output, k) in [(u64::MAX, (1u64 << 53) - 1), (0, 0)] {
        let state = unmix(output).wrapping_sub(SplitMix64::GOLDEN);
        assert_eq!(SplitMix64::from_state(state).next_u64(), output);
        let open = SplitMix64::from_state(state).next_f64_open();
        let nonzero = SplitMix64::from_state(state).next_f64_nonzero();
        assert!(open > 0.0 && open < 1.0, "k = {k}: {open}");
        assert_eq!(nonzero, (k + 1) as f64 * scale);
    }
}

/// The inverse of `SplitMix64::mix`: each step undone (xor-shift by s undone by xor-ing the
/// shifts s, 2s, 4s, …; an odd multiplication by the modular inverse).
fn unmix(mut z: u64) -> u64 {
    let unshift = |mut x: u64, s: u32| {
        let mut k = s;
        let y = x;
        while k < 64 {
            x = y ^ (x >> s);
            k += s;
        }
        x
    };
    let inverse = |a: u64| {
        // Newton's iteration for the inverse modulo 2⁶⁴ of an odd a: 6 steps double the bits.
        let mut x = a;
        for _ in 0..6 {
            x = x.wrapping_mul(2u64.wrapping_sub(a.wrapping_mul(x)));
        }
        x
    };
    z = unshift(z, 31);
    z = z.wrapping_mul(inverse(0x94d0_49bb_1331_11eb));
    z = unshift(z, 27);
    z = z.wrapping_mul(inverse(0xbf58_476d_1ce4_e5b9));
    unshift(z, 30)
}

#[test]
fn uniform_ranges() {
    let mut r = SplitMix64::new(3);
    for (lo, hi) in [
        (0.0, 1.0),
        (-3.0, -2.0),
        (1e-300, 2e-300),
        (-f64::MAX, f64::MAX),
        (5.0, 5.0),
    ] {
        for _ in 0..10_000 {
            let x = r.uniform(lo, hi);
            if lo < hi {
                assert!(x >= lo && x < hi, "{x} outside [{lo}, {hi})");
            } else {
                assert_eq!(x, lo);
            }
        }
    }
}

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
