//! The logistic `1 / (1 + exp(theta))` shared by Eq. 17 and Eq. 18, computed with `libm`.

#[cfg(test)]
mod tests;

/// `1 / (1 + exp(theta))`, in [0, 1]; NaN `theta` gives 1/2. Nonincreasing in `theta`.
pub(crate) fn logistic(theta: f64) -> f64 {
    if theta.is_nan() {
        return 0.5;
    }
    (1.0 / (1.0 + libm::exp(theta))).clamp(0.0, 1.0)
}
