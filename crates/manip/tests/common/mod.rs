//! Test-only helpers shared by the CLI tests: `manip` runs the built binary, and synthetic
//! replays are built here — never in the product.
#![allow(dead_code, clippy::unwrap_used)]

use manip::replay::{Fingertip, Frame, Object, ObjectKind, Replay};
use std::path::PathBuf;

/// Rotation by `a` about z, row by row.
pub fn rot_z(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// A synthetic run: an object of `kind` (ball radius 1.5 in or cube edge 3 in) at (0, 0, 4) in,
/// lifted 0.5 in/s and turned π/8 rad/s about z for 4 s (41 frames), held by four fingertips
/// (radius 0.5 in) on its equator that turn with it; four straight two-segment arms from
/// stations 10 in out on ±x and ±y, elbow raised 3 in.
pub fn demo(kind: ObjectKind) -> Replay {
    let size = match kind {
        ObjectKind::Ball => 1.5,
        ObjectKind::Cube => 3.0,
    };
    // Centre to the contact: the ball's radius, the cube's half edge.
    let reach = 1.5;
    let tip_r = 0.5;
    let frames = (0..=40)
        .map(|k| {
            let t = 0.1 * f64::from(k);
            let a = t * std::f64::consts::PI / 8.0;
            let centre = [0.0, 0.0, 4.0 + 0.5 * t];
            let mut arms = Vec::new();
            let mut fingertips = Vec::new();
            for i in 0..4 {
                let station = std::f64::consts::FRAC_PI_2 * f64::from(i);
                let base = [10.0 * station.cos(), 10.0 * station.sin(), 0.0];
                let dir = [(station + a).cos(), (station + a).sin()];
                let tip = [
                    centre[0] + (reach + tip_r) * dir[0],
                    centre[1] + (reach + tip_r) * dir[1],
                    centre[2],
                ];
                let elbow = [
                    0.5 * (base[0] + tip[0]),
                    0.5 * (base[1] + tip[1]),
                    0.5 * (base[2] + tip[2]) + 3.0,
                ];
                arms.push(vec![base, elbow, tip]);
                fingertips.push(Fingertip {
                    centre: tip,
                    radius: tip_r,
                });
            }
            Frame {
                t,
                arms,
                fingertips,
                object: Object {
                    kind,
                    centre,
                    rotation: rot_z(a),
                    size,
                },
                note: Some(format!("turn {:.0}°", a.to_degrees())),
            }
        })
        .collect();
    Replay {
        title: "synthetic turn (test data)".into(),
        units: "in".into(),
        frames,
    }
}

/// A fresh empty directory under the system temp dir, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> TempDir {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let p =
            std::env::temp_dir().join(format!("manip-test-{tag}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Equal JSON documents up to a relative 1e-14 in the numbers (serde_json's default float
/// parsing may be off by an ulp).
pub fn json_close(a: &serde_json::Value, b: &serde_json::Value) -> Result<(), String> {
    use serde_json::Value as V;
    fn walk(a: &V, b: &V, path: &mut String) -> Result<(), String> {
        match (a, b) {
            (V::Number(x), V::Number(y)) => {
                let (x, y) = (
                    x.as_f64().unwrap_or(f64::NAN),
                    y.as_f64().unwrap_or(f64::NAN),
                );
                if (x - y).abs() <= 1e-14 * (1.0 + x.abs().max(y.abs())) {
                    Ok(())
                } else {
                    Err(format!("{path}: {x} vs {y}"))
                }
            }
            (V::Array(x), V::Array(y)) if x.len() == y.len() => {
                for (i, (p, q)) in x.iter().zip(y).enumerate() {
                    let n = path.len();
                    path.push_str(&format!("[{i}]"));
                    walk(p, q, path)?;
                    path.truncate(n);
                }
                Ok(())
            }
            (V::Object(x), V::Object(y)) if x.len() == y.len() => {
                for (k, p) in x {
                    let q = y.get(k).ok_or_else(|| format!("{path}.{k} missing"))?;
                    let n = path.len();
                    path.push('.');
                    path.push_str(k);
                    walk(p, q, path)?;
                    path.truncate(n);
                }
                Ok(())
            }
            _ if a == b => Ok(()),
            _ => Err(format!("{path}: {a} vs {b}")),
        }
    }
    walk(a, b, &mut String::new())
}

/// The 8 corners of a cube object, recomputed here as the player script computes them.
pub fn cube_corners(o: &Object) -> [[f64; 3]; 8] {
    let h = 0.5 * o.size;
    let mut out = [[0.0; 3]; 8];
    for (k, c) in out.iter_mut().enumerate() {
        let s = [
            if k & 1 == 0 { -h } else { h },
            if k & 2 == 0 { -h } else { h },
            if k & 4 == 0 { -h } else { h },
        ];
        for i in 0..3 {
            c[i] = o.centre[i]
                + o.rotation[i][0] * s[0]
                + o.rotation[i][1] * s[1]
                + o.rotation[i][2] * s[2];
        }
    }
    out
}

/// Run the built `manip` binary with `args` and collect its output.
pub fn manip(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_manip"))
        .args(args)
        .output()
        .unwrap()
}

/// Bad input: `manip args` exits with 2, says why on stderr and prints nothing on stdout.
pub fn assert_bad_input(args: &[&str]) {
    let o = manip(args);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.stdout.is_empty());
}
