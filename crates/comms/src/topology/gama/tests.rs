//! Unit tests for the gama topology: aims, link policy, pending tracking, delivery.

use super::*;
use crate::medium::Medium;
use crate::medium::MediumParams;
use crate::topology::Detection;

/// The thesis's rule (the reference these tests were written for).
fn thesis() -> GamaParams {
    GamaParams {
        rule: GamaRule::Thesis,
        pnp_from: crate::topology::PnpSource::Estimates,
        margin: 0.2,
        min_dwell: 0,
        ..GamaParams::default()
    }
}

fn gama(n: usize, params: GamaParams) -> Gama {
    Gama::new(n, &params, 11).expect("valid gama")
}

fn medium(n: usize, loss: f64) -> Medium {
    Medium::new(n, &MediumParams { latency: 1, loss }, 5).expect("valid medium")
}

fn degrees(g: &Gama) -> Vec<usize> {
    (0..g.n() as NodeId).map(|r| g.degree(r)).collect()
}

/// What one learning event did, as the trace records it.
#[derive(Debug, PartialEq)]
struct Snap {
    pnp: f64,
    gamma: f64,
    aimed_degree: u32,
    detection: Option<Detection>,
}

/// Robot `robot` learns (`pnp`, `feed`) at `step`; its link messages go to the medium at
/// `step`, as the episode sends them. `None` for an out-of-range robot.
fn learn(
    g: &mut Gama,
    m: &mut Medium,
    robot: NodeId,
    pnp: f64,
    feed: bool,
    step: u64,
) -> Option<Snap> {
    let mut out = Outbox::new();
    let event = LearningEvent {
        robot,
        pnp,
        feed,
        step,
    };
    let note = g.on_learning_event(&event, &mut out);
    m.send_all(step, &mut out);
    Some(Snap {
        pnp,
        gamma: note.gamma?,
        aimed_degree: g.aimed_degree(robot)?,
        detection: note.detection,
    })
}

/// Drains robot `r`'s inbox and returns (from, payload) pairs.
fn inbox(m: &mut Medium, r: NodeId) -> Vec<(NodeId, Payload)> {
    let mut out = Vec::new();
    m.drain_inbox(r, &mut out);
    out.into_iter().map(|msg| (msg.from, msg.payload)).collect()
}

#[test]
fn starts_as_the_ring_aiming_low() {
    let g = gama(6, thesis());
    assert_eq!(degrees(&g), vec![2; 6]);
    assert!((0..6).all(|r| g.aimed_degree(r) == Some(2)));
    assert_eq!(g.degree_bounds(), (2, 5));
    assert_eq!(g.name(), "gama");
}

#[test]
fn jump_aims_high_then_drop_aims_low_keeping_ring_neighbours() {
    let n = 6;
    let mut g = gama(n, thesis());
    let mut m = medium(n, 0.0);

    // First event: just stores the PnP; projected degree 2 == aim 2: nothing sent.
    let s = learn(&mut g, &mut m, 0, 1.0, true, 0).expect("in range");
    assert_eq!(
        s,
        Snap {
            pnp: 1.0,
            gamma: 0.0,
            aimed_degree: 2,
            detection: None
        }
    );
    assert_eq!(m.counters().sent, 0);

    // PnP doubles: 0.9 ln 2 > 0.15 -> Up: aim n - 1 = 5; hi to the 3 robots not linked.
    let s = learn(&mut g, &mut m, 0, 2.0, true, 1).expect("in range");
    assert_eq!(s.detection, Some(Detection::Up));
    assert_eq!(s.aimed_degree, 5);
    assert_eq!(s.gamma, 0.0);
    assert_eq!(m.counters().link_sent, 3);
    assert_eq!(g.pending_from(0), 3);
    assert_eq!(degrees(&g), vec![2; 6], "links change only at delivery");

    // Another event before delivery: the hi are in flight, nothing duplicated.
    learn(&mut g, &mut m, 0, 2.0, true, 1);
    assert_eq!(m.counters().link_sent, 3);

    m.deliver(1, &mut g);
    assert_eq!(degrees(&g), vec![2; 6]);
    m.deliver(2, &mut g);
    assert_eq!(
        degrees(&g),
        vec![5, 2, 3, 3, 3, 2],
        "robot 0 at n-1, receivers +1"
    );
    assert_eq!(g.pending_from(0), 0);
    for r in [2, 3, 4] {
        assert_eq!(inbox(&mut m, r), vec![(0, Payload::Hi)]);
        // The receivers hold 3 links but still aim for 2.
        assert_eq!(g.aimed_degree(r), Some(2));
    }
    assert_eq!(g.links_held(), 9);

    // PnP halves: 0.9 ln 0.5 < -0.15 -> Down: aim 2; bye over the 3 surplus links,
    // keeping the ring neighbours 1 and 5.
    let s = learn(&mut g, &mut m, 0, 1.0, true, 3).expect("in range");
    assert_eq!(s.detection, Some(Detection::Down));
    assert_eq!(s.aimed_degree, 2);
    assert_eq!(m.counters().link_sent, 6);
    assert_eq!(g.degree(0), 5);
    m.deliver(4, &mut g);
    assert_eq!(degrees(&g), vec![2; 6]);
    assert_eq!(g.links().neighbours(0), &[1, 5]);
    for r in [2, 3, 4] {
        assert_eq!(inbox(&mut m, r), vec![(0, Payload::Bye)]);
    }
    assert_eq!(g.links_held(), 6);
}

#[test]
fn receivers_trim_their_own_surplus_at_their_events() {
    let n = 6;
    let mut g = gama(n, thesis());
    let mut m = medium(n, 0.0);
    learn(&mut g, &mut m, 0, 1.0, true, 0);
    learn(&mut g, &mut m, 0, 2.0, true, 0);
    m.deliver(1, &mut g);
    assert_eq!(g.degree(3), 3);
    // Robot 3 aims for 2 and holds 3 (2, 4 and 0): it byes the non-ring one, robot 0.
    let s = learn(&mut g, &mut m, 3, 1.0, true, 1).expect("in range");
    assert_eq!((s.aimed_degree, s.detection), (2, None));
    m.deliver(2, &mut g);
    assert_eq!(g.links().neighbours(3), &[2, 4]);
    // Robot 0 still aims for 5 but now holds 4: its degree differs from its aim ...
    assert_eq!((g.degree(0), g.aimed_degree(0)), (4, Some(5)));
    assert_eq!(inbox(&mut m, 0), vec![(3, Payload::Bye)]);
    // ... until its next event, when it greets robot 3 again.
    let sent = m.counters().link_sent;
    learn(&mut g, &mut m, 0, 2.0, true, 2);
    assert_eq!(m.counters().link_sent, sent + 1);
    m.deliver(3, &mut g);
    assert_eq!(g.degree(0), 5);
}

#[test]
fn ring_choice_greets_in_ascending_order_from_i_plus_1_wrapping() {
    let n = 10;
    let params = GamaParams {
        high_degree: Some(5),
        ..thesis()
    };
    let mut g = gama(n, params);
    let mut m = medium(n, 0.0);
    learn(&mut g, &mut m, 7, 1.0, true, 0);
    learn(&mut g, &mut m, 7, 2.0, true, 0);
    m.deliver(1, &mut g);
    // Ring neighbours 6, 8; shortfall 3: 9, 0, 1.
    assert_eq!(g.links().neighbours(7), &[0, 1, 6, 8, 9]);
}

#[test]
fn random_choice_is_seeded_and_respects_counts() {
    let run = |seed| {
        let params = GamaParams {
            keep: LinkChoice::Random,
            high_degree: Some(5),
            ..thesis()
        };
        let mut g = Gama::new(12, &params, seed).expect("valid");
        let mut m = medium(12, 0.0);
        learn(&mut g, &mut m, 0, 1.0, true, 0);
        learn(&mut g, &mut m, 0, 2.0, true, 0);
        m.deliver(1, &mut g);
        let high = g.links().neighbours(0).to_vec();
        learn(&mut g, &mut m, 0, 1.0, true, 1);
        m.deliver(2, &mut g);
        (high, g.links().neighbours(0).to_vec())
    };
    let (high, low) = run(1);
    assert_eq!(high.len(), 5);
    assert!(
        high.contains(&1) && high.contains(&11),
        "ring links kept while growing"
    );
    assert_eq!(low.len(), 2);
    assert!(low.iter().all(|r| high.contains(r)));
    assert_eq!(
        run(1),
        (high.clone(), low.clone()),
        "same seed, same choice"
    );
    let differs = (2..20).any(|seed| run(seed) != (high.clone(), low.clone()));
    assert!(differs, "other seeds choose otherwise");
}

#[test]
fn lost_link_messages_are_forgotten_and_resent() {
    let n = 6;
    let mut g = gama(n, thesis());
    let mut m = medium(n, 1.0);
    learn(&mut g, &mut m, 0, 1.0, true, 0);
    learn(&mut g, &mut m, 0, 2.0, true, 0);
    m.deliver(1, &mut g);
    assert_eq!(m.counters().lost, 3);
    assert_eq!(g.pending_from(0), 0);
    assert_eq!(g.degree(0), 2);
    learn(&mut g, &mut m, 0, 2.0, true, 1);
    assert_eq!(m.counters().link_sent, 6, "re-sent after the loss");
}

#[test]
fn out_of_range_and_tiny_swarms() {
    let mut g = gama(2, thesis());
    let mut m = medium(2, 0.0);
    assert_eq!(learn(&mut g, &mut m, 5, 1.0, true, 0), None);
    assert_eq!(g.degree_bounds(), (1, 1));
    learn(&mut g, &mut m, 0, 1.0, true, 0);
    learn(&mut g, &mut m, 0, 9.0, true, 0);
    assert_eq!(
        m.counters().sent,
        0,
        "already linked to the only other robot"
    );
    let e = Gama::new(
        4,
        &GamaParams {
            beta: 0.0,
            ..thesis()
        },
        0,
    )
    .expect_err("bad beta");
    assert!(e.to_string().contains("gama.beta"));
}

/// Feeds robot 0 the PnP sequence and returns its aimed degree after each event.
fn aims(params: GamaParams, pnps: &[f64]) -> Vec<u32> {
    let n = 6;
    let mut g = gama(n, params);
    let mut m = medium(n, 0.0);
    pnps.iter()
        .enumerate()
        .map(|(t, &p)| {
            learn(&mut g, &mut m, 0, p, true, t as u64)
                .expect("in range")
                .aimed_degree
        })
        .collect()
}

fn with_rule(rule: GamaRule) -> GamaParams {
    GamaParams {
        rule,
        beta: 0.5,
        ..thesis()
    }
}

#[test]
fn every_rule_follows_a_clean_step() {
    // Cheap transfers (PnP 0.5) then dear ones (PnP 2.0), then cheap again.
    let mut pnps = vec![0.5; 6];
    pnps.extend([2.0; 6]);
    pnps.extend([0.5; 6]);
    for rule in [GamaRule::Thesis, GamaRule::Agree, GamaRule::Level] {
        let a = aims(with_rule(rule), &pnps);
        assert_eq!(a[5], 2, "{rule:?}: low while cheap");
        assert_eq!(a[11], 5, "{rule:?}: high after the rise");
        assert_eq!(a[17], 2, "{rule:?}: low after the fall");
    }
}

#[test]
fn a_single_outlier_does_not_flip_agree_or_level() {
    // Cheap transfers, one outlier event that doubles PnP (still below 1), then cheap again.
    let pnps = [0.4, 0.4, 0.4, 0.9, 0.4, 0.4, 0.4];
    // The thesis rule flips on the change alone.
    assert!(aims(with_rule(GamaRule::Thesis), &pnps).contains(&5));
    // Agree: the rise is detected but the level (ln 0.9 < 0.2) disagrees.
    assert!(!aims(with_rule(GamaRule::Agree), &pnps).contains(&5));
    // Level: 0.9 is inside the band.
    assert!(!aims(with_rule(GamaRule::Level), &pnps).contains(&5));
    // An outlier above the band does flip the level rule: the band is the guard, and a dwell
    // only keeps it from flipping back at once (below).
    let pnps = [0.4, 0.4, 0.4, 0.4, 3.0, 0.4, 0.4, 0.4];
    assert_eq!(aims(with_rule(GamaRule::Level), &pnps)[4], 5);
}

#[test]
fn min_dwell_holds_the_aim() {
    let dwell = GamaParams {
        min_dwell: 3,
        ..with_rule(GamaRule::Level)
    };
    // The first change of aim may come at once (high at the first event); the fall right
    // after it must wait until more than 3 updates have passed since that change.
    let a = aims(dwell, &[3.0, 0.3, 0.3, 0.3, 0.3, 0.3]);
    assert_eq!(a, vec![5, 5, 5, 5, 2, 2]);
}

#[test]
fn an_unfed_event_leaves_the_filter_and_the_aim() {
    let n = 6;
    let mut g = gama(n, with_rule(GamaRule::Level));
    let mut m = medium(n, 0.0);
    learn(&mut g, &mut m, 0, 0.5, true, 0);
    let before = g.filter(0).cloned();
    // A give-up under pnp_from = completed is not fed: PnP 5.0 changes nothing.
    let s = learn(&mut g, &mut m, 0, 5.0, false, 1).expect("in range");
    assert_eq!(g.filter(0).cloned(), before);
    assert_eq!(s.aimed_degree, 2);
    assert_eq!(s.detection, None);
}
