//! Exact gradient of a step's effort (and of any weighted sum of its
//! constraints) with respect to the free control points, through the
//! per-sample linear solves.
//!
//! At each sample the closed-chain forces solve r(x, p) = A(p) x − b(p) = 0,
//! so dx/dp = A⁻¹ (db/dp − dA/dp x) = −A⁻¹ ∂r/∂p. For an objective L that
//! depends on x through g = ∂L/∂x, the adjoint λ = A⁻ᵀ g (one transposed
//! solve reusing the sample's LU factorisation) gives
//! dL/dp = −λᵀ ∂r/∂p (Nocedal & Wright, *Numerical Optimization*, 2nd ed.,
//! §8.2 and the reduced-gradient argument of §15.3). ∂r/∂p at fixed x comes
//! from evaluating the residual with dual-number kinematics: the derivatives
//! of the B-spline basis, the passive-joint constraint and the outward
//! recursion are carried exactly. The Coulomb sign is piecewise constant and
//! held fixed; a smoothed friction law is differentiated through the
//! sliding speed. The open chain needs no solve: its torques are dual numbers.

use super::constraints::ConstraintKind;
use super::dual::{Dual, Real, MAX_PARAMS};
use super::effort;
use super::lu::MAX_N;
use super::step_model::{Forward, StepModel};
use super::GRAVITY_M_S2;

impl StepModel {
    /// ∇(effort_weight · J + Σ_i w_i c_i) w.r.t. p, where c_i are the
    /// forward pass's sampled constraints (`weights` empty means all zero).
    pub(crate) fn gradient(&self, fw: &Forward, effort_weight: f64, weights: &[f64]) -> Vec<f64> {
        let n_p = self.param_count();
        let m_count = fw.kin.len();
        let d = self.plan.mechanism.driven_joints();
        let dt = self.dt_s();
        let mut grad = [0.0; MAX_PARAMS];
        // ∂L/∂τ per joint and sample.
        let mut g_tau = vec![vec![0.0; m_count]; d];
        for j in 0..d {
            effort::joint_effort_gradient(&fw.torque_nm[j], dt, &mut g_tau[j]);
            g_tau[j].iter_mut().for_each(|v| *v *= effort_weight);
        }
        // Direct constraint terms; force terms collected per sample.
        let mut g_normal = vec![0.0; m_count];
        let inv_mg = 1.0 / (self.params.link.mass_kg * GRAVITY_M_S2);
        for (c, &w) in fw.constraints.iter().zip(weights) {
            if w == 0.0 {
                continue;
            }
            if c.kind == ConstraintKind::NormalForce {
                g_normal[c.sample] -= w * inv_mg;
            } else {
                for q in 0..n_p {
                    grad[q] += w * c.grad[q];
                }
            }
        }
        if self.plan.mechanism.is_closed() {
            self.adjoint_terms(fw, &g_tau, &g_normal, &mut grad);
        } else {
            for m in 0..m_count {
                for (j, g) in g_tau.iter().enumerate() {
                    let t = fw.open_torque[m][j];
                    for q in 0..n_p {
                        grad[q] += g[m] * t.d[q];
                    }
                }
            }
        }
        grad[..n_p].to_vec()
    }

    /// Adds −λ_mᵀ ∂r_m/∂p over the samples of a closed chain.
    fn adjoint_terms(
        &self,
        fw: &Forward,
        g_tau: &[Vec<f64>],
        g_normal: &[f64],
        grad: &mut [f64; MAX_PARAMS],
    ) {
        let chain = self.closed_chain();
        let n = chain.size();
        let n_p = self.param_count();
        for m in 0..fw.kin.len() {
            let mut g = [0.0; MAX_N];
            for (j, gt) in g_tau.iter().enumerate() {
                g[chain.torque_index(j + 1)] = gt[m];
            }
            g[chain.normal_index()] = g_normal[m];
            if g[..n].iter().all(|&v| v == 0.0) {
                continue;
            }
            let lambda = fw.lu[m].solve_transpose(&g);
            let mut r = [Dual::cst(0.0); MAX_N];
            let kin = &fw.kin[m];
            let sign = self.friction.sign(kin.joint_vel[kin.links][0]);
            chain.residual(kin, sign, &fw.x[m][..n], &mut r[..n]);
            for e in 0..n {
                if lambda[e] != 0.0 {
                    for q in 0..n_p {
                        grad[q] -= lambda[e] * r[e].d[q];
                    }
                }
            }
        }
    }
}
