//! Which exercises a student has passed, and when: kept in the settings file (the window and
//! `exercise check` both record a pass; each keeps the first time).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Exercise name → the first pass, in seconds since 1970 (UTC).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Progress(pub BTreeMap<String, u64>);

impl Progress {
    /// Records a pass of `name` now, unless it passed before.
    pub fn passed(&mut self, name: &str) {
        let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
        self.0.entry(name.to_owned()).or_insert(now);
    }

    /// Both records, each exercise's earliest pass.
    pub fn merge(&mut self, other: &Progress) {
        for (name, &at) in &other.0 {
            let e = self.0.entry(name.clone()).or_insert(at);
            *e = (*e).min(at);
        }
    }

    /// When `name` first passed, as "2026-12-19 22:40 UTC".
    pub fn when(&self, name: &str) -> Option<String> {
        self.0.get(name).map(|&s| utc(s))
    }
}

/// Seconds since 1970 as a UTC date and time (Howard Hinnant's days-to-civil).
pub fn utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02} UTC", rem / 3600, rem % 3600 / 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_and_the_earliest_pass() {
        assert_eq!(utc(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc(1_797_720_000), "2026-12-19 22:40 UTC");
        let mut a = Progress::default();
        a.0.insert("rim_lighting".into(), 200);
        let mut b = Progress::default();
        b.0.insert("rim_lighting".into(), 100);
        b.0.insert("cel_shading".into(), 300);
        a.merge(&b);
        assert_eq!(a.0.get("rim_lighting"), Some(&100));
        assert_eq!(a.0.len(), 2);
        a.passed("rim_lighting");
        assert_eq!(a.0.get("rim_lighting"), Some(&100), "a later pass keeps the first time");
    }
}
