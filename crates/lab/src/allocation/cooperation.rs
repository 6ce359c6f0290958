//! phi = 1/a with its SE (MODEL.md §3.4's `range-max`): Eq. 4's a, the fastest decrease of the
//! marginal utility on the concave envelopes of the curves of the rates in use, up to the team
//! size, as the engine reads it ([`forage_decision::allocation::fastest_decrease`]) and as
//! `optimum` prints it.
//!
//! The SE: a is a linear combination of measured f(r) once the envelope's vertices are held
//! fixed ([`forage_decision::allocation::decrease_weights`]); the points are independent
//! means (each team size runs its own replicates), so SE(a)² = sum of (w_j SE_j)², and by the
//! delta method SE(phi) = SE(a) / a². It leaves out the chance that another r or another curve
//! holds the largest decrease in another run.

#[cfg(test)]
mod tests;

use super::curves::{CurveKey, Curves};
use crate::error::LabError;

/// phi = 1/a and where a is.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeMax {
    /// The curve holding the fastest decrease.
    pub key: CurveKey,
    /// From `r` to `r + 1` robots.
    pub r: u32,
    /// a, objects per period per robot.
    pub a: f64,
    /// Its SE.
    pub a_se: f64,
    /// phi = 1/a.
    pub phi: f64,
    /// Its SE, SE(a) / a².
    pub phi_se: f64,
}

/// phi = 1/a off `curves` at `keys` (the rooms' rates) for a team of `team`.
pub fn range_max(curves: &Curves, keys: &[CurveKey], team: u32) -> Result<RangeMax, LabError> {
    let mut read = Vec::with_capacity(keys.len());
    for k in keys {
        let c = curves.get(k).ok_or_else(|| {
            LabError::invalid(
                "curves",
                format!("have no curve at {k}"),
                "a curves file with every room's rate (forage-cli curves --rates ...)",
            )
        })?;
        read.push(c);
    }
    let f: Vec<Vec<f64>> = read
        .iter()
        .map(|c| c.points.iter().map(|p| p.f_mean).collect())
        .collect();
    let d = forage_decision::allocation::fastest_decrease(&f, team).ok_or_else(|| {
        LabError::invalid(
            "robots",
            format!("= {team}: the curves hold no two team sizes up to it"),
            "a team of at least 2 robots, on curves of at least 2 team sizes",
        )
    })?;
    let phi = d.range_max().ok_or_else(|| {
        LabError::invalid(
            "curves",
            "never bend (a = 0 on every envelope), so phi = 1/a has no top".to_string(),
            "curves of diminishing returns (or a number for phi)",
        )
    })?;
    let c = read[d.curve];
    let var: f64 = forage_decision::allocation::decrease_weights(&f[d.curve], d.r)
        .iter()
        .map(|&(j, w)| (w * c.points[j - 1].f_se).powi(2))
        .sum();
    let a_se = var.sqrt();
    Ok(RangeMax {
        key: c.key.clone(),
        r: d.r,
        a: d.a,
        a_se,
        phi,
        phi_se: a_se / (d.a * d.a),
    })
}
