//! Upper bounds on what one episode may ask for, checked before anything is allocated, with
//! the memory they would take where that is the reason.

/// The largest team (10,000-robot episodes are a goal; this leaves a factor of ten).
pub const MAX_ROBOTS: u32 = 100_000;

/// The longest episode, in steps (6,666 times the thesis's 15,000).
pub const MAX_STEPS: u64 = 100_000_000;

/// The most samples one recording interval may take in an episode (time-series rows,
/// frames, trace hashes: steps / interval).
pub const MAX_SAMPLES: u64 = 10_000_000;

/// Memory one robot takes in an episode, measured (a 10,000-robot episode peaks at 28 MB).
pub const BYTES_PER_ROBOT: u64 = 2_800;

/// `bytes` in words (`"3.2 GB"`).
pub fn memory(bytes: u64) -> String {
    let gb = bytes as f64 / 1e9;
    if gb >= 1.0 {
        format!("{gb:.1} GB")
    } else {
        format!("{:.0} MB", bytes as f64 / 1e6)
    }
}

/// What a team size may be (the allowed set of [`check_robots`]).
pub fn allowed_robots() -> Vec<String> {
    vec![format!("1 to {MAX_ROBOTS} robots")]
}

/// What an episode length may be (the allowed set of [`check_steps`]).
pub fn allowed_steps() -> Vec<String> {
    vec![format!("1 to {MAX_STEPS} steps")]
}

/// What a recording interval over `steps` steps may be (the allowed set of [`check_every`]).
pub fn allowed_every(steps: u64) -> Vec<String> {
    vec![format!(
        "a number of steps >= {}",
        steps.div_ceil(MAX_SAMPLES).max(1)
    )]
}

/// Checks a team size: `Err` holds what is wrong (the allowed set is [`allowed_robots`]).
pub fn check_robots(n: u32) -> Result<(), String> {
    if n == 0 {
        return Err("= 0 must be at least 1".into());
    }
    if n > MAX_ROBOTS {
        return Err(format!(
            "= {n} is above the bound of {MAX_ROBOTS} robots (it would need about {} of memory)",
            memory(u64::from(n) * BYTES_PER_ROBOT)
        ));
    }
    Ok(())
}

/// Checks an episode length.
pub fn check_steps(steps: u64) -> Result<(), String> {
    if steps == 0 {
        return Err("= 0 must be at least 1".into());
    }
    if steps > MAX_STEPS {
        return Err(format!("= {steps} is above the bound of {MAX_STEPS} steps"));
    }
    Ok(())
}

/// The most robot positions a recording (`--mcap`, frames every `record_every` steps) holds:
/// frames x robots (about 2 GB of JSON at the bound).
pub const MAX_ROBOT_FRAMES: u64 = 25_000_000;

/// Checks that frames every `every` steps over `steps` steps of `robots` robots stay within
/// [`MAX_ROBOT_FRAMES`].
pub fn check_frames(every: u64, steps: u64, robots: u32) -> Result<(), String> {
    let frames = steps / every.max(1) + 1;
    let total = frames.saturating_mul(u64::from(robots));
    if total > MAX_ROBOT_FRAMES {
        return Err(format!(
            "= {every} over {steps} steps records {frames} frames of {robots} robots \
             ({total} positions); at most {MAX_ROBOT_FRAMES}"
        ));
    }
    Ok(())
}

/// What a frame interval may be for `steps` steps of `robots` robots ([`check_frames`]).
pub fn allowed_frames(steps: u64, robots: u32) -> Vec<String> {
    let most_frames = (MAX_ROBOT_FRAMES / u64::from(robots.max(1))).max(2);
    vec![format!(
        "a number of steps >= {}",
        steps.div_ceil(most_frames - 1).max(1)
    )]
}

/// Checks a recording interval `every` over `steps` steps.
pub fn check_every(every: u64, steps: u64) -> Result<(), String> {
    if every == 0 {
        return Err("= 0 must be at least 1 (steps between samples)".into());
    }
    if steps / every > MAX_SAMPLES {
        return Err(format!(
            "= {every} over {steps} steps takes {} samples; at most {MAX_SAMPLES}",
            steps / every
        ));
    }
    Ok(())
}
