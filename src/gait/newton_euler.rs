//! Recursive Newton–Euler for the open chain (step 1 lifted clear of the
//! ground): outward kinematics with gravity entered as an upward base
//! acceleration g ŷ, then inward forces and torques (Craig, *Introduction to
//! Robotics*, 3rd ed., §6.5, eqs. 6.45–6.53, specialised to the plane and
//! written in world axes).
//!
//! Inward, for i = k … 1, with F_(i−1)i the force link i − 1 exerts on link i
//! at joint i and F_k(k+1) = 0, τ_(k+1) = 0:
//!
//!   F_(i−1)i = F_i(i+1) + m a'_ci            (a' includes the g ŷ base term)
//!   τ_i = τ_(i+1) − (l/2) sin φ_i (F_(i−1)i,x + F_i(i+1),x)
//!                 + (l/2) cos φ_i (F_(i−1)i,y + F_i(i+1),y) + I φ̈_i
//!
//! Units: N, N·m, rad, s.

use super::dual::Real;
use super::kinematics::{MAX_LINKS, V2};
use super::{LinkParams, GRAVITY_M_S2};

/// Joint torques (N·m, index j − 1) and the force the base exerts on link 1
/// (N), for link angles, rates and accelerations of `n` links.
pub fn open_chain<S: Real>(
    link: &LinkParams,
    phi: &[S],
    omega: &[S],
    alpha: &[S],
) -> ([S; MAX_LINKS], V2<S>) {
    let n = phi.len();
    let l = link.length_m;
    let zero = S::cst(0.0);
    // Outward: joint accelerations with the base accelerating upward at g.
    let mut joint_acc: V2<S> = [zero, S::cst(GRAVITY_M_S2)];
    let mut centroid_acc = [[zero; 2]; MAX_LINKS];
    let mut trig = [(zero, zero); MAX_LINKS];
    for i in 0..n {
        let (s, c) = (phi[i].sin(), phi[i].cos());
        trig[i] = (s, c);
        let (w, a) = (omega[i], alpha[i]);
        let w2 = w * w;
        let acc = |r: f64| [(-(a * s) - w2 * c).scale(r), (a * c - w2 * s).scale(r)];
        let half = acc(0.5 * l);
        centroid_acc[i] = [joint_acc[0] + half[0], joint_acc[1] + half[1]];
        let full = acc(l);
        joint_acc = [joint_acc[0] + full[0], joint_acc[1] + full[1]];
    }
    // Inward: forces and torques.
    let mut torque = [zero; MAX_LINKS];
    let mut f_out: V2<S> = [zero, zero];
    let mut tau_out = zero;
    for i in (0..n).rev() {
        let (s, c) = trig[i];
        let f_in = [
            f_out[0] + centroid_acc[i][0].scale(link.mass_kg),
            f_out[1] + centroid_acc[i][1].scale(link.mass_kg),
        ];
        let tau = tau_out - (s * (f_in[0] + f_out[0])).scale(0.5 * l)
            + (c * (f_in[1] + f_out[1])).scale(0.5 * l)
            + alpha[i].scale(link.izz_kg_m2);
        torque[i] = tau;
        f_out = f_in;
        tau_out = tau;
    }
    (torque, f_out)
}

/// Plain-number convenience: joint torques (N·m) of an open planar chain of
/// identical links at link angles `phi` (rad), rates (rad/s) and
/// accelerations (rad/s²), base at rest, gravity along −y.
pub fn open_chain_torques(
    link: &LinkParams,
    phi: &[f64],
    omega: &[f64],
    alpha: &[f64],
) -> Vec<f64> {
    let (t, _) = open_chain(link, phi, omega, alpha);
    t[..phi.len()].to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rnd(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    /// Craig's two-link planar arm, in joint coordinates, with the mass of
    /// each link at its midpoint and centroidal inertia I (Craig §6.7 with
    /// l_c = l/2 and link inertias added; also Spong, Hutchinson & Vidyasagar
    /// eq. 7.87). Angles q1 = φ1 from the ground, q2 = θ2 relative.
    fn craig_two_link(link: &LinkParams, q: [f64; 2], qd: [f64; 2], qdd: [f64; 2]) -> [f64; 2] {
        let (m, l, i) = (link.mass_kg, link.length_m, link.izz_kg_m2);
        let lc = l / 2.0;
        let g = GRAVITY_M_S2;
        let c2 = q[1].cos();
        let s2 = q[1].sin();
        let m11 = m * lc * lc + m * (l * l + lc * lc + 2.0 * l * lc * c2) + 2.0 * i;
        let m12 = m * (lc * lc + l * lc * c2) + i;
        let m22 = m * lc * lc + i;
        let h = m * l * lc * s2;
        let g1 = (m * lc + m * l) * g * q[0].cos() + m * lc * g * (q[0] + q[1]).cos();
        let g2 = m * lc * g * (q[0] + q[1]).cos();
        let t1 = m11 * qdd[0] + m12 * qdd[1] - h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) + g1;
        let t2 = m12 * qdd[0] + m22 * qdd[1] + h * qd[0] * qd[0] + g2;
        [t1, t2]
    }

    #[test]
    fn open_chain_matches_craig_two_link_closed_form() {
        let link = LinkParams {
            mass_kg: 0.3,
            length_m: 0.25,
            izz_kg_m2: 0.004,
            com_from_rear_m: 0.125,
        };
        let mut seed = 11u64;
        for _ in 0..200 {
            let q = [rnd(&mut seed) * 3.0, rnd(&mut seed) * 3.0];
            let qd = [rnd(&mut seed) * 4.0, rnd(&mut seed) * 4.0];
            let qdd = [rnd(&mut seed) * 10.0, rnd(&mut seed) * 10.0];
            let phi = [q[0], q[0] + q[1]];
            let w = [qd[0], qd[0] + qd[1]];
            let a = [qdd[0], qdd[0] + qdd[1]];
            let t = open_chain_torques(&link, &phi, &w, &a);
            let c = craig_two_link(&link, q, qd, qdd);
            for j in 0..2 {
                assert!(
                    (t[j] - c[j]).abs() < 1e-12 * (1.0 + c[j].abs()),
                    "joint {j}: {} vs {}",
                    t[j],
                    c[j]
                );
            }
        }
    }

    #[test]
    fn static_open_chain_holds_the_weight_moments() {
        // Horizontal three-link arm at rest: τ_1 = m g l (1/2 + 3/2 + 5/2).
        let link = LinkParams {
            mass_kg: 0.015,
            length_m: 0.14,
            izz_kg_m2: 0.015 * 0.14 * 0.14 / 12.0,
            com_from_rear_m: 0.07,
        };
        let t = open_chain_torques(&link, &[0.0; 3], &[0.0; 3], &[0.0; 3]);
        let mgl = link.mass_kg * GRAVITY_M_S2 * link.length_m;
        assert!((t[0] - mgl * 4.5).abs() < 1e-15);
        assert!((t[1] - mgl * 2.0).abs() < 1e-15);
        assert!((t[2] - mgl * 0.5).abs() < 1e-15);
    }
}
