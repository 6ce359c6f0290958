//! Unit tests for Eq. 14.

use super::*;

#[test]
fn hand_computed() {
    // 0.4 * 500 + 0.6 * 1000 = 200 + 600 = 800
    assert!((learn(500.0, 1000.0, 0.6) - 800.0).abs() < 1e-9);
    // 0.4 * 1000 + 0.6 * 500 = 400 + 300 = 700
    assert!((learn(1000.0, 500.0, 0.6) - 700.0).abs() < 1e-9);
    // alpha = 1 forgets the past
    assert_eq!(learn(123.0, 456.0, 1.0), 456.0);
}
