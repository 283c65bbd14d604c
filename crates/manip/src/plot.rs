//! A small, general SVG helper: axes frames, line panels, heat maps with a colour bar, and an
//! atomic file write (temp file + rename). No dependencies; shared by the subcommands.

use std::fmt::Write as _;
use std::path::Path;

/// One line series of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Data points.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour.
    pub colour: String,
}

/// An SVG document being drawn.
#[derive(Debug, Clone)]
pub struct Svg {
    width: f64,
    height: f64,
    body: String,
}

/// A rectangle on the page with data ranges mapped onto it (y up).
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// Left edge (px).
    pub x: f64,
    /// Top edge (px).
    pub y: f64,
    /// Width (px).
    pub w: f64,
    /// Height (px).
    pub h: f64,
    /// Data range on x.
    pub xr: (f64, f64),
    /// Data range on y.
    pub yr: (f64, f64),
}

impl Frame {
    /// Page coordinates of a data point.
    pub fn map(&self, x: f64, y: f64) -> (f64, f64) {
        let u = (x - self.xr.0) / (self.xr.1 - self.xr.0);
        let v = (y - self.yr.0) / (self.yr.1 - self.yr.0);
        (self.x + u * self.w, self.y + (1.0 - v) * self.h)
    }
}

/// Escape text for SVG.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A qualitative palette for series.
pub const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// Diverging blue–white–red colour for t in [0, 1].
pub fn diverging(t: f64) -> String {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let (r, g, b) = if t < 0.5 {
        let s = t / 0.5;
        (
            33.0 + s * (247.0 - 33.0),
            102.0 + s * (247.0 - 102.0),
            172.0 + s * (247.0 - 172.0),
        )
    } else {
        let s = (t - 0.5) / 0.5;
        (
            247.0 + s * (178.0 - 247.0),
            247.0 + s * (24.0 - 247.0),
            247.0 + s * (43.0 - 247.0),
        )
    };
    format!("#{:02x}{:02x}{:02x}", r as u8, g as u8, b as u8)
}

fn tick_label(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

impl Svg {
    /// A blank white page.
    pub fn new(width: f64, height: f64) -> Self {
        Svg {
            width,
            height,
            body: String::new(),
        }
    }

    /// Text at a point (anchor: start, middle, end).
    pub fn text(&mut self, x: f64, y: f64, size: f64, anchor: &str, s: &str) {
        let _ = writeln!(
            self.body,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{size}" text-anchor="{anchor}" font-family="sans-serif">{}</text>"#,
            esc(s)
        );
    }

    /// A filled rectangle.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str) {
        let _ = writeln!(
            self.body,
            r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{fill}"/>"#
        );
    }

    /// A polyline through page points.
    pub fn polyline(&mut self, pts: &[(f64, f64)], stroke: &str, width: f64) {
        let mut p = String::new();
        for (x, y) in pts {
            let _ = write!(p, "{x:.2},{y:.2} ");
        }
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{stroke}" stroke-width="{width}"/>"#,
            p.trim_end()
        );
    }

    /// Axes box with 5 ticks per axis, a title and axis labels.
    pub fn axes(&mut self, f: &Frame, title: &str, xlabel: &str, ylabel: &str) {
        let _ = writeln!(
            self.body,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#333"/>"##,
            f.x, f.y, f.w, f.h
        );
        for k in 0..=4 {
            let t = k as f64 / 4.0;
            let xv = f.xr.0 + t * (f.xr.1 - f.xr.0);
            let (px, _) = f.map(xv, f.yr.0);
            self.polyline(&[(px, f.y + f.h), (px, f.y + f.h + 4.0)], "#333", 1.0);
            self.text(px, f.y + f.h + 15.0, 10.0, "middle", &tick_label(xv));
            let yv = f.yr.0 + t * (f.yr.1 - f.yr.0);
            let (_, py) = f.map(f.xr.0, yv);
            self.polyline(&[(f.x - 4.0, py), (f.x, py)], "#333", 1.0);
            self.text(f.x - 6.0, py + 3.5, 10.0, "end", &tick_label(yv));
        }
        self.text(f.x + f.w / 2.0, f.y - 6.0, 12.0, "middle", title);
        self.text(f.x + f.w / 2.0, f.y + f.h + 30.0, 11.0, "middle", xlabel);
        let (cx, cy) = (f.x - 38.0, f.y + f.h / 2.0);
        let _ = writeln!(
            self.body,
            r#"<text x="{cx:.1}" y="{cy:.1}" font-size="11" text-anchor="middle" font-family="sans-serif" transform="rotate(-90 {cx:.1} {cy:.1})">{}</text>"#,
            esc(ylabel)
        );
    }

    /// A line panel; the series' labels form a legend.
    pub fn line_panel(
        &mut self,
        f: &Frame,
        title: &str,
        xlabel: &str,
        ylabel: &str,
        series: &[Series],
    ) {
        self.axes(f, title, xlabel, ylabel);
        for (
            i,
            Series {
                label,
                points: pts,
                colour,
            },
        ) in series.iter().enumerate()
        {
            let page: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| f.map(x, y)).collect();
            self.polyline(&page, colour, 1.6);
            let lx = f.x + 6.0 + 48.0 * i as f64;
            self.polyline(&[(lx, f.y + 10.0), (lx + 12.0, f.y + 10.0)], colour, 2.0);
            self.text(lx + 14.0, f.y + 13.5, 9.0, "start", label);
        }
    }

    /// A heat map: `z[j][i]` is the cell at column i (x) and row j (y, bottom to top), coloured
    /// over `zr`; `None` cells are grey. A colour bar is drawn to the right.
    pub fn heatmap(
        &mut self,
        f: &Frame,
        title: &str,
        xlabel: &str,
        ylabel: &str,
        z: &[Vec<Option<f64>>],
        zr: (f64, f64),
        zlabel: &str,
    ) {
        let rows = z.len().max(1);
        let cols = z.first().map_or(1, |r| r.len().max(1));
        let (cw, ch) = (f.w / cols as f64, f.h / rows as f64);
        for (j, row) in z.iter().enumerate() {
            for (i, v) in row.iter().enumerate() {
                let fill = match v {
                    Some(v) => diverging((v - zr.0) / (zr.1 - zr.0)),
                    None => "#999999".to_string(),
                };
                let x = f.x + i as f64 * cw;
                let y = f.y + f.h - (j + 1) as f64 * ch;
                self.rect(x, y, cw + 0.3, ch + 0.3, &fill);
            }
        }
        self.axes(f, title, xlabel, ylabel);
        let (bx, bw) = (f.x + f.w + 18.0, 14.0);
        let n = 50;
        for k in 0..n {
            let t = k as f64 / n as f64;
            let y = f.y + f.h - (k + 1) as f64 * f.h / n as f64;
            self.rect(
                bx,
                y,
                bw,
                f.h / n as f64 + 0.3,
                &diverging(t + 0.5 / n as f64),
            );
        }
        for k in 0..=4 {
            let t = k as f64 / 4.0;
            let y = f.y + f.h - t * f.h;
            self.text(
                bx + bw + 4.0,
                y + 3.5,
                10.0,
                "start",
                &tick_label(zr.0 + t * (zr.1 - zr.0)),
            );
        }
        self.text(bx + bw / 2.0, f.y - 6.0, 11.0, "middle", zlabel);
    }

    /// The finished document.
    pub fn finish(&self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
            self.body,
            w = self.width,
            h = self.height
        )
    }
}

/// Write `contents` to `path` atomically: a temporary file beside it, then a rename, so a
/// reader never sees a half-written file.
pub fn write_atomic(path: &Path, contents: &str) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, contents)?;
    match std::fs::rename(&tmp, path) {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}
