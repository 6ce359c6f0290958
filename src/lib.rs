//! forage: re-exports forage-core so that root tests and benches belong to a package.
pub use forage_core::*;
