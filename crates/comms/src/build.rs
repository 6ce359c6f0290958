//! [`build`]: a topology for a team from its [`TopologySpec`].

use crate::error::{CommsError, check_n};
use crate::spec::TopologySpec;
use crate::topology::{Full, Gama, GamaParams, Topology, none, regular, ring, small_world};

/// Builds the topology `spec` for `n` robots. `gama` is used (and validated) only for
/// [`TopologySpec::Gama`]; `seed` drives small-world rewiring and gama's random link choice.
pub fn build(
    spec: &TopologySpec,
    n: usize,
    gama: &GamaParams,
    seed: u64,
) -> Result<Box<dyn Topology>, CommsError> {
    check_n(n)?;
    Ok(match *spec {
        TopologySpec::None => Box::new(none(n)),
        TopologySpec::Ring => Box::new(ring(n)),
        TopologySpec::Regular(k) => Box::new(regular(n, k)?),
        TopologySpec::SmallWorld(p) => Box::new(small_world(n, p, seed)?),
        TopologySpec::Full => Box::new(Full::new(n)),
        TopologySpec::Gama => Box::new(Gama::new(n, gama, seed)?),
        TopologySpec::Custom(ref f) => f.build(n, seed)?,
    })
}
