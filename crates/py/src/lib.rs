//! `import forage`: a thin Python front end over forage-core and forage-lab (one episode as a dict, the names
//! of the built-in scenarios, strategies, challenges). Errors become `ValueError`s carrying
//! forage's one-line message (file, key, allowed values).

use pyo3::prelude::*;

/// The Python module.
#[pymodule]
mod forage {
    use forage_core::{BUILTIN_CHALLENGES, Episode, StrategyKind};
    use forage_lab::run_options::RunOptions;
    use pyo3::exceptions::PyValueError;
    use pyo3::prelude::*;

    fn value_error(e: impl std::fmt::Display) -> PyErr {
        PyValueError::new_err(e.to_string())
    }

    /// Runs one episode and returns its summary as a dict (the keys of `forage-cli run --json`).
    /// With `timeseries_every`, the dict also holds "timeseries": a list of rows; with
    /// `robot_trace` (True for every robot, or a list of robot indices), "robot_trace": one
    /// dict per learning event; with `mcap` (a path), the episode is recorded there as
    /// `forage-cli run --mcap` does, a frame every `record_every` steps.
    #[pyfunction]
    #[pyo3(signature = (scenario = "partition-sweep", strategy = None, challenge = None, robots = None, seed = 1, steps = None, topology = None, set = None, timeseries_every = None, robot_trace = None, mcap = None, record_every = 10))]
    #[expect(
        clippy::too_many_arguments,
        reason = "mirrors the keyword arguments of forage-cli run"
    )]
    fn run<'py>(
        py: Python<'py>,
        scenario: &str,
        strategy: Option<&str>,
        challenge: Option<&str>,
        robots: Option<u32>,
        seed: u64,
        steps: Option<u64>,
        topology: Option<&str>,
        set: Option<Vec<String>>,
        timeseries_every: Option<u64>,
        robot_trace: Option<Bound<'py, PyAny>>,
        mcap: Option<std::path::PathBuf>,
        record_every: u64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let traced: Option<Vec<u32>> = match robot_trace {
            None => None,
            Some(v) => match v.extract::<bool>() {
                Ok(true) => Some(Vec::new()),
                Ok(false) => None,
                Err(_) => Some(v.extract::<Vec<u32>>().map_err(|_| {
                    value_error("robot_trace: True, False or a list of robot indices")
                })?),
            },
        };
        let options = RunOptions {
            scenario: scenario.to_string(),
            set: set.unwrap_or_default(),
            strategy: strategy.map(str::to_string),
            challenge: challenge.map(str::to_string),
            robots,
            seed,
            steps,
            topology: topology.map(str::to_string),
            timeseries_every,
            robot_trace: traced.clone(),
            // Checked even without `mcap` (a keyword's value must be valid).
            record_every: Some(record_every),
        };
        let mut cfg = options.build().map_err(value_error)?;
        cfg.record_every = mcap.is_some().then_some(record_every);
        // The simulation does not touch Python objects: let other Python threads run. A
        // recording streams to its file as the episode runs.
        let result = match &mcap {
            Some(path) => py
                .detach(|| forage_lab::recording::record(cfg, path))
                .map_err(value_error)?,
            None => {
                let episode = Episode::new(cfg).map_err(value_error)?;
                py.detach(|| episode.run())
            }
        };
        let mut v = serde_json::to_value(&result.summary).map_err(value_error)?;
        if let Some(obj) = v.as_object_mut() {
            if timeseries_every.is_some() {
                let rows = serde_json::to_value(&result.timeseries).map_err(value_error)?;
                obj.insert("timeseries".into(), rows);
            }
            if traced.is_some() {
                let rows: Vec<serde_json::Value> = result
                    .robot_trace
                    .iter()
                    .map(forage_lab::recording::learning_json)
                    .collect();
                obj.insert("robot_trace".into(), rows.into());
            }
        }
        let text = serde_json::to_string(&v).map_err(value_error)?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The built-in scenario names.
    #[pyfunction]
    fn scenarios() -> Vec<String> {
        forage_core::scenario::BUILTIN
            .iter()
            .map(|(n, _)| (*n).to_string())
            .collect()
    }

    /// The strategy names.
    #[pyfunction]
    fn strategies() -> Vec<String> {
        StrategyKind::ALL
            .iter()
            .map(|s| s.name().to_string())
            .collect()
    }

    /// The built-in challenge names.
    #[pyfunction]
    fn challenges() -> Vec<String> {
        BUILTIN_CHALLENGES
            .iter()
            .map(|s| (*s).to_string())
            .collect()
    }

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
