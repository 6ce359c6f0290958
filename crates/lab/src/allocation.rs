//! The target of the task-allocation scenario (MODEL.md §3.5), as pure analysis with no world
//! in it: the diminishing-returns curves f(r) and s(r) with their standard errors
//! ([`curves`]), the optimal distribution of a team over regions by exhaustive enumeration and
//! the distance to it ([`optimum`]), and the curves' CSV and Markdown files ([`curve_files`]).

pub mod compare;
pub mod compare_plan;
pub mod curve_files;
pub mod curves;
pub mod optimum;
pub mod run;

pub use compare::{Comparison, ConfigRow, final_distance, settling_period};
pub use compare_plan::{
    ALLOCATION_COLUMNS, AllocationFolder, ComparePlan, Target, merge_allocation,
};
pub use curve_files::{
    CURVE_COLUMNS, curves_csv, curves_markdown, parse_curves, read_curves, write_curves,
};
pub use curves::{Bump, Curve, CurveKey, CurvePoint, Curves, PeriodCounts, check_level, curves};
pub use optimum::{
    Distribution, EnvelopeBest, MAX_DISTRIBUTIONS, MAX_REGIONS, Margin, Optimum, RegionCurve,
    Scored, count_distributions, distance, envelope_best, envelope_regions_for, optimum,
    regions_for,
};
pub use run::{CurvesPlan, CurvesRun, run_curves};

/// The built-in reference curves of the calibrated world (`docs/data/allocation-curves.csv`: 5 rates x 32 team sizes
/// x 30 replicates of allocation-small's room 0, `forage-cli curves`).
pub const REFERENCE_CURVES: &str = include_str!("../../../docs/data/allocation-curves.csv");

/// The name the built-in reference curves go by in reports.
pub const REFERENCE_CURVES_NAME: &str = "built-in:allocation-curves";

/// The built-in reference curves.
pub fn reference_curves() -> Result<Curves, crate::error::LabError> {
    parse_curves(REFERENCE_CURVES_NAME, REFERENCE_CURVES)
}

/// `allocation.decision.estimator = "curve"` with no `allocation.reference` of its own: fill
/// each room's f(1), f(2), ... from `curves` at the room's rate (MODEL.md §3.3's reference
/// mode). Nothing changes for another estimator or a scenario that has its curves.
pub fn apply_reference(
    sc: &mut forage_core::Scenario,
    curves: &Curves,
) -> Result<(), crate::error::LabError> {
    let a = &mut sc.allocation;
    if sc.model != forage_core::scenario::ModelKind::ALLOCATION
        || a.decision.estimator != forage_decision::allocation::Estimator::Curve
        || !a.reference.is_empty()
    {
        return Ok(());
    }
    let mut refs = Vec::new();
    for &rate in &a.rates {
        let c = curves.get(&CurveKey::Rate(rate)).ok_or_else(|| {
            crate::error::LabError::invalid(
                "curves",
                format!("have no curve at rate {rate} %"),
                "a curves file with every room's rate (forage-cli curves --rates ...)",
            )
        })?;
        refs.push(c.points.iter().map(|p| p.f_mean).collect());
    }
    a.reference = refs;
    Ok(())
}
