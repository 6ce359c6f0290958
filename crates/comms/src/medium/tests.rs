//! Unit tests for the medium: latency, loss, counters, broadcast and link delivery.

use super::*;
use crate::build;
use crate::spec::TopologySpec;
use crate::topology::GamaParams;

fn topo(spec: TopologySpec, n: usize) -> Box<dyn Topology> {
    build(&spec, n, &GamaParams::default(), 1).expect("valid topology")
}

fn medium(n: usize, latency: u32, loss: f64, seed: u64) -> Medium {
    Medium::new(n, &MediumParams { latency, loss }, seed).expect("valid medium")
}

fn updating(from: NodeId, to: NodeId) -> Message {
    Message {
        from,
        to,
        payload: Payload::Updating {
            task: 1,
            t_m: 2.5,
            completed: true,
        },
    }
}

#[test]
fn defaults() {
    assert_eq!(
        MediumParams::default(),
        MediumParams {
            latency: 1,
            loss: 0.0
        }
    );
}

#[test]
fn latency_one_delivers_at_next_step_not_same_step() {
    let mut t = topo(TopologySpec::Ring, 10);
    let mut m = medium(10, 1, 0.0, 0);
    let mut out = Vec::new();
    m.send(5, updating(0, 1));
    m.deliver(5, t.as_mut());
    m.drain_inbox(1, &mut out);
    assert!(out.is_empty(), "not at step t");
    assert_eq!(m.in_flight(), 1);
    m.deliver(6, t.as_mut());
    m.drain_inbox(1, &mut out);
    assert_eq!(out, vec![updating(0, 1)]);
    assert_eq!(m.in_flight(), 0);
    m.drain_inbox(1, &mut out);
    assert!(out.is_empty(), "drained");
}

#[test]
fn latency_three_and_zero() {
    let mut t = topo(TopologySpec::Ring, 10);
    let mut m = medium(10, 3, 0.0, 0);
    let mut out = Vec::new();
    m.send(5, updating(0, 1));
    for step in 5..8 {
        m.deliver(step, t.as_mut());
        m.drain_inbox(1, &mut out);
        assert!(out.is_empty(), "early at {step}");
    }
    m.deliver(8, t.as_mut());
    m.drain_inbox(1, &mut out);
    assert_eq!(out.len(), 1);

    let mut m = medium(10, 0, 0.0, 0);
    m.send(5, updating(0, 1));
    m.deliver(5, t.as_mut());
    m.drain_inbox(1, &mut out);
    assert_eq!(out.len(), 1, "latency 0: same step");
}

#[test]
fn late_deliver_catches_up_in_order() {
    let mut t = topo(TopologySpec::Ring, 3);
    let mut m = medium(3, 1, 0.0, 0);
    m.send(2, updating(2, 1));
    m.send(1, updating(0, 1));
    m.deliver(10, t.as_mut());
    let mut out = vec![updating(9, 9)];
    m.drain_inbox(1, &mut out);
    assert_eq!(
        out,
        vec![updating(0, 1), updating(2, 1)],
        "due order, out cleared first"
    );
}

fn lossy_run(seed: u64) -> (MediumCounters, Vec<Message>) {
    let mut t = topo(TopologySpec::Full, 2);
    let mut m = medium(2, 1, 0.5, seed);
    for k in 0..10_000u32 {
        m.send(
            0,
            Message {
                from: 0,
                to: 1,
                payload: Payload::Updating {
                    task: 0,
                    t_m: f64::from(k),
                    completed: true,
                },
            },
        );
    }
    m.deliver(1, t.as_mut());
    let mut out = Vec::new();
    m.drain_inbox(1, &mut out);
    (m.counters(), out)
}

#[test]
fn loss_half_loses_about_half_reproducibly() {
    let (c, got) = lossy_run(42);
    assert_eq!(c.sent, 10_000);
    assert!((4_800..=5_200).contains(&c.lost), "lost {}", c.lost);
    assert_eq!(c.lost + c.received, 10_000);
    assert_eq!(got.len() as u64, c.received);
    let (c2, got2) = lossy_run(42);
    assert_eq!((c, &got), (c2, &got2), "same seed, same losses");
    let (_, got3) = lossy_run(43);
    assert_ne!(got, got3, "another seed, other losses");
}

#[test]
fn loss_zero_loses_none() {
    let mut t = topo(TopologySpec::Full, 2);
    let mut m = medium(2, 1, 0.0, 7);
    for _ in 0..10_000 {
        m.send(0, updating(1, 0));
    }
    m.deliver(1, t.as_mut());
    let c = m.counters();
    assert_eq!((c.lost, c.received), (0, 10_000));
}

#[test]
fn loss_outside_unit_interval_is_an_error_naming_comms_loss() {
    for loss in [-0.1, 1.5, f64::NAN] {
        let e = Medium::<crate::NoModel>::new(3, &MediumParams { latency: 1, loss }, 0)
            .expect_err("bad loss");
        assert!(e.to_string().contains("comms.loss"), "{e}");
    }
    assert!(
        Medium::<crate::NoModel>::new(
            3,
            &MediumParams {
                latency: 1,
                loss: 1.0
            },
            0
        )
        .is_ok()
    );
}

#[test]
fn broadcast_over_ring_counts_one_per_link() {
    let mut t = topo(TopologySpec::Ring, 10);
    let mut m = medium(10, 1, 0.0, 0);
    m.broadcast(
        0,
        0,
        t.as_ref(),
        Payload::Updating {
            task: 2,
            t_m: 1.0,
            completed: true,
        },
    );
    let c = m.counters();
    assert_eq!(
        (c.sent, c.updating_sent, c.link_sent, c.received),
        (2, 2, 0, 0)
    );
    m.deliver(1, t.as_mut());
    assert_eq!(m.counters().received, 2);
    let mut out = Vec::new();
    for (robot, expect) in [(1, 1), (9, 1), (2, 0), (0, 0)] {
        m.drain_inbox(robot, &mut out);
        assert_eq!(out.len(), expect, "robot {robot}");
    }
}

#[test]
fn robot_without_neighbours_sends_nothing() {
    let mut t = topo(TopologySpec::None, 10);
    let mut m = medium(10, 1, 0.0, 0);
    m.broadcast(
        0,
        3,
        t.as_ref(),
        Payload::Updating {
            task: 0,
            t_m: 1.0,
            completed: true,
        },
    );
    m.deliver(1, t.as_mut());
    assert_eq!(m.counters(), MediumCounters::default());
    assert_eq!(m.in_flight(), 0);
}

#[test]
fn broadcast_over_full_reaches_everyone() {
    let n = 10_000;
    let mut t = topo(TopologySpec::Full, n);
    let mut m = medium(n, 1, 0.0, 0);
    m.broadcast(
        0,
        17,
        t.as_ref(),
        Payload::Updating {
            task: 0,
            t_m: 1.0,
            completed: true,
        },
    );
    assert_eq!(m.counters().sent, (n - 1) as u64);
    m.deliver(1, t.as_mut());
    let mut out = Vec::new();
    m.drain_inbox(17, &mut out);
    assert!(out.is_empty());
    m.drain_inbox(9_999, &mut out);
    assert_eq!(out.len(), 1);
}

#[test]
fn message_to_missing_robot_is_lost() {
    let mut t = topo(TopologySpec::Ring, 3);
    let mut m = medium(3, 1, 0.0, 0);
    m.send(0, updating(0, 99));
    m.deliver(1, t.as_mut());
    let c = m.counters();
    assert_eq!((c.sent, c.lost, c.received), (1, 1, 0));
}

#[test]
fn hi_and_bye_apply_at_delivery_and_reach_the_inbox() {
    let mut t = topo(TopologySpec::Gama, 6);
    let mut m = medium(6, 1, 0.0, 0);
    let hi = Message {
        from: 0,
        to: 3,
        payload: Payload::Hi,
    };
    m.send(0, hi);
    assert_eq!(m.counters().link_sent, 1);
    m.deliver(0, t.as_mut());
    assert!(!t.is_linked(0, 3), "links change only at delivery");
    m.deliver(1, t.as_mut());
    assert!(
        t.is_linked(0, 3) && t.is_linked(3, 0),
        "undirected: both see it"
    );
    assert_eq!((t.degree(0), t.degree(3)), (3, 3));
    let mut out = Vec::new();
    m.drain_inbox(3, &mut out);
    assert_eq!(out, vec![hi]);

    // A hi to an already linked robot is a no-op.
    let before = t.links_held();
    m.send(
        1,
        Message {
            from: 1,
            to: 0,
            payload: Payload::Hi,
        },
    );
    m.deliver(2, t.as_mut());
    assert_eq!(t.links_held(), before);

    // Bye from the other end removes it, at delivery.
    m.send(
        2,
        Message {
            from: 3,
            to: 0,
            payload: Payload::Bye,
        },
    );
    assert!(t.is_linked(0, 3));
    m.deliver(3, t.as_mut());
    assert!(!t.is_linked(0, 3) && !t.is_linked(3, 0));
    assert_eq!(t.links_held(), before - 1);
}
