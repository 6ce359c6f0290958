//! The target of the task-allocation scenario (MODEL.md §3.5), as pure analysis with no world
//! in it: the diminishing-returns curves f(r) and s(r) with their standard errors
//! ([`curves`]), the optimal distribution of a team over regions by exhaustive enumeration and
//! the distance to it ([`optimum`]), and the curves' CSV and Markdown files ([`curve_files`]).

pub mod compare;
pub mod compare_plan;
pub mod cooperation;
pub mod curve_files;
pub mod curves;
pub mod optimum;
pub mod run;

pub use compare::{Comparison, ConfigRow, final_distance, settling_period};
pub use compare_plan::{
    ALLOCATION_COLUMNS, AllocationFolder, ComparePlan, Target, merge_allocation,
};
pub use cooperation::{RangeMax, range_max};
pub use curve_files::{
    CURVE_COLUMNS, curves_csv, curves_markdown, parse_curves, read_curves, write_curves,
};
pub use curves::{Bump, Curve, CurveKey, CurvePoint, Curves, PeriodCounts, check_level, curves};
pub use optimum::{
    Distribution, EnvelopeBest, MAX_DISTRIBUTIONS, MAX_REGIONS, Margin, Optimum, RegionCurve,
    Scored, count_distributions, distance, envelope_best, envelope_regions_for, optimum,
    regions_for,
};
pub use run::{CurvesPlan, CurvesRun, curve_configs, run_curves};

/// The built-in reference curves of the calibrated world (`docs/data/allocation-curves.csv`: 5 rates x 32 team sizes
/// x 30 replicates of allocation-small's room 0, `forage-cli curves`).
pub const REFERENCE_CURVES: &str = include_str!("../../../docs/data/allocation-curves.csv");

/// The name the built-in reference curves go by in reports.
pub const REFERENCE_CURVES_NAME: &str = "built-in:allocation-curves";

/// The built-in reference curves.
pub fn reference_curves() -> Result<Curves, crate::error::LabError> {
    parse_curves(REFERENCE_CURVES_NAME, REFERENCE_CURVES)
}

/// An allocation scenario that reads the reference curves and has none of its own
/// (`allocation.reference` empty): fill each room's f(1), f(2), ... from `curves` at the room's
/// rate. They are read by `estimator = "curve"` (MODEL.md §3.3's reference mode) and by
/// `phi = "range-max"` or `phi_l = "range-max"` (§3.4: phi = 1/a off the curves). Nothing
/// changes for a scenario that reads none of them or has its curves.
pub fn apply_reference(
    sc: &mut forage_core::Scenario,
    curves: &Curves,
) -> Result<(), crate::error::LabError> {
    let a = &mut sc.allocation;
    if sc.model != forage_core::scenario::ModelKind::ALLOCATION
        || !reads_reference(&a.decision)
        || !a.reference.is_empty()
    {
        return Ok(());
    }
    // Only phi or phi_l read them: without a curve at every rate the scenario is left as it is,
    // and the engine refuses the strategies that read them, naming the key; the others run.
    if a.decision.estimator != forage_decision::allocation::Estimator::Curve
        && a.rates
            .iter()
            .any(|&r| curves.get(&CurveKey::Rate(r)).is_none())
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

/// Whether the decision constants read the reference curves: `estimator = "curve"`, or phi or
/// phi_l at `"range-max"`.
pub fn reads_reference(d: &forage_decision::allocation::AllocationDecisionParams) -> bool {
    use forage_decision::allocation::{Cooperation, Estimator};
    d.estimator == Estimator::Curve
        || d.phi == Cooperation::RangeMax
        || d.phi_l == Cooperation::RangeMax
}
