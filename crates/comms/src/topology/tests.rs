//! Unit tests for the static topologies: degree sequences, connectivity, names, errors.

use proptest::prelude::*;

use super::*;
use crate::links::Links;
use crate::{TopologySpec, build};

fn topo(spec: TopologySpec, n: usize, seed: u64) -> Box<dyn Topology> {
    build(&spec, n, &GamaParams::default(), seed).expect("valid topology")
}

fn neighbours(t: &dyn Topology, robot: NodeId) -> Vec<NodeId> {
    let mut v = Vec::new();
    t.for_each_neighbour(robot, &mut |m| v.push(m));
    v
}

fn degrees(t: &dyn Topology) -> Vec<usize> {
    (0..t.n() as NodeId).map(|r| t.degree(r)).collect()
}

fn edges(t: &dyn Topology) -> Vec<(NodeId, NodeId)> {
    let mut e = Vec::new();
    for a in 0..t.n() as NodeId {
        e.extend(
            neighbours(t, a)
                .into_iter()
                .filter(|&b| b > a)
                .map(|b| (a, b)),
        );
    }
    e
}

fn connected(t: &dyn Topology) -> bool {
    let mut links = Links::new(t.n());
    for (a, b) in edges(t) {
        links.add(a, b);
    }
    links.is_connected()
}

#[test]
fn ring_degree_two() {
    let t = topo(TopologySpec::Ring, 10, 0);
    assert_eq!(degrees(t.as_ref()), vec![2; 10]);
    assert_eq!(neighbours(t.as_ref(), 0), vec![1, 9]);
    assert_eq!(neighbours(t.as_ref(), 4), vec![3, 5]);
    assert_eq!(t.links_held(), 10);
    assert!(connected(t.as_ref()));
    assert_eq!(t.name(), "ring");

    let t = topo(TopologySpec::Ring, 2, 0);
    assert_eq!((degrees(t.as_ref()), t.links_held()), (vec![1, 1], 1));
    let t = topo(TopologySpec::Ring, 1, 0);
    assert_eq!((degrees(t.as_ref()), t.links_held()), (vec![0], 0));
}

#[test]
fn none_has_no_links() {
    let t = topo(TopologySpec::None, 10, 0);
    assert_eq!(degrees(t.as_ref()), vec![0; 10]);
    assert_eq!(t.links_held(), 0);
    assert!(!t.is_linked(0, 1));
}

#[test]
fn regular_3_on_10_is_3_regular() {
    let t = topo(TopologySpec::Regular(3), 10, 0);
    assert_eq!(degrees(t.as_ref()), vec![3; 10]);
    assert_eq!(neighbours(t.as_ref(), 0), vec![1, 5, 9]);
    assert_eq!(t.links_held(), 15);
    assert!(connected(t.as_ref()));
    assert_eq!(t.name(), "regular:3");
}

#[test]
fn regular_3_on_11_last_robot_has_degree_2() {
    // n·K = 33 is odd: robots 0..=9 get degree 3, robot 10 degree 2 (see regular.rs).
    let t = topo(TopologySpec::Regular(3), 11, 0);
    let mut want = vec![3; 11];
    want[10] = 2;
    assert_eq!(degrees(t.as_ref()), want);
    assert_eq!(t.links_held(), 16);
    assert_eq!(neighbours(t.as_ref(), 0), vec![1, 5, 10]);
    assert!(connected(t.as_ref()));
}

#[test]
fn regular_errors() {
    let e = build(&TopologySpec::Regular(10), 10, &GamaParams::default(), 0)
        .expect_err("too dense")
        .to_string();
    assert!(
        e.contains("regular:10") && e.contains("at most n - 1 = 9"),
        "{e}"
    );
    let e = build(&TopologySpec::Regular(0), 10, &GamaParams::default(), 0)
        .expect_err("K = 0")
        .to_string();
    assert!(e.contains("K must be an integer >= 1"), "{e}");
    let t = topo(TopologySpec::Regular(9), 10, 0);
    assert_eq!(t.links_held(), 45, "K = n - 1 is complete");
}

proptest! {
    #[test]
    fn regular_degrees_as_documented(n in 2usize..40, k_frac in 0.0f64..1.0) {
        let k = 1 + ((n - 1) as f64 * k_frac) as u32;
        let k = k.min(n as u32 - 1);
        let t = topo(TopologySpec::Regular(k), n, 0);
        let d = degrees(t.as_ref());
        let k = k as usize;
        if k % 2 == 1 && n % 2 == 1 {
            prop_assert!(d[..n - 1].iter().all(|&x| x == k), "{:?}", d);
            prop_assert_eq!(d[n - 1], k - 1);
        } else {
            prop_assert!(d.iter().all(|&x| x == k), "{:?}", d);
        }
    }
}

#[test]
fn small_world_seeded_connected_and_edge_count_preserved() {
    let spec = TopologySpec::SmallWorld(0.2);
    let a = topo(spec.clone(), 50, 7);
    let b = topo(spec.clone(), 50, 7);
    let c = topo(spec.clone(), 50, 8);
    assert_eq!(
        edges(a.as_ref()),
        edges(b.as_ref()),
        "same seed, same edges"
    );
    assert_ne!(
        edges(a.as_ref()),
        edges(c.as_ref()),
        "other seed, other edges"
    );
    let ring = topo(TopologySpec::Ring, 50, 0);
    assert_ne!(
        edges(a.as_ref()),
        edges(ring.as_ref()),
        "something was rewired"
    );
    for t in [&a, &c] {
        assert!(connected(t.as_ref()));
        assert_eq!(t.links_held(), 50);
        assert_eq!(edges(t.as_ref()).len(), 50);
    }
    assert_eq!(a.name(), "small-world:0.2");
    let p0 = topo(TopologySpec::SmallWorld(0.0), 50, 7);
    assert_eq!(
        edges(p0.as_ref()),
        edges(ring.as_ref()),
        "P = 0 is the ring"
    );
}

#[test]
fn small_world_gives_up_after_the_allowed_draws() {
    // A full rewiring of a 2000-robot ring is connected with probability ~3% per draw;
    // with this seed the single allowed draw is not.
    let e = small_world::small_world_links_within(2000, 1.0, 0, 1)
        .expect_err("disconnected draw")
        .to_string();
    assert!(
        e.contains("small-world:1") && e.contains("in 1 draws"),
        "{e}"
    );
    let e = build(
        &TopologySpec::SmallWorld(1.5),
        20,
        &GamaParams::default(),
        0,
    )
    .expect_err("bad P")
    .to_string();
    assert!(e.contains("[0, 1]"), "{e}");
}

#[test]
fn full_is_implicit_with_n_minus_1_neighbours() {
    let n = 10_000;
    let t = topo(TopologySpec::Full, n, 0);
    for r in [0, 1, 5_000, 9_999] {
        assert_eq!(t.degree(r), n - 1);
    }
    let nb = neighbours(t.as_ref(), 5_000);
    assert_eq!(nb.len(), n - 1);
    assert!(nb.windows(2).all(|w| w[0] < w[1]), "ascending");
    assert!(!nb.contains(&5_000));
    assert_eq!(t.links_held(), (n as u64) * (n as u64 - 1) / 2);
    assert!(t.is_linked(3, 9_999) && !t.is_linked(3, 3) && !t.is_linked(3, 10_000));
    assert_eq!(t.degree(10_000), 0);
    // No edge list: the struct holds only `n`.
    assert_eq!(std::mem::size_of::<Full>(), std::mem::size_of::<usize>());
    assert_eq!(t.name(), "full");
}

#[test]
fn names_match_the_spec_display() {
    for spec in [
        TopologySpec::None,
        TopologySpec::Ring,
        TopologySpec::Regular(4),
        TopologySpec::SmallWorld(0.1),
        TopologySpec::Full,
        TopologySpec::Gama,
    ] {
        assert_eq!(topo(spec.clone(), 20, 3).name(), spec.to_string());
    }
}

#[test]
fn static_topologies_ignore_links_and_learning_events() {
    let mut t = topo(TopologySpec::Ring, 5, 0);
    t.apply_link(&Message {
        from: 0,
        to: 2,
        payload: crate::Payload::Hi,
    });
    assert!(!t.is_linked(0, 2));
    let mut out = crate::Outbox::new();
    let event = LearningEvent {
        robot: 0,
        pnp: 1.0,
        feed: true,
        step: 0,
    };
    assert_eq!(t.on_learning_event(&event, &mut out), EventNote::default());
    assert!(out.is_empty());
}

#[test]
fn too_many_robots_is_an_error() {
    let n = usize::try_from(u64::from(NodeId::MAX) + 1).unwrap_or(usize::MAX);
    if n as u64 > u64::from(NodeId::MAX) {
        let e = build(&TopologySpec::Full, n, &GamaParams::default(), 0).expect_err("too many");
        assert!(e.to_string().contains("`n`"), "{e}");
    }
}
