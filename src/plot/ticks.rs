//! Tick values and their labels: "nice" steps (1, 2 or 5 × 10^k) on a linear axis, decades
//! on a log axis (whose values are log10 of the quantity, labelled as the quantity).

/// An axis's ticks inside its range, with their labels.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    pub values: Vec<f64>,
    pub labels: Vec<String>,
}

/// About five to ten ticks over `range`.
pub fn ticks(range: [f64; 2], log: bool) -> Ticks {
    let [lo, hi] = range;
    if log {
        let values: Vec<f64> = (lo.ceil() as i32..=hi.floor() as i32).map(f64::from).collect();
        let labels = values.iter().map(|v| format!("{}", 10f64.powf(*v).round())).collect();
        return Ticks { values, labels };
    }
    let raw = (hi - lo) / 6.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let values: Vec<f64> = (first..=last).map(|k| k as f64 * step).collect();
    // -0.0 prints as "-0": the tick at zero is "0".
    let labels =
        values.iter().map(|v| format!("{:.*}", decimals, if v.abs() < step / 2.0 { 0.0 } else { *v })).collect();
    Ticks { values, labels }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_and_decades() {
        let t = ticks([-0.05, 1.05], false);
        assert_eq!(t.labels, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t = ticks([-9.0, 189.0], false);
        assert_eq!(t.labels, ["0", "50", "100", "150"]);
        let t = ticks([-0.1, 3.6], true);
        assert_eq!(t.labels, ["1", "10", "100", "1000"]);
    }
}
