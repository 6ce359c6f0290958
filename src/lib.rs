//! forage: re-exports forage-core (the model) and forage-lab's modules (the experiment layer)
//! so that root tests and benches belong to a package.
pub use forage_core::*;
pub use forage_lab::io::{output, recording};
pub use forage_lab::partition::borda;
pub use forage_lab::{allocation as lab_allocation, batch, calibrate, detection, stats, sweep};
