//! The report written by `manip run`: `results.json`, one SVG per figure and `index.html`,
//! written to a temporary directory and moved into place so that an interrupted run leaves the
//! previous report intact (issue 8).

use crate::error::CliError;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

/// One figure: an SVG document with its file name and caption.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File name inside the report directory (`car-paths.svg`).
    pub file: String,
    /// The SVG document.
    pub svg: String,
    /// Caption, plain text, naming the dissertation figure it remakes.
    pub caption: String,
}

/// A table: header row and body rows, plain text cells.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// Column headings.
    pub header: Vec<String>,
    /// Body rows.
    pub rows: Vec<Vec<String>>,
}

/// One section of the report: some text, figures, an optional table and its results.
#[derive(Debug, Clone)]
pub struct Section {
    /// Identifier used as the key in `results.json` and as the HTML anchor.
    pub id: String,
    /// Heading.
    pub title: String,
    /// Paragraphs of plain text.
    pub text: Vec<String>,
    /// The figures.
    pub figures: Vec<Figure>,
    /// An optional table.
    pub table: Option<Table>,
    /// Machine-readable results of the section.
    pub results: Value,
}

/// The whole report.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// The sections, in order.
    pub sections: Vec<Section>,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Report {
    /// The `results.json` document: one key per section plus the figure list.
    pub fn results_json(&self) -> Value {
        let mut sections = serde_json::Map::new();
        for s in &self.sections {
            sections.insert(
                s.id.clone(),
                json!({
                    "title": s.title,
                    "figures": s.figures.iter().map(|f| f.file.clone()).collect::<Vec<_>>(),
                    "results": s.results,
                }),
            );
        }
        json!({
            "generator": concat!("manip ", env!("CARGO_PKG_VERSION")),
            "sections": Value::Object(sections),
        })
    }

    /// The `index.html` page: self-contained except for the SVG files next to it.
    pub fn index_html(&self) -> String {
        let mut h = String::new();
        h.push_str(concat!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">",
            "<title>manip report</title><style>",
            "body{font-family:sans-serif;max-width:64em;margin:2em auto;padding:0 1em;color:#222}",
            "figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}",
            "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.2em .6em}",
            "nav a{margin-right:1em}</style></head><body>\n",
            "<h1>manip: the dissertation's figures and tables, remade</h1>\n<nav>"
        ));
        for s in &self.sections {
            let _ = write!(h, "<a href=\"#{}\">{}</a>", escape(&s.id), escape(&s.title));
        }
        h.push_str("</nav>\n");
        for s in &self.sections {
            let _ = writeln!(
                h,
                "<section id=\"{}\"><h2>{}</h2>",
                escape(&s.id),
                escape(&s.title)
            );
            for p in &s.text {
                let _ = writeln!(h, "<p>{}</p>", escape(p));
            }
            if let Some(t) = &s.table {
                h.push_str("<table><tr>");
                for c in &t.header {
                    let _ = write!(h, "<th>{}</th>", escape(c));
                }
                h.push_str("</tr>\n");
                for r in &t.rows {
                    h.push_str("<tr>");
                    for c in r {
                        let _ = write!(h, "<td>{}</td>", escape(c));
                    }
                    h.push_str("</tr>\n");
                }
                h.push_str("</table>\n");
            }
            for f in &s.figures {
                let _ = writeln!(
                    h,
                    "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
                    escape(&f.file),
                    escape(&f.caption),
                    escape(&f.caption)
                );
            }
            h.push_str("</section>\n");
        }
        h.push_str("</body></html>\n");
        h
    }

    /// Write the report into `out`, replacing what was there only once everything is written.
    pub fn write(&self, out: &Path) -> Result<(), CliError> {
        let io = |what: &str, p: &Path, e: std::io::Error| {
            CliError::internal(format!("{what} {}: {e}", p.display()))
        };
        let name = out
            .file_name()
            .ok_or_else(|| {
                CliError::input(format!(
                    "--out {}: expected a directory name",
                    out.display()
                ))
            })?
            .to_string_lossy()
            .into_owned();
        let parent = match out.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent).map_err(|e| io("creating", &parent, e))?;
        let pid = std::process::id();
        let tmp = parent.join(format!(".{name}.tmp-{pid}"));
        let old = parent.join(format!(".{name}.old-{pid}"));
        if tmp.exists() {
            fs::remove_dir_all(&tmp).map_err(|e| io("removing", &tmp, e))?;
        }
        fs::create_dir_all(&tmp).map_err(|e| io("creating", &tmp, e))?;
        let result = (|| {
            for s in &self.sections {
                for f in &s.figures {
                    let p = tmp.join(&f.file);
                    fs::write(&p, &f.svg).map_err(|e| io("writing", &p, e))?;
                }
            }
            let results =
                serde_json::to_string_pretty(&self.results_json()).map_err(CliError::internal)?;
            let p = tmp.join("results.json");
            fs::write(&p, results).map_err(|e| io("writing", &p, e))?;
            let p = tmp.join("index.html");
            fs::write(&p, self.index_html()).map_err(|e| io("writing", &p, e))?;
            Ok(())
        })();
        if let Err(e) = result {
            let _ = fs::remove_dir_all(&tmp);
            return Err(e);
        }
        if out.exists() {
            fs::rename(out, &old).map_err(|e| io("moving aside", out, e))?;
        }
        if let Err(e) = fs::rename(&tmp, out) {
            // Put the previous report back before failing.
            let _ = fs::rename(&old, out);
            return Err(io("moving into place", out, e));
        }
        if old.exists() {
            fs::remove_dir_all(&old).map_err(|e| io("removing", &old, e))?;
        }
        Ok(())
    }
}
