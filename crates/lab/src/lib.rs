//! forage-lab: what runs and analyses many episodes of `forage-core`'s model. Batches on rayon,
//! the sweep grid with its paired seeds and rows, Borda ranking, statistics, calibration
//! against CALIBRATION.md, Gama's detection and tracking measures, MCAP recordings and atomic
//! result files, and the task-allocation analysis (curves and optimum). The front ends (`forage-cli`, the Python binding) call it and print.

pub mod allocation;
pub mod batch;
pub mod borda;
pub mod borda_files;
pub mod calibrate;
pub mod detection;
pub mod error;
pub mod fault;
pub mod grid_effects;
pub mod journal;
pub mod limits;
pub mod lock;
pub mod measure;
pub mod output;
pub mod plugins;
pub mod recording;
pub mod run_csv;
pub mod run_options;
pub mod scenario_keys;
pub mod stats;
pub mod sweep;
pub mod sweep_folder;
pub mod sweep_grid;
pub mod table;

pub use error::LabError;
pub use plugins::Plugins;
pub use sweep_folder::SweepFolder;
pub use sweep_grid::SweepGrid;
