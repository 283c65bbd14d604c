//! Prints build times and sizes of P. Hall coordinates (a quick look, not a benchmark).
use lie::coords::PHallCoords;
use lie::hall::HallBasis;
use std::time::Instant;

fn main() -> Result<(), lie::LieError> {
    for (m, k) in [(2, 3), (2, 5), (2, 8), (3, 6)] {
        let t = Instant::now();
        let b = HallBasis::new(m, k)?;
        let pc = PHallCoords::new(&b)?;
        println!(
            "m={m} k={k}: s={} Q terms={} build {:?}",
            pc.len(),
            pc.q_term_count(),
            t.elapsed()
        );
    }
    let pc = PHallCoords::new(&HallBasis::new(2, 3)?)?;
    for r in 0..pc.len() {
        println!("{}", pc.q_row_string(r));
    }
    Ok(())
}
