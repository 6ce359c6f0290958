//! forage-lab: what runs and analyses many episodes of `forage-core`'s model. Batches on rayon,
//! the sweep grid with its paired seeds and rows, Borda ranking, statistics, calibration
//! against CALIBRATION.md, Gama's detection and tracking measures, MCAP recordings and atomic
//! result files, the task-allocation analysis (curves and optimum), and the thesis's experiments as files
//! (`reproduce`). The front ends (`forage-cli`, the Python binding) call it and print.

pub mod allocation;
pub mod batch;
pub mod calibrate;
pub mod detection;
pub mod error;
pub mod fault;
pub mod folder;
pub mod io;
pub mod limits;
pub mod measure;
pub mod partition;
pub mod plugins;
pub mod reproduce;
pub mod run_options;
pub mod scenario_keys;
pub mod stats;
pub mod sweep;

pub use error::LabError;
pub use folder::grid::SweepGrid;
pub use partition::SweepFolder;
pub use plugins::Plugins;
