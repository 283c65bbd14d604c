//! Run one experiment file and print its metrics as JSON:
//! `cargo run -p testbed --release --example experiment -- examples/FILE.toml`
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: experiment FILE.toml")?;
    let text = std::fs::read_to_string(&path)?;
    let exp = testbed::Experiment::from_toml_str(&text)?;
    let (log, outcome) = exp.run(|k, n, what| eprintln!("[{k}/{n}] {what}"))?;
    for e in &log.events {
        eprintln!("event: {e}");
    }
    for p in &log.procedures {
        eprintln!(
            "{}: achieved {:.4} of {:.4}, stop: {}",
            p.name, p.achieved, p.target, p.stop
        );
        for n in &p.notes {
            eprintln!("    {n}");
        }
    }
    println!("{}", serde_json::to_string_pretty(&outcome)?);
    Ok(())
}
