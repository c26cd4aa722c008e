//! A small dense LU factorisation with partial pivoting (Golub & Van Loan,
//! *Matrix Computations*, Alg. 3.4.1) on the stack, for the per-sample
//! linear systems of the closed chains (at most 14×14). It solves with A for
//! the forces and with Aᵀ for the adjoint of the gradient, from one
//! factorisation.

/// Largest system size (M3: 14 unknowns).
pub const MAX_N: usize = 14;

/// P A = L U, with unit lower L and U packed in one array.
#[derive(Debug, Clone)]
pub struct Lu {
    n: usize,
    a: [[f64; MAX_N]; MAX_N],
    perm: [usize; MAX_N],
}

impl Lu {
    /// Factorises the leading n×n block of `a`; `None` if it is singular.
    pub fn factor(n: usize, mut a: [[f64; MAX_N]; MAX_N]) -> Option<Self> {
        let mut perm = [0usize; MAX_N];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        let scale = a
            .iter()
            .take(n)
            .flat_map(|r| r[..n].iter())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for k in 0..n {
            let piv = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
            if !(a[piv][k].abs() > 1e-14 * scale) {
                return None;
            }
            a.swap(k, piv);
            perm.swap(k, piv);
            let inv = 1.0 / a[k][k];
            for i in k + 1..n {
                let f = a[i][k] * inv;
                a[i][k] = f;
                if f != 0.0 {
                    for j in k + 1..n {
                        a[i][j] -= f * a[k][j];
                    }
                }
            }
        }
        Some(Lu { n, a, perm })
    }

    /// x with A x = b.
    pub fn solve(&self, b: &[f64]) -> [f64; MAX_N] {
        let n = self.n;
        let mut x = [0.0; MAX_N];
        for i in 0..n {
            let mut s = b[self.perm[i]];
            for j in 0..i {
                s -= self.a[i][j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for j in i + 1..n {
                s -= self.a[i][j] * x[j];
            }
            x[i] = s / self.a[i][i];
        }
        x
    }

    /// λ with Aᵀ λ = g: Uᵀ y = g, Lᵀ w = y, λ = Pᵀ w.
    pub fn solve_transpose(&self, g: &[f64]) -> [f64; MAX_N] {
        let n = self.n;
        let mut w = [0.0; MAX_N];
        for i in 0..n {
            let mut s = g[i];
            for j in 0..i {
                s -= self.a[j][i] * w[j];
            }
            w[i] = s / self.a[i][i];
        }
        for i in (0..n).rev() {
            let mut s = w[i];
            for j in i + 1..n {
                s -= self.a[j][i] * w[j];
            }
            w[i] = s;
        }
        let mut lambda = [0.0; MAX_N];
        for i in 0..n {
            lambda[self.perm[i]] = w[i];
        }
        lambda
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_and_transposed_solves() {
        let n = 5;
        let mut a = [[0.0; MAX_N]; MAX_N];
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for row in a.iter_mut().take(n) {
            for v in row.iter_mut().take(n) {
                *v = rnd();
            }
        }
        a[0][0] = 0.0; // forces a pivot
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let lu = Lu::factor(n, a).unwrap();
        let x = lu.solve(&b);
        let l = lu.solve_transpose(&b);
        for i in 0..n {
            let r: f64 = (0..n).map(|j| a[i][j] * x[j]).sum::<f64>() - b[i];
            let rt: f64 = (0..n).map(|j| a[j][i] * l[j]).sum::<f64>() - b[i];
            assert!(r.abs() < 1e-12 && rt.abs() < 1e-12);
        }
    }
}
