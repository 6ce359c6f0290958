//! Unit tests of the measures: medians and re-adaptation.
#![allow(clippy::unwrap_used, reason = "a test should fail loudly on any error")]

use super::*;

#[test]
fn median_of_odd_and_even_lists() {
    assert_eq!(median(&[5, 1, 3]), 3.0);
    assert_eq!(median(&[4, 1, 3, 2]), 2.5);
    assert_eq!(median(&[]), 0.0);
}

/// A share that sits at `a` until `c`, then moves linearly to `b` over `ramp` steps.
fn ramp(len: usize, c: usize, a: f32, b: f32, ramp: usize) -> Vec<f32> {
    (0..len)
        .map(|t| {
            if t < c {
                a
            } else if t >= c + ramp {
                b
            } else {
                a + (b - a) * (t - c) as f32 / ramp as f32
            }
        })
        .collect()
}

#[test]
fn a_linear_move_is_half_way_at_half_the_ramp_plus_the_smoothing_lag() {
    // 0.8 -> 0.2 over 1,000 steps from step 3,000: the raw share is at 0.5 after 500 steps; the
    // trailing 100-step mean lags it by about 50.
    let share = ramp(8000, 3000, 0.8, 0.2, 1000);
    let near = |r: Vec<Option<u64>>, want: u64| {
        let got = r[0].unwrap();
        assert!(got.abs_diff(want) <= 1, "{got} steps, expected {want}");
    };
    near(readaptation_steps(&share, &[3000], 1000, 100, 0.05), 551);
    // A rise is found the same way.
    let up: Vec<f32> = share.iter().map(|x| 1.0 - x).collect();
    near(readaptation_steps(&up, &[3000], 1000, 100, 0.05), 551);
    // Without smoothing: the first step at or past 0.5 is 500 steps in.
    near(readaptation_steps(&share, &[3000], 1000, 1, 0.05), 501);
}

#[test]
fn no_move_or_an_unreached_mark_gives_none() {
    let flat = vec![0.5f32; 5000];
    assert_eq!(
        readaptation_steps(&flat, &[2500], 1000, 100, 0.05),
        vec![None]
    );
    // Each piece is measured up to the next change: the second change comes before the first
    // move is half done, so the first answer uses the levels of its own piece.
    let mut s = ramp(9000, 3000, 0.8, 0.2, 1000);
    for (t, x) in s.iter_mut().enumerate().skip(6000) {
        *x = 0.2 + 0.6 * ((t - 6000) as f32 / 3000.0);
    }
    let r = readaptation_steps(&s, &[3000, 6000], 1000, 1, 0.05);
    assert!(r[0].unwrap().abs_diff(501) <= 1, "{r:?}");
    // The second piece ends at 0.8 (mean of the last 1,000 steps 0.7); half way is 0.45,
    // reached 1,250 steps in.
    assert!(r[1].unwrap().abs_diff(1251) <= 1, "{r:?}");
    assert_eq!(
        readaptation_steps(&s, &[], 1000, 100, 0.05),
        Vec::<Option<u64>>::new()
    );
    // A change past the end of the series is not measured.
    assert_eq!(
        readaptation_steps(&s, &[20_000], 1000, 100, 0.05),
        vec![None]
    );
}

#[test]
fn one_noisy_step_right_after_the_change_does_not_count_as_re_adapted() {
    // 0.3 until 2,000, one step at 0.9, then 0.3 again until the level jumps to 0.5 at 2,300.
    let mut s: Vec<f32> = (0..5000)
        .map(|t| if t < 2300 { 0.3 } else { 0.5 })
        .collect();
    s[2000] = 0.9;
    let r = readaptation_steps(&s, &[2000], 1000, 100, 0.05)[0].unwrap();
    // Half way (0.4) on the trailing 100-step mean: 50 steps after the jump at 300.
    assert!(r.abs_diff(351) <= 1, "{r}");
}

#[test]
fn a_share_still_moving_at_the_change_is_measured_from_where_it_was() {
    // 0.8 at step 0 down to 0.2 at 6,000, flat after; the change at 3,000 finds it near 0.5
    // (the mean of the 100 steps before it: 0.505). Half way to 0.2 is 0.3525, which the
    // trailing mean (lagging 50 steps) reaches at 4,525.
    let s: Vec<f32> = (0..9000)
        .map(|t| {
            if t < 6000 {
                0.8 - 0.6 * t as f32 / 6000.0
            } else {
                0.2
            }
        })
        .collect();
    let r = readaptation_steps(&s, &[3000], 1000, 100, 0.05)[0].unwrap();
    assert!(r.abs_diff(1525) <= 2, "{r}");
}
