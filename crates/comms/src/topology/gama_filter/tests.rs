//! Unit tests for the gama filter against hand-computed sequences (lambda 0.9, beta 0.15).

use super::*;

fn filter(change: ChangeMeasure) -> GamaFilter {
    GamaFilter::new(&GamaParams {
        change,
        ..GamaParams::default()
    })
}

/// Feeds `pnps`; returns (detection, gamma after) per event.
fn run(f: &mut GamaFilter, pnps: &[f64]) -> Vec<(Option<Detection>, f64)> {
    pnps.iter().map(|&p| (f.update(p), f.gamma())).collect()
}

fn assert_close(got: f64, want: f64) {
    assert!((got - want).abs() < 1e-6, "got {got}, want {want}");
}

#[test]
fn step_up_detected_at_the_step_only_then_reset() {
    // 1, 1, 1, 2, 2, 2 with log ratio:
    // e1: first event, d = 0            -> gamma 0
    // e2, e3: d = ln 1 = 0              -> gamma 0
    // e4: d = ln 2 = 0.693147, gamma = 0.9 * 0.693147 = 0.623832 > 0.15 -> Up, reset to 0
    // e5, e6: d = 0, gamma = 0.9 * 0 = 0 -> nothing
    let mut f = filter(ChangeMeasure::LogRatio);
    let got = run(&mut f, &[1.0, 1.0, 1.0, 2.0, 2.0, 2.0]);
    let detections: Vec<_> = got.iter().map(|g| g.0).collect();
    assert_eq!(
        detections,
        [None, None, None, Some(Detection::Up), None, None]
    );
    for (_, gamma) in &got {
        assert_close(*gamma, 0.0);
    }
}

#[test]
fn gradual_rise_accumulates_and_resets() {
    // PnP grows by a factor 1.1 per event: d = ln 1.1 = 0.0953102 each time after the first.
    // e1: gamma 0
    // e2: 0.9 * (0 + 0.0953102)         = 0.0857792   (< 0.15)
    // e3: 0.9 * (0.0857792 + 0.0953102) = 0.1629804 > 0.15 -> Up, reset to 0
    // e4: 0.9 * (0 + 0.0953102)         = 0.0857792
    // e5: same as e3                     -> Up, reset to 0
    let mut f = filter(ChangeMeasure::LogRatio);
    let got = run(&mut f, &[1.0, 1.1, 1.21, 1.331, 1.4641]);
    let want = [
        (None, 0.0),
        (None, 0.0857792),
        (Some(Detection::Up), 0.0),
        (None, 0.0857792),
        (Some(Detection::Up), 0.0),
    ];
    for ((gd, gg), (wd, wg)) in got.iter().zip(want) {
        assert_eq!(*gd, wd);
        assert_close(*gg, wg);
    }
}

#[test]
fn fall_by_the_same_factor_is_detected_as_fast_with_log_ratio() {
    // PnP divided by 1.1 per event: d = -0.0953102: gammas 0, -0.0857792, -0.1629804 -> Down.
    let mut f = filter(ChangeMeasure::LogRatio);
    let got = run(
        &mut f,
        &[1.0, 1.0 / 1.1, 1.0 / 1.21, 1.0 / 1.331, 1.0 / 1.4641],
    );
    let want = [
        (None, 0.0),
        (None, -0.0857792),
        (Some(Detection::Down), 0.0),
        (None, -0.0857792),
        (Some(Detection::Down), 0.0),
    ];
    for ((gd, gg), (wd, wg)) in got.iter().zip(want) {
        assert_eq!(*gd, wd);
        assert_close(*gg, wg);
    }
    // A halving is detected at once, like a doubling: 0.9 * ln 0.5 = -0.623832 < -0.15.
    let mut f = filter(ChangeMeasure::LogRatio);
    assert_eq!(f.update(2.0), None);
    assert_eq!(f.update(1.0), Some(Detection::Down));
    assert_close(f.gamma(), 0.0);
}

#[test]
fn constant_never_detects_and_small_step_decays() {
    let mut f = filter(ChangeMeasure::LogRatio);
    for _ in 0..1000 {
        assert_eq!(f.update(3.7), None);
        assert_close(f.gamma(), 0.0);
    }
    // A step by 1.15 (d = ln 1.15 = 0.1397619): gamma 0.9 * 0.1397619 = 0.1257857 < 0.15,
    // then constant: 0.1132071, 0.1018864, ... decaying, never detected.
    let mut f = filter(ChangeMeasure::LogRatio);
    f.update(1.0);
    assert_eq!(f.update(1.15), None);
    assert_close(f.gamma(), 0.1257857);
    assert_eq!(f.update(1.15), None);
    assert_close(f.gamma(), 0.1132071);
    for _ in 0..100 {
        assert_eq!(f.update(1.15), None);
    }
    assert!(f.gamma() < 1e-4);
}

#[test]
fn relative_and_difference_measures() {
    // Relative: 1 -> 1.1 -> 1.21: d = 0.1, 0.1: gamma 0.09, then 0.9 * 0.19 = 0.171 -> Up.
    let mut f = filter(ChangeMeasure::Relative);
    assert_eq!(f.update(1.0), None);
    assert_eq!(f.update(1.1), None);
    assert_close(f.gamma(), 0.09);
    assert_eq!(f.update(1.21), Some(Detection::Up));
    // Difference: 10 -> 10.1: d = 0.1, gamma 0.09; -> 10.0: d = -0.1, gamma 0.9 * -0.01 = -0.009.
    let mut f = filter(ChangeMeasure::Difference);
    f.update(10.0);
    assert_eq!(f.update(10.1), None);
    assert_close(f.gamma(), 0.09);
    assert_eq!(f.update(10.0), None);
    assert_close(f.gamma(), -0.009);
    assert_eq!(f.update(5.0), Some(Detection::Down));
    assert_eq!(ChangeMeasure::Relative.measure(0.0, 1.0), None);
    assert_eq!(ChangeMeasure::Difference.measure(0.0, 1.0), Some(1.0));
}

#[test]
fn invalid_pnp_is_ignored() {
    let mut f = filter(ChangeMeasure::LogRatio);
    f.update(1.0);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(f.update(bad), None);
        assert_eq!(f.last_pnp(), Some(1.0));
        assert_close(f.gamma(), 0.0);
    }
    assert_eq!(f.update(2.0), Some(Detection::Up));
}
