//! PNG pictures of an analysis, drawn on a small RGB raster with an 8x8 bitmap font (no system
//! font or graphics library needed):
//!
//! - the minimum fuel of LP1 over the clean-force and clean-torque spheres (like Figs. 2.15 and
//!   2.20), as an azimuth/elevation map of the sphere, with a colour bar; wrenches outside the
//!   envelope are grey;
//! - the distribution of the boundary distances I_d of LP 3.12 (histogram), with the exact
//!   inradius and circumradius marked when known.

use super::fuel::{surface_wrench, FuelSurface};
use super::lp::{self, FuelLp, LpResult};
use super::{AnalysisError, AnalysisOptions, LayoutReport};
use crate::geometry::Geometry;
use font8x8::UnicodeFonts;
use std::path::{Path, PathBuf};

type Rgb = [u8; 3];
const WHITE: Rgb = [255, 255, 255];
const BLACK: Rgb = [0, 0, 0];
const GREY: Rgb = [170, 170, 170];
const RED: Rgb = [200, 30, 30];

/// An RGB raster.
struct Canvas {
    width: usize,
    height: usize,
    pixels: Vec<Rgb>,
}

impl Canvas {
    fn new(width: usize, height: usize) -> Canvas {
        Canvas {
            width,
            height,
            pixels: vec![WHITE; width * height],
        }
    }

    fn fill_rect(&mut self, x: usize, y: usize, w: usize, h: usize, color: Rgb) {
        for row in y..(y + h).min(self.height) {
            for col in x..(x + w).min(self.width) {
                self.pixels[row * self.width + col] = color;
            }
        }
    }

    fn frame(&mut self, x: usize, y: usize, w: usize, h: usize) {
        self.fill_rect(x, y, w, 1, BLACK);
        self.fill_rect(x, y + h, w + 1, 1, BLACK);
        self.fill_rect(x, y, 1, h, BLACK);
        self.fill_rect(x + w, y, 1, h, BLACK);
    }

    /// Draws `text` with its top-left corner at (x, y), each font pixel `scale` pixels wide.
    fn text(&mut self, x: usize, y: usize, text: &str, scale: usize) {
        for (i, ch) in text.chars().enumerate() {
            let glyph = font8x8::BASIC_FONTS.get(ch).unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for bit in 0..8 {
                    if bits >> bit & 1 == 1 {
                        let px = x + (i * 8 + bit) * scale;
                        self.fill_rect(px, y + row * scale, scale, scale, BLACK);
                    }
                }
            }
        }
    }

    fn text_width(text: &str, scale: usize) -> usize {
        text.chars().count() * 8 * scale
    }

    fn save(&self, path: &Path) -> Result<(), AnalysisError> {
        let error = |message: String| AnalysisError::Write {
            path: path.display().to_string(),
            message,
        };
        let file = std::fs::File::create(path).map_err(|e| error(e.to_string()))?;
        let mut encoder = png::Encoder::new(
            std::io::BufWriter::new(file),
            self.width as u32,
            self.height as u32,
        );
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(|e| error(e.to_string()))?;
        let data: Vec<u8> = self.pixels.iter().flatten().copied().collect();
        writer
            .write_image_data(&data)
            .map_err(|e| error(e.to_string()))
    }
}

/// Viridis-like colour map of `t` in [0, 1] (dark blue - green - yellow).
fn colormap(t: f64) -> Rgb {
    const STOPS: [Rgb; 5] = [
        [68, 1, 84],
        [59, 82, 139],
        [33, 145, 140],
        [94, 201, 98],
        [253, 231, 37],
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [mix(a[0], b[0]), mix(a[1], b[1]), mix(a[2], b[2])]
}

/// Minimum fuel on an azimuth/elevation grid of a clean-force or clean-torque sphere.
pub struct FuelMap {
    /// Grid step \[deg\].
    pub step_deg: f64,
    /// Columns (azimuth -180..180) and rows (elevation 90..-90).
    pub columns: usize,
    pub rows: usize,
    /// Fuel per cell, row-major, NaN outside the envelope.
    pub fuel: Vec<f64>,
}

/// Evaluates LP1 at the centre of every `step_deg` cell of the sphere of radius `radius` in the
/// force (or torque) subspace. None when the layout controls fewer than three such axes.
pub fn fuel_map(
    geometry: &Geometry,
    options: &AnalysisOptions,
    surface: FuelSurface,
    step_deg: f64,
    progress: &indicatif::ProgressBar,
) -> Option<FuelMap> {
    let rows_of_b = surface.rows(&geometry.axes);
    if rows_of_b.len() != 3 || surface == FuelSurface::Sphere {
        return None;
    }
    let columns = (360.0 / step_deg).round() as usize;
    let rows = (180.0 / step_deg).round() as usize;
    let mut directions = Vec::with_capacity(columns * rows * 3);
    for row in 0..rows {
        let elevation = (90.0 - (row as f64 + 0.5) * step_deg).to_radians();
        for col in 0..columns {
            let azimuth = (-180.0 + (col as f64 + 0.5) * step_deg).to_radians();
            directions.extend([
                azimuth.cos() * elevation.cos(),
                azimuth.sin() * elevation.cos(),
                elevation.sin(),
            ]);
        }
    }
    progress.inc_length((columns * rows) as u64);
    let m = geometry.n_axes();
    let unit = vec![1.0; m];
    let results = lp::solve_each(
        &directions,
        3,
        &|| {
            (
                FuelLp::new(&geometry.b, options.u_max, options.backend),
                vec![0.0; m],
            )
        },
        &|(lp, wrench), y| {
            surface_wrench(&rows_of_b, &unit, options.radius(), y, wrench);
            lp.fuel(wrench)
        },
        progress,
    );
    let fuel = results
        .iter()
        .map(|r| match r {
            LpResult::Value(v) => *v,
            _ => f64::NAN,
        })
        .collect();
    Some(FuelMap {
        step_deg,
        columns,
        rows,
        fuel,
    })
}

const MARGIN: usize = 60;
const CELL: usize = 4;

/// Draws a title at double size when it fits the canvas, else at single size.
fn title_text(canvas: &mut Canvas, title: &str) {
    let scale = if Canvas::text_width(title, 2) + 2 * 10 <= canvas.width {
        2
    } else {
        1
    };
    canvas.text(10, 20, title, scale);
}

/// Renders a fuel map: azimuth across, elevation up, colour bar on the right.
fn render_fuel_map(map: &FuelMap, title: &str) -> Canvas {
    let (plot_w, plot_h) = (map.columns * CELL, map.rows * CELL);
    let mut canvas = Canvas::new(plot_w + 2 * MARGIN + 120, plot_h + 2 * MARGIN);
    let finite = map.fuel.iter().copied().filter(|v| v.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, f64::min);
    let hi = finite.fold(f64::NEG_INFINITY, f64::max);
    let span = if hi > lo { hi - lo } else { 1.0 };
    for row in 0..map.rows {
        for col in 0..map.columns {
            let value = map.fuel[row * map.columns + col];
            let color = if value.is_finite() {
                colormap((value - lo) / span)
            } else {
                GREY
            };
            canvas.fill_rect(MARGIN + col * CELL, MARGIN + row * CELL, CELL, CELL, color);
        }
    }
    canvas.frame(MARGIN - 1, MARGIN - 1, plot_w + 1, plot_h + 1);
    title_text(&mut canvas, title);
    for (i, label) in ["-180", "-90", "0", "90", "180"].iter().enumerate() {
        let x = MARGIN + i * plot_w / 4;
        canvas.fill_rect(x, MARGIN + plot_h, 1, 6, BLACK);
        canvas.text(
            x.saturating_sub(Canvas::text_width(label, 1) / 2),
            MARGIN + plot_h + 10,
            label,
            1,
        );
    }
    canvas.text(
        MARGIN + plot_w / 2 - 60,
        MARGIN + plot_h + 26,
        "azimuth [deg]",
        1,
    );
    for (i, label) in ["90", "45", "0", "-45", "-90"].iter().enumerate() {
        let y = MARGIN + i * plot_h / 4;
        canvas.fill_rect(MARGIN - 6, y, 6, 1, BLACK);
        canvas.text(
            MARGIN - 8 - Canvas::text_width(label, 1),
            y.saturating_sub(4),
            label,
            1,
        );
    }
    canvas.text(4, MARGIN - 14, "elev.", 1);
    let bar_x = MARGIN + plot_w + 30;
    for y in 0..plot_h {
        let t = 1.0 - y as f64 / plot_h.max(1) as f64;
        canvas.fill_rect(bar_x, MARGIN + y, 20, 1, colormap(t));
    }
    canvas.frame(bar_x - 1, MARGIN - 1, 21, plot_h + 1);
    canvas.text(bar_x + 26, MARGIN, &format!("{hi:.2}"), 1);
    canvas.text(bar_x + 26, MARGIN + plot_h - 8, &format!("{lo:.2}"), 1);
    canvas.text(bar_x - 4, MARGIN - 14, "fuel", 1);
    canvas
}

/// Renders the histogram of the sampled distances with the exact extremes as red lines.
fn render_distance_histogram(report: &LayoutReport) -> Option<Canvas> {
    let values: Vec<f64> = report
        .capability
        .samples
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let summary = report.capability.distances?;
    const BINS: usize = 50;
    let (plot_w, plot_h) = (BINS * 12, 320);
    let lo = report
        .exact
        .inradius
        .unwrap_or(summary.min)
        .min(summary.min);
    let hi = report
        .exact
        .circumradius
        .unwrap_or(summary.max)
        .max(summary.max);
    let width = (hi - lo).max(1e-12) / BINS as f64;
    let mut counts = [0usize; BINS];
    for v in &values {
        counts[(((v - lo) / width) as usize).min(BINS - 1)] += 1;
    }
    let tallest = counts.iter().copied().max().unwrap_or(1).max(1);
    let mut canvas = Canvas::new(plot_w + 2 * MARGIN, plot_h + 2 * MARGIN);
    for (i, &count) in counts.iter().enumerate() {
        let h = count * plot_h / tallest;
        canvas.fill_rect(
            MARGIN + i * 12 + 1,
            MARGIN + plot_h - h,
            10,
            h,
            colormap(0.35),
        );
    }
    for exact in [report.exact.inradius, report.exact.circumradius]
        .into_iter()
        .flatten()
    {
        let x = MARGIN + (((exact - lo) / (hi - lo).max(1e-12)) * plot_w as f64) as usize;
        canvas.fill_rect(x.min(MARGIN + plot_w), MARGIN, 2, plot_h, RED);
    }
    canvas.frame(MARGIN - 1, MARGIN - 1, plot_w + 1, plot_h + 1);
    let title = format!("{}: I_d of LP 3.12, N = {}", report.layout, values.len());
    title_text(&mut canvas, &title);
    canvas.text(MARGIN, MARGIN + plot_h + 10, &format!("{lo:.2}"), 1);
    let right = format!("{hi:.2}");
    canvas.text(
        MARGIN + plot_w - Canvas::text_width(&right, 1),
        MARGIN + plot_h + 10,
        &right,
        1,
    );
    let caption = format!(
        "distance d; avg {:.2}, std {:.2}; red: exact inradius/circumradius",
        summary.avg, summary.std
    );
    canvas.text(MARGIN, MARGIN + plot_h + 28, &caption, 1);
    canvas.text(4, MARGIN - 14, &format!("count (max {tallest})"), 1);
    Some(canvas)
}

/// Writes `<layout>_fuel_forces.png`, `<layout>_fuel_torques.png` and `<layout>_distances.png`
/// into `dir`, returning the paths written. `step_deg` is the fuel-map resolution.
pub fn write_plots(
    geometry: &Geometry,
    report: &LayoutReport,
    dir: &Path,
    step_deg: f64,
    progress: &indicatif::ProgressBar,
) -> Result<Vec<PathBuf>, AnalysisError> {
    std::fs::create_dir_all(dir).map_err(|e| AnalysisError::Write {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    let mut written = Vec::new();
    let radius = report.options.radius();
    for (surface, kind, unit) in [
        (FuelSurface::CleanForces, "forces", "N"),
        (FuelSurface::CleanTorques, "torques", "Nm"),
    ] {
        let Some(map) = fuel_map(geometry, &report.options, surface, step_deg, progress) else {
            continue;
        };
        let title = format!(
            "{}: min fuel of LP1, clean {kind} |.| = {radius} {unit}",
            report.layout
        );
        let path = dir.join(format!("{}_fuel_{kind}.png", file_stem(&report.layout)));
        render_fuel_map(&map, &title).save(&path)?;
        written.push(path);
    }
    if let Some(canvas) = render_distance_histogram(report) {
        let path = dir.join(format!("{}_distances.png", file_stem(&report.layout)));
        canvas.save(&path)?;
        written.push(path);
    }
    Ok(written)
}

/// The layout name as a file-name stem: every character other than a letter, a digit, `-`,
/// `_` or `.` becomes `_`, so a name such as `sub/dir` or `../x` stays one file inside the plot
/// directory.
pub fn file_stem(layout: &str) -> String {
    layout
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_names_become_plain_file_stems() {
        assert_eq!(file_stem("cube8"), "cube8");
        assert_eq!(file_stem("sub/dir name"), "sub_dir_name");
        assert_eq!(file_stem("../up"), ".._up");
        assert_eq!(file_stem("a\\b:c"), "a_b_c");
    }

    #[test]
    fn colormap_ends() {
        assert_eq!(colormap(0.0), [68, 1, 84]);
        assert_eq!(colormap(1.0), [253, 231, 37]);
        assert_eq!(colormap(7.0), colormap(1.0));
    }
}
