//! Judging the sweep: the noise margin, the Pareto front and the verdict, as pure functions
//! of measured frame times (the tests feed them synthetic timings).
//!
//! The margin is the upper quartile of the configurations' run-to-run spreads, at least
//! [`MIN_NOISE_MARGIN`]. A pass needs it to be at most [`MAX_NOISE_MARGIN`]: a larger margin
//! would keep any default "on the front" (under load it reached 43–49 %). While it is larger
//! and no default is beaten even by that margin, one more interleaved round is measured and
//! the latest `rounds` are judged again, up to [`MAX_ROUNDS_FACTOR`]× the rounds asked for;
//! then the verdict is "too noisy to judge".

use std::fmt;

use super::{ERROR_EPSILON, Row, Sweep, median};

/// The largest noise margin a pass may rest on.
pub const MAX_NOISE_MARGIN: f64 = 0.10;
/// The smallest margin: closer timings than this are never told apart.
pub const MIN_NOISE_MARGIN: f64 = 0.02;
/// At most this many times the requested rounds are measured before giving up.
pub const MAX_ROUNDS_FACTOR: usize = 3;

/// One interleaved round: each configuration's frame times (ms), in configuration order.
pub type Round = Vec<Vec<f64>>;

/// A configuration's timing over a window of rounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Median of every frame in the window.
    pub frame_ms: f64,
    /// (max − min) / `frame_ms` of the per-round medians.
    pub spread: f64,
}

/// Each configuration's [`Timing`] over `window` (rounds of equal length).
pub fn window_timings(window: &[Round]) -> Vec<Timing> {
    let configs = window.first().map_or(0, Vec::len);
    (0..configs)
        .map(|i| {
            let frames: Vec<f64> = window.iter().flat_map(|r| r.get(i).into_iter().flatten().copied()).collect();
            let frame_ms = median(&frames);
            let medians: Vec<f64> = window.iter().filter_map(|r| r.get(i)).map(|t| median(t)).collect();
            let lo = medians.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = medians.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let spread = if frame_ms > 0.0 && hi >= lo { (hi - lo) / frame_ms } else { 0.0 };
            Timing { frame_ms, spread }
        })
        .collect()
}

/// The upper quartile of `spreads` (one configuration hit by a burst of load should not blur
/// the whole front), at least [`MIN_NOISE_MARGIN`].
pub fn noise_margin(spreads: &[f64]) -> f64 {
    let mut s: Vec<f64> = spreads.iter().copied().filter(|x| x.is_finite()).collect();
    s.sort_by(f64::total_cmp);
    s.get(s.len() * 3 / 4).copied().unwrap_or(0.0).max(MIN_NOISE_MARGIN)
}

/// Marks the Pareto front within each group: a row is dominated only if another row of its
/// group is faster by more than `margin` (relative) and more accurate by more than
/// `ERROR_EPSILON` mean code values.
pub fn mark_pareto(rows: &mut [Row], margin: f64) {
    let snapshot: Vec<(&'static str, f64, f64)> =
        rows.iter().map(|r| (r.config.group, r.frame_ms, r.mean_code_err)).collect();
    for (i, row) in rows.iter_mut().enumerate() {
        row.pareto = !snapshot.iter().enumerate().any(|(j, &(group, ms, err))| {
            j != i
                && group == row.config.group
                && ms < row.frame_ms * (1.0 - margin)
                && err < row.mean_code_err - ERROR_EPSILON
        });
    }
}

/// Puts `timings` into `rows` (whose errors are measured), marks the front with the noise
/// margin of their spreads and returns that margin.
pub fn judge(rows: &mut [Row], timings: &[Timing]) -> f64 {
    for (row, t) in rows.iter_mut().zip(timings) {
        row.frame_ms = t.frame_ms;
        row.spread = t.spread;
    }
    let groups: Vec<&'static str> = rows.iter().map(|r| r.config.group).collect();
    for group in groups {
        let fastest = rows.iter().filter(|r| r.config.group == group).map(|r| r.frame_ms).fold(f64::INFINITY, f64::min);
        for r in rows.iter_mut().filter(|r| r.config.group == group) {
            r.ratio_to_fastest = r.frame_ms / fastest;
        }
    }
    let margin = noise_margin(&rows.iter().map(|r| r.spread).collect::<Vec<_>>());
    mark_pareto(rows, margin);
    margin
}

/// How many rounds were measured and judged, and the margin of the judged ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judged {
    pub noise_margin: f64,
    pub rounds_measured: usize,
    pub rounds_judged: usize,
}

/// Measures interleaved rounds with `measure_round` and judges the latest `rounds` of them
/// (see the module's notes) until the verdict is decided or [`MAX_ROUNDS_FACTOR`]× `rounds`
/// were measured. Decided: the margin is within [`MAX_NOISE_MARGIN`], or a default row is
/// off the front even by the larger margin (no noise can hide that).
pub fn measure_and_judge<E>(
    rows: &mut [Row],
    rounds: usize,
    mut measure_round: impl FnMut() -> Result<Round, E>,
) -> Result<Judged, E> {
    let rounds = rounds.max(1);
    let mut history: Vec<Round> = Vec::with_capacity(rounds * MAX_ROUNDS_FACTOR);
    loop {
        history.push(measure_round()?);
        if history.len() < rounds {
            continue;
        }
        let window = &history[history.len() - rounds..];
        let noise_margin = judge(rows, &window_timings(window));
        let beaten = rows.iter().any(|r| r.config.is_default && !r.pareto);
        if noise_margin <= MAX_NOISE_MARGIN || beaten || history.len() >= rounds * MAX_ROUNDS_FACTOR {
            return Ok(Judged { noise_margin, rounds_measured: history.len(), rounds_judged: rounds });
        }
    }
}

/// What `shadelab bench` concludes.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Every default row is on the front and meets the accuracy bar.
    Pass,
    /// A default row is off the front or misses the bar (exit status 1).
    Fail(Vec<String>),
    /// The timings are too noisy to tell (exit status 2: worth running again).
    TooNoisy { spread: f64, rounds: usize },
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Verdict::Pass => write!(f, "default quality: on the Pareto front and within the accuracy bar"),
            Verdict::Fail(failures) => write!(f, "{}", failures.join("; ")),
            Verdict::TooNoisy { spread, rounds } => write!(
                f,
                "too noisy to judge: spread {:.1} % after {rounds} rounds (the gate needs at most {:.0} %)",
                100.0 * spread,
                100.0 * MAX_NOISE_MARGIN
            ),
        }
    }
}

impl Sweep {
    /// The default rows that are off the front or miss the accuracy bar.
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        for r in self.rows.iter().filter(|r| r.config.is_default) {
            if !r.pareto {
                out.push(format!("{} is off the Pareto front", r.config.name));
            }
            if r.meets_bar == Some(false) {
                out.push(format!("{} misses the accuracy bar", r.config.name));
            }
        }
        if !self.rows.iter().any(|r| r.config.is_default) {
            out.push("no default configuration was measured".into());
        }
        out
    }

    /// Failures first (they hold whatever the noise); a pass only on a margin within the cap.
    pub fn verdict(&self) -> Verdict {
        let failures = self.failures();
        if !failures.is_empty() {
            Verdict::Fail(failures)
        } else if self.noise_margin > MAX_NOISE_MARGIN {
            Verdict::TooNoisy { spread: self.noise_margin, rounds: self.rounds_measured }
        } else {
            Verdict::Pass
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::super::Config;
    use super::*;
    use crate::scene::Params;

    fn row(name: &str, ms: f64, err: f64) -> Row {
        Row {
            config: Config { name: name.into(), group: "g", params: Params::default(), is_default: false },
            frame_ms: ms,
            spread: 0.0,
            ratio_to_fastest: 1.0,
            mean_code_err: err,
            max_code_err: 0,
            pct_over_1: 0.0,
            flip_mean: 0.0,
            pareto: false,
            meets_bar: None,
        }
    }

    /// Rows with measured errors only (timings come from the rounds); `g-default` is the
    /// default, with `bar` as its accuracy bar.
    fn with_errors(errors: &[(&str, f64)]) -> Vec<Row> {
        errors
            .iter()
            .map(|&(name, err)| {
                let mut r = row(name, 0.0, err);
                r.config.is_default = name == "g-default";
                r.meets_bar = r.config.is_default.then_some(true);
                r
            })
            .collect()
    }

    /// Interleaved rounds of 5 frames per configuration at `ms`, each round scaled by
    /// `factor(round)`; returns the sweep-like result and how many rounds it took.
    fn run(rows: &mut [Row], ms: &[f64], rounds: usize, factor: impl Fn(usize) -> f64) -> Sweep {
        let mut k = 0;
        let judged = measure_and_judge::<()>(rows, rounds, || {
            let f = factor(k);
            k += 1;
            Ok(ms.iter().map(|m| vec![m * f; 5]).collect())
        })
        .unwrap();
        assert_eq!(judged.rounds_measured, k);
        Sweep {
            rows: rows.to_vec(),
            noise_margin: judged.noise_margin,
            rounds_measured: judged.rounds_measured,
            rounds_judged: judged.rounds_judged,
            width: 1,
            height: 1,
        }
    }

    /// 30 % between rounds: every other round is 1.3× slower, every configuration alike.
    fn planted_30_percent(round: usize) -> f64 {
        if round % 2 == 1 { 1.3 } else { 1.0 }
    }

    const ERRORS: [(&str, f64); 4] = [("g-fast", 1.0), ("g-default", 0.1), ("g-accurate", 0.04), ("g-slow", 0.5)];

    #[test]
    fn dominated_only_beyond_the_noise_margin() {
        let mut rows = vec![
            row("fast-bad", 10.0, 1.0),
            row("slow-good", 20.0, 0.1),
            row("worse", 25.0, 0.5),
            row("near", 10.5, 1.2),
        ];
        mark_pareto(&mut rows, 0.1);
        let front: Vec<&str> = rows.iter().filter(|r| r.pareto).map(|r| r.config.name.as_str()).collect();
        // "worse" is slower and less accurate than "slow-good" by more than 10%; "near" is
        // only 5% slower than "fast-bad": within the noise, so it stays on the front.
        assert_eq!(front, vec!["fast-bad", "slow-good", "near"]);
    }

    #[test]
    fn the_margin_is_the_upper_quartile_of_the_spreads_and_at_least_2_percent() {
        assert_eq!(noise_margin(&[0.01, 0.05, 0.03, 0.5]), 0.5);
        assert_eq!(noise_margin(&[0.01, 0.05, 0.03, 0.04, 0.02, 0.5, 0.06, 0.07]), 0.07);
        assert_eq!(noise_margin(&[0.0, 0.001]), MIN_NOISE_MARGIN);
        assert_eq!(noise_margin(&[]), MIN_NOISE_MARGIN);
        let t = window_timings(&[vec![vec![10.0, 10.0]], vec![vec![12.0, 12.0]], vec![vec![10.0, 10.0]]]);
        assert_eq!(t, vec![Timing { frame_ms: 10.0, spread: 0.2 }]);
    }

    #[test]
    fn quiet_timings_are_judged_after_the_rounds_asked_for() {
        let mut rows = with_errors(&ERRORS);
        let sweep = run(&mut rows, &[5.0, 10.0, 20.0, 30.0], 3, |_| 1.0);
        assert_eq!((sweep.rounds_measured, sweep.rounds_judged), (3, 3));
        assert_eq!(sweep.noise_margin, MIN_NOISE_MARGIN);
        assert_eq!(sweep.verdict(), Verdict::Pass);
        assert!(!sweep.rows[3].pareto, "g-slow is beaten by g-default");
    }

    #[test]
    fn a_planted_30_percent_spread_is_too_noisy_to_judge() {
        let mut rows = with_errors(&ERRORS);
        let sweep = run(&mut rows, &[5.0, 10.0, 20.0, 30.0], 3, planted_30_percent);
        // More rounds were measured (3× the 3 asked for); the latest 3 are still 30 % apart.
        assert_eq!(sweep.rounds_measured, 9);
        assert!((sweep.noise_margin - 0.3).abs() < 1e-9, "{}", sweep.noise_margin);
        let verdict = sweep.verdict();
        assert!(matches!(verdict, Verdict::TooNoisy { .. }), "{verdict:?}");
        assert!(verdict.to_string().starts_with("too noisy to judge: spread 30.0 %"), "{verdict}");
    }

    #[test]
    fn a_default_slightly_beaten_under_a_wide_margin_is_not_passed() {
        // g-accurate is 15 % faster and more accurate than the default: within a 30 % noise
        // margin, so the old gate (margin = the spread, uncapped) called the default "on the
        // front". Now: too noisy, never a pass.
        let mut rows = with_errors(&ERRORS);
        let sweep = run(&mut rows, &[5.0, 10.0, 8.5, 30.0], 3, planted_30_percent);
        assert!(sweep.rows[1].pareto, "within the measured noise");
        assert!(matches!(sweep.verdict(), Verdict::TooNoisy { .. }), "{:?}", sweep.verdict());
        // With quiet timings the same 15 % puts the default off the front.
        let mut rows = with_errors(&ERRORS);
        let sweep = run(&mut rows, &[5.0, 10.0, 8.5, 30.0], 3, |_| 1.0);
        assert_eq!(sweep.verdict(), Verdict::Fail(vec!["g-default is off the Pareto front".into()]));
    }

    #[test]
    fn a_default_beaten_beyond_the_noise_is_off_the_front_at_once() {
        // The default takes 3× the time of a more accurate configuration: beyond even a 30 %
        // noise margin, so it is decided after the rounds asked for.
        let mut rows = with_errors(&ERRORS);
        let sweep = run(&mut rows, &[5.0, 30.0, 10.0, 40.0], 3, planted_30_percent);
        assert_eq!(sweep.rounds_measured, 3);
        assert_eq!(sweep.verdict(), Verdict::Fail(vec!["g-default is off the Pareto front".into()]));
    }

    #[test]
    fn noise_that_passes_is_measured_again() {
        // The first rounds are 30 % apart, then the machine quietens: the latest 3 decide.
        let mut rows = with_errors(&ERRORS);
        let sweep = run(&mut rows, &[5.0, 10.0, 20.0, 30.0], 3, |k| if k < 3 { planted_30_percent(k) } else { 1.0 });
        assert_eq!(sweep.rounds_measured, 5);
        assert_eq!(sweep.noise_margin, MIN_NOISE_MARGIN);
        assert_eq!(sweep.verdict(), Verdict::Pass);
    }

    #[test]
    fn a_missed_bar_fails_whatever_the_noise() {
        let mut rows = with_errors(&ERRORS);
        rows[1].meets_bar = Some(false);
        let sweep = run(&mut rows, &[5.0, 10.0, 20.0, 30.0], 3, planted_30_percent);
        assert_eq!(sweep.verdict(), Verdict::Fail(vec!["g-default misses the accuracy bar".into()]));
    }
}
