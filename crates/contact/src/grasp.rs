//! Grasp map, hand Jacobian and the grasp constraint equations (§3.9.2, §3.9.4; [MLS94] §5.2).

use crate::error::{ContactError, Result};
use crate::models::ContactModel;
use crate::se3::{adjoint, adjoint_inv};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix6, Vector6};

/// One contact on the object: its contact frame in the object frame, g_oc (z = the normal into
/// the object), and the model that says which wrenches it transmits (§3.9.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// g_oc: contact frame relative to the object frame O.
    pub g_oc: Isometry3<f64>,
    /// The contact model.
    pub model: ContactModel,
}

/// The contact map of one contact, G_i = Ad_{g_oc⁻¹}ᵀ B_c (6 × m): contact forces f_c to the
/// object wrench in O ([MLS94] Eq 5.14; the dissertation writes its transpose,
/// G := B_cᵀ Ad⁻¹_{g_oc}, §3.9.2).
pub fn contact_map(c: &Contact) -> DMatrix<f64> {
    let adt = adjoint_inv(&c.g_oc).transpose();
    let b = c.model.wrench_basis();
    let a = DMatrix::from_iterator(6, 6, adt.iter().copied());
    a * b
}

/// The grasp map G = [G_1 … G_n], 6 × Σm_i (§3.9.2).
pub fn grasp_map(contacts: &[Contact]) -> DMatrix<f64> {
    let cols: usize = contacts.iter().map(|c| c.model.dim()).sum();
    let mut g = DMatrix::zeros(6, cols);
    let mut j = 0;
    for c in contacts {
        let gi = contact_map(c);
        g.view_mut((0, j), (6, gi.ncols())).copy_from(&gi);
        j += gi.ncols();
    }
    g
}

/// Numerical rank of a matrix: singular values above `tol · σ_max` (and above `tol`).
pub fn rank(m: &DMatrix<f64>, tol: f64) -> usize {
    if m.is_empty() {
        return 0;
    }
    let sv = m.clone().svd(false, false).singular_values;
    let smax = sv.iter().copied().fold(0.0, f64::max);
    sv.iter().filter(|&&s| s > tol * smax.max(1.0)).count()
}

/// One finger of a hand for the fixed-contact constraint (Eq 3.19): its contact frame in the
/// finger's station frame g_sc, its model, and its spatial Jacobian J^s_sf (6 × n_i, in the
/// station frame). The test bed passes the PUMA's spatial Jacobian here.
#[derive(Debug, Clone, PartialEq)]
pub struct Finger {
    /// g_sc: contact frame relative to the station frame S.
    pub g_sc: Isometry3<f64>,
    /// The contact model.
    pub model: ContactModel,
    /// J^s_sf, 6 × n_i.
    pub jacobian: DMatrix<f64>,
}

fn select_rows(model: ContactModel, m: &Matrix6<f64>) -> DMatrix<f64> {
    let rows = model.rows();
    DMatrix::from_fn(rows.len(), 6, |i, j| m[(rows[i], j)])
}

/// The finger Jacobian J_f = B_cᵀ Ad⁻¹_{g_sc} J^s_sf (m × n_i, §3.9.2 after Eq 3.19).
pub fn finger_jacobian(f: &Finger) -> Result<DMatrix<f64>> {
    if f.jacobian.nrows() != 6 {
        return Err(ContactError::Dimension {
            what: "finger spatial Jacobian".into(),
            expected: "6 rows".into(),
            got: format!("{} rows", f.jacobian.nrows()),
        });
    }
    let a = select_rows(f.model, &adjoint_inv(&f.g_sc));
    Ok(a * &f.jacobian)
}

/// The hand Jacobian J_h = blockdiag(J_f1, …, J_fn), Σm_i × Σn_i (§3.9.2).
pub fn hand_jacobian(fingers: &[Finger]) -> Result<DMatrix<f64>> {
    let blocks = fingers
        .iter()
        .map(finger_jacobian)
        .collect::<Result<Vec<_>>>()?;
    let rows: usize = blocks.iter().map(|b| b.nrows()).sum();
    let cols: usize = blocks.iter().map(|b| b.ncols()).sum();
    let mut jh = DMatrix::zeros(rows, cols);
    let (mut r, mut c) = (0, 0);
    for b in &blocks {
        jh.view_mut((r, c), (b.nrows(), b.ncols())).copy_from(b);
        r += b.nrows();
        c += b.ncols();
    }
    Ok(jh)
}

/// The result of solving the fixed-contact constraint J_h θ̇ = Gᵀ V^b_po (Eq 3.20).
#[derive(Debug, Clone, PartialEq)]
pub struct JointRates {
    /// θ̇, stacked finger by finger (minimum-norm solution).
    pub rates: DVector<f64>,
    /// ‖J_h θ̇ − Gᵀ V‖: zero when the fingers can carry the commanded twist.
    pub residual: f64,
    /// Rank of J_h.
    pub rank: usize,
}

/// Solve Eq 3.19–3.20, J_h θ̇ = Gᵀ V^b_po, for the joint rates that carry the object twist
/// V^b_po (object body velocity relative to the palm). The contact frames in the object g_oc_i
/// and in the stations g_sc_i must describe the same contacts. Minimum-norm least squares
/// (SVD); a non-zero residual says the hand cannot follow the twist.
pub fn fixed_contact_rates(
    fingers: &[Finger],
    g_oc: &[Isometry3<f64>],
    v_po_body: &Vector6<f64>,
) -> Result<JointRates> {
    if g_oc.len() != fingers.len() {
        return Err(ContactError::Dimension {
            what: "contact frames g_oc".into(),
            expected: format!("{} (one per finger)", fingers.len()),
            got: g_oc.len().to_string(),
        });
    }
    let jh = hand_jacobian(fingers)?;
    let contacts: Vec<Contact> = fingers
        .iter()
        .zip(g_oc)
        .map(|(f, g)| Contact {
            g_oc: *g,
            model: f.model,
        })
        .collect();
    let g = grasp_map(&contacts);
    let v = DVector::from_column_slice(v_po_body.as_slice());
    let rhs = g.transpose() * v;
    let svd = jh.clone().svd(true, true);
    let smax = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let eps = 1e-10 * smax.max(1.0);
    let rank = svd.singular_values.iter().filter(|&&s| s > eps).count();
    let rates = svd.solve(&rhs, eps).map_err(|e| ContactError::Singular {
        what: "hand Jacobian".into(),
        detail: e.into(),
    })?;
    let residual = (&jh * &rates - rhs).norm();
    Ok(JointRates {
        rates,
        residual,
        rank,
    })
}

/// The modified (rolling) constraint, Eq 3.28: the joint rates of one finger,
/// θ̇_f = (J^s_sF)⁻¹ [Ad⁻¹_{g_ps} V^s_po + Ad_{g_slf} ξ],
/// from the object's spatial velocity V^s_po (in the palm frame) and the controlled relative
/// velocities ξ = V^b_{l_o l_f} = (v_x, v_y, v_z, ω_x, ω_y, ω_z) (pure rolling:
/// ξ = (0, 0, 0, ω_x, ω_y, 0)). `g_ps` is the station in the palm, `g_slf` the finger's contact
/// frame in the station, `j_sf` the 6 × 6 spatial Jacobian of the finger. Derived from
/// Eq 3.26–3.27 (checked: the Ad products compose to Ad_{g_sp}).
pub fn rolling_joint_rates(
    j_sf: &Matrix6<f64>,
    g_ps: &Isometry3<f64>,
    g_slf: &Isometry3<f64>,
    v_po_spatial: &Vector6<f64>,
    xi: &Vector6<f64>,
) -> Result<Vector6<f64>> {
    let rhs = adjoint_inv(g_ps) * v_po_spatial + adjoint(g_slf) * xi;
    let lu = j_sf.lu();
    lu.solve(&rhs).ok_or_else(|| ContactError::Singular {
        what: "finger spatial Jacobian J^s_sF".into(),
        detail: "the arm is at a singular configuration (no unique joint rates)".into(),
    })
}

/// Eq 3.28 for n fingers at once (the object's twist is shared, each finger has its own ξ),
/// writing into `out` (no allocation).
pub fn rolling_joint_rates_hand(
    jacobians: &[Matrix6<f64>],
    g_ps: &[Isometry3<f64>],
    g_slf: &[Isometry3<f64>],
    v_po_spatial: &Vector6<f64>,
    xi: &[Vector6<f64>],
    out: &mut [Vector6<f64>],
) -> Result<()> {
    let n = jacobians.len();
    if g_ps.len() != n || g_slf.len() != n || xi.len() != n || out.len() != n {
        return Err(ContactError::Dimension {
            what: "rolling_joint_rates_hand inputs".into(),
            expected: format!("{n} of each"),
            got: format!("{} {} {} {}", g_ps.len(), g_slf.len(), xi.len(), out.len()),
        });
    }
    for i in 0..n {
        out[i] = rolling_joint_rates(&jacobians[i], &g_ps[i], &g_slf[i], v_po_spatial, &xi[i])?;
    }
    Ok(())
}

/// Eq 3.27, forward: the relative body velocity V^b_{l_o l_f} of the finger's local frame with
/// respect to the object's, from the joint rates and the object's spatial velocity.
pub fn relative_contact_velocity(
    j_sf: &Matrix6<f64>,
    g_ps: &Isometry3<f64>,
    g_slf: &Isometry3<f64>,
    theta_dot: &Vector6<f64>,
    v_po_spatial: &Vector6<f64>,
) -> Vector6<f64> {
    let g_plf = g_ps * g_slf;
    adjoint_inv(g_slf) * (j_sf * theta_dot) - adjoint_inv(&g_plf) * v_po_spatial
}
