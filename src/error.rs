//! Formatting shared by every error type of the crate (each type lives beside the code that
//! raises it): compact numbers and one-line source chains. Imports nothing of the crate.

/// A number as people write it: `0.5`, `4096`, `1e300`, `-2.5e-7` (never 301 digits).
pub fn compact(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

/// An error and its sources on one line, "could not open the GPU device: <wgpu's reason>":
/// what the window shows (the CLI's anyhow prints the same chain with `{:#}`).
pub fn chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let more = s.to_string();
        // A message that already quotes its source is not repeated.
        if !text.ends_with(&more) {
            text = format!("{text}: {more}");
        }
        source = s.source();
    }
    text
}
