//! Names and keys: the built-in scenarios, strategies, challenges and structures, and every
//! key of a scenario with its value and documentation (`forage.scenario`).

use forage_core::{BUILTIN_CHALLENGES, StrategyKind, TopologySpec};
use pyo3::prelude::*;
use serde_json::{Value, json};

use crate::errors::Ctx;
use crate::json::from_json;

/// The built-in scenario names.
#[pyfunction]
pub fn scenarios() -> Vec<String> {
    forage_core::scenario::BUILTIN
        .iter()
        .map(|(n, _)| (*n).to_string())
        .collect()
}

/// The strategy names of the task-partitioning model (`model = "partition"`), of the
/// task-allocation model (`"allocation"`), or of both (None, partition first).
#[pyfunction]
#[pyo3(signature = (model = None))]
pub fn strategies(model: Option<&str>) -> PyResult<Vec<String>> {
    let partition = || StrategyKind::ALL.iter().map(|s| s.name().to_string());
    let allocation = || {
        forage_decision::AllocationKind::ALL
            .iter()
            .map(|s| s.name().to_string())
    };
    Ok(match model {
        None => partition().chain(allocation()).collect(),
        Some("partition") => partition().collect(),
        Some("allocation") => allocation().collect(),
        Some(other) => {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "model: {other:?} is not a model; allowed: partition, allocation"
            )));
        }
    })
}

/// The built-in challenge names.
#[pyfunction]
pub fn challenges() -> Vec<String> {
    BUILTIN_CHALLENGES
        .iter()
        .map(|s| (*s).to_string())
        .collect()
}

/// The communication structures as written (`regular:K`, `small-world[:P]` with their forms).
#[pyfunction]
pub fn topologies() -> Vec<String> {
    TopologySpec::NAMES.map(str::to_string).into()
}

/// Every key of the scenario `name` after `set`: a list of (key, value, doc).
#[pyfunction]
#[pyo3(signature = (name, set))]
pub fn scenario_keys<'py>(
    py: Python<'py>,
    name: &str,
    set: Vec<String>,
) -> PyResult<Bound<'py, PyAny>> {
    let sc = forage_core::Scenario::load(name, &set)
        .map_err(|e| crate::errors::core_error(py, &e, Ctx::set(&set)))?;
    let rows: Vec<Value> = forage_lab::scenario_keys::scenario_keys(&sc)
        .into_iter()
        .map(|k| json!([k.key, k.value, k.doc]))
        .collect();
    from_json(py, &Value::Array(rows))
}
