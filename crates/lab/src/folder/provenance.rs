//! What made a sweep (`provenance.txt`) and where a sweep goes when no folder is given.

use std::path::PathBuf;

/// What made a sweep: forage's version, the git commit it was built from (or "unknown"),
/// a hash of the Cargo.lock it was built from, the rapier2d version and the platform.
pub fn provenance() -> String {
    let lock = include_str!("../../../../Cargo.lock");
    let rapier = lock
        .split("[[package]]")
        .find(|p| p.contains("name = \"rapier2d\""))
        .and_then(|p| p.lines().find(|l| l.starts_with("version")))
        .map(|l| {
            l.trim_start_matches("version = ")
                .trim_matches('"')
                .to_string()
        })
        .unwrap_or_else(|| "unknown".into());
    let commit = env!("FORAGE_GIT_COMMIT");
    format!(
        "forage {}\ngit commit {commit}\nCargo.lock hash {:016x}\nrapier2d {rapier}\nplatform {}-{}\n",
        env!("CARGO_PKG_VERSION"),
        forage_core::rng::label_hash(lock),
        std::env::consts::ARCH,
        std::env::consts::OS
    )
}

/// `runs/<UTC date>T<time>-sweep`: a new dated folder.
pub fn default_dir() -> PathBuf {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    PathBuf::from("runs").join(format!(
        "{year:04}-{month:02}-{day:02}T{:02}{:02}{:02}-sweep",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    ))
}
