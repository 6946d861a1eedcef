//! A grid of time-series panels: one row per signal, one column per controller (or run), every
//! row on one y scale so the columns compare at a glance, one legend strip for the whole
//! figure below the panels (a legend inside a panel always covers some data).

use super::style::{padded_range, stride, tick_label, Line, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;

/// The lines of one panel.
pub type Panel = Vec<Line<(f64, f64)>>;

/// A figure of `rows × columns` time-series panels.
#[derive(Clone, Debug)]
pub struct GridFigure {
    /// Figure title.
    pub title: String,
    /// One heading per column (e.g. "BSMC", "fuzzy BSMC").
    pub column_titles: Vec<String>,
    /// One y-axis label per row, with its unit, e.g. "x [m]".
    pub row_labels: Vec<String>,
    /// x-axis label of the bottom row, e.g. "t [s]".
    pub x_label: String,
    /// Time range of every panel.
    pub x_range: Range<f64>,
    /// `cells[row][column]`: the lines of one panel.
    pub cells: Vec<Vec<Panel>>,
}

/// Height of the legend strip and the column headings, px.
const STRIP_PX: u32 = 36;

impl GridFigure {
    /// The y range of each row: all lines of all its columns, padded.
    fn row_range(&self, row: usize) -> Range<f64> {
        padded_range(
            self.cells[row]
                .iter()
                .flatten()
                .flat_map(|l| l.points.iter().map(|p| p.1)),
        )
    }

    /// Every distinct (label, colour, dash) once, in order of first appearance.
    fn legend(&self) -> Vec<(String, RGBColor, bool)> {
        let mut entries: Vec<(String, RGBColor, bool)> = Vec::new();
        for line in self.cells.iter().flatten().flatten() {
            if !entries.iter().any(|e| e.0 == line.label) {
                entries.push((line.label.clone(), line.color, line.dashed));
            }
        }
        entries
    }

    /// Draws the figure onto `root` (any plotters backend).
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, 26))?;
        let (_, h) = body.dim_in_pixel();
        let (body, legend) = body.split_vertically(h.saturating_sub(STRIP_PX));
        let (header, panels) = body.split_vertically(STRIP_PX);
        let columns = self.column_titles.len().max(1);
        let rows = self.cells.len().max(1);
        for (cell, title) in header
            .split_evenly((1, columns))
            .iter()
            .zip(&self.column_titles)
        {
            cell.titled(title, (FONT, 22).into_font().style(FontStyle::Bold))?;
        }
        let areas = panels.split_evenly((rows, columns));
        for (row, lines_of_row) in self.cells.iter().enumerate() {
            let y_range = self.row_range(row);
            for (col, lines) in lines_of_row.iter().enumerate() {
                let area = &areas[row * columns + col];
                let bottom = row + 1 == rows;
                self.draw_panel(area, row, bottom, y_range.clone(), lines)?;
            }
        }
        draw_legend(&legend, &self.legend())
    }

    fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        row: usize,
        bottom: bool,
        y_range: Range<f64>,
        lines: &[Line<(f64, f64)>],
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let y_span = y_range.end - y_range.start;
        let x_span = self.x_range.end - self.x_range.start;
        let mut chart = ChartBuilder::on(area)
            .margin_top(6)
            .margin_right(30)
            .margin_left(6)
            .x_label_area_size(if bottom { 44 } else { 24 })
            .y_label_area_size(78)
            .build_cartesian_2d(self.x_range.clone(), y_range)?;
        let y_fmt = move |v: &f64| tick_label(*v, y_span);
        let x_fmt = move |v: &f64| tick_label(*v, x_span);
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(self.row_labels.get(row).map_or("", String::as_str))
            .light_line_style(TRANSPARENT)
            .bold_line_style(BLACK.mix(0.12))
            .y_label_formatter(&y_fmt)
            .x_label_formatter(&x_fmt)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .y_labels(5)
            .x_labels(11);
        if bottom {
            mesh.x_desc(self.x_label.as_str());
        }
        mesh.draw()?;
        for line in lines {
            if line.dashed {
                chart.draw_series(DashedLineSeries::new(
                    stride(&line.points, 300),
                    8,
                    5,
                    line.color.stroke_width(2),
                ))?;
            } else {
                chart.draw_series(LineSeries::new(
                    line.points.iter().copied(),
                    line.color.stroke_width(1),
                ))?;
            }
        }
        Ok(())
    }
}

/// Legend entries side by side, centred in `area`: a line sample (dashed or solid) and its text.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor, bool)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font: TextStyle = (FONT, 18).into_font().into();
    let widths: Vec<i32> = entries
        .iter()
        .map(|e| {
            area.estimate_text_size(&e.0, &font)
                .map_or(100, |(w, _)| w as i32)
        })
        .collect();
    let (w, h) = area.dim_in_pixel();
    let sample = 40;
    let gap = 28;
    let total: i32 = widths.iter().map(|tw| sample + 8 + tw + gap).sum::<i32>() - gap;
    let mut x = ((w as i32 - total) / 2).max(4);
    let y = h as i32 / 2;
    for (entry, tw) in entries.iter().zip(&widths) {
        let style = entry.1.stroke_width(if entry.2 { 2 } else { 3 });
        if entry.2 {
            for k in (0..sample).step_by(12) {
                area.draw(&PathElement::new(
                    vec![(x + k, y), (x + (k + 7).min(sample), y)],
                    style,
                ))?;
            }
        } else {
            area.draw(&PathElement::new(vec![(x, y), (x + sample, y)], style))?;
        }
        area.draw(&Text::new(
            entry.0.clone(),
            (x + sample + 8, y),
            font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        x += sample + 8 + tw + gap;
    }
    Ok(())
}
