//! The replay of one manipulation run shown on the report page (issue 8).
//!
//! [`Replay`] is the player's whole input: a list of [`Frame`]s, each a snapshot of the bench at
//! one time — the four arms as polylines of joint positions, the fingertips as spheres, the object
//! (ball or cube) with its pose. It depends on nothing else in the workspace, so any run log can be
//! converted into it (the test bed's run log is to be converted by the `manip run` suite step
//! that runs a manipulation). The whole replay is embedded in the page, so keep it to a few
//! thousand frames (subsample a fine-stepped log).
//!
//! [`player_html`] turns a replay into an HTML fragment for `index.html`: two inline SVG views
//! (top, x–y, and side, x–z), play/pause and a time slider, the replay as JSON inside a
//! `<script type="application/json">` element and the player script (`replay_player.js`,
//! inlined). Nothing is fetched at run time and no third-party code is used.
//!
//! The script reports what it drew in `#replay-status` (`data-replay-ok`, `data-frame`,
//! `data-object`, `data-fingertips`), and a URL hash `#frame=N` selects frame `N` on load; the
//! headless-browser test (tests/report_browser.rs) reads both.

use crate::error::CliError;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// The player script, inlined into the page.
const PLAYER_JS: &str = include_str!("replay_player.js");

/// A replay of one run: what the page's player draws.
///
/// All lengths are in [`Replay::units`] (inches for the test bed's models), all positions in
/// one world frame whose z axis points up (the side view looks along +y, the top view down −z).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Replay {
    /// Heading shown above the player ("rotate the ball 90° about z").
    pub title: String,
    /// Length unit of every coordinate, shown on the axes ("in").
    pub units: String,
    /// Snapshots in time order (non-decreasing `t`); at least one.
    pub frames: Vec<Frame>,
}

/// The bench at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frame {
    /// Time since the start of the run, seconds.
    pub t: f64,
    /// One polyline per arm: the joint positions from the base to the wrist or fingertip.
    /// Each arm needs at least one point.
    pub arms: Vec<Vec<[f64; 3]>>,
    /// The fingertips (spheres); the i-th is drawn in the i-th arm's colour.
    pub fingertips: Vec<Fingertip>,
    /// The object being manipulated.
    pub object: Object,
    /// What is happening now ("lift", "bracket twist 3/4", "slip corrected"), shown under the views.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// A spherical fingertip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fingertip {
    /// Centre of the sphere.
    pub centre: [f64; 3],
    /// Radius, > 0.
    pub radius: f64,
}

/// The shape of the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectKind {
    /// A sphere; [`Object::size`] is its radius. Drawn as a circle with its body axes, so that
    /// its rotation shows.
    Ball,
    /// A cube; [`Object::size`] is its edge length. Drawn by its 8 corners and 12 edges.
    Cube,
}

/// The object and its pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Object {
    /// Ball or cube.
    pub kind: ObjectKind,
    /// Position of the centre.
    pub centre: [f64; 3],
    /// Orientation: the rotation matrix from object to world frame, row by row
    /// (`rotation[i][j]`, column j is the object's j-th axis in world coordinates).
    pub rotation: [[f64; 3]; 3],
    /// Ball: radius; cube: edge length. > 0.
    pub size: f64,
}

/// Tolerance on ‖RᵀR − I‖ (largest entry) for an object's rotation.
const ROTATION_TOL: f64 = 1e-6;

fn finite3(p: &[f64; 3]) -> bool {
    p.iter().all(|v| v.is_finite())
}

impl Replay {
    /// Check that the player can draw this replay: at least one frame, times finite and
    /// non-decreasing, every coordinate finite, radii and sizes positive, rotations orthonormal
    /// with determinant +1 (within 1e-6), no empty arm polyline.
    pub fn check(&self) -> Result<(), CliError> {
        let bad = |i: usize, what: String| {
            CliError::internal(format!("replay '{}', frame {i}: {what}", self.title))
        };
        if self.frames.is_empty() {
            return Err(CliError::internal(format!(
                "replay '{}' has no frames (expected at least one)",
                self.title
            )));
        }
        let mut t_prev = f64::NEG_INFINITY;
        for (i, f) in self.frames.iter().enumerate() {
            if !f.t.is_finite() || f.t < t_prev {
                return Err(bad(
                    i,
                    format!("time {} (expected finite and ≥ the previous {t_prev})", f.t),
                ));
            }
            t_prev = f.t;
            for (a, arm) in f.arms.iter().enumerate() {
                if arm.is_empty() {
                    return Err(bad(i, format!("arm {a} has no points (expected ≥ 1)")));
                }
                if let Some(p) = arm.iter().find(|p| !finite3(p)) {
                    return Err(bad(i, format!("arm {a} has a non-finite point {p:?}")));
                }
            }
            for (k, tip) in f.fingertips.iter().enumerate() {
                if !finite3(&tip.centre) || !tip.radius.is_finite() || tip.radius <= 0.0 {
                    return Err(bad(
                        i,
                        format!(
                            "fingertip {k}: centre {:?}, radius {} (expected finite, radius > 0)",
                            tip.centre, tip.radius
                        ),
                    ));
                }
            }
            let o = &f.object;
            if !finite3(&o.centre) || !o.size.is_finite() || o.size <= 0.0 {
                return Err(bad(
                    i,
                    format!(
                        "object centre {:?}, size {} (expected finite, size > 0)",
                        o.centre, o.size
                    ),
                ));
            }
            let r = &o.rotation;
            let mut err = 0.0_f64;
            for a in 0..3 {
                for b in 0..3 {
                    let dot: f64 = (0..3).map(|k| r[k][a] * r[k][b]).sum();
                    let want = if a == b { 1.0 } else { 0.0 };
                    err = err.max((dot - want).abs());
                }
            }
            let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
            if !r.iter().flatten().all(|v| v.is_finite()) || err > ROTATION_TOL || det <= 0.0 {
                return Err(bad(
                    i,
                    format!(
                        "object rotation {r:?} is not a rotation (|RᵀR − I| = {err:e}, det = {det}; \
                         expected ≤ {ROTATION_TOL:e} and det = +1)"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Duration of the run: last frame time minus first (0 for no frames).
    pub fn duration(&self) -> f64 {
        match (self.frames.first(), self.frames.last()) {
            (Some(a), Some(b)) => b.t - a.t,
            _ => 0.0,
        }
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The replay as JSON safe to place inside a `<script>` element: `<`, `>` and `&` are written
/// as `\u003c`, `\u003e`, `\u0026` (they can occur only inside JSON strings, where the escapes
/// mean the same characters), so no `</script>` can end the element early.
pub fn script_json(replay: &Replay) -> Result<String, CliError> {
    let s = serde_json::to_string(replay).map_err(CliError::internal)?;
    Ok(s.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026"))
}

/// The player as an HTML fragment (a `<section id="replay">`) for `index.html`.
///
/// Fails if the replay does not pass [`Replay::check`].
pub fn player_html(replay: &Replay) -> Result<String, CliError> {
    replay.check()?;
    let data = script_json(replay)?;
    let n = replay.frames.len();
    let mut h = String::new();
    let _ = write!(
        h,
        concat!(
            "<section id=\"replay\"><h2>Replay: {title}</h2>\n",
            "<p>The run seen from the top (x–y) and from the side (x–z); unit of length: {units}. ",
            "Arms are drawn as their joint polylines, fingertips as circles of their radius, ",
            "the object with its body axes (x red, y green, z blue) or its cube edges.</p>\n",
            "<div class=\"replay-controls\">",
            "<button type=\"button\" id=\"replay-play\">Play</button> ",
            "<input type=\"range\" id=\"replay-slider\" min=\"0\" max=\"{max}\" step=\"1\" value=\"0\" ",
            "aria-label=\"frame\"> ",
            "<span id=\"replay-time\"></span></div>\n",
            "<div class=\"replay-views\">",
            "<figure><svg id=\"replay-top\" class=\"replay-view\" xmlns=\"http://www.w3.org/2000/svg\" ",
            "role=\"img\" aria-label=\"top view\"></svg><figcaption>Top view (x right, y up)</figcaption></figure>",
            "<figure><svg id=\"replay-side\" class=\"replay-view\" xmlns=\"http://www.w3.org/2000/svg\" ",
            "role=\"img\" aria-label=\"side view\"></svg><figcaption>Side view (x right, z up)</figcaption></figure>",
            "</div>\n",
            "<p id=\"replay-status\" data-replay-ok=\"false\" data-frames=\"{n}\">",
            "The replay needs JavaScript.</p>\n",
            "<script type=\"application/json\" id=\"replay-data\">{data}</script>\n",
            "<script>\n{js}</script>\n</section>\n"
        ),
        title = escape(&replay.title),
        units = escape(&replay.units),
        max = n.saturating_sub(1),
        n = n,
        data = data,
        js = PLAYER_JS,
    );
    Ok(h)
}

/// CSS of the player, added to the page's `<style>` when a replay is present.
pub const PLAYER_CSS: &str = concat!(
    ".replay-views{display:flex;flex-wrap:wrap;gap:1em}",
    ".replay-views figure{flex:1 1 28em;margin:0}",
    ".replay-view{width:100%;height:auto;border:1px solid #ddd;background:#fff}",
    ".replay-controls input{width:60%;vertical-align:middle}",
    "#replay-status{font-family:monospace;font-size:90%}"
);
