//! The target of the task-allocation scenario (MODEL.md §3.5), as pure analysis with no world
//! in it: the diminishing-returns curves f(r) and s(r) with their standard errors
//! ([`curves`]), the optimal distribution of a team over regions by exhaustive enumeration and
//! the distance to it ([`optimum`]), and the curves' CSV and Markdown files ([`curve_files`]).

pub mod compare;
pub mod curve_files;
pub mod curves;
pub mod optimum;
pub mod run;

pub use compare::{
    ComparePlan, Comparison, ConfigRow, final_distance, run_compare, settling_period,
};
pub use curve_files::{
    CURVE_COLUMNS, curves_csv, curves_markdown, parse_curves, read_curves, write_curves,
};
pub use curves::{Bump, Curve, CurveKey, CurvePoint, Curves, PeriodCounts, check_level, curves};
pub use optimum::{
    Distribution, MAX_DISTRIBUTIONS, MAX_REGIONS, Margin, Optimum, RegionCurve, Scored,
    count_distributions, distance, optimum, regions_for,
};
pub use run::{CurvesPlan, CurvesRun, run_curves};
