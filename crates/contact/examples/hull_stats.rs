//! Hull-search statistics for the Table 6.3 grasp: `cargo run -p contact --release --example hull_stats`.
use contact::closure::{grasp_quality, QualityOptions};
use contact::table63::{table_6_3, BALL_RADIUS};
use contact::ContactModel;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let o = QualityOptions {
        torque_scale: BALL_RADIUS,
        ..Default::default()
    };
    for m in [ContactModel::Pcwf, ContactModel::Sf, ContactModel::Cf] {
        let t = std::time::Instant::now();
        let q = grasp_quality(&table_6_3(m), &o)?;
        println!("{m:?}: {q:?} in {:?}", t.elapsed());
    }
    Ok(())
}
