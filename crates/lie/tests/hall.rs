#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Tests of the P. Hall and Lyndon bases (Def 3.2.7–3.2.8, Witt's formula [Reu93]).

use lie::hall::{witt_dimension, Bracket, HallBasis};

const WITT_M2: [usize; 8] = [2, 1, 2, 3, 6, 9, 18, 30];
const WITT_M3: [usize; 8] = [3, 3, 8, 18, 48, 116, 312, 810];
const WITT_M4: [usize; 8] = [4, 6, 20, 60, 204, 670, 2340, 8160];

#[test]
fn witt_formula_values() {
    for (l, &d) in WITT_M2.iter().enumerate() {
        assert_eq!(witt_dimension(2, l + 1), Some(d));
    }
    for (l, &d) in WITT_M3.iter().enumerate() {
        assert_eq!(witt_dimension(3, l + 1), Some(d));
    }
    for (l, &d) in WITT_M4.iter().enumerate() {
        assert_eq!(witt_dimension(4, l + 1), Some(d));
    }
}

#[test]
fn hall_counts_match_witt_m2_m3_m4_to_length_8() {
    for (m, table) in [(2, WITT_M2), (3, WITT_M3), (4, WITT_M4)] {
        let b = HallBasis::new(m, 8).unwrap();
        assert_eq!(b.counts_by_length(), table.to_vec(), "P. Hall, m = {m}");
        let l = HallBasis::lyndon(m, 8).unwrap();
        assert_eq!(l.counts_by_length(), table.to_vec(), "Lyndon, m = {m}");
    }
    for m in 1..=5 {
        let b = HallBasis::new(m, 6).unwrap();
        for len in 1..=6 {
            assert_eq!(
                b.range_of_length(len).len(),
                witt_dimension(m, len).unwrap(),
                "m = {m}, length {len}"
            );
        }
    }
}

#[test]
fn dissertation_order_m2() {
    let b = HallBasis::new(2, 4).unwrap();
    let labels = b.labels();
    assert_eq!(
        &labels[..5],
        &["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]", "[g2,[g1,g2]]"]
    );
    assert_eq!(
        &labels[5..],
        &[
            "[g1,[g1,[g1,g2]]]",
            "[g2,[g1,[g1,g2]]]",
            "[g2,[g2,[g1,g2]]]"
        ]
    );
    let e4 = &b.elements()[3];
    assert_eq!((e4.left, e4.right, e4.length), (Some(0), Some(2), 3));
}

#[test]
fn hall_conditions_hold() {
    // Every element satisfies condition 3 after Def 3.2.8, lengths are sorted, factors precede.
    let b = HallBasis::new(3, 6).unwrap();
    let el = b.elements();
    for (idx, e) in el.iter().enumerate() {
        assert_eq!(e.tree.length(), e.length);
        assert_eq!(e.tree.label(), e.label);
        assert_eq!(b.index_of(&e.tree), Some(idx));
        if idx > 0 {
            assert!(el[idx - 1].length <= e.length);
        }
        if let (Some(i), Some(j)) = (e.left, e.right) {
            assert!(i < j && j < idx);
            if let Some(l) = el[j].left {
                assert!(l <= i);
            }
            assert_eq!(e.length, el[i].length + el[j].length);
        }
    }
}

#[test]
fn lyndon_m2_begins_as_documented() {
    let b = HallBasis::lyndon(2, 4).unwrap();
    let labels = b.labels();
    assert_eq!(
        &labels[..5],
        &["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]", "[[g1,g2],g2]"]
    );
    for e in b.elements() {
        // The foliage of a Lyndon element is its Lyndon word: strictly smaller than its rotations.
        let w = e.tree.foliage();
        for r in 1..w.len() {
            let mut rot = w[r..].to_vec();
            rot.extend_from_slice(&w[..r]);
            assert!(w < rot, "{} is not Lyndon", e.label);
        }
    }
}

#[test]
fn parse_round_trip_and_errors() {
    let t = Bracket::parse("[g2, [g1,g2]]").unwrap();
    assert_eq!(t.label(), "[g2,[g1,g2]]");
    assert_eq!(t.length(), 3);
    let b = HallBasis::new(2, 3).unwrap();
    assert_eq!(b.index_of_label("[g2,[g1,g2]]"), Some(4));
    assert_eq!(b.index_of_label("[[g1,g2],g2]"), None);
    assert!(Bracket::parse("[g1,g2").is_err());
    assert!(Bracket::parse("g0").is_err());
    assert!(Bracket::parse("[g1,g2]x").is_err());
}

#[test]
fn invalid_sizes_are_errors() {
    assert!(HallBasis::new(0, 3).is_err());
    assert!(HallBasis::new(2, 0).is_err());
    assert!(HallBasis::new(2, 100).is_err());
    assert!(HallBasis::new(10, 12).is_err());
    assert!(HallBasis::lyndon(0, 3).is_err());
    // m = 1: only g1.
    let b = HallBasis::new(1, 5).unwrap();
    assert_eq!(b.len(), 1);
}
