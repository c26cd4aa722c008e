//! Exact gradient of a step's effort (and of any weighted sum of its
//! constraints) with respect to the free control points, through the
//! per-sample linear solves.
//!
//! At each sample the closed-chain forces solve r(x, p) = A(p) x − b(p) = 0,
//! so dx/dp = A⁻¹ (db/dp − dA/dp x) = −A⁻¹ ∂r/∂p. For an objective L that
//! depends on x through g = ∂L/∂x, the adjoint λ = A⁻ᵀ g (one transposed
//! solve reusing the sample's LU factorisation) gives
//! dL/dp = −λᵀ ∂r/∂p (Nocedal & Wright, *Numerical Optimization*, 2nd ed.,
//! §8.2 and the reduced-gradient argument of §15.3). λᵀ ∂r/∂p at fixed x,
//! and the kinematic constraints' terms, come from one reverse-mode pass
//! per sample: the residual's adjoint ([`ClosedChain::residual_adjoint`])
//! gives the adjoints of the kinematic quantities, the reverse of the
//! kinematics ([`kinematics_adjoint`]: outward recursion, passive joint,
//! partial sums) those of the driven joint states, and the B-spline basis
//! (the trajectories are linear in p) those of p. All of it is exact; it
//! only replaces carrying a nine-component derivative through every
//! quantity with one backward sweep. The Coulomb sign is piecewise constant
//! and held fixed; a smoothed friction law is differentiated through the
//! sliding speed. The open chain needs no solve: its torques are dual
//! numbers.
//!
//! [`ClosedChain::residual_adjoint`]: super::closed_chain::ClosedChain::residual_adjoint
// Index loops: the adjoint sweep indexes the parameter q across the
// gradient and the per-sample derivative arrays together.
#![allow(clippy::needless_range_loop)]

use super::constraints::ConstraintKind;
use super::dual::MAX_PARAMS;
use super::effort;
use super::kinematics::{kinematics_adjoint, KinBar, MAX_JOINTS, MAX_LINKS};
use super::step_model::{Forward, Friction, StepModel};
use super::GRAVITY_M_S2;

/// Per-sample seeds of the constraint terms: ∂L/∂θ_j and ∂L/∂y_i.
#[derive(Clone, Copy, Default)]
struct Seeds {
    theta: [f64; MAX_JOINTS],
    height: [f64; MAX_LINKS + 1],
    normal: f64,
    /// ∂L/∂τ_1 and ∂L/∂F_01 from the base-stability margins.
    tau1: f64,
    base_force: [f64; 2],
    /// ∂L/∂(wedge sine).
    wedge: f64,
    any: bool,
}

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
        let mut g_tau = vec![[0.0; 3]; m_count];
        let mut scratch = vec![0.0; m_count];
        for j in 0..d {
            effort::joint_effort_gradient(&fw.torque_nm[j], dt, &mut scratch);
            for (g, v) in g_tau.iter_mut().zip(&scratch) {
                g[j] = v * effort_weight;
            }
        }
        // Constraint seeds per sample.
        let mut seeds = vec![Seeds::default(); m_count];
        let inv_mg = 1.0 / (self.params.link.mass_kg * GRAVITY_M_S2);
        let inv_l = 1.0 / self.params.link.length_m;
        let inv_mgl = inv_mg * inv_l;
        let base = self.base();
        let mu = self.params.mu;
        let hold = 1.0 - super::constraints::STABILITY_RESERVE;
        for (c, &w) in fw.constraints.iter().zip(weights) {
            if w == 0.0 {
                continue;
            }
            let s = &mut seeds[c.sample];
            s.any = true;
            match c.kind {
                ConstraintKind::NormalForce => s.normal -= w * inv_mg,
                ConstraintKind::JointRange => {
                    let th = fw.kin[c.sample].theta[c.joint];
                    s.theta[c.joint] += if th >= 0.0 { w } else { -w };
                }
                ConstraintKind::GroundClearance => s.height[c.joint] -= w * inv_l,
                ConstraintKind::AsinDomain | ConstraintKind::RegularSystem => {}
                // (τ_1 − (1 − r) W c) / m g l
                ConstraintKind::BaseTipFarEnd => s.tau1 += w * inv_mgl,
                // (−τ_1 − (1 − r) (W (L − c) + L F_y)) / m g l
                ConstraintKind::BaseTipNearEnd => {
                    s.tau1 -= w * inv_mgl;
                    s.base_force[1] -= w * hold * base.length_m * inv_mgl;
                }
                // (±F_x − (1 − r) μ (W + F_y)) / m g
                ConstraintKind::BaseSlide => {
                    let dir = if c.joint == 0 { 1.0 } else { -1.0 };
                    s.base_force[0] += dir * w * inv_mg;
                    s.base_force[1] -= hold * mu * w * inv_mg;
                }
                // sin 5° − wedge sine
                ConstraintKind::TipWedge => s.wedge -= w,
                // −(F_R − (1 + r) F_min) / m g
                ConstraintKind::GroupLift => s.normal -= w * inv_mg,
            }
        }
        let mech = self.plan.mechanism;
        let l = self.params.link.length_m;
        let chain = self.closed_chain();
        let n = chain.size();
        for m in 0..m_count {
            let seed = &seeds[m];
            let kin = &fw.kin[m];
            let mut bar = KinBar::default();
            let mut active = seed.any;
            if mech.is_closed() {
                let mut tau_bar = g_tau[m];
                tau_bar[0] += seed.tau1;
                let loads_seeded = seed.normal != 0.0
                    || seed.base_force != [0.0; 2]
                    || tau_bar[..d].iter().any(|&v| v != 0.0);
                if loads_seeded || seed.wedge != 0.0 {
                    active = true;
                    let mut sign_bar = if loads_seeded {
                        chain.solve_adjoint(
                            kin,
                            fw.sign[m],
                            &fw.x[m][..n],
                            &tau_bar[..d],
                            seed.normal,
                            seed.base_force,
                            &mut bar,
                        )
                    } else {
                        0.0
                    };
                    if seed.wedge != 0.0 {
                        // wedge sine = (cos φ_k + μ sign sin φ_k) / √(1 + μ²)
                        let last = kin.links - 1;
                        let k = seed.wedge / (1.0 + mu * mu).sqrt();
                        bar.cos_phi[last] += k;
                        bar.sin_phi[last] += k * mu * fw.sign[m];
                        sign_bar += k * mu * kin.sin_phi[last];
                    }
                    if let Friction::Smoothed(eps) = self.friction {
                        let t = fw.sign[m];
                        bar.joint_vel[kin.links][0] += sign_bar * (1.0 - t * t) / eps;
                    }
                }
            } else {
                for (j, &g) in g_tau[m].iter().enumerate() {
                    let g = if j == 0 { g + seed.tau1 } else { g };
                    let t = fw.open_torque[m][j];
                    for q in 0..n_p {
                        grad[q] += g * t.d[q];
                    }
                }
                let f = fw.open_base_force[m];
                for (axis, &g) in seed.base_force.iter().enumerate() {
                    for q in 0..n_p {
                        grad[q] += g * f[axis].d[q];
                    }
                }
            }
            if !active {
                continue;
            }
            bar.theta = seed.theta;
            for (i, &h) in seed.height.iter().enumerate() {
                bar.joint_pos[i][1] += h;
            }
            let driven = kinematics_adjoint(mech, l, kin, &mut bar);
            self.add_driven_adjoint(m, &driven, &mut grad[..n_p]);
        }
        grad[..n_p].to_vec()
    }
}
