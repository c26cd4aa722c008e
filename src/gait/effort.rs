//! Effort of a step (gait-model.md, "Effort and optimisation"), sampled at
//! M points, Δt = t_s / (M − 1):
//!
//!   J = ½ Σ_joints Σ_intervals ((τ_m + τ_(m+1)) / 2)² Δt     (N²·m²·s)
//!
//! and its derivative with respect to each sampled torque,
//! ∂J/∂τ_m = ½ Δt (ā_(m−1) + ā_m) with ā_m = (τ_m + τ_(m+1)) / 2 (terms
//! outside the intervals dropped).

/// Effort of one joint's sampled torque (N·m) at spacing `dt_s`.
pub fn joint_effort(torque_nm: &[f64], dt_s: f64) -> f64 {
    0.5 * dt_s
        * torque_nm
            .windows(2)
            .map(|w| (0.5 * (w[0] + w[1])).powi(2))
            .sum::<f64>()
}

/// ∂J/∂τ_m for one joint, written into `out` (same length as `torque_nm`).
pub fn joint_effort_gradient(torque_nm: &[f64], dt_s: f64, out: &mut [f64]) {
    out.iter_mut().for_each(|v| *v = 0.0);
    for (m, w) in torque_nm.windows(2).enumerate() {
        let mid = 0.5 * (w[0] + w[1]);
        out[m] += 0.5 * dt_s * mid;
        out[m + 1] += 0.5 * dt_s * mid;
    }
}

/// RMS torque over the step by the same midpoint rule, N·m:
/// √(Σ ā_m² Δt / t_s) = √(2 J / t_s).
pub fn rms_torque(torque_nm: &[f64], dt_s: f64) -> f64 {
    let t_s = dt_s * (torque_nm.len().saturating_sub(1)) as f64;
    if t_s > 0.0 {
        (2.0 * joint_effort(torque_nm, dt_s) / t_s).sqrt()
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_torque_effort_is_half_tau_squared_time() {
        let tau = vec![0.2; 21];
        let j = joint_effort(&tau, 0.05);
        assert!((j - 0.5 * 0.04 * 1.0).abs() < 1e-15);
        assert!((rms_torque(&tau, 0.05) - 0.2).abs() < 1e-15);
    }

    #[test]
    fn effort_gradient_matches_differences() {
        let tau: Vec<f64> = (0..7).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut g = vec![0.0; 7];
        joint_effort_gradient(&tau, 0.1, &mut g);
        for m in 0..7 {
            let mut p = tau.clone();
            p[m] += 1e-6;
            let mut q = tau.clone();
            q[m] -= 1e-6;
            let fd = (joint_effort(&p, 0.1) - joint_effort(&q, 0.1)) / 2e-6;
            assert!((g[m] - fd).abs() < 1e-9);
        }
    }
}
