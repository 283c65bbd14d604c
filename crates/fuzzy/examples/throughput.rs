//! CPU-time throughput of the slip controller per defuzzifier (a load-independent companion
//! of `benches/engine.rs` for a shared machine): `cargo run --release --example throughput`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use fuzzy::{Defuzzifier, SlipController};
use std::hint::black_box;

/// User + system CPU seconds of this process (Linux /proc; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    let Some(after) = stat.rsplit(')').next() else {
        return 0.0;
    };
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|s| s.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0 // utime, stime in clock ticks (USER_HZ = 100)
}

#[path = "../tests/common/c_fuzzy_ctlr.rs"]
mod c_ctlr;
use c_ctlr::c_fuzzy_controller;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2_000_000);
    let base = SlipController::ball().unwrap();
    let pts: Vec<(f64, f64)> = (0..64)
        .map(|i| {
            let f = 4.2 * ((i * 37) % 64) as f64 / 63.0;
            let x = 27.9 + 3.2 * ((i * 11) % 64) as f64 / 63.0;
            (f, x)
        })
        .collect();
    let only = std::env::args().nth(2);
    if only.is_none() {
        // floor: a literal transcription of fuzzy_ctlr.c (no data model, no trace)
        let t0 = cpu_seconds();
        let mut acc = 0.0;
        for k in 0..n {
            let (f, x) = pts[k & 63];
            acc += c_fuzzy_controller(black_box(f), black_box(x), false, 1.0);
        }
        let dt = cpu_seconds() - t0;
        black_box(acc);
        println!(
            "{:>22}: {:8.1} ns/inference (CPU time)",
            "fuzzy_ctlr.c in Rust",
            dt / n as f64 * 1e9
        );
    }
    for name in ["clipped-area-centroid", "centroid", "bisector", "mom"] {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let def = Defuzzifier::from_name(name).unwrap();
        let ctrl = SlipController::new(base.engine().with_defuzzifier(&def).unwrap()).unwrap();
        let mut s = ctrl.scratch();
        let t0 = cpu_seconds();
        let mut acc = 0.0;
        for k in 0..n {
            let (f, x) = pts[k & 63];
            acc += ctrl.dx(black_box(f), black_box(x), &mut s).unwrap();
        }
        let dt = cpu_seconds() - t0;
        black_box(acc);
        println!(
            "{name:>22}: {:8.1} ns/inference (CPU time), {:.2e} inferences/s",
            dt / n as f64 * 1e9,
            n as f64 / dt
        );
    }
}
