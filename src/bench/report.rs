//! The sweep's report: a Markdown table, a CSV and the Pareto plot (PNG, written atomically).

use std::fmt::Write as _;
use std::path::Path;

use crate::export;

use super::pareto::MAX_NOISE_MARGIN;
use super::{PlotError, REFERENCE_SUPERSAMPLES, Row, Sweep};

fn draw(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}

impl Sweep {
    pub const CSV_HEADER: &'static str =
        "config,frame_ms,ratio_to_fastest,mean_code_err,max_code_err,pct_over_1,flip_mean,pareto";

    pub fn csv(&self) -> String {
        let mut s = format!("{}\n", Self::CSV_HEADER);
        for r in &self.rows {
            let _ = writeln!(
                s,
                "{},{:.4},{:.3},{:.4},{},{:.3},{:.5},{}",
                r.config.name,
                r.frame_ms,
                r.ratio_to_fastest,
                r.mean_code_err,
                r.max_code_err,
                r.pct_over_1,
                r.flip_mean,
                r.pareto
            );
        }
        s
    }

    /// A Markdown table for stdout and BENCHMARKS.md.
    pub fn table(&self) -> String {
        let mut s = String::from(
            "| config | frame ms | × fastest | mean code err | max | % > 1 code | mean FLIP | Pareto | bar |\n|---|---:|---:|---:|---:|---:|---:|:-:|:-:|\n",
        );
        for r in &self.rows {
            let bar = match r.meets_bar {
                Some(true) => "meets",
                Some(false) => "MISSES",
                None => "",
            };
            let _ = writeln!(
                s,
                "| {} | {:.2} ±{:.0}% | {:.2} | {:.3} | {} | {:.2} | {:.4} | {} | {} |",
                r.config.name,
                r.frame_ms,
                100.0 * r.spread,
                r.ratio_to_fastest,
                r.mean_code_err,
                r.max_code_err,
                r.pct_over_1,
                r.flip_mean,
                if r.pareto { "front" } else { "" },
                bar
            );
        }
        let _ = writeln!(
            s,
            "\n{}×{}, errors against the {n}×{n}-supersampled f64 reference; noise margin {:.1}% (upper quartile \
             of the run-to-run spreads, ± column, over the latest {} of {} rounds; a pass needs at most {:.0}%).",
            self.width,
            self.height,
            100.0 * self.noise_margin,
            self.rounds_judged,
            self.rounds_measured,
            100.0 * MAX_NOISE_MARGIN,
            n = REFERENCE_SUPERSAMPLES
        );
        s
    }

    /// Time against error, one panel per group, front points joined.
    pub fn plot_png(&self, path: &Path) -> Result<(), PlotError> {
        use plotters::prelude::*;
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
        let (w, h) = (1200u32, 520u32);
        let mut buffer = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(draw)?;
            let panels = root.split_evenly((1, 2));
            for (panel, group) in panels.iter().zip(["sphere", "floor"]) {
                let rows: Vec<&Row> = self.rows.iter().filter(|r| r.config.group == group).collect();
                if rows.is_empty() {
                    continue;
                }
                let xmax = rows.iter().map(|r| r.frame_ms).fold(0.0, f64::max) * 1.15;
                let ymax = rows.iter().map(|r| r.mean_code_err).fold(0.0, f64::max) * 1.15 + 0.01;
                let mut chart = ChartBuilder::on(panel)
                    .caption(format!("{group}: time against error"), ("sans-serif", 22))
                    .margin(12)
                    .x_label_area_size(40)
                    .y_label_area_size(60)
                    .build_cartesian_2d(0.0..xmax, 0.0..ymax)
                    .map_err(draw)?;
                chart
                    .configure_mesh()
                    .x_desc("render pass, ms (median)")
                    .y_desc("mean code error")
                    .label_style(("sans-serif", 14))
                    .draw()
                    .map_err(draw)?;
                let mut front: Vec<(f64, f64)> =
                    rows.iter().filter(|r| r.pareto).map(|r| (r.frame_ms, r.mean_code_err)).collect();
                front.sort_by(|a, b| a.0.total_cmp(&b.0));
                chart.draw_series(LineSeries::new(front, BLUE.stroke_width(2))).map_err(draw)?;
                for r in &rows {
                    let color = if r.config.is_default {
                        RED
                    } else if r.pareto {
                        BLUE
                    } else {
                        RGBColor(120, 120, 120)
                    };
                    let label = r.config.name.trim_start_matches(&format!("{group}-")).to_owned();
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at((r.frame_ms, r.mean_code_err))
                                + Circle::new((0, 0), 5, color.filled())
                                + Text::new(label, (7, -7), ("sans-serif", 13).into_font().color(&color)),
                        ))
                        .map_err(draw)?;
                }
            }
            root.present().map_err(draw)?;
        }
        let rgb = image::RgbImage::from_raw(w, h, buffer).ok_or_else(|| PlotError::Draw("plot buffer size".into()))?;
        export::write_png(path, &image::DynamicImage::ImageRgb8(rgb).to_rgba8(), None)?;
        Ok(())
    }
}
