//! Unit and property tests for Eq. 17.

use super::*;
use proptest::prelude::*;

const S: f64 = -2.5;

#[test]
fn hand_computed() {
    // A = 1000, B = 2000: B > A, x = B/A - 1 = 1, theta = -2.5,
    // P = 1 / (1 + e^-2.5) = 1 / (1 + 0.0820849986238988) = 0.9241418199787566
    let p = partition_probability(1000.0, 2000.0, S);
    assert!((p - 0.924_141_819_978_756_6).abs() < 1e-12, "{p}");
    // A = 2000, B = 1000: B <= A, x = 1 - A/B = 1 - 2 = -1, theta = 2.5,
    // P = 1 / (1 + e^2.5) = 1 / (1 + 12.182493960703473) = 0.07585818002124355
    let p = partition_probability(2000.0, 1000.0, S);
    assert!((p - 0.075_858_180_021_243_55).abs() < 1e-12, "{p}");
    // A = 1000, B = 1500: x = 0.5, theta = -1.25, P = 1/(1+0.28650479686019015) = 0.7772998611746911
    let p = partition_probability(1000.0, 1500.0, S);
    assert!((p - 0.777_299_861_174_691_1).abs() < 1e-12, "{p}");
}

#[test]
fn equal_costs_give_half() {
    assert_eq!(partition_probability(1234.0, 1234.0, S), 0.5);
}

#[test]
fn guards() {
    assert_eq!(partition_probability(0.0, 1000.0, S), 1.0);
    assert_eq!(partition_probability(-5.0, 1000.0, S), 1.0);
    assert_eq!(partition_probability(1000.0, 0.0, S), 0.0);
    assert_eq!(partition_probability(0.0, 0.0, S), 0.5);
    assert_eq!(partition_probability(f64::NAN, 1.0, S), 0.5);
    assert_eq!(partition_probability(1.0, 2.0, 0.0), 0.5);
    assert_eq!(partition_probability(0.0, 2.0, 0.0), 0.5);
    assert_eq!(partition_probability(1.0, f64::INFINITY, S), 1.0);
}

#[test]
fn from_estimates() {
    let e = Estimates {
        t: [250.0, 250.0, 250.0, 250.0, 1000.0, 1000.0],
    };
    let p = estimated_partition_probability(&e, S);
    assert!((p - 0.924_141_819_978_756_6).abs() < 1e-12, "{p}");
}

proptest! {
    #[test]
    fn half_at_equal(a in 1e-6f64..1e6) {
        prop_assert_eq!(partition_probability(a, a, S), 0.5);
    }

    #[test]
    fn in_unit_interval(a in -1e6f64..1e6, b in -1e6f64..1e6, s in -10.0f64..10.0) {
        let p = partition_probability(a, b, s);
        prop_assert!((0.0..=1.0).contains(&p), "{}", p);
    }

    #[test]
    fn increases_with_b(a in 1e-6f64..1e6, b1 in 1e-6f64..1e6, b2 in 1e-6f64..1e6) {
        let (lo, hi) = if b1 <= b2 { (b1, b2) } else { (b2, b1) };
        let p_lo = partition_probability(a, lo, S);
        let p_hi = partition_probability(a, hi, S);
        prop_assert!(p_lo <= p_hi, "a={} b {}->{}: {} > {}", a, lo, hi, p_lo, p_hi);
    }

    #[test]
    fn cheaper_partition_favoured(a in 1e-6f64..1e6, b in 1e-6f64..1e6) {
        let p = partition_probability(a, b, S);
        if a < b { prop_assert!(p >= 0.5); }
        if a > b { prop_assert!(p <= 0.5); }
    }
}
