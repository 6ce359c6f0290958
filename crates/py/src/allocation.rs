//! The task-allocation comparison from Python (`forage.sweep(scenario="allocation-small")`,
//! run by `sweep.rs`'s `sweep_run`): its report, one row per episode, the optimum it measured
//! to; the curves.

use std::path::PathBuf;

use forage_lab::allocation::{AllocationFolder, ComparePlan};
use forage_lab::folder::grid::SweepGrid;
use pyo3::prelude::*;
use serde_json::json;

use crate::errors::{Ctx, lab_error};
use crate::json::from_json;

/// The finished comparison in `folder` (`ran` episodes run now), reported: {kind:
/// "allocation", optimum, near, envelope_optimum, curves, ran, markdown, scenario_name, set,
/// steps, rows: [{strategy, topology, rep, seed, delivered, travels, set_offs, door_give_ups,
/// distance, settling, messages}]}.
pub fn allocation_result<'py>(
    py: Python<'py>,
    folder: &AllocationFolder,
    ran: usize,
    ctx: Ctx<'_>,
) -> PyResult<Bound<'py, PyAny>> {
    let cmp = py
        .detach(|| folder.report())
        .map_err(|e| lab_error(py, &e, ctx, "out"))?;
    let seeds: std::collections::BTreeMap<(String, String, u64), u64> = folder
        .spec()
        .episodes()
        .map_err(|e| lab_error(py, &e, ctx, "out"))?
        .into_iter()
        .map(|(key, cfg)| ((key.strategy, key.topology, key.rep), cfg.seed))
        .collect();
    let mut rows = Vec::new();
    for r in &cmp.rows {
        for k in 0..r.delivered.len() {
            let seed = seeds.get(&(r.strategy.clone(), r.topology.clone(), k as u64));
            rows.push(json!({
                "strategy": r.strategy,
                "topology": r.topology,
                "rep": k,
                "seed": seed,
                "delivered": r.delivered[k],
                "travels": r.travels.get(k),
                "set_offs": r.set_offs.get(k),
                "door_give_ups": r.door_give_ups.get(k),
                "distance": r.distance.get(k).filter(|d| d.is_finite()),
                "settling": r.settling.get(k).copied().flatten(),
                "messages": r.messages[k],
            }));
        }
    }
    let o = &cmp.optimum;
    from_json(
        py,
        &json!({
            "kind": "allocation",
            "scenario": cmp.scenario,
            "robots": cmp.robots,
            "rates": cmp.rates,
            "optimum": o.best.distribution,
            "optimum_total": o.best.total,
            "optimum_se": o.se,
            "near": o.near.iter().map(|s| s.distribution.clone()).collect::<Vec<_>>(),
            "envelope_optimum": cmp.envelope.best.distribution,
            "scenario_name": folder.spec().scenario,
            "set": folder.spec().set,
            "steps": folder.spec().steps,
            "curves": cmp.curves_source,
            "ran": ran,
            "rows": rows,
            "markdown": cmp.markdown(),
        }),
    )
}

/// The curves CSV `path` (the built-in reference curves when `None`), read and checked as
/// `forage-cli optimum --curves` reads it: {source, first_period, columns: {kind, curve, robots,
/// f_mean, f_se, s_mean, s_se, n, f_envelope}} with one row per curve and team size;
/// `f_envelope` is the curve's concave envelope (what `estimator = "curve"` reads by default).
#[pyfunction]
#[pyo3(signature = (path=None))]
pub fn curves_table(py: Python<'_>, path: Option<PathBuf>) -> PyResult<Bound<'_, PyAny>> {
    let ctx = Ctx::default();
    let (source, curves) = match &path {
        Some(p) => (
            p.display().to_string(),
            forage_lab::allocation::read_curves(p).map_err(|e| lab_error(py, &e, ctx, "path"))?,
        ),
        None => (
            forage_lab::allocation::REFERENCE_CURVES_NAME.to_string(),
            forage_lab::allocation::reference_curves()
                .map_err(|e| lab_error(py, &e, ctx, "path"))?,
        ),
    };
    let mut cols: [Vec<serde_json::Value>; 9] = Default::default();
    for c in &curves.curves {
        let (kind, name) = c.key.csv_fields();
        let f: Vec<f64> = c.points.iter().map(|p| p.f_mean).collect();
        let envelope = forage_decision::allocation::concave_envelope(&f);
        for (p, e) in c.points.iter().zip(envelope) {
            let row = [
                json!(kind),
                json!(name),
                json!(p.robots),
                json!(p.f_mean),
                json!(p.f_se),
                json!(p.s_mean),
                json!(p.s_se),
                json!(p.n),
                json!(e),
            ];
            for (col, v) in cols.iter_mut().zip(row) {
                col.push(v);
            }
        }
    }
    // The curves CSV's columns but `first_period` (given once), then the envelope.
    let names = forage_lab::allocation::CURVE_COLUMNS[..8]
        .iter()
        .chain(&["f_envelope"]);
    let columns: serde_json::Map<String, serde_json::Value> = names
        .zip(cols)
        .map(|(n, c)| (n.to_string(), serde_json::Value::Array(c)))
        .collect();
    from_json(
        py,
        &json!({
            "source": source,
            "first_period": curves.first_period,
            "columns": columns,
        }),
    )
}

/// Whether the folder `out` holds an allocation sweep (its `grid.json` is a comparison plan).
#[pyfunction]
pub fn is_allocation_folder(out: PathBuf) -> bool {
    forage_lab::folder::holds::<ComparePlan>(&out)
}
