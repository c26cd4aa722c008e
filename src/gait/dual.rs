//! Forward-mode dual numbers: the scalar the kinematics and the equations of
//! motion are written over, so that one generic code path gives values
//! (`f64`) and exact first derivatives with respect to the free control
//! points (`Dual`).
//!
//! A `Dual` carries a value and its gradient with respect to up to
//! [`MAX_PARAMS`] parameters; every operation applies the chain rule
//! (Nocedal & Wright, *Numerical Optimization*, 2nd ed., §8.2, forward mode).
// Index loops: each derivative component q is combined across several
// operands by the same index, as in the chain rule written out.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Largest number of free control points of one step (three driven joints,
/// three free control points each).
pub const MAX_PARAMS: usize = 9;

/// The scalar operations the gait model needs.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant (zero derivative).
    fn cst(v: f64) -> Self;
    /// The value, derivatives dropped.
    fn val(self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Arc sine; the caller keeps the argument inside (−1, 1).
    fn asin(self) -> Self;
    /// Square root of a positive value.
    fn sqrt(self) -> Self;
    /// Multiplication by a plain number.
    fn scale(self, k: f64) -> Self;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
}

impl Real for f64 {
    fn cst(v: f64) -> Self {
        v
    }
    fn val(self) -> f64 {
        self
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn asin(self) -> Self {
        f64::asin(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn scale(self, k: f64) -> Self {
        self * k
    }
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
}

/// A value with its gradient with respect to the step's free control points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual {
    /// The value.
    pub v: f64,
    /// ∂value/∂p_q for each free control point q.
    pub d: [f64; MAX_PARAMS],
}

impl Dual {
    /// A value with the given gradient.
    pub fn new(v: f64, d: [f64; MAX_PARAMS]) -> Self {
        Dual { v, d }
    }
    fn chain(self, v: f64, dv: f64) -> Self {
        let mut d = self.d;
        for x in &mut d {
            *x *= dv;
        }
        Dual { v, d }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(mut self, o: Dual) -> Dual {
        self.v += o.v;
        for q in 0..MAX_PARAMS {
            self.d[q] += o.d[q];
        }
        self
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(mut self, o: Dual) -> Dual {
        self.v -= o.v;
        for q in 0..MAX_PARAMS {
            self.d[q] -= o.d[q];
        }
        self
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        let mut d = [0.0; MAX_PARAMS];
        for q in 0..MAX_PARAMS {
            d[q] = self.d[q] * o.v + self.v * o.d[q];
        }
        Dual { v: self.v * o.v, d }
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let inv = 1.0 / o.v;
        let v = self.v * inv;
        let mut d = [0.0; MAX_PARAMS];
        for q in 0..MAX_PARAMS {
            d[q] = (self.d[q] - v * o.d[q]) * inv;
        }
        Dual { v, d }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        self.chain(-self.v, -1.0)
    }
}

impl Real for Dual {
    fn cst(v: f64) -> Self {
        Dual {
            v,
            d: [0.0; MAX_PARAMS],
        }
    }
    fn val(self) -> f64 {
        self.v
    }
    fn sin(self) -> Self {
        self.chain(self.v.sin(), self.v.cos())
    }
    fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin())
    }
    fn asin(self) -> Self {
        self.chain(self.v.asin(), 1.0 / (1.0 - self.v * self.v).sqrt())
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r)
    }
    fn scale(self, k: f64) -> Self {
        self.chain(self.v * k, k)
    }
    fn tanh(self) -> Self {
        let t = self.v.tanh();
        self.chain(t, 1.0 - t * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed(v: f64) -> Dual {
        let mut d = [0.0; MAX_PARAMS];
        d[0] = 1.0;
        Dual::new(v, d)
    }

    #[test]
    fn dual_derivatives_match_calculus() {
        let x = seed(0.3);
        let f = (x.sin() * x.cos() + x.asin()) / (x * x + Dual::cst(1.0)).sqrt() + x.tanh();
        let h = 1e-6;
        let g = |x: f64| (x.sin() * x.cos() + x.asin()) / (x * x + 1.0).sqrt() + x.tanh();
        let fd = (g(0.3 + h) - g(0.3 - h)) / (2.0 * h);
        assert!((f.d[0] - fd).abs() < 1e-8, "{} vs {}", f.d[0], fd);
        assert!((f.v - g(0.3)).abs() < 1e-15);
    }
}
