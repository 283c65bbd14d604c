#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Force closure and ε on the Table 6.3 grasp and textbook cases.

use contact::closure::{grasp_quality, QualityOptions};
use contact::grasp::Contact;
use contact::table63::{contact_from_point_normal, table_6_3, BALL_RADIUS};
use contact::{ContactModel, Friction};
use nalgebra::Vector3;

fn opts(mu: f64) -> QualityOptions {
    QualityOptions {
        friction: Friction {
            mu,
            torsion: 0.1,
            rolling: 0.1,
        },
        edges: 8,
        torque_scale: BALL_RADIUS,
    }
}

#[test]
fn table_6_3_ranks_per_model() {
    let want = [
        (ContactModel::Fpc, 2),
        (ContactModel::Pcwf, 6),
        (ContactModel::Sf, 6),
        (ContactModel::Cf, 6),
    ];
    for (m, r) in want {
        let q = grasp_quality(&table_6_3(m), &opts(0.5)).unwrap();
        assert_eq!(q.rank, r, "{m:?}");
    }
}

#[test]
fn table_6_3_force_closure_pcwf_not_fpc() {
    let q = grasp_quality(&table_6_3(ContactModel::Pcwf), &opts(0.5)).unwrap();
    assert!(q.force_closure && q.epsilon > 0.0, "{q:?}");
    let q = grasp_quality(&table_6_3(ContactModel::Fpc), &opts(0.5)).unwrap();
    assert!(!q.force_closure && q.epsilon == 0.0, "{q:?}");
    // SF and CF add wrenches, so ε can only grow.
    let e_p = grasp_quality(&table_6_3(ContactModel::Pcwf), &opts(0.5))
        .unwrap()
        .epsilon;
    let e_s = grasp_quality(&table_6_3(ContactModel::Sf), &opts(0.5))
        .unwrap()
        .epsilon;
    let e_c = grasp_quality(&table_6_3(ContactModel::Cf), &opts(0.5))
        .unwrap()
        .epsilon;
    assert!(e_s >= e_p - 1e-9 && e_c >= e_s - 1e-9, "{e_p} {e_s} {e_c}");
}

#[test]
fn epsilon_grows_with_friction() {
    let mut last = 0.0;
    for mu in [0.1, 0.3, 0.5, 0.8] {
        let e = grasp_quality(&table_6_3(ContactModel::Pcwf), &opts(mu))
            .unwrap()
            .epsilon;
        assert!(e > last, "mu {mu}: {e} <= {last}");
        last = e;
    }
}

fn antipodal(model: ContactModel) -> Vec<Contact> {
    [1.0, -1.0]
        .iter()
        .map(|&s| {
            contact_from_point_normal(
                &Vector3::new(s, 0.0, 0.0),
                &Vector3::new(s, 0.0, 0.0),
                model,
            )
            .unwrap()
        })
        .collect()
}

#[test]
fn two_antipodal_point_contacts_are_not_force_closure_but_soft_fingers_are() {
    // [MLS94] §5.4: two PCwF contacts cannot resist a torque about the line through them;
    // two soft fingers can.
    let o = QualityOptions {
        friction: Friction {
            mu: 0.5,
            torsion: 0.2,
            rolling: 0.1,
        },
        edges: 8,
        torque_scale: 1.0,
    };
    let q = grasp_quality(&antipodal(ContactModel::Pcwf), &o).unwrap();
    assert!(!q.force_closure, "{q:?}");
    let q = grasp_quality(&antipodal(ContactModel::Sf), &o).unwrap();
    assert!(q.force_closure, "{q:?}");
}

#[test]
fn epsilon_of_a_frictionless_octahedron_grasp() {
    // Six frictionless contacts, one at each face centre of a cube, cannot resist torques:
    // not force closure. A ring of such contacts with friction is.
    let mut cs = Vec::new();
    for k in 0..3 {
        for s in [1.0, -1.0] {
            let mut n = Vector3::zeros();
            n[k] = s;
            cs.push(contact_from_point_normal(&n, &n, ContactModel::Fpc).unwrap());
        }
    }
    let o = QualityOptions {
        friction: Friction::default(),
        edges: 8,
        torque_scale: 1.0,
    };
    assert!(!grasp_quality(&cs, &o).unwrap().force_closure);
    let cs: Vec<_> = cs
        .iter()
        .map(|c| Contact {
            g_oc: c.g_oc,
            model: ContactModel::Pcwf,
        })
        .collect();
    let q = grasp_quality(&cs, &o).unwrap();
    assert!(q.force_closure, "{q:?}");
}

#[test]
fn bad_friction_is_an_error() {
    let o = QualityOptions {
        friction: Friction {
            mu: -1.0,
            torsion: 0.0,
            rolling: 0.0,
        },
        edges: 8,
        torque_scale: 1.0,
    };
    assert!(grasp_quality(&table_6_3(ContactModel::Pcwf), &o).is_err());
}

#[test]
fn search_agrees_with_the_full_hull() {
    use contact::closure::primitive_wrenches;
    use contact::hull::{boundary_distance, convex_hull};
    for (m, mu) in [
        (ContactModel::Pcwf, 0.5),
        (ContactModel::Pcwf, 0.2),
        (ContactModel::Sf, 0.4),
    ] {
        let o = QualityOptions {
            edges: 4,
            ..opts(mu)
        };
        let w: Vec<nalgebra::DVector<f64>> = primitive_wrenches(&table_6_3(m), &o)
            .unwrap()
            .iter()
            .map(|v| nalgebra::DVector::from_column_slice(v.as_slice()))
            .collect();
        let full = convex_hull(&w, 1e-6)
            .unwrap()
            .inner_distance(&nalgebra::DVector::zeros(6));
        let (s, _) = boundary_distance(&w, &nalgebra::DVector::zeros(6), 1e-6).unwrap();
        assert!(
            (full - s).abs() < 1e-6,
            "{m:?} mu {mu}: full {full} search {s}"
        );
    }
}

#[test]
fn epsilon_is_below_every_sampled_support() {
    // The ball of radius ε lies in the hull, so every direction's support h(d) ≥ ε; and the
    // smallest sampled support is not far above ε.
    use contact::closure::primitive_wrenches;
    let o = opts(0.5);
    let cs = table_6_3(ContactModel::Pcwf);
    let e = grasp_quality(&cs, &o).unwrap().epsilon;
    let w = primitive_wrenches(&cs, &o).unwrap();
    let mut s = 99u64;
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut min_h = f64::INFINITY;
    for _ in 0..20000 {
        let d = nalgebra::Vector6::from_fn(|_, _| rnd()).normalize();
        let h = w
            .iter()
            .map(|x| x.dot(&d))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(h >= e - 1e-6, "support {h} < ε {e}");
        min_h = min_h.min(h);
    }
    assert!(min_h < 1.5 * e, "sampled min support {min_h}, ε {e}");
}
