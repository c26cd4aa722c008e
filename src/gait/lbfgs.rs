//! Projected L-BFGS for bound-constrained minimisation, with the problem
//! (a trait) kept apart from the solver, as in argmin.
//!
//! Each iteration fixes the variables that sit on a bound with the gradient
//! pushing outward, takes the L-BFGS direction on the others (two-loop
//! recursion, Nocedal & Wright, *Numerical Optimization*, 2nd ed., Alg. 7.4,
//! initial scaling γ = sᵀy / yᵀy, eq. 7.20), and backtracks along the
//! projected path P(x + t d) until the Armijo condition
//! f(x_t) ≤ f(x) + c₁ ∇f(x)ᵀ (x_t − x) holds (N&W Alg. 3.1; Bertsekas,
//! *Nonlinear Programming*, §2.3 for the projected arc). Curvature pairs
//! with sᵀy ≤ 0 are skipped, which keeps the implicit Hessian positive
//! definite. Points where the objective is undefined (returns `None`) are
//! treated as infinitely bad: the line search backs off them.
//!
//! Stops when the projected gradient ‖P(x − ∇f) − x‖∞ falls below
//! `pg_tol`, when two successive steps lower f by less than
//! `f_tol · max(1, |f|)` or are shorter than `x_tol` (the search is stuck
//! at a jump of a piecewise-smooth objective), or after `max_iters`
//! iterations.

use std::collections::VecDeque;

/// A differentiable objective.
pub trait Objective {
    /// f(x) and ∇f(x), or `None` where f is undefined.
    fn value_gradient(&mut self, x: &[f64]) -> Option<(f64, Vec<f64>)>;
    /// f(x) alone (the line search's trial points); an objective that can
    /// give the value without the gradient overrides it together with
    /// [`Objective::gradient`].
    fn value(&mut self, x: &[f64]) -> Option<f64> {
        self.value_gradient(x).map(|(f, _)| f)
    }
    /// ∇f(x) at a point where [`Objective::value`] was just defined.
    fn gradient(&mut self, x: &[f64]) -> Vec<f64> {
        self.value_gradient(x)
            .map(|(_, g)| g)
            .expect("gradient asked where the value is defined")
    }
}

/// Solver settings. Defaults: memory 8, 200 iterations, pg_tol 1e-7,
/// f_tol 1e-12, c₁ = 1e-4, 30 backtracks, x_tol 1e-9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectedLbfgs {
    /// Stored curvature pairs.
    pub memory: usize,
    /// Iteration limit.
    pub max_iters: usize,
    /// Projected-gradient tolerance.
    pub pg_tol: f64,
    /// Relative decrease tolerance.
    pub f_tol: f64,
    /// Armijo constant c₁.
    pub c1: f64,
    /// Most halvings of the step in one line search.
    pub max_backtracks: usize,
    /// Steps shorter than this (∞-norm) count as no progress: the search
    /// has run into a jump of the objective (a friction switch).
    pub x_tol: f64,
}

impl Default for ProjectedLbfgs {
    fn default() -> Self {
        ProjectedLbfgs {
            memory: 8,
            max_iters: 200,
            pg_tol: 1e-7,
            f_tol: 1e-12,
            c1: 1e-4,
            max_backtracks: 30,
            x_tol: 1e-9,
        }
    }
}

/// What a run ended with.
#[derive(Debug, Clone, PartialEq)]
pub struct LbfgsOutcome {
    /// Final point.
    pub x: Vec<f64>,
    /// f there.
    pub f: f64,
    /// Iterations taken.
    pub iterations: usize,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Whether a stopping test (not the iteration limit or a failed line
    /// search) ended the run.
    pub converged: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn project(x: &mut [f64], lo: &[f64], hi: &[f64]) {
    for i in 0..x.len() {
        x[i] = x[i].clamp(lo[i], hi[i]);
    }
}

impl ProjectedLbfgs {
    /// Minimises `obj` over lo ≤ x ≤ hi from `x0`; `None` if f(x0) is
    /// undefined.
    pub fn minimise<O: Objective>(
        &self,
        obj: &mut O,
        x0: &[f64],
        lo: &[f64],
        hi: &[f64],
    ) -> Option<LbfgsOutcome> {
        let n = x0.len();
        let mut x = x0.to_vec();
        project(&mut x, lo, hi);
        let (mut f, mut g) = obj.value_gradient(&x)?;
        let mut evaluations = 1;
        let mut pairs: VecDeque<(Vec<f64>, Vec<f64>, f64)> = VecDeque::new();
        let mut small_steps = 0;
        let mut last_t = 1.0f64;
        let mut converged = false;
        let mut iterations = 0;
        while iterations < self.max_iters {
            let pg = (0..n)
                .map(|i| (x[i] - (x[i] - g[i]).clamp(lo[i], hi[i])).abs())
                .fold(0.0, f64::max);
            if pg < self.pg_tol {
                converged = true;
                break;
            }
            iterations += 1;
            let free: Vec<bool> = (0..n)
                .map(|i| !((x[i] <= lo[i] && g[i] > 0.0) || (x[i] >= hi[i] && g[i] < 0.0)))
                .collect();
            let mut d = self.direction(&g, &free, &pairs);
            if dot(&g, &d) >= 0.0 {
                pairs.clear();
                d = (0..n).map(|i| if free[i] { -g[i] } else { 0.0 }).collect();
            }
            // Start where the last search ended (doubled) if it had to back
            // off: near a jump of the objective that saves most halvings.
            let mut t = if pairs.is_empty() {
                (0.1 / d.iter().fold(0.0f64, |m, v| m.max(v.abs()))).min(1.0)
            } else {
                (2.0 * last_t).min(1.0)
            };
            let mut accepted = None;
            for _ in 0..self.max_backtracks {
                let mut xt: Vec<f64> = (0..n).map(|i| x[i] + t * d[i]).collect();
                project(&mut xt, lo, hi);
                let step: Vec<f64> = (0..n).map(|i| xt[i] - x[i]).collect();
                if step.iter().all(|&s| s == 0.0) {
                    break;
                }
                evaluations += 1;
                // The gradient only at the accepted point.
                if let Some(ft) = obj.value(&xt) {
                    if ft <= f + self.c1 * dot(&g, &step) {
                        last_t = t;
                        let gt = obj.gradient(&xt);
                        accepted = Some((xt, ft, gt, step));
                        break;
                    }
                }
                t *= 0.5;
            }
            let Some((xt, ft, gt, s)) = accepted else {
                if pairs.is_empty() {
                    break;
                }
                pairs.clear();
                continue;
            };
            let tiny = s.iter().fold(0.0f64, |m, v| m.max(v.abs())) < self.x_tol;
            let y: Vec<f64> = (0..n).map(|i| gt[i] - g[i]).collect();
            let sy = dot(&s, &y);
            if sy > 1e-12 * dot(&s, &s).sqrt() * dot(&y, &y).sqrt() {
                if pairs.len() == self.memory {
                    pairs.pop_front();
                }
                pairs.push_back((s, y, 1.0 / sy));
            }
            small_steps = if tiny || f - ft <= self.f_tol * f.abs().max(1.0) {
                small_steps + 1
            } else {
                0
            };
            x = xt;
            f = ft;
            g = gt;
            if small_steps >= 2 {
                converged = true;
                break;
            }
        }
        Some(LbfgsOutcome {
            x,
            f,
            iterations,
            evaluations,
            converged,
        })
    }

    /// −H g on the free variables by the two-loop recursion.
    fn direction(
        &self,
        g: &[f64],
        free: &[bool],
        pairs: &VecDeque<(Vec<f64>, Vec<f64>, f64)>,
    ) -> Vec<f64> {
        let mask = |v: &mut Vec<f64>| {
            v.iter_mut().zip(free).for_each(|(x, &f)| {
                if !f {
                    *x = 0.0
                }
            })
        };
        let mut q = g.to_vec();
        mask(&mut q);
        let mut a = Vec::with_capacity(pairs.len());
        for (s, y, rho) in pairs.iter().rev() {
            let ai = rho * dot(s, &q);
            q.iter_mut().zip(y).for_each(|(qi, yi)| *qi -= ai * yi);
            a.push(ai);
        }
        let gamma = pairs.back().map_or(1.0, |(s, y, _)| dot(s, y) / dot(y, y));
        let mut r: Vec<f64> = q.iter().map(|v| gamma * v).collect();
        for ((s, y, rho), ai) in pairs.iter().zip(a.iter().rev()) {
            let b = rho * dot(y, &r);
            r.iter_mut()
                .zip(s)
                .for_each(|(ri, si)| *ri += si * (ai - b));
        }
        mask(&mut r);
        r.iter().map(|v| -v).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Rosenbrock;
    impl Objective for Rosenbrock {
        fn value_gradient(&mut self, x: &[f64]) -> Option<(f64, Vec<f64>)> {
            let (a, b) = (x[0], x[1]);
            let f = (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2);
            Some((
                f,
                vec![
                    -2.0 * (1.0 - a) - 400.0 * a * (b - a * a),
                    200.0 * (b - a * a),
                ],
            ))
        }
    }

    #[test]
    fn lbfgs_finds_the_rosenbrock_minimum_and_respects_bounds() {
        let s = ProjectedLbfgs {
            max_iters: 500,
            ..Default::default()
        };
        let free = s
            .minimise(&mut Rosenbrock, &[-1.2, 1.0], &[-5.0, -5.0], &[5.0, 5.0])
            .unwrap();
        assert!(
            (free.x[0] - 1.0).abs() < 1e-5 && (free.x[1] - 1.0).abs() < 1e-5,
            "{:?}",
            free.x
        );
        // With b ≤ 0.5 the minimum is on the bound.
        let bound = s
            .minimise(&mut Rosenbrock, &[-1.2, 0.0], &[-5.0, -5.0], &[5.0, 0.5])
            .unwrap();
        assert!(
            bound.x[1] <= 0.5 && (bound.x[1] - 0.5).abs() < 1e-9,
            "{:?}",
            bound.x
        );
        assert!(bound.f < 0.1);
    }
}
