//! `forage._native`: the native half of the `forage` Python package (the pure-Python half is
//! `crates/py/python/forage`). Thin calls into forage-lab and forage-decision: one episode,
//! many episodes, a sweep through its folder (in-process on rayon, or cell by cell through a
//! Python executor), the Borda count, the decision maths over arrays, the scenario's keys.
//! Errors become `forage.ForageError`s built from the same data as the CLI's messages.

mod allocation;
mod decision;
mod episode;
mod errors;
mod interrupt;
mod json;
mod names;
mod sweep;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
mod _native {
    #[pymodule_export]
    use crate::allocation::{curves_table, is_allocation_folder};
    #[pymodule_export]
    use crate::decision::{
        adaptive_give_up_probability, decision_defaults, eq20_m, give_up_probability, learn,
        partition_probability, rescale, strategy_give_up, strategy_partition_probability,
    };
    #[pymodule_export]
    use crate::episode::{run, run_many};
    #[pymodule_export]
    use crate::names::{challenges, scenario_keys, scenarios, strategies, topologies};
    #[pymodule_export]
    use crate::sweep::{
        borda_standings, check_jobs, folder_cells, grid_of, run_cell, schedule_of, sweep_defaults,
        sweep_run, sweep_verify,
    };
    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
