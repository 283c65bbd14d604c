//! Line and point plots rendered to SVG with `plotters` (docs/decisions/0002-plotting.md).
//!
//! Every figure of the report and of the `--plot`/`--surface` options goes through here, so the
//! look is the same everywhere and no caller writes SVG by hand.

use crate::error::CliError;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A polyline through the points, shown in the legend.
    Line,
    /// A polyline drawn thin and without a legend entry (outlines, construction lines).
    Outline,
    /// Markers at the points, shown in the legend.
    Points,
}

/// One data series of a plot.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text (ignored for [`Kind::Outline`]).
    pub label: String,
    /// The data, in plot units.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub kind: Kind,
    /// Index into the palette; series with the same index share a colour.
    pub color: usize,
}

impl Series {
    /// A legend-labelled line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Series {
            label: label.into(),
            points,
            kind: Kind::Line,
            color,
        }
    }

    /// A thin unlabelled outline.
    pub fn outline(points: Vec<(f64, f64)>, color: usize) -> Self {
        Series {
            label: String::new(),
            points,
            kind: Kind::Outline,
            color,
        }
    }

    /// Legend-labelled markers.
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Series {
            label: label.into(),
            points,
            kind: Kind::Points,
            color,
        }
    }
}

/// A 2-D plot of several series.
#[derive(Debug, Clone)]
pub struct Plot {
    /// Caption above the plot.
    pub title: String,
    /// Horizontal axis label (with units).
    pub x_label: String,
    /// Vertical axis label (with units).
    pub y_label: String,
    /// The data.
    pub series: Vec<Series>,
    /// Keep one unit the same length on both axes (paths in the plane).
    pub equal_aspect: bool,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

const WIDTH: u32 = 720;
const HEIGHT: u32 = 540;

fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The data range of all series, padded by 5 % (and widened to square cells if asked).
/// A closed interval of plot units.
type Range = (f64, f64);

fn bounds(plot: &Plot) -> Result<(Range, Range), CliError> {
    let mut it = plot.series.iter().flat_map(|s| s.points.iter().copied());
    let first = it
        .next()
        .ok_or_else(|| CliError::internal(format!("plot '{}' has no data", plot.title)))?;
    let (mut x0, mut x1, mut y0, mut y1) = (first.0, first.0, first.1, first.1);
    for (x, y) in it {
        if !x.is_finite() || !y.is_finite() {
            return Err(CliError::internal(format!(
                "plot '{}' has a non-finite point ({x}, {y})",
                plot.title
            )));
        }
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let pad = |a: f64, b: f64| {
        let w = (b - a).abs().max(1e-9 * (1.0 + a.abs()));
        (a - 0.05 * w, b + 0.05 * w)
    };
    let (mut x0, mut x1) = pad(x0, x1);
    let (mut y0, mut y1) = pad(y0, y1);
    if plot.equal_aspect {
        // The drawing area is roughly WIDTH-70 by HEIGHT-80 pixels.
        let (pw, ph) = (f64::from(WIDTH - 70), f64::from(HEIGHT - 80));
        let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        x0 = cx - 0.5 * scale * pw;
        x1 = cx + 0.5 * scale * pw;
        y0 = cy - 0.5 * scale * ph;
        y1 = cy + 0.5 * scale * ph;
    }
    Ok(((x0, x1), (y0, y1)))
}

/// Render the plot to an SVG document.
pub fn render(plot: &Plot) -> Result<String, CliError> {
    let ((x0, x1), (y0, y1)) = bounds(plot)?;
    let mut svg = String::new();
    let draw_err = |e: &dyn std::fmt::Display| {
        CliError::internal(format!("drawing plot '{}': {e}", plot.title))
    };
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&plot.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(52)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| draw_err(&e))?;
        chart
            .configure_mesh()
            .x_desc(&plot.x_label)
            .y_desc(&plot.y_label)
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| draw_err(&e))?;
        let mut any_label = false;
        for s in &plot.series {
            let c = color(s.color);
            match s.kind {
                Kind::Line => {
                    any_label = true;
                    chart
                        .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(2)))
                        .map_err(|e| draw_err(&e))?
                        .label(s.label.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                        });
                }
                Kind::Outline => {
                    chart
                        .draw_series(LineSeries::new(s.points.iter().copied(), c.mix(0.6)))
                        .map_err(|e| draw_err(&e))?;
                }
                Kind::Points => {
                    any_label = true;
                    chart
                        .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, c.filled())))
                        .map_err(|e| draw_err(&e))?
                        .label(s.label.clone())
                        .legend(move |(x, y)| Circle::new((x + 9, y), 4, c.filled()));
                }
            }
        }
        if any_label {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.3))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(|e| draw_err(&e))?;
        }
        root.present().map_err(|e| draw_err(&e))?;
    }
    Ok(svg)
}
