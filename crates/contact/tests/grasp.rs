#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Grasp map, hand Jacobian, Eq 3.19/3.20 and Eq 3.27/3.28.

use contact::grasp::{
    fixed_contact_rates, grasp_map, hand_jacobian, rank, relative_contact_velocity,
    rolling_joint_rates, rolling_joint_rates_hand, Finger,
};
use contact::se3::adjoint;
use contact::table63::table_6_3;
use contact::ContactModel;
use nalgebra::{DMatrix, Isometry3, Matrix6, Vector3, Vector6};
use proptest::prelude::*;

fn iso(t: [f64; 3], r: [f64; 3]) -> Isometry3<f64> {
    Isometry3::new(Vector3::from(t), Vector3::from(r))
}

fn jac(seed: u64) -> Matrix6<f64> {
    let mut s = seed;
    Matrix6::from_fn(|i, j| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5 + if i == j { 2.0 } else { 0.0 }
    })
}

#[test]
fn fpc_grasp_map_of_table_6_3_is_the_inward_normals() {
    let g = grasp_map(&table_6_3(ContactModel::Fpc));
    assert_eq!(g.shape(), (6, 4));
    // v_o = −π/2, π/2, 0, −π: contacts at −y, +y, +x, −x; normals into the ball.
    let want = [
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
    ];
    for (j, w) in want.iter().enumerate() {
        for k in 0..3 {
            assert!(
                (g[(k, j)] - w[k]).abs() < 1e-12,
                "column {j}: {}",
                g.column(j)
            );
            assert!(g[(k + 3, j)].abs() < 1e-12);
        }
    }
    assert_eq!(rank(&g, 1e-9), 2);
}

#[test]
fn hand_jacobian_is_block_diagonal() {
    let fingers: Vec<Finger> = (0..4)
        .map(|i| Finger {
            g_sc: iso([1.0 + i as f64, 0.5, 2.0], [0.1, 0.2 * i as f64, 0.0]),
            model: ContactModel::Sf,
            jacobian: DMatrix::from_column_slice(6, 6, jac(i).as_slice()),
        })
        .collect();
    let jh = hand_jacobian(&fingers).unwrap();
    assert_eq!(jh.shape(), (16, 24));
    assert!(jh.view((0, 6), (4, 18)).abs().max() == 0.0);
    let bad = Finger {
        jacobian: DMatrix::zeros(5, 6),
        ..fingers[0].clone()
    };
    assert!(hand_jacobian(&[bad]).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// With CF contacts (all six directions constrained) Eq 3.19 makes each finger move
    /// rigidly with the object: J θ̇ = Ad_{g_so} V^b (spatial velocity of the object in S).
    #[test]
    fn fixed_contact_carries_the_object(v in proptest::array::uniform6(-1.0f64..1.0), seed in 0u64..1000) {
        let contacts = table_6_3(ContactModel::Cf);
        let g_so: Vec<Isometry3<f64>> = (0..4).map(|i| iso([10.0 + i as f64, -3.0, 2.0], [0.0, 0.0, 0.7 * i as f64])).collect();
        let fingers: Vec<Finger> = contacts.iter().zip(&g_so).enumerate().map(|(i, (c, gso))| Finger {
            g_sc: gso * c.g_oc,
            model: ContactModel::Cf,
            jacobian: DMatrix::from_column_slice(6, 6, jac(seed + i as u64).as_slice()),
        }).collect();
        let g_oc: Vec<Isometry3<f64>> = contacts.iter().map(|c| c.g_oc).collect();
        let vb = Vector6::from_column_slice(&v);
        let sol = fixed_contact_rates(&fingers, &g_oc, &vb).unwrap();
        prop_assert!(sol.residual < 1e-9, "residual {}", sol.residual);
        for i in 0..4 {
            let td = sol.rates.rows(6 * i, 6).into_owned();
            let vs = DMatrix::from_column_slice(6, 6, jac(seed + i as u64).as_slice()) * td;
            let want = adjoint(&g_so[i]) * vb;
            prop_assert!((vs - DMatrix::from_column_slice(6, 1, want.as_slice())).abs().max() < 1e-9);
        }
    }

    /// Eq 3.28 inverts Eq 3.27: the relative velocity it produces is the commanded ξ.
    #[test]
    fn eq_3_28_inverts_eq_3_27(v in proptest::array::uniform6(-1.0f64..1.0), w in proptest::array::uniform2(-1.0f64..1.0), seed in 0u64..1000) {
        let j = jac(seed);
        let g_ps = iso([47.0, 14.0, 0.0], [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let g_slf = iso([28.0, 0.3, 8.5], [0.2, -0.4, 0.1]);
        let vpo = Vector6::from_column_slice(&v);
        let xi = Vector6::new(0.0, 0.0, 0.0, w[0], w[1], 0.0);
        let td = rolling_joint_rates(&j, &g_ps, &g_slf, &vpo, &xi).unwrap();
        let back = relative_contact_velocity(&j, &g_ps, &g_slf, &td, &vpo);
        prop_assert!((back - xi).abs().max() < 1e-9, "{back} vs {xi}");
    }
}

#[test]
fn pure_rolling_keeps_the_contact_point_still() {
    // V_po = 0, ξ = (0,0,0,ω_x,ω_y,0): the finger turns about an axis through the contact
    // point, so that point of the finger has zero velocity.
    let j = jac(7);
    let g_ps = Isometry3::identity();
    let g_slf = iso([28.0, 0.3, 8.5], [0.2, -0.4, 0.1]);
    let td = rolling_joint_rates(
        &j,
        &g_ps,
        &g_slf,
        &Vector6::zeros(),
        &Vector6::new(0.0, 0.0, 0.0, 0.3, -0.2, 0.0),
    )
    .unwrap();
    let vs = j * td;
    let (v, w) = (
        Vector3::new(vs[0], vs[1], vs[2]),
        Vector3::new(vs[3], vs[4], vs[5]),
    );
    let p = g_slf.translation.vector;
    assert!((v + w.cross(&p)).norm() < 1e-9);
    assert!(w.norm() > 0.1);
}

#[test]
fn four_fingers_and_singular_arms() {
    let js = [jac(1), jac(2), jac(3), jac(4)];
    let gps = [Isometry3::identity(); 4];
    let gsl = [iso([1.0, 2.0, 3.0], [0.0; 3]); 4];
    let xi = [Vector6::zeros(); 4];
    let mut out = [Vector6::zeros(); 4];
    let v = Vector6::new(0.0, 0.0, 0.1, 0.0, 0.0, 0.2);
    rolling_joint_rates_hand(&js, &gps, &gsl, &v, &xi, &mut out).unwrap();
    for i in 0..4 {
        assert!((js[i] * out[i] - adjoint(&gps[i]).try_inverse().unwrap() * v).norm() < 1e-9);
    }
    assert!(rolling_joint_rates(&Matrix6::zeros(), &gps[0], &gsl[0], &v, &xi[0]).is_err());
    assert!(rolling_joint_rates_hand(&js, &gps[..3], &gsl, &v, &xi, &mut out).is_err());
}
