//! The topology sweep of task partitioning (MODEL.md §4): its grid with paired seeds and its
//! rows (`grid`), the Borda count and report (`borda`, `borda_files`), and what the extra grid
//! dimensions change (`grid_effects`).

pub mod borda;
pub mod borda_files;
pub mod grid;
pub mod grid_effects;
