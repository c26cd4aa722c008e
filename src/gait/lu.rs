//! A small dense LU factorisation with partial pivoting (Golub & Van Loan,
//! *Matrix Computations*, Alg. 3.4.1) on the stack, for the closed chains'
//! per-sample linear systems (at most 14×14), with solves by A and by Aᵀ.
//! The step model solves those systems by their structure
//! ([`super::closed_chain::ClosedChain::solve_structured`], far cheaper);
//! this general solver ([`super::closed_chain::ClosedChain::solve`]) is the
//! reference it is checked against.
// Index loops: the elimination reads and writes several rows and columns
// of the same matrix by index, as the textbook algorithm does.
#![allow(clippy::needless_range_loop)]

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
    pub fn factor(n: usize, a: [[f64; MAX_N]; MAX_N]) -> Option<Self> {
        let mut lu = Lu {
            n,
            a,
            perm: [0; MAX_N],
        };
        lu.factor_in_place().then_some(lu)
    }

    /// An n×n zero matrix to fill through [`Lu::matrix_mut`] and then
    /// factorise in place (saves copying the matrix around).
    pub fn zeroed(n: usize) -> Self {
        Lu {
            n,
            a: [[0.0; MAX_N]; MAX_N],
            perm: [0; MAX_N],
        }
    }

    /// The matrix before [`Lu::factor_in_place`].
    pub fn matrix_mut(&mut self) -> &mut [[f64; MAX_N]; MAX_N] {
        &mut self.a
    }

    /// Factorises the stored matrix; `false` if it is singular (a pivot
    /// below 1e-14 of the largest entry).
    pub fn factor_in_place(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.a;
        for (i, p) in self.perm.iter_mut().enumerate() {
            *p = i;
        }
        let mut scale = 0.0f64;
        for row in a.iter().take(n) {
            for v in &row[..n] {
                let v = v.abs();
                if v > scale {
                    scale = v;
                }
            }
        }
        for k in 0..n {
            let mut piv = k;
            for i in k + 1..n {
                if a[i][k].abs() > a[piv][k].abs() {
                    piv = i;
                }
            }
            // A NaN pivot counts as singular.
            let pivot = a[piv][k].abs().partial_cmp(&(1e-14 * scale));
            if pivot != Some(std::cmp::Ordering::Greater) {
                return false;
            }
            a.swap(k, piv);
            self.perm.swap(k, piv);
            let inv = 1.0 / a[k][k];
            let (upper, lower) = a.split_at_mut(k + 1);
            let pivot_row = &upper[k];
            // The systems are banded with a few dense columns: update only
            // the pivot row's nonzero columns.
            let mut cols = [0usize; MAX_N];
            let mut count = 0;
            for j in k + 1..n {
                if pivot_row[j] != 0.0 {
                    cols[count] = j;
                    count += 1;
                }
            }
            for row in lower.iter_mut().take(n - k - 1) {
                let f = row[k] * inv;
                row[k] = f;
                if f != 0.0 {
                    for &j in &cols[..count] {
                        row[j] -= f * pivot_row[j];
                    }
                }
            }
        }
        true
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
