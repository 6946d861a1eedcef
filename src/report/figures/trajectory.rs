//! The 3D trajectory figure: one 3D chart per controller, side by side, on the same box.

use super::grid::draw_legend;
use super::style::{padded_range, stride, Line, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;

/// A world-frame point `(x, y, z)`, m.
pub type Point3 = (f64, f64, f64);

/// Side-by-side 3D paths.
#[derive(Clone, Debug)]
pub struct TrajectoryFigure {
    /// Figure title.
    pub title: String,
    /// One heading per chart.
    pub column_titles: Vec<String>,
    /// `paths[column]`: the lines of one chart (world x, y, z in m).
    pub paths: Vec<Vec<Line<Point3>>>,
}

impl TrajectoryFigure {
    /// One box for every chart: the x, y, z ranges over all paths, padded.
    fn ranges(&self) -> [Range<f64>; 3] {
        let all = || self.paths.iter().flatten().flat_map(|l| l.points.iter());
        [
            padded_range(all().map(|p| p.0)),
            padded_range(all().map(|p| p.1)),
            padded_range(all().map(|p| p.2)),
        ]
    }

    /// Draws the figure onto `root`. plotters' 3D charts have y up, so world z is drawn on
    /// plotters' y axis and world y on its z axis; the axis names say which is which.
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, 26))?;
        let (_, h) = body.dim_in_pixel();
        let (body, legend) = body.split_vertically(h.saturating_sub(36));
        let [xr, yr, zr] = self.ranges();
        let columns = self.paths.len().max(1);
        let axis_font = (FONT, 18).into_font();
        for (col, area) in body.split_evenly((1, columns)).iter().enumerate() {
            let title = self.column_titles.get(col).map_or("", String::as_str);
            let area = area.titled(title, (FONT, 22).into_font().style(FontStyle::Bold))?;
            let mut chart = ChartBuilder::on(&area).margin(20).build_cartesian_3d(
                xr.clone(),
                zr.clone(),
                yr.clone(),
            )?;
            chart.with_projection(|mut p| {
                p.yaw = 0.65;
                p.pitch = 0.35;
                p.scale = 0.8;
                p.into_matrix()
            });
            chart
                .configure_axes()
                .light_grid_style(BLACK.mix(0.08))
                .bold_grid_style(BLACK.mix(0.2))
                .max_light_lines(2)
                .label_style((FONT, 14))
                .draw()?;
            // Axis names just past the far end of each axis (plotters' 3D axes have none).
            let beyond = |r: &Range<f64>, f: f64| r.end + f * (r.end - r.start);
            for (text, at) in [
                ("x [m]", (beyond(&xr, 0.12), zr.start, yr.start)),
                ("y [m]", (xr.start, zr.start, beyond(&yr, 0.3))),
                ("z [m]", (xr.start, beyond(&zr, 0.12), yr.start)),
            ] {
                chart.draw_series(std::iter::once(Text::new(text, at, axis_font.clone())))?;
            }
            // Flown paths first, references on top: a STEP reference is a single point and
            // must not hide under the path that ends on it.
            let mut lines: Vec<&Line<Point3>> = self.paths.get(col).into_iter().flatten().collect();
            lines.sort_by_key(|l| l.dashed);
            for line in lines {
                let end = line.points.last().map(|&(x, y, z)| (x, z, y));
                if line.dashed {
                    chart.draw_series(DashedLineSeries::new(
                        stride(&line.points, 300)
                            .into_iter()
                            .map(|(x, y, z)| (x, z, y)),
                        8,
                        5,
                        line.color.stroke_width(2),
                    ))?;
                    if let Some(p) = end {
                        chart.draw_series(std::iter::once(Cross::new(
                            p,
                            7,
                            line.color.stroke_width(2),
                        )))?;
                    }
                } else {
                    let points = line.points.iter().map(|&(x, y, z)| (x, z, y));
                    chart.draw_series(LineSeries::new(points, line.color.stroke_width(2)))?;
                    if let Some(p) = end {
                        chart.draw_series(std::iter::once(Circle::new(
                            p,
                            5,
                            line.color.filled(),
                        )))?;
                    }
                }
            }
        }
        let mut entries: Vec<(String, RGBColor, bool)> = Vec::new();
        for line in self.paths.iter().flatten() {
            if !entries.iter().any(|e| e.0 == line.label) {
                entries.push((line.label.clone(), line.color, line.dashed));
            }
        }
        draw_legend(&legend, &entries)
    }
}
