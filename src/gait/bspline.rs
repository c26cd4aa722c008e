//! The joint trajectories: clamped cubic B-splines in normalised time
//! u = t / t_s ∈ [0, 1] (gait-model.md, "Trajectories").
//!
//! Knots `[0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1]`, seven control points
//! `[θ_start, θ_start, C1, C2, C3, θ_end, θ_end]`. The doubled end points make
//! a trajectory start and stop at rest on its boundary angles; C1–C3 are the
//! free design variables. Basis functions and their derivatives follow the
//! Cox–de Boor recursion (Piegl & Tiller, *The NURBS Book*, eqs. 2.5 and 2.9).

/// The knot vector of every trajectory.
pub const KNOTS: [f64; 11] = [0.0, 0.0, 0.0, 0.0, 0.25, 0.5, 0.75, 1.0, 1.0, 1.0, 1.0];

/// Number of control points per trajectory.
pub const CONTROL_COUNT: usize = 7;

/// Number of free control points (C1, C2, C3) per trajectory.
pub const FREE_COUNT: usize = 3;

/// Index of C1 in the control vector.
pub const FIRST_FREE: usize = 2;

/// The seven basis functions at one u with their first and second
/// derivatives with respect to u (not t: divide by t_s and t_s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basis {
    /// N_i(u).
    pub value: [f64; CONTROL_COUNT],
    /// dN_i/du.
    pub d1: [f64; CONTROL_COUNT],
    /// d²N_i/du².
    pub d2: [f64; CONTROL_COUNT],
}

fn ratio(num: f64, den: f64) -> f64 {
    // The 0/0 := 0 convention of the recursion at repeated knots.
    if den == 0.0 {
        0.0
    } else {
        num / den
    }
}

/// Degree-`p` basis functions N_{i,p}(u), i = 0..(10 − p).
fn basis_of_degree(u: f64, p: usize) -> Vec<f64> {
    let t = &KNOTS;
    let span = if u >= 1.0 {
        6
    } else {
        (3..7).rev().find(|&i| u >= t[i]).unwrap_or(3)
    };
    let mut n: Vec<f64> = (0..10).map(|i| if i == span { 1.0 } else { 0.0 }).collect();
    for q in 1..=p {
        n = (0..10 - q)
            .map(|i| {
                ratio(u - t[i], t[i + q] - t[i]) * n[i]
                    + ratio(t[i + q + 1] - u, t[i + q + 1] - t[i + 1]) * n[i + 1]
            })
            .collect();
    }
    n
}

/// Derivative coefficients: dN_{i,p}/du from the degree-(p−1) functions.
fn differentiate(lower: &[f64], p: usize) -> Vec<f64> {
    let t = &KNOTS;
    let pf = p as f64;
    (0..lower.len() - 1)
        .map(|i| {
            pf * (ratio(lower[i], t[i + p] - t[i]) - ratio(lower[i + 1], t[i + p + 1] - t[i + 1]))
        })
        .collect()
}

impl Basis {
    /// The basis at `u`, clamped into [0, 1].
    pub fn at(u: f64) -> Self {
        let u = u.clamp(0.0, 1.0);
        let n3 = basis_of_degree(u, 3);
        let n2 = basis_of_degree(u, 2);
        let n1 = basis_of_degree(u, 1);
        let d1 = differentiate(&n2, 3);
        let dn2 = differentiate(&n1, 2);
        let d2 = differentiate(&dn2, 3);
        let mut b = Basis {
            value: [0.0; 7],
            d1: [0.0; 7],
            d2: [0.0; 7],
        };
        b.value.copy_from_slice(&n3[..7]);
        b.d1.copy_from_slice(&d1[..7]);
        b.d2.copy_from_slice(&d2[..7]);
        b
    }

    /// ∂/∂C_k of (θ, dθ/du, d²θ/du²) for the free control points C1–C3:
    /// the trajectory is linear in its control points, so these are the
    /// basis functions of indices 2, 3, 4 and their derivatives.
    pub fn free_derivatives(&self) -> [[f64; FREE_COUNT]; 3] {
        let pick = |w: &[f64; CONTROL_COUNT]| [w[FIRST_FREE], w[FIRST_FREE + 1], w[FIRST_FREE + 2]];
        [pick(&self.value), pick(&self.d1), pick(&self.d2)]
    }

    /// Value, du and du² of the trajectory with these control points.
    pub fn eval(&self, controls: &[f64; CONTROL_COUNT]) -> (f64, f64, f64) {
        let dot = |w: &[f64; 7]| w.iter().zip(controls).map(|(a, b)| a * b).sum::<f64>();
        (dot(&self.value), dot(&self.d1), dot(&self.d2))
    }
}

/// The full control vector of one trajectory.
pub fn controls(start_rad: f64, free: &[f64], end_rad: f64) -> [f64; CONTROL_COUNT] {
    [
        start_rad, start_rad, free[0], free[1], free[2], end_rad, end_rad,
    ]
}

/// The straight-line guess: C1–C3 on the line from start to end at the
/// Greville abscissae 0.25, 0.5, 0.75 (with those, a linear control polygon
/// gives a trajectory that moves monotonically from start to end).
pub fn straight_line(start_rad: f64, end_rad: f64) -> [f64; FREE_COUNT] {
    let at = |s: f64| start_rad + (end_rad - start_rad) * s;
    [at(0.25), at(0.5), at(0.75)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bspline_hits_end_angles_with_zero_end_velocity() {
        let c = controls(0.2, &[0.9, -0.4, 0.1], -0.7);
        let (v0, d0, _) = Basis::at(0.0).eval(&c);
        let (v1, d1, _) = Basis::at(1.0).eval(&c);
        assert!(
            (v0 - 0.2).abs() < 1e-15 && (v1 + 0.7).abs() < 1e-15,
            "{v0} {v1}"
        );
        assert!(d0.abs() < 1e-12 && d1.abs() < 1e-12, "{d0} {d1}");
    }

    #[test]
    fn basis_is_a_partition_of_unity_and_derivatives_match_differences() {
        let c = controls(0.0, &[0.5, -0.3, 0.8], 0.4);
        let h = 1e-6;
        for k in 1..40 {
            let u = k as f64 / 40.0 + 0.003;
            let b = Basis::at(u);
            assert!((b.value.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            let (_, d1, d2) = b.eval(&c);
            let (vp, dp, _) = Basis::at(u + h).eval(&c);
            let (vm, dm, _) = Basis::at(u - h).eval(&c);
            assert!((d1 - (vp - vm) / (2.0 * h)).abs() < 1e-7, "u {u}");
            assert!((d2 - (dp - dm) / (2.0 * h)).abs() < 1e-5, "u {u}");
        }
    }

    #[test]
    fn free_control_derivatives_match_differences() {
        let free = [0.5, -0.3, 0.8];
        let h = 1e-7;
        for k in 0..=20 {
            let b = Basis::at(k as f64 / 20.0);
            let exact = b.free_derivatives();
            for q in 0..FREE_COUNT {
                let (mut up, mut down) = (free, free);
                up[q] += h;
                down[q] -= h;
                let (vu, du, au) = b.eval(&controls(0.1, &up, 0.4));
                let (vd, dd, ad) = b.eval(&controls(0.1, &down, 0.4));
                let fd = [
                    (vu - vd) / (2.0 * h),
                    (du - dd) / (2.0 * h),
                    (au - ad) / (2.0 * h),
                ];
                for order in 0..3 {
                    assert!(
                        (exact[order][q] - fd[order]).abs() < 1e-6 * (1.0 + fd[order].abs()),
                        "u {k}/20 C{} order {order}",
                        q + 1
                    );
                }
            }
        }
    }

    #[test]
    fn straight_controls_give_a_monotone_trajectory() {
        let c = controls(0.0, &straight_line(0.0, 1.0), 1.0);
        let mut last = -1.0;
        for k in 0..=100 {
            let (v, _, _) = Basis::at(k as f64 / 100.0).eval(&c);
            assert!(v >= last - 1e-15 && (-1e-15..=1.0 + 1e-15).contains(&v));
            last = v;
        }
    }
}
