//! A verdict as people read it (`exercise check` without `--json`, the window's panel).

use super::grade::{CheckResult, Grade};
use super::num::short;

/// One line per check and, under a failing one, where, by how much and the likely mistake.
pub fn text(g: &Grade) -> String {
    let failed = g.checks.iter().filter(|c| !c.passed).count();
    let mut s = if g.passed {
        format!("{}: passed, all {} checks ({:.2} s)\n", g.exercise, g.checks.len(), g.seconds)
    } else {
        format!("{}: not yet, {failed} of {} checks failed ({:.2} s)\n", g.exercise, g.checks.len(), g.seconds)
    };
    for c in &g.checks {
        s.push_str(&check_text(c));
    }
    s
}

/// A check's lines.
pub fn check_text(c: &CheckResult) -> String {
    let mark = if c.passed { '✓' } else { '✗' };
    if c.term == "time" {
        let d = c.diagnosis.as_ref().map_or(String::new(), |d| format!("{}: {}", d.mistake, d.advice));
        return format!("  {mark} {}: {d}\n", c.name);
    }
    // A measurement: one value against the accepted range.
    if let (1, 1, Some(e)) = (c.width, c.height, &c.example) {
        let range = e.reference.components();
        let inputs: Vec<String> = e.inputs.0.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        let accepted = match range[..] {
            [lo, hi] if lo == hi => format!("{} is required", short(lo)),
            [lo, hi] if hi.is_infinite() => format!("over {} is required", short(if lo < 1e-300 { 0.0 } else { lo })),
            [lo, hi] => format!("{} to {} is accepted", short(lo), short(hi)),
            _ => String::new(),
        };
        return format!("  {mark} {}: {} ({}); {accepted}\n    {}\n", c.name, e.yours, inputs.join(", "), c.about);
    }
    if c.passed {
        return format!(
            "  ✓ {}: {} within tolerance at {} pixels (largest error {}, {} allowed there)\n",
            c.name,
            c.term,
            c.pixels,
            short(c.max_error.0),
            short(c.tolerance.0)
        );
    }
    let mut s = format!("  ✗ {}: {} wrong at {} of {} pixels", c.name, c.term, c.pixels_failed, c.pixels);
    if c.non_finite > 0 {
        s.push_str(&format!(", NaN or infinite at {}", c.non_finite));
    }
    if c.max_error.0.is_finite() && c.max_error.0 > 0.0 {
        s.push_str(&format!("; largest error {} where {} is allowed", short(c.max_error.0), short(c.tolerance.0)));
    }
    s.push('\n');
    if let Some(e) = &c.example {
        let inputs: Vec<String> = e.inputs.0.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        let image = e.image.as_ref().map_or(String::new(), |i| format!(" of the image with {i}"));
        s.push_str(&format!(
            "    at pixel ({}, {}){image}: {} → yours {}, reference {}\n",
            e.pixel[0],
            e.pixel[1],
            inputs.join(", "),
            e.yours,
            e.reference
        ));
    }
    match &c.diagnosis {
        Some(d) => s.push_str(&format!(
            "    likely mistake: {} (matches {:.0}% of the failing pixels). {}\n",
            d.mistake,
            d.matched * 100.0,
            d.advice
        )),
        None if c.about.is_empty() => {}
        None => s.push_str(&format!("    this check: {}\n", c.about)),
    }
    s
}
