//! Unit tests for topology spec parsing, display and serde.

use serde::de::IntoDeserializer;
use serde::de::value::{Error as DeError, StrDeserializer};

use super::*;

#[test]
fn parse_display_round_trip() {
    for (text, spec) in [
        ("none", TopologySpec::None),
        ("ring", TopologySpec::Ring),
        ("regular:3", TopologySpec::Regular(3)),
        ("small-world:0.3", TopologySpec::SmallWorld(0.3)),
        ("small-world:0", TopologySpec::SmallWorld(0.0)),
        ("small-world:1", TopologySpec::SmallWorld(1.0)),
        ("full", TopologySpec::Full),
        ("gama", TopologySpec::Gama),
    ] {
        let parsed: TopologySpec = text.parse().expect("valid spec");
        assert_eq!(parsed, spec);
        assert_eq!(spec.to_string(), text);
        assert_eq!(spec.to_string().parse::<TopologySpec>(), Ok(spec));
    }
}

#[test]
fn small_world_defaults_to_p_0_2_and_displays_it() {
    let spec: TopologySpec = "small-world".parse().expect("valid");
    assert_eq!(spec, TopologySpec::SmallWorld(0.2));
    assert_eq!(spec.to_string(), "small-world:0.2");
}

#[test]
fn unknown_name_error_text() {
    let e = "x".parse::<TopologySpec>().expect_err("unknown");
    assert_eq!(
        e.to_string(),
        "unknown topology \"x\"; allowed: none, ring, regular:K, small-world[:P], full, gama"
    );
    assert!(matches!(
        "ring:3".parse::<TopologySpec>(),
        Err(CommsError::UnknownTopology { .. })
    ));
}

#[test]
fn bad_parameters_name_what_is_allowed() {
    for bad in ["regular:0", "regular", "regular:x", "regular:-1"] {
        let e = bad.parse::<TopologySpec>().expect_err(bad).to_string();
        assert!(
            e.contains(bad) && e.contains("K must be an integer >= 1"),
            "{e}"
        );
    }
    for bad in [
        "small-world:1.5",
        "small-world:-0.1",
        "small-world:nan",
        "small-world:",
    ] {
        let e = bad.parse::<TopologySpec>().expect_err(bad).to_string();
        assert!(e.contains("P must be a number in [0, 1]"), "{e}");
    }
}

#[test]
fn deserializes_from_its_name() {
    let de: StrDeserializer<'_, DeError> = "regular:4".into_deserializer();
    assert_eq!(TopologySpec::deserialize(de), Ok(TopologySpec::Regular(4)));
    let de: StrDeserializer<'_, DeError> = "star".into_deserializer();
    let e = TopologySpec::deserialize(de)
        .expect_err("unknown")
        .to_string();
    assert!(e.contains("unknown topology \"star\""), "{e}");
}

/// A user topology: robot 0 linked to everyone (a star), made by its factory.
#[derive(Debug)]
struct StarFactory;

impl TopologyFactory for StarFactory {
    fn name(&self) -> String {
        "star".into()
    }

    fn build(&self, n: usize, _seed: u64) -> Result<Box<dyn crate::Topology>, CommsError> {
        let mut links = crate::Links::new(n);
        for i in 1..n {
            links.add(0, i as crate::NodeId);
        }
        Ok(Box::new(crate::FixedTopology::new("star".into(), links)))
    }
}

#[test]
fn a_custom_topology_is_built_by_its_factory_and_named_by_it() {
    let spec = TopologySpec::Custom(Arc::new(StarFactory));
    assert_eq!(spec.to_string(), "star");
    assert_eq!(spec, TopologySpec::Custom(Arc::new(StarFactory)));
    assert_ne!(spec, TopologySpec::Full);
    let t = crate::build(&spec, 5, &crate::GamaParams::default(), 0).expect("star");
    assert_eq!(t.name(), "star");
    assert_eq!((t.degree(0), t.degree(3), t.links_held()), (4, 1, 4));
    assert!(t.is_linked(0, 4) && !t.is_linked(1, 2));
}
