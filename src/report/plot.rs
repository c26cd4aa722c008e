//! Plots on a page: a frame with ticks and labels on linear or log axes,
//! line series, horizontal reference lines, stacked bars, a legend.

use super::page::{Align, Page, Weight};

/// One axis: range, scale and label.
#[derive(Debug, Clone)]
pub struct PlotAxis {
    /// Smallest value shown.
    pub min: f64,
    /// Largest value shown.
    pub max: f64,
    /// Logarithmic (base 10).
    pub log: bool,
    /// Label with its unit.
    pub label: String,
}

impl PlotAxis {
    /// A linear axis over `[min, max]` widened to nice tick values.
    pub fn linear(min: f64, max: f64, label: &str) -> Self {
        let (lo, hi) = if max > min {
            (min, max)
        } else {
            (min - 1.0, min + 1.0)
        };
        let step = nice_step((hi - lo) / 5.0);
        PlotAxis {
            min: (lo / step).floor() * step,
            max: (hi / step).ceil() * step,
            log: false,
            label: label.to_string(),
        }
    }
    /// A log axis over whole decades covering `[min, max]` (both > 0).
    pub fn log(min: f64, max: f64, label: &str) -> Self {
        PlotAxis {
            min: 10f64.powf(min.max(1e-12).log10().floor()),
            max: 10f64.powf(max.max(min * 10.0).log10().ceil()),
            log: true,
            label: label.to_string(),
        }
    }
    fn fraction(&self, v: f64) -> f64 {
        if self.log {
            (v.max(1e-300).log10() - self.min.log10()) / (self.max.log10() - self.min.log10())
        } else {
            (v - self.min) / (self.max - self.min)
        }
    }
    /// Tick values with their labels.
    pub fn ticks(&self) -> Vec<(f64, String)> {
        if self.log {
            let (a, b) = (
                self.min.log10().round() as i32,
                self.max.log10().round() as i32,
            );
            return (a..=b)
                .map(|k| (10f64.powi(k), format_tick(10f64.powi(k))))
                .collect();
        }
        let step = nice_step((self.max - self.min) / 5.0);
        let n = ((self.max - self.min) / step).round() as i32;
        (0..=n)
            .map(|i| {
                let v = self.min + f64::from(i) * step;
                (v, format_tick(v))
            })
            .collect()
    }
}

/// 1, 2 or 5 times a power of ten, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let raw = if raw > 0.0 && raw.is_finite() {
        raw
    } else {
        1.0
    };
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    }
}

fn format_tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if a >= 1000.0 || (a - a.round()).abs() < 1e-9 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.1}")
    } else if a >= 0.01 {
        format!("{v:.2}")
    } else {
        format!("{v:.1e}")
    }
}

/// A plot area on a page.
#[derive(Debug, Clone)]
pub struct Plot {
    /// Left of the data area, mm.
    pub x: f64,
    /// Top of the data area, mm.
    pub y: f64,
    /// Width, mm.
    pub w: f64,
    /// Height, mm.
    pub h: f64,
    /// Horizontal axis.
    pub xa: PlotAxis,
    /// Vertical axis.
    pub ya: PlotAxis,
}

impl Plot {
    /// Page position of a data point.
    pub fn at(&self, vx: f64, vy: f64) -> (f64, f64) {
        let fx = self.xa.fraction(vx).clamp(-0.05, 1.05);
        let fy = self.ya.fraction(vy).clamp(-0.05, 1.05);
        (self.x + fx * self.w, self.y + self.h - fy * self.h)
    }

    /// The frame, grid, ticks, tick labels and axis labels, and a title.
    pub fn frame(&self, page: &mut Page, title: &str) {
        page.text(self.x, self.y - 3.0, 10.0, Weight::Bold, Align::Left, title);
        page.stroke(0.1, 0.85);
        for (v, _) in self.xa.ticks() {
            let (px, _) = self.at(v, self.ya.min);
            page.line((px, self.y), (px, self.y + self.h));
        }
        for (v, _) in self.ya.ticks() {
            let (_, py) = self.at(self.xa.min, v);
            page.line((self.x, py), (self.x + self.w, py));
        }
        page.stroke(0.3, 0.0);
        page.rect(self.x, self.y, self.w, self.h);
        for (v, label) in self.xa.ticks() {
            let (px, py) = self.at(v, self.ya.min);
            page.line((px, py), (px, py + 1.5));
            page.text(px, py + 5.0, 8.0, Weight::Regular, Align::Centre, &label);
        }
        for (v, label) in self.ya.ticks() {
            let (px, py) = self.at(self.xa.min, v);
            page.line((px - 1.5, py), (px, py));
            page.text(
                px - 2.5,
                py + 1.0,
                8.0,
                Weight::Regular,
                Align::Right,
                &label,
            );
        }
        let xl = &self.xa.label;
        page.text(
            self.x + 0.5 * self.w,
            self.y + self.h + 10.0,
            9.0,
            Weight::Regular,
            Align::Centre,
            xl,
        );
        page.text(
            self.x + self.w,
            self.y - 3.0,
            9.0,
            Weight::Regular,
            Align::Right,
            &self.ya.label,
        );
    }

    /// A line through the data points, with a small mark at each.
    pub fn series(&self, page: &mut Page, pts: &[(f64, f64)], rgb: [f64; 3], marks: bool) {
        let path: Vec<(f64, f64)> = pts.iter().map(|&(a, b)| self.at(a, b)).collect();
        page.stroke_rgb(0.45, rgb);
        page.polyline(&path);
        if marks {
            for &(px, py) in &path {
                page.fill_rect(px - 0.8, py - 0.8, 1.6, 1.6, rgb);
            }
        }
    }

    /// A legend at the top-left inside the plot.
    pub fn legend(&self, page: &mut Page, entries: &[(&str, [f64; 3])]) {
        for (k, (label, rgb)) in entries.iter().enumerate() {
            let y = self.y + 5.0 + 4.5 * k as f64;
            page.fill_rect(self.x + 3.0, y - 2.2, 5.0, 2.0, *rgb);
            page.text(self.x + 10.0, y, 8.0, Weight::Regular, Align::Left, label);
        }
    }
}

/// A categorical palette, distinguishable in print.
pub const PALETTE: [[f64; 3]; 9] = [
    [0.12, 0.47, 0.71],
    [1.00, 0.50, 0.05],
    [0.17, 0.63, 0.17],
    [0.84, 0.15, 0.16],
    [0.58, 0.40, 0.74],
    [0.55, 0.34, 0.29],
    [0.89, 0.47, 0.76],
    [0.50, 0.50, 0.50],
    [0.74, 0.74, 0.13],
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axis_covers_whole_decades() {
        let a = PlotAxis::log(1.0, 1000.0, "q");
        assert_eq!((a.min, a.max), (1.0, 1000.0));
        let t: Vec<String> = a.ticks().into_iter().map(|(_, l)| l).collect();
        assert_eq!(t, ["1", "10", "100", "1000"]);
        let b = PlotAxis::log(65.0, 480.0, "usd");
        assert_eq!((b.min, b.max), (10.0, 1000.0));
    }

    #[test]
    fn linear_axis_ticks_are_round_and_cover_the_range() {
        let a = PlotAxis::linear(0.0, 0.137, "N m");
        let t = a.ticks();
        assert!(a.min <= 0.0 && a.max >= 0.137);
        assert!(t.len() >= 4 && t.len() <= 11, "{t:?}");
        assert_eq!(t[1].1, "0.05");
        assert!((nice_step(0.0274) - 0.05).abs() < 1e-12);
        assert!((nice_step(17.0) - 20.0).abs() < 1e-12);
    }
}
