//! Unit tests of the aim rules against hand-made cases.

use super::*;

#[test]
fn thesis_follows_the_detection_only() {
    let r = GamaRule::Thesis;
    assert!(r.aims_high(false, Some(Detection::Up), 0.5, 0.2));
    assert!(!r.aims_high(true, Some(Detection::Down), 5.0, 0.2));
    assert!(r.aims_high(true, None, 0.1, 0.2));
    assert!(!r.aims_high(false, None, 10.0, 0.2));
}

#[test]
fn agree_needs_the_level() {
    let r = GamaRule::Agree;
    // ln 1.5 = 0.405 > 0.2: a rise is taken; ln 1.1 = 0.095: not.
    assert!(r.aims_high(false, Some(Detection::Up), 1.5, 0.2));
    assert!(!r.aims_high(false, Some(Detection::Up), 1.1, 0.2));
    // ln 0.7 = -0.357 < -0.2: a fall is taken; ln 0.9 = -0.105: not.
    assert!(!r.aims_high(true, Some(Detection::Down), 0.7, 0.2));
    assert!(r.aims_high(true, Some(Detection::Down), 0.9, 0.2));
    // No detection, no change, whatever the level.
    assert!(!r.aims_high(false, None, 10.0, 0.2));
}

#[test]
fn level_has_hysteresis() {
    let r = GamaRule::Level;
    assert!(r.aims_high(false, None, 1.3, 0.2));
    assert!(!r.aims_high(true, None, 0.8, 0.2));
    // Inside the band [e^-0.2, e^0.2] = [0.819, 1.221]: unchanged.
    for pnp in [0.83, 1.0, 1.2] {
        assert!(r.aims_high(true, None, pnp, 0.2));
        assert!(!r.aims_high(false, None, pnp, 0.2));
    }
    // A detection against the level does not count.
    assert!(r.aims_high(true, Some(Detection::Down), 1.5, 0.2));
    // An unusable PnP changes nothing.
    assert!(r.aims_high(true, None, f64::NAN, 0.2));
    assert!(!r.aims_high(false, None, -1.0, 0.2));
}

#[test]
fn agree_rise_gates_rises_only() {
    let r = GamaRule::AgreeRise;
    assert!(r.aims_high(false, Some(Detection::Up), 1.5, 0.2));
    assert!(!r.aims_high(false, Some(Detection::Up), 1.1, 0.2));
    // A fall is taken whatever the level.
    assert!(!r.aims_high(true, Some(Detection::Down), 3.0, 0.2));
    assert!(r.aims_high(true, None, 0.1, 0.2));
}

#[test]
fn banded_level_outside_detection_inside() {
    let r = GamaRule::Banded;
    // Outside the band [0.819, 1.221] the level decides, whatever the detection.
    assert!(!r.aims_high(true, Some(Detection::Up), 0.5, 0.2));
    assert!(r.aims_high(false, Some(Detection::Down), 2.0, 0.2));
    assert!(r.aims_high(false, None, 2.0, 0.2));
    // Inside it, the detection; without one, the aim stays.
    assert!(r.aims_high(false, Some(Detection::Up), 1.0, 0.2));
    assert!(!r.aims_high(true, Some(Detection::Down), 1.0, 0.2));
    assert!(r.aims_high(true, None, 1.0, 0.2));
}
