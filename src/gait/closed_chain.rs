//! The closed chains M1, M2 and M3 (and the tent's T1, T2, T3): Newton and
//! Euler for every moving link at one sample, as a linear system
//! A(φ) x = b(φ, φ̇, φ̈) in the joint forces, the normal force and the driven
//! torques (gait-model.md, "Dynamics"; 9×9, 12×12, 14×14; the tent's 6×6,
//! 9×9, 11×11).
//!
//! Unknowns x: F_(i−1)i (x, y) for i = 1..=k' (k' = k, plus the joint into
//! the flat group in M3 and T3), then F_R, then τ_1..τ_d. Passive joints carry zero
//! torque. For link i, with G_i the force it exerts on link i + 1 (for the
//! last link of M1/M2 the ground contact enters as G_k = −(F_fr, F_R)):
//!
//!   F_(i−1)i − G_i = m (a_ci + g ŷ)
//!   τ_i − τ_(i+1) + (l/2) sin φ_i (F_(i−1)i,x + G_i,x)
//!                 − (l/2) cos φ_i (F_(i−1)i,y + G_i,y) = I φ̈_i
//!
//! and with a flat group of mass m_f (rows 3k, 3k + 1):
//! F_k(k+1) + (F_fr, F_R) = m_f (a_(k+1) + g ŷ).
//! Coulomb friction F_fr = −μ F_R sign(v_slide,x), sign(v) = 0 for
//! |v| < 1e-12 m/s, keeps the system linear at each sample.
//!
//! The equations are written once, as the residual r(x) = A x − b, generic
//! over [`Real`]; A and b are read off r in plain numbers, and the gradient
//! uses ∂r/∂p at fixed x with dual numbers (see [`super::gradient`]).
// Index loops: link i indexes the forward and adjoint arrays together.
#![allow(clippy::needless_range_loop)]

use super::dual::Real;
use super::kinematics::{Kin, KinBar};
use super::lu::{Lu, MAX_N};
use super::steps::Mechanism;
use super::{LinkParams, GRAVITY_M_S2};
use std::cmp::Ordering;

/// Sliding speeds below this count as at rest (m/s), per the spec.
pub const REST_SPEED_M_S: f64 = 1e-12;

/// Coulomb sign with the spec's dead zone.
pub fn sliding_sign(v_m_s: f64) -> f64 {
    if v_m_s.abs() < REST_SPEED_M_S {
        0.0
    } else {
        v_m_s.signum()
    }
}

/// What the equations need beyond the kinematics.
#[derive(Debug, Clone, Copy)]
pub struct ClosedChain {
    /// The mechanism (closed: M1, M2, M3, T1, T2 or T3).
    pub mechanism: Mechanism,
    /// The moving links.
    pub link: LinkParams,
    /// Mass of the flat sliding group (M3, T3), kg.
    pub flat_mass_kg: f64,
    /// Coulomb coefficient μ.
    pub mu: f64,
}

impl ClosedChain {
    /// Force pairs k' among the unknowns.
    pub fn force_pairs(&self) -> usize {
        self.mechanism.rigid_links() + usize::from(self.mechanism.has_flat_group())
    }
    /// Index of F_(i−1)i,x (i 1-based).
    pub fn force_index(&self, i: usize) -> usize {
        2 * (i - 1)
    }
    /// Index of F_R.
    pub fn normal_index(&self) -> usize {
        2 * self.force_pairs()
    }
    /// Index of τ_j (j 1-based, driven).
    pub fn torque_index(&self, j: usize) -> usize {
        2 * self.force_pairs() + j
    }
    /// Size of the system.
    pub fn size(&self) -> usize {
        self.mechanism.unknowns()
    }
    /// The sliding contact's velocity along x, m/s.
    pub fn slide_velocity<S: Real>(&self, kin: &Kin<S>) -> f64 {
        kin.joint_vel[kin.links][0].val()
    }

    /// r = A x − b at the state `kin` with the friction sign `sign` (a
    /// number in [−1, 1]; a function of the state when friction is
    /// smoothed, see [`super::step_model::Friction`]).
    pub fn residual<S: Real>(&self, kin: &Kin<S>, sign: S, x: &[f64], r: &mut [S]) {
        let k = kin.links;
        let (m, half, inertia) = (
            self.link.mass_kg,
            0.5 * self.link.length_m,
            self.link.izz_kg_m2,
        );
        let d = self.mechanism.driven_joints();
        let force = |i: usize| {
            [
                S::cst(x[self.force_index(i)]),
                S::cst(x[self.force_index(i) + 1]),
            ]
        };
        let torque = |j: usize| {
            if j >= 1 && j <= d {
                x[self.torque_index(j)]
            } else {
                0.0
            }
        };
        let normal = x[self.normal_index()];
        let friction = sign.scale(-self.mu * normal);
        for i in 1..=k {
            let f_in = force(i);
            let g_out = if i < self.force_pairs() {
                force(i + 1)
            } else {
                [-friction, S::cst(-normal)]
            };
            let a = kin.centroid_acc[i - 1];
            let (s, c) = (kin.sin_phi[i - 1], kin.cos_phi[i - 1]);
            let row = 3 * (i - 1);
            r[row] = f_in[0] - g_out[0] - a[0].scale(m);
            r[row + 1] = f_in[1] - g_out[1] - (a[1] + S::cst(GRAVITY_M_S2)).scale(m);
            r[row + 2] = S::cst(torque(i) - torque(i + 1)) + (s * (f_in[0] + g_out[0])).scale(half)
                - (c * (f_in[1] + g_out[1])).scale(half)
                - kin.alpha[i - 1].scale(inertia);
        }
        if self.mechanism.has_flat_group() {
            let f = force(k + 1);
            let a = kin.joint_acc[k];
            r[3 * k] = f[0] + friction - a[0].scale(self.flat_mass_kg);
            r[3 * k + 1] = f[1] + S::cst(normal - self.flat_mass_kg * GRAVITY_M_S2)
                - a[1].scale(self.flat_mass_kg);
        }
    }

    /// Reverse mode of [`ClosedChain::residual`] at fixed x: adds
    /// ∂(Σ_e w_e r_e)/∂(kinematic quantity) into `bar` and returns
    /// ∂(Σ_e w_e r_e)/∂sign.
    pub fn residual_adjoint(
        &self,
        kin: &Kin<f64>,
        sign: f64,
        x: &[f64],
        w: &[f64],
        bar: &mut KinBar,
    ) -> f64 {
        let k = kin.links;
        let (m, half, inertia) = (
            self.link.mass_kg,
            0.5 * self.link.length_m,
            self.link.izz_kg_m2,
        );
        let normal = x[self.normal_index()];
        let mu_n = self.mu * normal;
        // Contact force as G = (μ F_R sign, −F_R).
        let contact = [mu_n * sign, -normal];
        let mut sign_bar = 0.0;
        for i in 1..=k {
            let fi = self.force_index(i);
            let f_in = [x[fi], x[fi + 1]];
            let is_contact = i >= self.force_pairs();
            let g_out = if is_contact {
                contact
            } else {
                let fo = self.force_index(i + 1);
                [x[fo], x[fo + 1]]
            };
            let row = 3 * (i - 1);
            let (s, wr) = (kin.sin_phi[i - 1], w[row + 2]);
            bar.centroid_acc[i - 1][0] -= m * w[row];
            bar.centroid_acc[i - 1][1] -= m * w[row + 1];
            bar.sin_phi[i - 1] += half * (f_in[0] + g_out[0]) * wr;
            bar.cos_phi[i - 1] -= half * (f_in[1] + g_out[1]) * wr;
            bar.alpha[i - 1] -= inertia * wr;
            if is_contact {
                sign_bar += -mu_n * w[row] + half * s * mu_n * wr;
            }
        }
        if self.mechanism.has_flat_group() {
            bar.joint_acc[k][0] -= self.flat_mass_kg * w[3 * k];
            bar.joint_acc[k][1] -= self.flat_mass_kg * w[3 * k + 1];
            sign_bar -= mu_n * w[3 * k];
        }
        sign_bar
    }

    /// Solves one sample by the chain's structure instead of a dense
    /// factorisation (same equations as [`ClosedChain::residual`]): every
    /// joint force is affine in the normal force, F_i = U_i + F_R v with
    /// v = (μ sign, −1), by the inward force balances from the contact;
    /// the rotation equation of the passive last rigid link (τ = 0 on both
    /// sides) fixes F_R; the driven torques follow inward,
    /// τ_i = τ_(i+1) − M_i. `None` if that equation does not determine F_R
    /// (the system is singular).
    #[inline]
    pub fn solve_structured(&self, kin: &Kin<f64>, sign: f64) -> Option<[f64; MAX_N]> {
        let k = kin.links;
        let d = self.mechanism.driven_joints();
        let (m, half, inertia) = (
            self.link.mass_kg,
            0.5 * self.link.length_m,
            self.link.izz_kg_m2,
        );
        let vx = self.mu * sign;
        // U of the force each link exerts outward (G_i) and receives (F_i).
        let mut ug = [[0.0; 2]; 5];
        let mut uf = [[0.0; 2]; 5];
        if self.mechanism.has_flat_group() {
            let a = kin.joint_acc[k];
            let mf = self.flat_mass_kg;
            ug[k - 1] = [mf * a[0], mf * (a[1] + GRAVITY_M_S2)];
        }
        for i in (0..k).rev() {
            if i + 1 < k {
                ug[i] = uf[i + 1];
            }
            let a = kin.centroid_acc[i];
            uf[i] = [ug[i][0] + m * a[0], ug[i][1] + m * (a[1] + GRAVITY_M_S2)];
        }
        let last = k - 1;
        let (sk, ck) = (kin.sin_phi[last], kin.cos_phi[last]);
        let mu_part = half * sk * (uf[last][0] + ug[last][0])
            - half * ck * (uf[last][1] + ug[last][1])
            - inertia * kin.alpha[last];
        let mv_part = 2.0 * half * (sk * vx + ck);
        // NaN takes the None branch too.
        if !matches!(
            mv_part.abs().partial_cmp(&(1e-14 * half)),
            Some(Ordering::Greater)
        ) {
            return None;
        }
        let normal = -mu_part / mv_part;
        let mut x = [0.0; MAX_N];
        for i in 0..k {
            let fi = self.force_index(i + 1);
            x[fi] = uf[i][0] + normal * vx;
            x[fi + 1] = uf[i][1] - normal;
        }
        if self.mechanism.has_flat_group() {
            let group = self.force_index(k + 1);
            x[group] = ug[last][0] + normal * vx;
            x[group + 1] = ug[last][1] - normal;
        }
        x[self.normal_index()] = normal;
        let mut tau = 0.0;
        for i in (0..d).rev() {
            let (s, c) = (kin.sin_phi[i], kin.cos_phi[i]);
            let sx = uf[i][0] + ug[i][0] + 2.0 * normal * vx;
            let sy = uf[i][1] + ug[i][1] - 2.0 * normal;
            tau -= half * s * sx - half * c * sy - inertia * kin.alpha[i];
            x[self.torque_index(i + 1)] = tau;
        }
        Some(x)
    }

    /// Reverse mode of [`ClosedChain::solve_structured`] at its solution
    /// `x`: from ∂L/∂τ_j (`tau_bar`, index j − 1), ∂L/∂F_R (`normal_bar`)
    /// and ∂L/∂F_01 (`base_force_bar`, the force of the base on link 1),
    /// adds the adjoints of the kinematic quantities into `bar` and returns
    /// ∂L/∂sign.
    // The inputs mirror solve_structured's outputs and the three
    // adjoint seeds one for one; a struct would only rename them.
    #[allow(clippy::too_many_arguments)]
    pub fn solve_adjoint(
        &self,
        kin: &Kin<f64>,
        sign: f64,
        x: &[f64],
        tau_bar: &[f64],
        normal_bar: f64,
        base_force_bar: [f64; 2],
        bar: &mut KinBar,
    ) -> f64 {
        let k = kin.links;
        let d = self.mechanism.driven_joints();
        let (m, half, inertia) = (
            self.link.mass_kg,
            0.5 * self.link.length_m,
            self.link.izz_kg_m2,
        );
        let vx = self.mu * sign;
        let normal = x[self.normal_index()];
        // Recover U from the solution: F_i = U_i + F_R v.
        let mut uf = [[0.0; 2]; 5];
        let mut ug = [[0.0; 2]; 5];
        for i in 0..self.force_pairs() {
            let fi = self.force_index(i + 1);
            uf[i] = [x[fi] - normal * vx, x[fi + 1] + normal];
        }
        ug[..k].copy_from_slice(&uf[1..k + 1]);
        let mut ufb = [[0.0; 2]; 5];
        let mut ugb = [[0.0; 2]; 5];
        let mut nb = normal_bar;
        let mut vxb = 0.0;
        // F_01 = U_1 + F_R (μ sign, −1).
        ufb[0][0] += base_force_bar[0];
        ufb[0][1] += base_force_bar[1];
        nb += base_force_bar[0] * vx - base_force_bar[1];
        vxb += base_force_bar[0] * normal;
        // τ_i = Σ_(i'=i..d) −M_i'.
        let mut mb = 0.0;
        let mut mbs = [0.0; 3];
        for i in 0..d {
            mb -= tau_bar[i];
            mbs[i] = mb;
        }
        for i in 0..d {
            let mb = mbs[i];
            let (s, c) = (kin.sin_phi[i], kin.cos_phi[i]);
            let sx = uf[i][0] + ug[i][0] + 2.0 * normal * vx;
            let sy = uf[i][1] + ug[i][1] - 2.0 * normal;
            bar.sin_phi[i] += mb * half * sx;
            bar.cos_phi[i] -= mb * half * sy;
            bar.alpha[i] -= mb * inertia;
            let (sxb, syb) = (mb * half * s, -mb * half * c);
            ufb[i][0] += sxb;
            ufb[i][1] += syb;
            ugb[i][0] += sxb;
            ugb[i][1] += syb;
            nb += 2.0 * vx * sxb - 2.0 * syb;
            vxb += 2.0 * normal * sxb;
        }
        // F_R = −Mu / Mv.
        let last = k - 1;
        let (sk, ck) = (kin.sin_phi[last], kin.cos_phi[last]);
        let mv_part = 2.0 * half * (sk * vx + ck);
        let mub = -nb / mv_part;
        let mvb = -nb * normal / mv_part;
        bar.sin_phi[last] += mvb * 2.0 * half * vx;
        bar.cos_phi[last] += mvb * 2.0 * half;
        vxb += mvb * 2.0 * half * sk;
        bar.sin_phi[last] += mub * half * (uf[last][0] + ug[last][0]);
        bar.cos_phi[last] -= mub * half * (uf[last][1] + ug[last][1]);
        bar.alpha[last] -= mub * inertia;
        let (sxb, syb) = (mub * half * sk, -mub * half * ck);
        ufb[last][0] += sxb;
        ufb[last][1] += syb;
        ugb[last][0] += sxb;
        ugb[last][1] += syb;
        // The inward force balances, backwards (outward).
        for i in 0..k {
            let a = &mut bar.centroid_acc[i];
            a[0] += m * ufb[i][0];
            a[1] += m * ufb[i][1];
            ugb[i][0] += ufb[i][0];
            ugb[i][1] += ufb[i][1];
            if i + 1 < k {
                ufb[i + 1][0] += ugb[i][0];
                ufb[i + 1][1] += ugb[i][1];
            }
        }
        if self.mechanism.has_flat_group() {
            let mf = self.flat_mass_kg;
            bar.joint_acc[k][0] += mf * ugb[last][0];
            bar.joint_acc[k][1] += mf * ugb[last][1];
        }
        self.mu * vxb
    }

    /// A and b, read off the residual: b = −r(0), column j of A = r(e_j) + b
    /// (the slow, obviously right way; [`ClosedChain::assemble_into`] is
    /// checked against it).
    pub fn assemble_by_probing(
        &self,
        kin: &Kin<f64>,
        sign: f64,
    ) -> ([[f64; MAX_N]; MAX_N], [f64; MAX_N]) {
        let n = self.size();
        let mut a = [[0.0; MAX_N]; MAX_N];
        let mut x = [0.0; MAX_N];
        let mut r = [0.0; MAX_N];
        self.residual(kin, sign, &x[..n], &mut r[..n]);
        let mut b = [0.0; MAX_N];
        for i in 0..n {
            b[i] = -r[i];
        }
        for j in 0..n {
            x[j] = 1.0;
            self.residual(kin, sign, &x[..n], &mut r[..n]);
            x[j] = 0.0;
            for i in 0..n {
                a[i][j] = r[i] + b[i];
            }
        }
        (a, b)
    }

    /// Writes the coefficients of [`ClosedChain::residual`] into `a`
    /// (zeroed by the caller) and returns b = −r(0).
    pub fn assemble_into(
        &self,
        kin: &Kin<f64>,
        sign: f64,
        a: &mut [[f64; MAX_N]; MAX_N],
    ) -> [f64; MAX_N] {
        let n = self.size();
        let mut r = [0.0; MAX_N];
        self.residual(kin, sign, &[0.0; MAX_N][..n], &mut r[..n]);
        let mut b = [0.0; MAX_N];
        for i in 0..n {
            b[i] = -r[i];
        }
        let half = 0.5 * self.link.length_m;
        let d = self.mechanism.driven_joints();
        let normal = self.normal_index();
        let mu_sign = self.mu * sign;
        for i in 1..=kin.links {
            let row = 3 * (i - 1);
            let (s, c) = (kin.sin_phi[i - 1], kin.cos_phi[i - 1]);
            let fi = self.force_index(i);
            a[row][fi] = 1.0;
            a[row + 1][fi + 1] = 1.0;
            a[row + 2][fi] = half * s;
            a[row + 2][fi + 1] = -half * c;
            if i < self.force_pairs() {
                let fo = self.force_index(i + 1);
                a[row][fo] = -1.0;
                a[row + 1][fo + 1] = -1.0;
                a[row + 2][fo] = half * s;
                a[row + 2][fo + 1] = -half * c;
            } else {
                // Contact as G = (μ sign F_R, −F_R).
                a[row][normal] = -mu_sign;
                a[row + 1][normal] = 1.0;
                a[row + 2][normal] = half * s * mu_sign + half * c;
            }
            if i <= d {
                a[row + 2][self.torque_index(i)] = 1.0;
            }
            if i < d {
                a[row + 2][self.torque_index(i + 1)] = -1.0;
            }
        }
        if self.mechanism.has_flat_group() {
            let (group, row) = (self.force_index(kin.links + 1), 3 * kin.links);
            a[row][group] = 1.0;
            a[row][normal] = -mu_sign;
            a[row + 1][group + 1] = 1.0;
            a[row + 1][normal] = 1.0;
        }
        b
    }

    /// Solves one sample: the factorisation (kept for the gradient) and x.
    pub fn solve(&self, kin: &Kin<f64>, sign: f64) -> Option<(Lu, [f64; MAX_N])> {
        let mut lu = Lu::zeroed(self.size());
        let x = self.solve_into(kin, sign, &mut lu)?;
        Some((lu, x))
    }

    /// As [`ClosedChain::solve`], factorising into `lu` (a [`Lu::zeroed`]
    /// of the system's size) in place.
    pub fn solve_into(&self, kin: &Kin<f64>, sign: f64, lu: &mut Lu) -> Option<[f64; MAX_N]> {
        let b = self.assemble_into(kin, sign, lu.matrix_mut());
        lu.factor_in_place().then(|| lu.solve(&b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::kinematics::kinematics;

    const CLOSED: [Mechanism; 6] = [
        Mechanism::M1,
        Mechanism::M2,
        Mechanism::M3,
        Mechanism::T1,
        Mechanism::T2,
        Mechanism::T3,
    ];

    #[test]
    fn structured_solve_matches_the_dense_factorisation() {
        let link = LinkParams::thin_rod(0.015, 0.14);
        for mechanism in CLOSED {
            for sign in [-1.0, 0.0, 0.3, 1.0] {
                let chain = ClosedChain {
                    mechanism,
                    link,
                    flat_mass_kg: 0.03,
                    mu: 0.4,
                };
                let kin = kinematics::<f64>(
                    mechanism,
                    0.14,
                    &[0.3, -0.2, -0.4],
                    &[0.5, -1.0, 0.7],
                    &[2.0, -3.0, 1.0],
                )
                .unwrap();
                let (_, dense) = chain.solve(&kin, sign).unwrap();
                let fast = chain.solve_structured(&kin, sign).unwrap();
                for i in 0..chain.size() {
                    assert!(
                        (dense[i] - fast[i]).abs() < 1e-12 * (1.0 + dense[i].abs()),
                        "{mechanism:?} x[{i}]: {} vs {}",
                        dense[i],
                        fast[i]
                    );
                }
            }
        }
    }

    #[test]
    fn direct_assembly_matches_probing_the_residual() {
        let link = LinkParams::thin_rod(0.015, 0.14);
        for mechanism in CLOSED {
            for sign in [-1.0, 0.0, 1.0] {
                let chain = ClosedChain {
                    mechanism,
                    link,
                    flat_mass_kg: 0.03,
                    mu: 0.4,
                };
                let th = [0.3, -0.2, -0.4];
                let kin =
                    kinematics::<f64>(mechanism, 0.14, &th, &[0.5, -1.0, 0.7], &[2.0, -3.0, 1.0])
                        .unwrap();
                let (a0, b0) = chain.assemble_by_probing(&kin, sign);
                let mut a = [[0.0; MAX_N]; MAX_N];
                let b = chain.assemble_into(&kin, sign, &mut a);
                for i in 0..chain.size() {
                    assert!((b[i] - b0[i]).abs() < 1e-15);
                    for j in 0..MAX_N {
                        assert!(
                            (a[i][j] - a0[i][j]).abs() < 1e-15,
                            "{mechanism:?} A[{i}][{j}]: {} vs {}",
                            a[i][j],
                            a0[i][j]
                        );
                    }
                }
            }
        }
    }
}
