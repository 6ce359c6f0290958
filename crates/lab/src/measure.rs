//! The type and range of each measure column of a sweep's rows: what a row read back from a
//! sweep folder (partial or finished) must hold, checked field by field.

/// The type and range of one measure column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// The episode's length, exactly.
    Steps,
    /// A whole number >= 0.
    Count,
    /// A whole number >= 0, or `-` (none).
    CountOrNone,
    /// A finite number in [0, 1].
    Share,
    /// A finite number >= 0.
    NonNegative,
    /// A finite number >= 0, or `-` (none).
    NonNegativeOrNone,
    /// `;`-separated entries, each a step in [0, steps] or `-` (empty for none).
    StepList,
}

fn check_kind(kind: Measure, steps: u64, f: &str) -> Result<(), &'static str> {
    let count = |f: &str| f.parse::<u64>().is_ok();
    let number = |f: &str| f.parse::<f64>().ok().filter(|x| x.is_finite());
    let ok = match kind {
        Measure::Steps => {
            return match f.parse::<u64>() {
                Ok(n) if n == steps => Ok(()),
                Ok(_) => Err("a step count other than the episode's length"),
                Err(_) => Err("a count that is not a whole number >= 0"),
            };
        }
        Measure::Count => count(f),
        Measure::CountOrNone => f == "-" || count(f),
        Measure::Share => {
            return match number(f) {
                Some(x) if (0.0..=1.0).contains(&x) => Ok(()),
                Some(_) => Err("a share outside [0, 1]"),
                None => Err("a measure that is not a finite number"),
            };
        }
        Measure::NonNegative | Measure::NonNegativeOrNone => {
            if kind == Measure::NonNegativeOrNone && f == "-" {
                return Ok(());
            }
            return match number(f) {
                Some(x) if x >= 0.0 => Ok(()),
                Some(_) => Err("a negative measure"),
                None => Err("a measure that is not a finite number"),
            };
        }
        Measure::StepList => {
            return if f.is_empty()
                || f.split(';')
                    .all(|e| e == "-" || e.parse::<u64>().is_ok_and(|n| n <= steps))
            {
                Ok(())
            } else {
                Err("a step list entry that is not a step of the episode or -")
            };
        }
    };
    if ok {
        Ok(())
    } else {
        Err("a count that is not a whole number >= 0")
    }
}

/// Checks measure fields against their kinds (one field per kind) for an episode of `steps`
/// steps; `Err` says what is wrong with the first field that fails.
pub fn check_kinds(kinds: &[Measure], steps: u64, measures: &[&str]) -> Result<(), &'static str> {
    if measures.len() != kinds.len() {
        return Err("a field is missing or extra");
    }
    for (k, f) in kinds.iter().zip(measures) {
        check_kind(*k, steps, f)?;
    }
    Ok(())
}
