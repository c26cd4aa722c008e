//! The closed chains M1, M2 and M3: Newton and Euler for every moving link
//! at one sample, as a linear system A(φ) x = b(φ, φ̇, φ̈) in the joint
//! forces, the normal force and the driven torques (gait-model.md,
//! "Dynamics"; 9×9, 12×12, 14×14).
//!
//! Unknowns x: F_(i−1)i (x, y) for i = 1..=k' (k' = k, plus the joint into
//! the flat group in M3), then F_R, then τ_1..τ_d. Passive joints carry zero
//! torque. For link i, with G_i the force it exerts on link i + 1 (for the
//! last link of M1/M2 the ground contact enters as G_k = −(F_fr, F_R)):
//!
//!   F_(i−1)i − G_i = m (a_ci + g ŷ)
//!   τ_i − τ_(i+1) + (l/2) sin φ_i (F_(i−1)i,x + G_i,x)
//!                 − (l/2) cos φ_i (F_(i−1)i,y + G_i,y) = I φ̈_i
//!
//! and in M3 the flat group of mass m_f: F_45 + (F_fr, F_R) = m_f (a_5 + g ŷ).
//! Coulomb friction F_fr = −μ F_R sign(v_slide,x), sign(v) = 0 for
//! |v| < 1e-12 m/s, keeps the system linear at each sample.
//!
//! The equations are written once, as the residual r(x) = A x − b, generic
//! over [`Real`]; A and b are read off r in plain numbers, and the gradient
//! uses ∂r/∂p at fixed x with dual numbers (see [`super::gradient`]).

use super::dual::Real;
use super::kinematics::Kin;
use super::lu::{Lu, MAX_N};
use super::steps::Mechanism;
use super::{LinkParams, GRAVITY_M_S2};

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
    /// The mechanism (M1, M2 or M3).
    pub mechanism: Mechanism,
    /// The moving links.
    pub link: LinkParams,
    /// Mass of the flat sliding group (M3), kg.
    pub flat_mass_kg: f64,
    /// Coulomb coefficient μ.
    pub mu: f64,
}

impl ClosedChain {
    /// Force pairs k' among the unknowns.
    pub fn force_pairs(&self) -> usize {
        self.mechanism.rigid_links() + usize::from(self.mechanism == Mechanism::M3)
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

    /// r = A x − b at the state `kin` with the friction sign `sign`.
    pub fn residual<S: Real>(&self, kin: &Kin<S>, sign: f64, x: &[f64], r: &mut [S]) {
        let k = kin.links;
        let (m, half, inertia) = (
            self.link.mass_kg,
            0.5 * self.link.length_m,
            self.link.izz_kg_m2,
        );
        let d = self.mechanism.driven_joints();
        let force = |i: usize| [x[self.force_index(i)], x[self.force_index(i) + 1]];
        let torque = |j: usize| {
            if j >= 1 && j <= d {
                x[self.torque_index(j)]
            } else {
                0.0
            }
        };
        let normal = x[self.normal_index()];
        let friction = -self.mu * sign * normal;
        for i in 1..=k {
            let f_in = force(i);
            let g_out = if i < self.force_pairs() {
                force(i + 1)
            } else {
                [-friction, -normal]
            };
            let a = kin.centroid_acc[i - 1];
            let (s, c) = (kin.sin_phi[i - 1], kin.cos_phi[i - 1]);
            let row = 3 * (i - 1);
            r[row] = S::cst(f_in[0] - g_out[0]) - a[0].scale(m);
            r[row + 1] = S::cst(f_in[1] - g_out[1] - m * GRAVITY_M_S2) - a[1].scale(m);
            r[row + 2] = S::cst(torque(i) - torque(i + 1)) + s.scale(half * (f_in[0] + g_out[0]))
                - c.scale(half * (f_in[1] + g_out[1]))
                - kin.alpha[i - 1].scale(inertia);
        }
        if self.mechanism == Mechanism::M3 {
            let f = force(5);
            let a = kin.joint_acc[k];
            r[12] = S::cst(f[0] + friction) - a[0].scale(self.flat_mass_kg);
            r[13] = S::cst(f[1] + normal - self.flat_mass_kg * GRAVITY_M_S2)
                - a[1].scale(self.flat_mass_kg);
        }
    }

    /// A and b, read off the residual: b = −r(0), column j of A = r(e_j) + b.
    pub fn assemble(&self, kin: &Kin<f64>, sign: f64) -> ([[f64; MAX_N]; MAX_N], [f64; MAX_N]) {
        let n = self.size();
        let mut x = [0.0; MAX_N];
        let mut r = [0.0; MAX_N];
        self.residual(kin, sign, &x[..n], &mut r[..n]);
        let mut b = [0.0; MAX_N];
        for i in 0..n {
            b[i] = -r[i];
        }
        let mut a = [[0.0; MAX_N]; MAX_N];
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

    /// Solves one sample: the factorisation (kept for the gradient) and x.
    pub fn solve(&self, kin: &Kin<f64>, sign: f64) -> Option<(Lu, [f64; MAX_N])> {
        let (a, b) = self.assemble(kin, sign);
        let lu = Lu::factor(self.size(), a)?;
        let x = lu.solve(&b);
        Some((lu, x))
    }
}
