//! Kinematics of one sample of a step (gait-model.md, "Kinematics"): link
//! angles φ_i = θ_1 + … + θ_i with their rates, the passive joint of a closed
//! chain from keeping the tip on the ground, and joint and centroid
//! positions, velocities and accelerations by the outward recursion of
//! Craig's Newton–Euler (Craig, *Introduction to Robotics*, 3rd ed., §6.5),
//! in the plane and in world axes.
//!
//! Closed chains: Σ_{i≤k} sin φ_i = 0, so φ_k = asin(−Σ_{i<k} sin φ_i);
//! once and twice differentiated,
//! φ̇_k = −Σ_{i<k} cos φ_i φ̇_i / cos φ_k and
//! φ̈_k = (Σ_{i<k} (sin φ_i φ̇_i² − cos φ_i φ̈_i) + sin φ_k φ̇_k²) / cos φ_k.
//! With a flat group (M3, T3) the group keeps θ_(k+1) = −φ_k and translates
//! with joint k + 1.
//!
//! Units: m, rad, s. Generic over [`Real`] so the same code gives values and
//! exact derivatives with respect to the free control points.

use super::dual::Real;
use super::steps::Mechanism;
use std::cmp::Ordering;

/// Most moving rigid links of any mechanism.
pub const MAX_LINKS: usize = 4;
/// Most local joints of any mechanism.
pub const MAX_JOINTS: usize = 5;

/// A planar vector.
pub type V2<S> = [S; 2];

/// The state of the moving part at one sample.
#[derive(Debug, Clone, Copy)]
pub struct Kin<S> {
    /// Moving rigid links k.
    pub links: usize,
    /// Absolute link angles φ_i, rad (index i − 1).
    pub phi: [S; MAX_LINKS],
    /// sin φ_i.
    pub sin_phi: [S; MAX_LINKS],
    /// cos φ_i.
    pub cos_phi: [S; MAX_LINKS],
    /// φ̇_i, rad/s.
    pub omega: [S; MAX_LINKS],
    /// φ̈_i, rad/s².
    pub alpha: [S; MAX_LINKS],
    /// Local joint angles θ_j, rad (driven then passive).
    pub theta: [S; MAX_JOINTS],
    /// θ̇_j, rad/s.
    pub theta_dot: [S; MAX_JOINTS],
    /// Joint positions, m: index 0 is joint 1 (origin), index k the tip of
    /// link k.
    pub joint_pos: [V2<S>; MAX_LINKS + 1],
    /// Joint velocities, m/s.
    pub joint_vel: [V2<S>; MAX_LINKS + 1],
    /// Joint accelerations, m/s².
    pub joint_acc: [V2<S>; MAX_LINKS + 1],
    /// Centroid accelerations of links 1..=k, m/s².
    pub centroid_acc: [V2<S>; MAX_LINKS],
    /// The asin argument −Σ_{i<k} sin φ_i of a closed chain (0 if open).
    pub asin_arg: f64,
}

/// Why a state has no kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AsinDomain {
    /// The asin argument found, outside (−1, 1).
    pub argument: f64,
}

/// Outward kinematics of `mechanism` for link length `length_m`, from the
/// driven joints' angles, rates and accelerations (rad, rad/s, rad/s²).
#[inline]
pub fn kinematics<S: Real>(
    mechanism: Mechanism,
    length_m: f64,
    theta: &[S],
    theta_dot: &[S],
    theta_ddot: &[S],
) -> Result<Kin<S>, AsinDomain> {
    let k = mechanism.rigid_links();
    let d = mechanism.driven_joints();
    let zero = S::cst(0.0);
    let mut phi = [zero; MAX_LINKS];
    let mut omega = [zero; MAX_LINKS];
    let mut alpha = [zero; MAX_LINKS];
    let (mut p, mut w, mut a) = (zero, zero, zero);
    for j in 0..d {
        p = p + theta[j];
        w = w + theta_dot[j];
        a = a + theta_ddot[j];
        phi[j] = p;
        omega[j] = w;
        alpha[j] = a;
    }
    let mut sin_phi = [zero; MAX_LINKS];
    let mut cos_phi = [zero; MAX_LINKS];
    for i in 0..d {
        sin_phi[i] = phi[i].sin();
        cos_phi[i] = phi[i].cos();
    }
    let mut asin_arg = 0.0;
    if mechanism.is_closed() {
        let last = k - 1;
        let mut s = zero;
        let mut sv = zero;
        let mut sa = zero;
        for i in 0..last {
            s = s + sin_phi[i];
            sv = sv + cos_phi[i] * omega[i];
            sa = sa + sin_phi[i] * omega[i] * omega[i] - cos_phi[i] * alpha[i];
        }
        asin_arg = -s.val();
        // NaN is out of the domain too.
        if asin_arg.abs().partial_cmp(&1.0) != Some(Ordering::Less) {
            return Err(AsinDomain { argument: asin_arg });
        }
        let sk = -s;
        let ck = (S::cst(1.0) - sk * sk).sqrt();
        phi[last] = sk.asin();
        sin_phi[last] = sk;
        cos_phi[last] = ck;
        omega[last] = -sv / ck;
        alpha[last] = (sa + sk * omega[last] * omega[last]) / ck;
    }
    let mut th = [zero; MAX_JOINTS];
    let mut thd = [zero; MAX_JOINTS];
    th[..d].copy_from_slice(&theta[..d]);
    thd[..d].copy_from_slice(&theta_dot[..d]);
    for j in d..k {
        th[j] = phi[j] - phi[j - 1];
        thd[j] = omega[j] - omega[j - 1];
    }
    if mechanism.has_flat_group() {
        th[k] = -phi[k - 1];
        thd[k] = -omega[k - 1];
    }
    let mut kin = Kin {
        links: k,
        phi,
        sin_phi,
        cos_phi,
        omega,
        alpha,
        theta: th,
        theta_dot: thd,
        joint_pos: [[zero; 2]; MAX_LINKS + 1],
        joint_vel: [[zero; 2]; MAX_LINKS + 1],
        joint_acc: [[zero; 2]; MAX_LINKS + 1],
        centroid_acc: [[zero; 2]; MAX_LINKS],
        asin_arg,
    };
    outward(&mut kin, length_m);
    Ok(kin)
}

/// Outward recursion of joint and centroid motion from the base (at rest at
/// the origin).
#[inline]
fn outward<S: Real>(kin: &mut Kin<S>, length_m: f64) {
    let l = length_m;
    for i in 0..kin.links {
        let (s, c, w, a) = (kin.sin_phi[i], kin.cos_phi[i], kin.omega[i], kin.alpha[i]);
        let w2 = w * w;
        // Acceleration of a point at distance r along the link: r α (−s, c) − r ω² (c, s).
        let acc = |r: f64| [(-(a * s) - w2 * c).scale(r), (a * c - w2 * s).scale(r)];
        let base = kin.joint_acc[i];
        let half = acc(0.5 * l);
        kin.centroid_acc[i] = [base[0] + half[0], base[1] + half[1]];
        let full = acc(l);
        kin.joint_acc[i + 1] = [base[0] + full[0], base[1] + full[1]];
        let v = kin.joint_vel[i];
        kin.joint_vel[i + 1] = [v[0] - (w * s).scale(l), v[1] + (w * c).scale(l)];
        let p = kin.joint_pos[i];
        kin.joint_pos[i + 1] = [p[0] + c.scale(l), p[1] + s.scale(l)];
    }
}

/// Adjoints (∂L/∂·) of the quantities of a [`Kin`] for some scalar L: the
/// input of [`kinematics_adjoint`]. Fields left zero do not enter L.
#[derive(Debug, Clone, Copy, Default)]
pub struct KinBar {
    /// ∂L/∂φ_i.
    pub phi: [f64; MAX_LINKS],
    /// ∂L/∂sin φ_i.
    pub sin_phi: [f64; MAX_LINKS],
    /// ∂L/∂cos φ_i.
    pub cos_phi: [f64; MAX_LINKS],
    /// ∂L/∂φ̇_i.
    pub omega: [f64; MAX_LINKS],
    /// ∂L/∂φ̈_i.
    pub alpha: [f64; MAX_LINKS],
    /// ∂L/∂θ_j.
    pub theta: [f64; MAX_JOINTS],
    /// ∂L/∂(joint positions).
    pub joint_pos: [V2<f64>; MAX_LINKS + 1],
    /// ∂L/∂(joint velocities).
    pub joint_vel: [V2<f64>; MAX_LINKS + 1],
    /// ∂L/∂(joint accelerations).
    pub joint_acc: [V2<f64>; MAX_LINKS + 1],
    /// ∂L/∂(centroid accelerations).
    pub centroid_acc: [V2<f64>; MAX_LINKS],
}

/// Reverse mode of [`kinematics`]: from the adjoints `bar` of the outputs
/// at the state `kin` (computed by [`kinematics`] in plain numbers), the
/// adjoints of the driven joints' angles, rates and accelerations,
/// `[∂L/∂θ, ∂L/∂θ̇, ∂L/∂θ̈]` (index j − 1). The same chain rule the dual
/// numbers apply, run backwards: one pass for any L instead of one
/// derivative component per parameter.
pub fn kinematics_adjoint(
    mechanism: Mechanism,
    length_m: f64,
    kin: &Kin<f64>,
    bar: &mut KinBar,
) -> [[f64; 3]; 3] {
    let l = length_m;
    let k = kin.links;
    let d = mechanism.driven_joints();
    // Outward recursion, backwards.
    for i in (0..k).rev() {
        let (s, c, w, a) = (kin.sin_phi[i], kin.cos_phi[i], kin.omega[i], kin.alpha[i]);
        let w2 = w * w;
        let cb = bar.centroid_acc[i];
        let jb = bar.joint_acc[i + 1];
        let axb = 0.5 * l * cb[0] + l * jb[0];
        let ayb = 0.5 * l * cb[1] + l * jb[1];
        bar.joint_acc[i][0] += cb[0] + jb[0];
        bar.joint_acc[i][1] += cb[1] + jb[1];
        bar.alpha[i] += -s * axb + c * ayb;
        let mut sb = -a * axb - w2 * ayb;
        let mut cbar = -w2 * axb + a * ayb;
        let w2b = -c * axb - s * ayb;
        let mut wb = 2.0 * w * w2b;
        let vb = bar.joint_vel[i + 1];
        bar.joint_vel[i][0] += vb[0];
        bar.joint_vel[i][1] += vb[1];
        wb += l * (-s * vb[0] + c * vb[1]);
        sb -= l * w * vb[0];
        cbar += l * w * vb[1];
        let pb = bar.joint_pos[i + 1];
        bar.joint_pos[i][0] += pb[0];
        bar.joint_pos[i][1] += pb[1];
        cbar += l * pb[0];
        sb += l * pb[1];
        bar.sin_phi[i] += sb;
        bar.cos_phi[i] += cbar;
        bar.omega[i] += wb;
    }
    // Passive joint angles.
    for j in d..k {
        bar.phi[j] += bar.theta[j];
        bar.phi[j - 1] -= bar.theta[j];
    }
    if mechanism.has_flat_group() {
        bar.phi[k - 1] -= bar.theta[k];
    }
    // The passive link of a closed chain.
    if mechanism.is_closed() {
        let last = k - 1;
        let (sk, ck) = (kin.sin_phi[last], kin.cos_phi[last]);
        let (wl, al) = (kin.omega[last], kin.alpha[last]);
        let alb = bar.alpha[last];
        // α_k = (Σa + s_k ω_k²) / c_k
        let sab = alb / ck;
        let mut skb = alb * wl * wl / ck + bar.sin_phi[last] + bar.phi[last] / ck;
        let wlb = bar.omega[last] + alb * 2.0 * sk * wl / ck;
        let mut ckb = -alb * al / ck + bar.cos_phi[last];
        // ω_k = −Σv / c_k
        let svb = -wlb / ck;
        ckb -= wlb * wl / ck;
        // c_k = √(1 − s_k²), s_k = −Σ sin φ_i
        skb -= ckb * sk / ck;
        let sum_b = -skb;
        for i in 0..last {
            let (s, c, w, a) = (kin.sin_phi[i], kin.cos_phi[i], kin.omega[i], kin.alpha[i]);
            bar.sin_phi[i] += sum_b + sab * w * w;
            bar.cos_phi[i] += svb * w - sab * a;
            bar.omega[i] += svb * c + sab * 2.0 * s * w;
            bar.alpha[i] -= sab * c;
        }
    }
    // Driven link angles: sin, cos, then the partial sums.
    for i in 0..d {
        bar.phi[i] += bar.sin_phi[i] * kin.cos_phi[i] - bar.cos_phi[i] * kin.sin_phi[i];
    }
    let mut out = [[0.0; 3]; 3];
    let (mut p, mut w, mut a) = (0.0, 0.0, 0.0);
    for j in (0..d).rev() {
        p += bar.phi[j];
        w += bar.omega[j];
        a += bar.alpha[j];
        out[0][j] = bar.theta[j] + p;
        out[1][j] = w;
        out[2][j] = a;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_chain_tip_stays_on_the_ground_with_zero_vertical_motion() {
        let th = [0.3, -0.5, 0.2];
        let thd = [0.7, -1.1, 0.4];
        let thdd = [2.0, 0.5, -3.0];
        for mech in [
            Mechanism::M1,
            Mechanism::M2,
            Mechanism::M3,
            Mechanism::T1,
            Mechanism::T2,
            Mechanism::T3,
        ] {
            let k = kinematics::<f64>(mech, 0.14, &th, &thd, &thdd).unwrap();
            let tip = k.links;
            assert!(k.joint_pos[tip][1].abs() < 1e-15);
            assert!(k.joint_vel[tip][1].abs() < 1e-14);
            assert!(k.joint_acc[tip][1].abs() < 1e-13, "{:?}", k.joint_acc[tip]);
        }
    }

    #[test]
    fn passive_rates_match_finite_differences_in_time() {
        // θ(t) = θ0 + θ̇ t + ½ θ̈ t²: compare φ̇_k, φ̈_k with differences of φ_k.
        let th0 = [0.2, 0.1, -0.5];
        let thd = [0.5, -0.8, 0.3];
        let thdd = [1.5, 0.5, -2.0];
        let at = |t: f64| {
            let th: Vec<f64> = (0..3)
                .map(|j| th0[j] + thd[j] * t + 0.5 * thdd[j] * t * t)
                .collect();
            let w: Vec<f64> = (0..3).map(|j| thd[j] + thdd[j] * t).collect();
            kinematics::<f64>(Mechanism::M2, 0.1, &th, &w, &thdd).unwrap()
        };
        let h = 1e-5;
        let (km, k0, kp) = (at(-h), at(0.0), at(h));
        let w_fd = (kp.phi[3] - km.phi[3]) / (2.0 * h);
        let a_fd = (kp.phi[3] - 2.0 * k0.phi[3] + km.phi[3]) / (h * h);
        assert!((k0.omega[3] - w_fd).abs() < 1e-8);
        assert!((k0.alpha[3] - a_fd).abs() < 1e-4);
    }

    #[test]
    fn unreachable_ground_is_an_asin_domain_error() {
        let th = [1.2, 0.0];
        let z = [0.0, 0.0];
        // sin 1.2 + sin 1.2 > 1: link 3 cannot reach the ground.
        assert!(kinematics::<f64>(Mechanism::M1, 0.1, &th, &z, &z).is_err());
    }
}
