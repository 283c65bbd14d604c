#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Systems: built-ins, TOML files, the car's brackets (§4.1.4), errors with locations.

use lie::system::System;

#[test]
fn car_brackets_print() {
    let car = System::builtin("car").unwrap();
    let g3 = car.bracket_of(0, 1).unwrap();
    println!("g3 = {:?}", car.show(&g3));
    let g4 = car.bracket_field(&lie::hall::Bracket::Br(Box::new(lie::hall::Bracket::Gen(0)), Box::new(lie::hall::Bracket::Br(Box::new(lie::hall::Bracket::Gen(0)), Box::new(lie::hall::Bracket::Gen(1)))))).unwrap();
    println!("g4 = {:?}", car.show(&g4));
    let g5 = car.bracket_field(&lie::hall::Bracket::Br(Box::new(lie::hall::Bracket::Gen(1)), Box::new(lie::hall::Bracket::Br(Box::new(lie::hall::Bracket::Gen(0)), Box::new(lie::hall::Bracket::Gen(1)))))).unwrap();
    println!("g5 = {:?}", car.show(&g5));
    for n in ["sphere-plane", "sphere-sphere", "brockett", "unicycle", "chained5"] {
        let s = System::builtin(n).unwrap();
        let g3 = s.bracket_of(0, 1).unwrap();
        println!("{n}: g3 = {:?}", s.show(&g3));
    }
}
