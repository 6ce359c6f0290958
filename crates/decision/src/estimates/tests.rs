//! Unit tests for `Estimates`.

use super::*;

fn est() -> Estimates {
    // PS, DC, PC, DN, S, H
    Estimates {
        t: [100.0, 200.0, 300.0, 400.0, 1500.0, 2500.0],
    }
}

#[test]
fn derived_sums() {
    let e = est();
    assert_eq!(e.t_phi1(), 300.0);
    assert_eq!(e.t_phi2(), 700.0);
    assert_eq!(e.t_phi_sum(), 1000.0);
    assert_eq!(e.t_big_phi(), 4000.0);
    assert_eq!(e.pnp(), 0.25);
    assert_eq!(e.t_phi(CacheSide::Dropping), 300.0);
    assert_eq!(e.t_phi(CacheSide::Picking), 700.0);
    assert_eq!(e.cache_estimate(CacheSide::Dropping), 200.0);
    assert_eq!(e.cache_estimate(CacheSide::Picking), 300.0);
}

#[test]
fn get_set_learn_override() {
    let mut e = est();
    e.set(Task::S, 500.0);
    assert_eq!(e.get(Task::S), 500.0);
    e.learn(Task::S, 1000.0, 0.6);
    assert!((e.get(Task::S) - 800.0).abs() < 1e-9);
    let o = e.with_override(Task::H, 10.0);
    assert_eq!(o.get(Task::H), 10.0);
    assert_eq!(e.get(Task::H), 2500.0, "original untouched");
    for t in [Task::PS, Task::DC, Task::PC, Task::DN, Task::S] {
        assert_eq!(o.get(t), e.get(t));
    }
}

#[test]
fn unit_draws_map_to_ranges() {
    let init = InitialEstimates::default();
    let e = Estimates::from_unit_draws([0.0, 0.5, 1.0, 0.25, 0.0, 1.0], &init);
    assert_eq!(e.t, [200.0, 500.0, 800.0, 350.0, 1000.0, 2500.0]);
    let e = Estimates::from_unit_draws([-1.0, 2.0, f64::NAN, 0.5, 0.5, 0.5], &init);
    assert_eq!(e.t, [200.0, 800.0, 200.0, 500.0, 1750.0, 1750.0]);
}
