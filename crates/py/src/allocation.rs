//! The task-allocation comparison from Python (`forage.sweep(scenario="allocation-small")`):
//! forage-lab's `allocation::run_compare`, one row per episode, the optimum it measured to.

use std::path::PathBuf;

use forage_lab::allocation::{ComparePlan, read_curves, reference_curves, run_compare};
use pyo3::prelude::*;
use serde_json::json;

use crate::errors::{Ctx, lab_error};
use crate::json::from_json;

/// Runs the comparison; returns {optimum, near, curves, rows: [{strategy, topology, rep,
/// delivered, travels, distance, settling, messages}]}.
#[pyfunction]
#[pyo3(signature = (scenario, set, strategies, topologies, reps, seed, steps, jobs, curves))]
#[allow(clippy::too_many_arguments)]
pub fn allocation_sweep<'py>(
    py: Python<'py>,
    scenario: String,
    set: Vec<String>,
    strategies: Vec<String>,
    topologies: Vec<String>,
    reps: u64,
    seed: u64,
    steps: Option<u64>,
    jobs: usize,
    curves: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let ctx = Ctx::set(&set);
    let (c, source) = match &curves {
        Some(p) => (
            read_curves(p).map_err(|e| lab_error(py, &e, ctx, "curves"))?,
            p.display().to_string(),
        ),
        None => (
            reference_curves().map_err(|e| lab_error(py, &e, ctx, "curves"))?,
            forage_lab::allocation::REFERENCE_CURVES_NAME.to_string(),
        ),
    };
    let plan = ComparePlan {
        scenario,
        set: set.clone(),
        strategies,
        topologies,
        reps,
        seed,
        steps,
    };
    forage_lab::limits::check_jobs(jobs).map_err(|e| lab_error(py, &e, ctx, "out"))?;
    let cmp = py
        .detach(|| run_compare(&plan, &c, &source, jobs, |_, _| {}))
        .map_err(|e| lab_error(py, &e, Ctx::set(&set), "curves"))?;
    let mut rows = Vec::new();
    for r in &cmp.rows {
        for k in 0..r.delivered.len() {
            rows.push(json!({
                "strategy": r.strategy,
                "topology": r.topology,
                "rep": k,
                "delivered": r.delivered[k],
                "travels": r.travels.get(k),
                "distance": r.distance.get(k),
                "settling": r.settling.get(k).copied().flatten(),
                "messages": r.messages[k],
            }));
        }
    }
    let o = &cmp.optimum;
    from_json(
        py,
        &json!({
            "scenario": cmp.scenario,
            "robots": cmp.robots,
            "rates": cmp.rates,
            "optimum": o.best.distribution,
            "optimum_total": o.best.total,
            "optimum_se": o.se,
            "near": o.near.iter().map(|s| s.distribution.clone()).collect::<Vec<_>>(),
            "curves": source,
            "rows": rows,
            "markdown": cmp.markdown(),
        }),
    )
}
