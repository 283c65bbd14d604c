#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! POE chains (Eq 3.12): Jacobian columns against finite differences of FK, spatial vs body
//! Jacobians, prismatic joints, manipulability and the singularity flag, bad input.

use nalgebra::{Matrix3, Vector3, Vector6};
use screw::puma::{Puma560, PumaTool};
use screw::*;

/// (g(q + h e_i) g(q − h e_i)⁻¹)∨ / 2h ≈ spatial twist of joint i.
fn fd_spatial_column(chain: &Chain, q: &[f64], i: usize, h: f64) -> Vector6<f64> {
    let mut qp = q.to_vec();
    let mut qm = q.to_vec();
    qp[i] += h;
    qm[i] -= h;
    let gp = chain.fk_pose(&qp).unwrap();
    let gm = chain.fk_pose(&qm).unwrap();
    let g0 = chain.fk_pose(q).unwrap();
    // central difference of g, then ġ g⁻¹
    let gdot = (gp.to_matrix4() - gm.to_matrix4()) / (2.0 * h);
    spatial_velocity(&g0.to_matrix4(), &gdot).to_vector()
}

fn mixed_chain() -> Chain {
    let j1 = Joint::revolute(Vector3::z(), Vector3::zeros()).unwrap();
    let j2 = Joint::prismatic(Vector3::x()).unwrap();
    let j3 = Joint::revolute(Vector3::new(0.0, 0.6, 0.8), Vector3::new(1.0, 2.0, 0.5)).unwrap();
    let j4 = Joint::prismatic(Vector3::new(0.0, 0.0, 1.0)).unwrap();
    let j5 = Joint::revolute(Vector3::x(), Vector3::new(0.0, 1.0, 1.0)).unwrap();
    let tool = Rigid {
        r: exp_so3(&Vector3::new(0.1, 0.2, 0.3)),
        p: Vector3::new(0.5, -0.2, 1.0),
    };
    Chain::new(vec![j1, j2, j3, j4, j5], tool)
}

#[test]
fn jacobian_columns_match_finite_differences() {
    let puma = Puma560::new(PumaTool::Finger);
    for chain in [puma.chain().clone(), mixed_chain()] {
        let mut d = chain.data();
        let n = chain.dof();
        let q: Vec<f64> = (0..n)
            .map(|i| 0.3 + 0.37 * i as f64 - 0.9 * (i % 2) as f64)
            .collect();
        let js = chain.jacobian_spatial(&q, &mut d).unwrap().clone();
        let h = 1e-6;
        for i in 0..n {
            let fd = fd_spatial_column(&chain, &q, i, h);
            let c: Vector6<f64> = js.column(i).into();
            // central difference error O(h²·|g'''|) plus rounding O(ε|g|/h) ≈ 1e-9 for inches
            assert!(
                (fd - c).norm() < 1e-7 * (1.0 + c.norm()),
                "joint {i}: {fd} vs {c}"
            );
        }
        // body Jacobian = Ad⁻¹ J^s
        let g = d.pose;
        let jb = chain.jacobian_body(&q, &mut d).unwrap().clone();
        let ai = adjoint_inv(&g.to_isometry());
        assert!((ai * &js - &jb).abs().max() < 1e-10);
    }
}

#[test]
fn first_column_is_first_twist_and_fk_checks_input() {
    let puma = Puma560::new(PumaTool::Wrist);
    let mut d = puma.chain().data();
    let j = puma
        .chain()
        .jacobian_spatial(&[0.4, 0.1, 0.2, 0.3, 0.4, 0.5], &mut d)
        .unwrap();
    let c: Vector6<f64> = j.column(0).into();
    assert_eq!(c, puma.chain().joints()[0].twist.to_vector());
    let e = puma.chain().fk(&[0.0; 5], &mut d).unwrap_err();
    assert!(e.to_string().contains("expected 6 values, got 5"), "{e}");
    assert!(puma
        .chain()
        .fk(&[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0], &mut d)
        .is_err());
}

#[test]
fn prismatic_joint_moves_the_tool() {
    let chain = Chain::new(
        vec![Joint::prismatic(Vector3::y()).unwrap()],
        Rigid::identity(),
    );
    let g = chain.fk_pose(&[2.0]).unwrap();
    assert_eq!(g.p, Vector3::new(0.0, 2.0, 0.0));
    assert_eq!(g.r, Matrix3::identity());
}

#[test]
fn manipulability_flags_the_wrist_singularity() {
    let puma = Puma560::new(PumaTool::Wrist);
    let mut d = puma.chain().data();
    let q = [0.2, -0.3, 0.4, 0.5, 0.6, 0.7];
    let m = manipulability(puma.chain().jacobian_spatial(&q, &mut d).unwrap(), 1e-6);
    assert!(!m.singular && m.sigma_min > 1e-3 && m.yoshikawa > 0.0);
    let q = [0.2, -0.3, 0.4, 0.5, std::f64::consts::FRAC_PI_2, 0.7];
    let m = manipulability(puma.chain().jacobian_spatial(&q, &mut d).unwrap(), 1e-6);
    assert!(m.singular && m.sigma_min < 1e-9, "{m:?}");
    // threshold is a parameter
    let m2 = manipulability(
        puma.chain()
            .jacobian_spatial(&[0.2, -0.3, 0.4, 0.5, 0.6, 0.7], &mut d)
            .unwrap(),
        1e6,
    );
    assert!(m2.singular);
}

#[test]
fn with_tool_moves_the_tool_frame() {
    let wrist = Puma560::new(PumaTool::Wrist);
    let finger = Puma560::new(PumaTool::Finger);
    let chain = wrist.chain().clone().with_tool(&Rigid {
        r: Matrix3::identity(),
        p: Vector3::new(6.0, 0.0, 0.0),
    });
    let q = [0.3, 0.2, -0.1, 0.5, 0.4, 0.3];
    assert!(chain.fk_pose(&q).unwrap().max_abs_diff(&finger.fk(&q)) < 1e-12);
}

#[test]
fn data_from_another_chain_does_not_panic() {
    let puma = Puma560::new(PumaTool::Wrist);
    let small = mixed_chain();
    let mut d = small.data();
    let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let a = puma.chain().fk(&q, &mut d).unwrap();
    assert!(a.max_abs_diff(&puma.fk(&q)) < 1e-13);
    assert!(puma.chain().jacobian_spatial(&q, &mut small.data()).is_ok());
    // short joint vector to the unchecked path: missing joints at zero, no panic
    let g = puma.chain().fk_unchecked(&q[..3], &mut d);
    assert!(g.max_abs_diff(&puma.fk(&[0.1, 0.2, 0.3, 0.0, 0.0, 0.0])) < 1e-13);
}
