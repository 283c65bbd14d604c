//! Shared space between a fingertip and the object (§3.9.5, §5.10): the height of the spherical
//! cap (Eq 5.4), its volume (Eq 5.5), and the shared-space fraction of the fingertip from which
//! the dissertation's compliance index is averaged over the fingers (Table 5.1).

use std::f64::consts::PI;

/// Height of the spherical cap, Eq 5.4: h = r_o + r_f − p_of, with p_of the distance between
/// the object's centre and the fingertip's centre; clamped to the physical range 0 ≤ h ≤ 2 r_f
/// (negative: not touching).
pub fn cap_height(r_o: f64, r_f: f64, p_of: f64) -> f64 {
    (r_o + r_f - p_of).clamp(0.0, 2.0 * r_f)
}

/// Volume of a spherical cap of height h on a sphere of radius r, Eq 5.5:
/// V_c = (π/3) h² (3r − h).
pub fn cap_volume(h: f64, r: f64) -> f64 {
    PI / 3.0 * h * h * (3.0 * r - h)
}

/// The shared space a flat object face cuts from the fingertip: the cap of height h on the
/// fingertip (§5.10, "slicing open a cantaloupe with a knife").
pub fn shared_volume_flat(h: f64, r_f: f64) -> f64 {
    cap_volume(h.clamp(0.0, 2.0 * r_f), r_f)
}

/// The shared space of a spherical object of radius r_o and a spherical fingertip of radius
/// r_f whose centres are p_of apart: the lens of the two caps cut by their intersection plane
/// (§5.10, "a scoop with a melon baller"); the whole fingertip when the object envelops it.
/// Exact geometry: the two caps' heights sum to h of Eq 5.4. (§5.10's text, garbled in the
/// extraction, speaks of "an additional cap whose height is also h"; we do not use that.)
pub fn shared_volume_spheres(r_o: f64, r_f: f64, p_of: f64) -> f64 {
    let d = p_of.max(0.0);
    if d >= r_o + r_f {
        return 0.0;
    }
    if d <= (r_o - r_f).abs() {
        let r = r_o.min(r_f);
        return 4.0 / 3.0 * PI * r * r * r;
    }
    // Distance from the object's centre to the intersection plane.
    let x = (d * d + r_o * r_o - r_f * r_f) / (2.0 * d);
    let h_o = r_o - x; // cap on the object
    let h_f = r_f - (d - x); // cap on the fingertip
    cap_volume(h_o, r_o) + cap_volume(h_f, r_f)
}

/// Shared-space fraction of the fingertip, V_shared / (4/3 π r_f³): 0 apart, 1 enveloped.
pub fn shared_fraction(shared: f64, r_f: f64) -> f64 {
    shared / (4.0 / 3.0 * PI * r_f.powi(3))
}
