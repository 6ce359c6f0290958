//! The ranges from which each robot's initial task-time estimates are drawn.

/// Uniform ranges `(lo, hi)` for the initial estimates: partitioning tasks (PS, DC, PC, DN)
/// and path tasks (S, H). Defaults: `(200, 800)` and `(1000, 2500)`.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialEstimates {
    /// Range for PS, DC, PC and DN.
    pub partitioning: (f64, f64),
    /// Range for S and H.
    pub path: (f64, f64),
}

impl Default for InitialEstimates {
    fn default() -> Self {
        InitialEstimates {
            partitioning: (200.0, 800.0),
            path: (1000.0, 2500.0),
        }
    }
}

impl InitialEstimates {
    /// The range a task's initial estimate is drawn from.
    pub fn range(&self, task: crate::Task) -> (f64, f64) {
        if task.is_partitioning() {
            self.partitioning
        } else {
            self.path
        }
    }
}
