//! Unit and property tests for the allocation rules: D (thesis, gain), SS / SS-TAM, P and
//! Eq. 13.

use super::*;
use proptest::prelude::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

const RHO: f64 = 4.0 / 3.0;

#[test]
fn d_thesis_orders_half_the_gap_to_the_best_neighbour() {
    // gap 9 - 2 = 7: floor(3.5) = 3 robots to region 2 (the better of 5 and 9)
    let n = [(1, 5.0), (2, 9.0)];
    assert_eq!(
        d_thesis_order(2.0, 6, &n, 1.0, true),
        Some(Order { to: 2, robots: 3 })
    );
    // phi = 2: floor(7) = 7, capped at r_i - 1 = 5
    assert_eq!(
        d_thesis_order(2.0, 6, &n, 2.0, true),
        Some(Order { to: 2, robots: 5 })
    );
    // capped at r_i - 1 = 2
    assert_eq!(
        d_thesis_order(2.0, 3, &n, 1.0, true),
        Some(Order { to: 2, robots: 2 })
    );
    // a small gap still moves one robot: floor(0.2) = 0 -> 1
    assert_eq!(
        d_thesis_order(2.0, 3, &[(0, 2.4)], 1.0, true),
        Some(Order { to: 0, robots: 1 })
    );
}

/// Eq. 9 as read (`d.min_one = false`): 0 robots for a gap below 2 / phi, floor(phi gap / 2)
/// above it, never the room's last robot.
#[test]
fn d_thesis_orders_no_robot_for_a_gap_below_two_over_phi() {
    for phi in [0.5, 1.0, 2.0, 3.0] {
        for gap10 in 0..=120u32 {
            let gap = f64::from(gap10) / 10.0;
            let got = d_thesis_order(2.0, 6, &[(1, 2.0 + gap)], phi, false);
            let u = (0.5 * phi * gap).floor();
            if gap == 0.0 || phi * gap < 2.0 - 1e-12 {
                assert_eq!(got, None, "phi {phi} gap {gap}");
            } else {
                let want = (u as u32).min(5);
                assert_eq!(
                    got,
                    Some(Order {
                        to: 1,
                        robots: want
                    }),
                    "phi {phi} gap {gap}"
                );
            }
        }
    }
    // Two robots: at most one leaves, whatever the gap.
    assert_eq!(
        d_thesis_order(0.0, 2, &[(1, 50.0)], 1.0, false),
        Some(Order { to: 1, robots: 1 })
    );
    // The earlier reading orders one for the same small gap.
    assert_eq!(
        d_thesis_order(2.0, 6, &[(1, 3.9)], 1.0, true),
        Some(Order { to: 1, robots: 1 })
    );
    assert_eq!(d_thesis_order(2.0, 6, &[(1, 3.9)], 1.0, false), None);
}

#[test]
fn d_thesis_keeps_everyone_when_no_neighbour_is_better_or_one_robot_is_left() {
    assert_eq!(
        d_thesis_order(5.0, 6, &[(1, 5.0), (2, 3.0)], 1.0, true),
        None
    );
    assert_eq!(
        d_thesis_order(2.0, 1, &[(1, 9.0)], 1.0, true),
        None,
        "last robot"
    );
    assert_eq!(d_thesis_order(2.0, 0, &[(1, 9.0)], 1.0, true), None);
    assert_eq!(d_thesis_order(2.0, 6, &[], 1.0, true), None);
    assert_eq!(d_thesis_order(f64::NAN, 6, &[(1, 9.0)], 1.0, true), None);
    // a NaN neighbour is no candidate; a tie picks the lower index
    assert_eq!(
        d_thesis_order(2.0, 6, &[(2, 6.0), (1, f64::NAN), (0, 6.0)], 1.0, true),
        Some(Order { to: 0, robots: 2 })
    );
}

#[test]
fn d_gain_moves_only_past_the_dead_band() {
    let g = [(1, 2.4), (2, 2.3)];
    assert_eq!(d_gain_order(2.0, 5, &g, 0.5, 1.0), None, "2.4 <= 2 + 0.5");
    assert_eq!(d_gain_order(2.0, 5, &[(1, 2.5)], 0.5, 1.0), None, "equal");
    assert_eq!(
        d_gain_order(2.0, 5, &g, 0.0, 1.0),
        Some(Order { to: 1, robots: 1 }),
        "max(1, floor(0.2))"
    );
    assert_eq!(d_gain_order(2.0, 5, &[(1, 2.0)], 0.0, 1.0), None, "g = s");
    // floor((8 - 2) / 2) = 3
    assert_eq!(
        d_gain_order(2.0, 5, &[(1, 8.0)], 0.5, 1.0),
        Some(Order { to: 1, robots: 3 })
    );
    assert_eq!(
        d_gain_order(2.0, 1, &[(1, 8.0)], 0.5, 1.0),
        None,
        "last robot"
    );
}

#[test]
fn ss_s_r1_keeps_a_robot_that_believes_it_is_alone() {
    let n = [(1, 100.0)];
    assert_eq!(ss_departure(1.4, 1.0, &n, 1.0), None);
    assert_eq!(ss_departure(1.0, 1.0, &n, 1.0), None);
    assert_eq!(ss_departure(f64::NAN, 1.0, &n, 1.0), None);
    assert!(
        ss_departure(1.5, 1.0, &n, 1.0).is_some(),
        "1.5 is not alone"
    );
}

#[test]
fn ss_leaving_probability_hand_computed_and_clamped() {
    // p = 0.5 * 1 * (3 - 1) / 2 = 0.5, toward the best better neighbour
    let d = ss_departure(2.0, 1.0, &[(0, 2.0), (2, 3.0)], 1.0).expect("better neighbour");
    assert_eq!(d, Departure { to: 2, p: 0.5 });
    assert_eq!(d.decide(0.49), Some(2));
    assert_eq!(d.decide(0.5), None);
    // p = 0.5 * 10 / 2 = 2.5 -> 1: every robot leaves
    let d = ss_departure(2.0, 1.0, &[(1, 11.0)], 1.0).expect("better neighbour");
    assert_eq!(d.p, 1.0);
    assert_eq!(d.decide(0.999_999), Some(1));
    // no better neighbour: stay
    assert_eq!(ss_departure(4.0, 3.0, &[(1, 3.0), (2, 1.0)], 1.0), None);
}

#[test]
fn p_thresholds_give_a_third_each_at_equal_estimates() {
    let x = p_ratio(4.0, 4.0);
    assert_eq!(x, 1.0);
    assert!(close(p_theta_1(x, RHO), 1.0 / 3.0, 1e-15));
    assert!(close(p_theta_2(x, RHO), 2.0 / 3.0, 1e-15));
    let j = Some((1, 4.0));
    let k = Some((2, 4.0));
    assert_eq!(
        p_choice(4.0, j, k, RHO, PThresholds::Properties, 0.2),
        Some(1)
    );
    assert_eq!(p_choice(4.0, j, k, RHO, PThresholds::Properties, 0.5), None);
    assert_eq!(
        p_choice(4.0, j, k, RHO, PThresholds::Properties, 0.9),
        Some(2)
    );
    // both estimates floored at 0.5: 0.1 / 0.2 reads as 0.5 / 0.5 = 1
    assert_eq!(p_ratio(0.1, 0.2), 1.0);
}

#[test]
fn p_thresholds_hand_computed() {
    // x_j = 2 / 1 = 2: theta_1 = (2/3) / (1 + e^(4/3)) = (2/3) / 4.793667900 = 0.13907235155069664
    // x_k = 2 / 4 = 0.5: theta_2 = 1 - (2/3) / (1 + e^(-2/3)) = 1 - (2/3) / 1.513417119
    //     = 0.5594957541561218
    assert!(close(
        p_theta_1(p_ratio(2.0, 1.0), RHO),
        0.139_072_351_550_696_64,
        1e-12
    ));
    assert!(close(
        p_theta_2(p_ratio(2.0, 4.0), RHO),
        0.559_495_754_156_121_8,
        1e-12
    ));
    // x* = 1 - ln(3) / (4/3) = 1 - 0.75 * 1.0986122886681098 = 0.17604078349891765
    assert!(close(
        p_stay_closes_below(RHO),
        0.176_040_783_498_917_65,
        1e-12
    ));
}

#[test]
fn p_a_draw_satisfying_both_rules_goes_to_the_better_region() {
    // x_j = 0.5 / 25 = 0.02, x_k = 0.5 / 20 = 0.025: theta_1 ~ 0.527 > theta_2 ~ 0.474
    let (j, k) = (Some((1, 25.0)), Some((2, 20.0)));
    assert!(p_theta_2(0.025, RHO) < p_theta_1(0.02, RHO));
    assert_eq!(
        p_choice(0.5, j, k, RHO, PThresholds::Properties, 0.5),
        Some(1)
    );
    let (j, k) = (Some((1, 20.0)), Some((2, 25.0)));
    assert_eq!(
        p_choice(0.5, j, k, RHO, PThresholds::Properties, 0.5),
        Some(2)
    );
    // a tie goes to j
    let (j, k) = (Some((1, 25.0)), Some((2, 25.0)));
    assert_eq!(
        p_choice(0.5, j, k, RHO, PThresholds::Properties, 0.5),
        Some(1)
    );
}

#[test]
fn p_with_one_or_no_candidate_uses_only_the_candidates_thresholds() {
    let s = Some((2, 4.0));
    assert_eq!(
        p_choice(4.0, None, s, RHO, PThresholds::Properties, 0.2),
        None,
        "no j: stay"
    );
    assert_eq!(
        p_choice(4.0, None, s, RHO, PThresholds::Properties, 0.9),
        Some(2)
    );
    assert_eq!(
        p_choice(4.0, Some((1, 4.0)), None, RHO, PThresholds::Properties, 0.2),
        Some(1)
    );
    assert_eq!(
        p_choice(4.0, Some((1, 4.0)), None, RHO, PThresholds::Properties, 0.9),
        None,
        "no k: stay"
    );
    for draw in [0.0, 0.3, 0.5, 0.99] {
        assert_eq!(
            p_choice(4.0, None, None, RHO, PThresholds::Properties, draw),
            None
        );
    }
}

#[test]
fn p_stay_can_close_with_one_ratio_above_x_star() {
    // MODEL.md says "only when both x are below 0.176"; with unequal ratios one suffices:
    // sigma(0.3) + sigma(0.01) = 0.71777 + 0.78916 = 1.50693 > 3/2.
    assert!(0.3 > p_stay_closes_below(RHO));
    assert!(p_theta_2(0.01, RHO) < p_theta_1(0.3, RHO));
}

#[test]
fn eq13_hand_computed() {
    // source delay 100, nest delay 300: t_hat = 2 * (100 + 300) + 200 = 1000.
    // t_i = 0:    Theta = -0.6 (5 * (-1) - 5) = 6,  P = 1/(1+e^6) = 1/404.4287934927351
    //             = 0.0024726231566347743
    // t_i = 1000: Theta = -0.6 (0 - 5) = 3,         P = 1/(1+e^3) = 1/21.085536923187668
    //             = 0.04742587317756678
    // t_i = 1500: Theta = -0.6 (2.5 - 5) = 1.5,     P = 1/(1+e^1.5) = 1/5.4816890703380645
    //             = 0.18242552380635635
    // t_i = 2000: Theta = -0.6 (5 - 5) = 0,         P = 1/2
    let t_hat = initial_door_t_hat(100.0, 300.0);
    assert_eq!(t_hat, 1000.0);
    let p = |t| door_give_up_probability(t, t_hat, &DoorGiveUpParams::default());
    assert!(
        close(p(0.0), 0.002_472_623_156_634_774_3, 1e-15),
        "{}",
        p(0.0)
    );
    assert!(close(p(1000.0), 0.047_425_873_177_566_78, 1e-15));
    assert!(close(p(1500.0), 0.182_425_523_806_356_35, 1e-15));
    assert!(close(p(2000.0), 0.5, 1e-15));
}

#[test]
fn eq13_guards() {
    let gp = DoorGiveUpParams::default();
    // t_hat <= 0: a step at 0, from P_g(0) (which is 1/(1+e^6) whatever t_hat) to 1
    assert_eq!(door_give_up_probability(1.0, 0.0, &gp), 1.0);
    for t_hat in [-5.0, 0.0, 1.0, 1e6] {
        let p0 = door_give_up_probability(0.0, t_hat, &gp);
        assert!(
            close(p0, 0.002_472_623_156_634_774_3, 1e-15),
            "{t_hat}: {p0}"
        );
    }
    // M = 0: the constant 1/(1+exp(K O)) = 1/(1+e^3)
    let m0 = DoorGiveUpParams { m: 0.0, ..gp };
    assert!(close(
        door_give_up_probability(1e9, 1000.0, &m0),
        0.047_425_873_177_566_78,
        1e-15
    ));
}

fn neighbours() -> impl Strategy<Value = Vec<(usize, f64)>> {
    proptest::collection::vec((0usize..3, 0.0f64..30.0), 0..3)
}

proptest! {
    #[test]
    fn d_thesis_orders_half_the_gap_at_least_one_never_the_last(
        s_i in 0.0f64..30.0, r_i in 0u32..20, n in neighbours(), phi in 0.1f64..3.0,
    ) {
        let best = n.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
        match d_thesis_order(s_i, r_i, &n, phi, true) {
            None => prop_assert!(r_i <= 1 || best <= s_i),
            Some(o) => {
                prop_assert!(r_i >= 2 && best > s_i);
                prop_assert!(o.robots >= 1 && o.robots < r_i);
                let want = (0.5 * phi * (best - s_i)).floor().clamp(1.0, f64::from(r_i - 1));
                prop_assert_eq!(f64::from(o.robots), want);
                prop_assert!(n.contains(&(o.to, best)));
            }
        }
        // Eq. 9 as read: the same order where it makes a whole robot, none where it does not.
        let strict = d_thesis_order(s_i, r_i, &n, phi, false);
        match d_thesis_order(s_i, r_i, &n, phi, true) {
            Some(o) if 0.5 * phi * (best - s_i) >= 1.0 => prop_assert_eq!(strict, Some(o)),
            _ => prop_assert_eq!(strict, None),
        }
    }

    #[test]
    fn d_gain_moves_exactly_when_the_gain_clears_the_dead_band(
        s_i in 0.0f64..30.0, r_i in 2u32..20, g in neighbours(), band in 0.0f64..2.0,
    ) {
        let best = g.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
        let order = d_gain_order(s_i, r_i, &g, band, 1.0);
        prop_assert_eq!(order.is_some(), best > s_i + band);
        if let Some(o) = order {
            prop_assert!(o.robots >= 1 && o.robots < r_i);
        }
    }

    #[test]
    fn ss_probability_is_always_in_the_unit_interval(
        r_hat in -5.0f64..40.0, s_i in -5.0f64..30.0, n in neighbours(), phi_l in -1.0f64..5.0,
        draw in 0.0f64..1.0,
    ) {
        if let Some(d) = ss_departure(r_hat, s_i, &n, phi_l) {
            prop_assert!(r_hat >= 1.5);
            prop_assert!((0.0..=1.0).contains(&d.p), "{}", d.p);
            prop_assert_eq!(d.decide(draw).is_some(), draw < d.p);
        }
    }

    #[test]
    fn p_stay_closes_only_below_x_star(
        s_i in 0.0f64..30.0, s_j in 0.0f64..30.0, s_k in 0.0f64..30.0,
    ) {
        let x_star = p_stay_closes_below(RHO);
        let (x_j, x_k) = (p_ratio(s_i, s_j), p_ratio(s_i, s_k));
        let (t1, t2) = (p_theta_1(x_j, RHO), p_theta_2(x_k, RHO));
        prop_assert!((0.0..=2.0 / 3.0).contains(&t1) && (1.0 / 3.0..=1.0).contains(&t2));
        let closed = t2 < t1;
        if x_j < x_star - 1e-9 && x_k < x_star - 1e-9 {
            prop_assert!(closed, "both below x*: {x_j} {x_k}");
        }
        if closed {
            prop_assert!(x_j.min(x_k) < x_star, "{x_j} {x_k}");
        }
        // equal ratios: closed exactly below x*
        let (te1, te2) = (p_theta_1(x_j, RHO), p_theta_2(x_j, RHO));
        if (x_j - x_star).abs() > 1e-9 {
            prop_assert_eq!(te2 < te1, x_j < x_star);
        }
    }

    #[test]
    fn p_choice_follows_its_thresholds(
        s_i in 0.0f64..30.0, s_j in 0.0f64..30.0, s_k in 0.0f64..30.0, draw in 0.0f64..1.0,
    ) {
        let t1 = p_theta_1(p_ratio(s_i, s_j), RHO);
        let t2 = p_theta_2(p_ratio(s_i, s_k), RHO);
        let got = p_choice(s_i, Some((1, s_j)), Some((2, s_k)), RHO, PThresholds::Properties, draw);
        let want = match (draw < t1, draw > t2) {
            (true, true) => Some(if s_k > s_j { 2 } else { 1 }),
            (true, false) => Some(1),
            (false, true) => Some(2),
            (false, false) => None,
        };
        prop_assert_eq!(got, want);
    }

    #[test]
    fn eq13_is_a_probability_nondecreasing_in_the_search_time(
        t in 0.0f64..1e5, dt in 0.0f64..1e4, t_hat in 1.0f64..1e4,
    ) {
        let gp = DoorGiveUpParams::default();
        let (a, b) = (
            door_give_up_probability(t, t_hat, &gp),
            door_give_up_probability(t + dt, t_hat, &gp),
        );
        prop_assert!((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b));
        prop_assert!(b >= a);
    }
}

/// Eq. 11-12 as printed (`p.thresholds = "printed"`), by hand: s_i = 2, j at 1 (x_j = 2, the
/// robot's room above it), k at 4 (x_k = 0.5, below): theta_1 = (4/3) / (1 + exp((2/3)(0.5 - 1)))
/// = 0.776760, theta_2 = (2/3) / (1 + exp((4/3)(2 - 1))) = 0.139072. A draw of 0.5 satisfies
/// both P-R2 (< theta_1: j) and P-R3 (> theta_2: k) and goes to the better, k; 0.1 only j; 0.9
/// only k: nobody stays. Equal estimates give theta_1 = 2/3 and theta_2 = 1/3.
#[test]
fn p_printed_thresholds_against_hand_computed_values() {
    let (t1, t2) = p_printed_thresholds((2.0, true), (0.5, false));
    assert!((t1 - 0.776_760_3).abs() < 1e-6, "{t1}");
    assert!((t2 - 0.139_072_4).abs() < 1e-6, "{t2}");
    let (j, k) = (Some((1, 1.0)), Some((2, 4.0)));
    let printed = PThresholds::Printed;
    assert_eq!(
        p_choice(2.0, j, k, RHO, printed, 0.5),
        Some(2),
        "both: the better"
    );
    assert_eq!(p_choice(2.0, j, k, RHO, printed, 0.1), Some(1));
    assert_eq!(p_choice(2.0, j, k, RHO, printed, 0.9), Some(2));
    let (t1, t2) = p_printed_thresholds((1.0, false), (1.0, false));
    assert!((t1 - 2.0 / 3.0).abs() < 1e-12 && (t2 - 1.0 / 3.0).abs() < 1e-12);
    // Every draw leaves, whatever the estimates (theta_1 > 2/3 > 1/3 > theta_2).
    for s_i in [0.2, 1.0, 3.0, 9.0] {
        for d in 0..=100 {
            let draw = f64::from(d) / 100.0;
            assert!(
                p_choice(s_i, j, k, RHO, printed, draw).is_some(),
                "{s_i} {draw}"
            );
        }
    }
    // The properties' thresholds keep a "stay" band at equal estimates.
    let same = (Some((1, 2.0)), Some((2, 2.0)));
    assert_eq!(
        p_choice(2.0, same.0, same.1, RHO, PThresholds::Properties, 0.5),
        None
    );
}

/// Eq. 13's draw: `per-look` takes a fresh number at every look; `once` one per search (the
/// caller empties the state when a search starts) and gives up as soon as P_g reaches it.
#[test]
fn the_once_give_up_draws_one_number_per_search() {
    let drawn = std::cell::Cell::new(0);
    let mut next = || {
        drawn.set(drawn.get() + 1);
        0.4
    };
    let mut state = None;
    let looks = [0.1, 0.2, 0.3, 0.39, 0.4, 0.9];
    let mut gave_up = None;
    for (i, pg) in looks.iter().enumerate() {
        if door_give_up(GiveUpDraw::Once, *pg, &mut state, &mut next) {
            gave_up = Some(i);
            break;
        }
    }
    assert_eq!(gave_up, Some(4), "P_g reaches u = 0.4 at the fifth look");
    assert_eq!(drawn.get(), 1, "one draw for the whole search");
    // A new search draws again.
    state = None;
    assert!(!door_give_up(GiveUpDraw::Once, 0.1, &mut state, &mut next));
    assert_eq!(drawn.get(), 2);
    // per-look: one draw per look, the state untouched.
    let mut per_look = None;
    for pg in looks {
        let _ = door_give_up(GiveUpDraw::PerLook, pg, &mut per_look, &mut next);
    }
    assert_eq!(drawn.get(), 2 + looks.len());
    assert_eq!(per_look, None);
}
