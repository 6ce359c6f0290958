//! forage-lab: what runs and analyses many episodes of `forage-core`'s model. Batches on rayon,
//! the sweep grid with its paired seeds and rows, Borda ranking, statistics, calibration
//! against CALIBRATION.md, Gama's detection and tracking measures, MCAP recordings and atomic
//! result files. The front ends (`forage-cli`, the Python binding) call it and print.

pub mod batch;
pub mod borda;
pub mod calibrate;
pub mod detection;
pub mod output;
pub mod recording;
pub mod stats;
pub mod sweep;
