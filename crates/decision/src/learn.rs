//! Eq. 14: the exponential-moving-average update of a task-time estimate.

#[cfg(test)]
mod tests;

/// Eq. 14: `(1 - alpha) * old + alpha * measured`.
///
/// Pure arithmetic: non-finite inputs give non-finite output; callers validate `alpha`
/// through `DecisionParams::validate`.
pub fn learn(old: f64, measured: f64, alpha: f64) -> f64 {
    (1.0 - alpha) * old + alpha * measured
}
