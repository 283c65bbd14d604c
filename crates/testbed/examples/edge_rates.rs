//! Edge detection rates (§6.3.2, Fig 6.18) over noisy simulated approaches of fingertip 3 up the
//! cube's +x face to its top edge: `cargo run --release -p testbed --example edge_rates -- [N]`.
//! Prints one JSON line per noise level.

use testbed::edge::{edge_rates, ApproachConfig, EdgeRule};
use testbed::Bench;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(200);
    let bench = Bench::cube();
    let rule = EdgeRule::default();
    for noise in [0.005, 0.05, 0.2, 0.5] {
        let r = edge_rates(
            &bench,
            rule,
            ApproachConfig {
                approaches: n,
                noise,
                ..ApproachConfig::default()
            },
        )?;
        let mean = r.detect_distance.iter().sum::<f64>() / r.detect_distance.len().max(1) as f64;
        let min = r
            .detect_distance
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let max = r
            .detect_distance
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        println!(
            "{}",
            serde_json::json!({
                "approaches": n, "noise_v": noise, "rule": rule,
                "false_positives": r.false_positives, "false_negatives": r.false_negatives,
                "fp_rate": r.fp_rate, "fn_rate": r.fn_rate,
                "detect_distance_in": {"mean": mean, "min": min, "max": max},
                "sample_fp": r.sample_fp, "sample_fn": r.sample_fn,
            })
        );
    }
    Ok(())
}
