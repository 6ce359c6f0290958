//! Files in and out: the CSV table reader (`table`), a run's CSV files (`run_csv`), MCAP
//! recordings (`recording`) and atomic result files (`output`).

pub mod output;
pub mod recording;
pub mod run_csv;
pub mod table;
