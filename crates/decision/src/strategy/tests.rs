//! Tests for the strategies: names, build, abandon rules, P? and G? values and properties.

use super::Strategy;
use super::*;
use crate::partition_probability;
use proptest::prelude::*;
use proptest::strategy::Strategy as _;

fn all() -> Vec<Box<dyn Strategy>> {
    let p = DecisionParams::default();
    StrategyKind::ALL
        .into_iter()
        .map(|k| build(k, &p))
        .collect()
}

// PS, DC, PC, DN, S, H: A = t_phi1 + t_phi2 = 400 + 600 = 1000, B = t_Phi = 4000.
fn est() -> Estimates {
    Estimates {
        t: [100.0, 300.0, 300.0, 300.0, 1500.0, 2500.0],
    }
}

#[test]
fn names_round_trip() {
    let names = [
        "always", "never", "m-2011", "m-2013", "m-sgu", "m-agu", "greedy", "oracle",
    ];
    for (k, n) in StrategyKind::ALL.into_iter().zip(names) {
        assert_eq!(k.name(), n);
        assert_eq!(k.to_string(), n);
        assert_eq!(n.parse::<StrategyKind>(), Ok(k));
        let json = serde_json::to_string(&k).expect("ser");
        assert_eq!(json, format!("\"{n}\""));
        assert_eq!(serde_json::from_str::<StrategyKind>(&json).expect("de"), k);
    }
    assert_eq!(StrategyKind::allowed(), names.join(", "));
}

#[test]
fn unknown_name() {
    let e = "m2011".parse::<StrategyKind>().expect_err("unknown");
    assert_eq!(e, UnknownStrategy("m2011".into()));
    assert_eq!(
        e.to_string(),
        "unknown strategy \"m2011\"; allowed: always, never, m-2011, m-2013, m-sgu, m-agu, greedy, oracle"
    );
    assert!("Always".parse::<StrategyKind>().is_err());
    let err = serde_json::from_str::<StrategyKind>("\"x\"").expect_err("unknown");
    assert!(
        err.to_string()
            .contains("unknown strategy \"x\"; allowed: always"),
        "{err}"
    );
}

/// The built-in kind of a strategy, from its name.
fn kind_of(s: &dyn Strategy) -> StrategyKind {
    s.name().parse().expect("a built-in strategy")
}

#[test]
fn build_gives_the_right_kind() {
    for (k, s) in StrategyKind::ALL.into_iter().zip(all()) {
        assert_eq!(kind_of(s.as_ref()), k);
    }
}

#[test]
fn abandon_rules_and_first_nest_task() {
    use Task::*;
    let cache_only = [DC, PC];
    let every = [DC, PC, S, H];
    for s in all() {
        let want: &[Task] = match kind_of(s.as_ref()) {
            StrategyKind::Always | StrategyKind::Never => &[],
            StrategyKind::M2011 | StrategyKind::M2013 | StrategyKind::Greedy => &cache_only,
            StrategyKind::MSgu | StrategyKind::MAgu | StrategyKind::Oracle => &every,
        };
        for t in Task::ALL {
            assert_eq!(
                s.abandons(t),
                want.contains(&t),
                "{} {t}",
                kind_of(s.as_ref())
            );
        }
        assert!(!s.abandons(PS) && !s.abandons(DN));
        let first = if kind_of(s.as_ref()) == StrategyKind::Never {
            H
        } else {
            PC
        };
        assert_eq!(s.first_nest_task(), first, "{}", kind_of(s.as_ref()));
    }
}

#[test]
fn partition_probabilities() {
    let e = est();
    let ctx = PartitionCtx {
        est: &e,
        oracle_cache_delay: 100.0,
    };
    let p = DecisionParams::default();
    // Eq. 17 at A = 1000, B = 4000: x = 3, Theta = -7.5, P = 1/(1+e^-7.5) = 0.9994472213630764
    let eq17 = 0.999_447_221_363_076_4;
    for s in all() {
        let got = s.partition_probability(&ctx);
        let want = match kind_of(s.as_ref()) {
            StrategyKind::Always => 1.0,
            StrategyKind::Never => 0.0,
            StrategyKind::Greedy => 0.9,
            StrategyKind::Oracle => 1.0,
            _ => eq17,
        };
        assert!(
            (got - want).abs() < 1e-12,
            "{}: {got} vs {want}",
            kind_of(s.as_ref())
        );
    }
    let greedy = build(StrategyKind::Greedy, &p);
    let dear = e.with_override(Task::H, 0.0).with_override(Task::S, 500.0); // B = 500 < A
    assert_eq!(
        greedy.partition_probability(&PartitionCtx {
            est: &dear,
            oracle_cache_delay: 0.0
        }),
        0.1
    );
    let tie = e.with_override(Task::H, 0.0).with_override(Task::S, 1000.0); // B = A
    assert_eq!(
        greedy.partition_probability(&PartitionCtx {
            est: &tie,
            oracle_cache_delay: 0.0
        }),
        0.5
    );

    let oracle = build(StrategyKind::Oracle, &p);
    let at = |d| {
        oracle.partition_probability(&PartitionCtx {
            est: &e,
            oracle_cache_delay: d,
        })
    };
    assert_eq!(at(0.0), 1.0);
    assert_eq!(at(299.9), 1.0);
    assert_eq!(at(300.0), 0.0);
    assert_eq!(at(1e9), 0.0);
    let oracle = build(
        StrategyKind::Oracle,
        &DecisionParams {
            oracle_crossover_delay: 50.0,
            ..p
        },
    );
    assert_eq!(
        oracle.partition_probability(&PartitionCtx {
            est: &e,
            oracle_cache_delay: 100.0
        }),
        0.0
    );
}

#[test]
fn abandon_reevaluation_uses_override() {
    // In S with a measured t_M = 6000 instead of t_S = 1500: B = 2500 + 6000 = 8500, A = 1000,
    // x = 7.5, P = 1/(1+e^-18.75), i.e. more likely to partition than with the estimate.
    let e = est();
    let s = build(StrategyKind::MAgu, &DecisionParams::default());
    let over = e.with_override(Task::S, 6000.0);
    let p_est = s.partition_probability(&PartitionCtx {
        est: &e,
        oracle_cache_delay: 0.0,
    });
    let p_over = s.partition_probability(&PartitionCtx {
        est: &over,
        oracle_cache_delay: 0.0,
    });
    assert_eq!(p_over, partition_probability(1000.0, 8500.0, -2.5));
    assert!(p_over > p_est);
}

#[test]
fn m2013_and_greedy_thresholds() {
    let e = est(); // t_phi1 = 400, t_phi2 = 600: tau = 1200 (dropping), 1800 (picking)
    let p = DecisionParams::default();
    for kind in [StrategyKind::M2013, StrategyKind::Greedy] {
        let s = build(kind, &p);
        let g = |side, t_m| s.give_up_cdf(&GiveUpCtx { est: &e, side, t_m });
        assert_eq!(g(CacheSide::Dropping, 1199.0), 0.0);
        assert_eq!(g(CacheSide::Dropping, 1201.0), 1.0);
        assert_eq!(g(CacheSide::Picking, 1799.0), 0.0);
        assert_eq!(g(CacheSide::Picking, 1801.0), 1.0);
    }
    let s = build(
        StrategyKind::M2013,
        &DecisionParams {
            threshold_factor: 1.0,
            ..p
        },
    );
    assert_eq!(
        s.give_up_cdf(&GiveUpCtx {
            est: &e,
            side: CacheSide::Dropping,
            t_m: 401.0
        }),
        1.0
    );
}

#[test]
fn never_and_always_never_give_up() {
    let e = est();
    for s in all().into_iter().take(2) {
        for t_m in [0.0, 1e3, 1e9, f64::INFINITY] {
            assert_eq!(
                s.give_up_cdf(&GiveUpCtx {
                    est: &e,
                    side: CacheSide::Picking,
                    t_m
                }),
                0.0
            );
        }
    }
}

#[test]
fn m_agu_and_oracle_leave_at_once() {
    // t_PC = 2100 >= (t_Phi + 1)/2 = 2000.5
    let e = est().with_override(Task::PC, 2100.0);
    for kind in [StrategyKind::MAgu, StrategyKind::Oracle] {
        let s = build(kind, &DecisionParams::default());
        assert_eq!(
            s.give_up_cdf(&GiveUpCtx {
                est: &e,
                side: CacheSide::Picking,
                t_m: 0.0
            }),
            1.0
        );
        assert_eq!(
            s.give_up_cdf(&GiveUpCtx {
                est: &e,
                side: CacheSide::Dropping,
                t_m: 0.0
            }),
            0.0
        );
    }
}

#[test]
fn per_look_probability_is_unrescaled_eq18() {
    // est(): t_hat = t_DC = 300, t_phi1 + t_phi2 = 1000, t_Phi = 4000.
    let e = est();
    let ctx = |t_m| GiveUpCtx {
        est: &e,
        side: CacheSide::Dropping,
        t_m,
    };
    let p = DecisionParams::default();
    let pg = |kind, t_m| build(kind, &p).give_up_probability(&ctx(t_m));
    // P_g(t_hat) = 1/(1+e^(K O)) = 1/(1+e^3) = 0.04742587317756678 for every M.
    for kind in [
        StrategyKind::M2011,
        StrategyKind::MSgu,
        StrategyKind::MAgu,
        StrategyKind::Oracle,
    ] {
        let v = pg(kind, 300.0).expect("an Eq. 18-19 strategy");
        assert!((v - 0.047_425_873_177_566_78).abs() < 1e-12, "{kind}: {v}");
    }
    // m-2011 at t_m = 0: Theta = -0.6 (-0.3 - 5) = 3.18, P = 1/(1+e^3.18) = 0.03992...
    let v = pg(StrategyKind::M2011, 0.0).expect("m-2011");
    assert!((v - 1.0 / (1.0 + 3.18f64.exp())).abs() < 1e-12, "{v}");
    // m-sgu (M = 5) at t_m = 0: Theta = -0.6 (-1.5 - 5) = 3.9.
    let v = pg(StrategyKind::MSgu, 0.0).expect("m-sgu");
    assert!((v - 1.0 / (1.0 + 3.9f64.exp())).abs() < 1e-12, "{v}");
    // m-agu at its median (t_Phi + 1)/2 = 2000.5: 1/2; at t_m = 0:
    // Theta = 3 * 4001 / 3401 = 3.529..., P = 1/(1+e^3.529...).
    assert_eq!(pg(StrategyKind::MAgu, 2000.5), Some(0.5));
    let v = pg(StrategyKind::MAgu, 0.0).expect("m-agu");
    assert!((v - 1.0 / (1.0 + (3.0 * 4001.0 / 3401.0f64).exp())).abs() < 1e-12);
    // Strategies without Eq. 18-19 keep the per-activity draw under every reading.
    for kind in [
        StrategyKind::Always,
        StrategyKind::Never,
        StrategyKind::M2013,
        StrategyKind::Greedy,
    ] {
        assert_eq!(pg(kind, 300.0), None, "{kind}");
    }
}

fn arb_est() -> impl proptest::strategy::Strategy<Value = Estimates> {
    proptest::array::uniform6(1e-6f64..1e6).prop_map(|t| Estimates { t })
}

fn arb_side() -> impl proptest::strategy::Strategy<Value = CacheSide> {
    prop_oneof![Just(CacheSide::Dropping), Just(CacheSide::Picking)]
}

proptest! {
    #[test]
    fn every_strategy_in_unit_and_g_nondecreasing(
        e in arb_est(), side in arb_side(), t1 in 0.0f64..1e6, t2 in 0.0f64..1e6,
        delay in 0.0f64..1e6,
    ) {
        let (lo, hi) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
        for s in all() {
            let p = s.partition_probability(&PartitionCtx { est: &e, oracle_cache_delay: delay });
            prop_assert!((0.0..=1.0).contains(&p), "{} P = {}", kind_of(s.as_ref()), p);
            let g_lo = s.give_up_cdf(&GiveUpCtx { est: &e, side, t_m: lo });
            let g_hi = s.give_up_cdf(&GiveUpCtx { est: &e, side, t_m: hi });
            prop_assert!((0.0..=1.0).contains(&g_lo), "{} G = {}", kind_of(s.as_ref()), g_lo);
            prop_assert!((0.0..=1.0).contains(&g_hi), "{} G = {}", kind_of(s.as_ref()), g_hi);
            prop_assert!(g_lo <= g_hi, "{}: G({}) = {} > G({}) = {}", kind_of(s.as_ref()), lo, g_lo, hi, g_hi);
            if let (Some(p_lo), Some(p_hi)) = (
                s.give_up_probability(&GiveUpCtx { est: &e, side, t_m: lo }),
                s.give_up_probability(&GiveUpCtx { est: &e, side, t_m: hi }),
            ) {
                prop_assert!((0.0..=1.0).contains(&p_lo), "{} P_g = {}", kind_of(s.as_ref()), p_lo);
                prop_assert!(p_lo <= p_hi, "{}: P_g not nondecreasing", kind_of(s.as_ref()));
            }
        }
    }

    #[test]
    fn sigmoid_strategies_start_at_zero(e in arb_est(), side in arb_side()) {
        let leaves_at_once = e.cache_estimate(side) >= (e.t_big_phi() + 1.0) / 2.0;
        for s in all() {
            let g0 = s.give_up_cdf(&GiveUpCtx { est: &e, side, t_m: 0.0 });
            match kind_of(s.as_ref()) {
                StrategyKind::M2011 | StrategyKind::MSgu => prop_assert_eq!(g0, 0.0),
                StrategyKind::MAgu | StrategyKind::Oracle => {
                    prop_assert_eq!(g0, if leaves_at_once { 1.0 } else { 0.0 });
                }
                _ => {}
            }
        }
    }

    #[test]
    fn sigmoid_g_reaches_one_eventually(e in arb_est(), side in arb_side()) {
        for kind in [StrategyKind::M2011, StrategyKind::MSgu, StrategyKind::MAgu] {
            let s = build(kind, &DecisionParams::default());
            let g = s.give_up_cdf(&GiveUpCtx { est: &e, side, t_m: 1e300 });
            prop_assert_eq!(g, 1.0, "{}", kind);
        }
    }
}

/// A user strategy: partitions with probability 0.25, gives up at once.
#[derive(Debug)]
struct Quarter;

impl Strategy for Quarter {
    fn name(&self) -> &str {
        "quarter"
    }
    fn partition_probability(&self, _ctx: &PartitionCtx<'_>) -> f64 {
        0.25
    }
    fn give_up_cdf(&self, _ctx: &GiveUpCtx<'_>) -> f64 {
        1.0
    }
    fn abandons(&self, _task: Task) -> bool {
        false
    }
}

#[derive(Debug)]
struct QuarterFactory;

impl StrategyFactory for QuarterFactory {
    fn name(&self) -> &str {
        "quarter"
    }
    fn build(&self, _params: &DecisionParams) -> Box<dyn Strategy> {
        Box::new(Quarter)
    }
}

#[test]
fn a_custom_strategy_is_built_by_its_factory_and_named_by_it() {
    let spec = StrategySpec::Custom(std::sync::Arc::new(QuarterFactory));
    assert_eq!(spec.name(), "quarter");
    assert_eq!(spec.builtin(), None);
    assert_eq!(
        spec,
        StrategySpec::Custom(std::sync::Arc::new(QuarterFactory))
    );
    assert_ne!(spec, StrategySpec::Builtin(StrategyKind::Greedy));
    let e = est();
    let s = spec.build(&DecisionParams::default());
    let ctx = PartitionCtx {
        est: &e,
        oracle_cache_delay: 0.0,
    };
    assert_eq!((s.name(), s.partition_probability(&ctx)), ("quarter", 0.25));
    let b: StrategySpec = "m-agu".parse().expect("built in");
    assert_eq!(b, StrategyKind::MAgu);
    assert_eq!(b.build(&DecisionParams::default()).name(), "m-agu");
    assert!("quarter".parse::<StrategySpec>().is_err());
}

proptest! {
    /// The true cache delay reaches every strategy's P? by one field named for the oracle:
    /// no other built-in strategy's P? may depend on it.
    #[test]
    fn only_the_oracle_reads_the_true_cache_delay(
        e in arb_est(), d1 in 0.0f64..1e6, d2 in 0.0f64..1e6,
    ) {
        for s in all() {
            let kind = kind_of(s.as_ref());
            let p1 = s.partition_probability(&PartitionCtx { est: &e, oracle_cache_delay: d1 });
            let p2 = s.partition_probability(&PartitionCtx { est: &e, oracle_cache_delay: d2 });
            if kind != StrategyKind::Oracle {
                prop_assert_eq!(p1.to_bits(), p2.to_bits(), "{:?} read the oracle's delay", kind);
            }
        }
    }
}
