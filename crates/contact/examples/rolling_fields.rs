//! Print the derived rolling fields of a few contact pairs and their first bracket:
//! `cargo run -p contact --release --example rolling_fields`.

use contact::rolling::ContactPair;
use contact::surface::Surface;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let pairs = [
        (
            "sphere-plane (r_f = 1.375)",
            ContactPair::sphere_plane(1.375)?,
        ),
        (
            "sphere-sphere (1.375 on 4.25)",
            ContactPair::sphere_sphere(1.375, 4.25)?,
        ),
        (
            "ellipsoid (2, 1.4, 1) on plane",
            ContactPair::new(
                Surface::Ellipsoid {
                    a: 2.0,
                    b: 1.4,
                    c: 1.0,
                },
                Surface::Plane,
            )?,
        ),
    ];
    for (name, p) in pairs {
        let t = std::time::Instant::now();
        let sys = p.rolling_system(name)?;
        let g3 = sys.bracket_of(0, 1)?;
        println!("== {name} (built + [g1,g2] in {:?})", t.elapsed());
        for (i, f) in sys.fields().iter().enumerate() {
            println!("g{}: {:?}", i + 1, sys.show(f));
        }
        let s = sys.show(&g3);
        let size: usize = g3.components().iter().map(|e| e.size()).sum();
        println!(
            "[g1,g2] ({size} nodes): {:?}",
            if size < 400 {
                s
            } else {
                vec!["(large)".into()]
            }
        );
    }
    Ok(())
}
