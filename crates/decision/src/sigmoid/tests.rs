//! Unit tests for the logistic.

use super::*;

#[test]
fn values() {
    assert_eq!(logistic(0.0), 0.5);
    assert_eq!(logistic(f64::NAN), 0.5);
    assert_eq!(logistic(f64::INFINITY), 0.0);
    assert_eq!(logistic(f64::NEG_INFINITY), 1.0);
    assert_eq!(logistic(1e308), 0.0);
    // 1 / (1 + e^-2.5) = 1 / 1.0820849986... = 0.9241418199787566
    assert!((logistic(-2.5) - 0.924_141_819_978_756_6).abs() < 1e-15);
}
