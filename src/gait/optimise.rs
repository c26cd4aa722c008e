//! Minimum-effort trajectories of one step: bounds on the control points by
//! projection, the sampled inequality constraints (joint range, ground
//! clearance, normal force) by an augmented Lagrangian, each subproblem
//! solved by projected L-BFGS with the exact gradient.
//!
//! Augmented Lagrangian for c_i(p) ≤ 0 (Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., §17.4, the bound-constrained formulation of
//! Alg. 17.4, with the inequality term of eq. 17.65, Powell–Hestenes–
//! Rockafellar form):
//!
//!   L(p; λ, ρ) = J(p)/J₀ + Σ_i ψ(c_i, λ_i, ρ),
//!   ψ = λ c + ½ ρ c²  if λ + ρ c > 0,  else −λ² / (2ρ),
//!
//! multipliers updated λ_i ← max(0, λ_i + ρ c_i), ρ ×10 whenever the worst
//! violation did not fall to a quarter of the previous one.
//!
//! Start: the straight-line guess if it satisfies every constraint;
//! otherwise a feasible start is searched for by minimising ½ Σ max(0, c_i)²
//! under the same bounds (phase one). Undefined points (the tip cannot
//! reach the ground) are treated as infinitely bad by the line search.
//!
//! Coulomb friction makes the effort jump wherever the sliding velocity of
//! a sample changes sign (the spec's sign(v) convention). The objective is
//! smooth between such switches, with an exact gradient there; a line
//! search that runs into a switch that raises the effort backs off and the
//! subproblem ends as stalled (see [`super::lbfgs`]). The result is a local
//! minimum of the piecewise-smooth effort, always evaluated with the true
//! model. To get near a good minimum before that, the optimiser first
//! solves the same problem with sign(v) replaced by tanh(v/ε) for
//! ε = 1e-2 and 1e-3 m/s (a homotopy; each stage starts where the last
//! ended, with its multipliers and penalty), then with the true law. Every iterate is judged with the true
//! model and the best feasible one is returned. (Holding the signs fixed
//! per subproblem was tried and gave worse true efforts.)

use super::lbfgs::{Objective, ProjectedLbfgs};
use super::step_model::{Forward, Friction, StepModel, StepResult};
use serde::Serialize;

/// How the optimiser started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StartKind {
    /// From the straight-line guess, which was feasible.
    StraightLine,
    /// From a caller's guess, which was feasible.
    GivenGuess,
    /// From a feasible point found by the phase-one search (the straight
    /// line was not feasible).
    Searched,
    /// The phase-one search found no feasible point; the augmented
    /// Lagrangian started from its best attempt.
    SearchFailed,
}

/// Settings. Defaults: 30 outer iterations, ρ₀ = 10, scaled constraint
/// tolerance 1e-7 (below every report tolerance), inner
/// [`ProjectedLbfgs::default`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimiseOptions {
    /// Outer (multiplier) iterations.
    pub max_outer: usize,
    /// Initial penalty ρ₀.
    pub rho0: f64,
    /// Largest scaled violation counted as satisfied.
    pub feasibility_tol: f64,
    /// Inner solver.
    pub inner: ProjectedLbfgs,
    /// Run the smoothed-friction stages before the true model (slower,
    /// markedly lower and more consistent optima). Default on.
    pub friction_homotopy: bool,
    /// Constrain the base- and contact-stability margins (base tipping
    /// both ways, base sliding, tip wedging, M3's flat group lifting).
    /// Default on; off reproduces the reference model's optimum, which
    /// the results then report as unstable where it is.
    pub base_stability: bool,
}

impl Default for OptimiseOptions {
    fn default() -> Self {
        OptimiseOptions {
            max_outer: 30,
            rho0: 10.0,
            feasibility_tol: 1e-7,
            inner: ProjectedLbfgs::default(),
            friction_homotopy: true,
            base_stability: true,
        }
    }
}

/// The outcome of optimising one step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Optimised {
    /// How it started.
    pub start: StartKind,
    /// Effort at the straight-line guess, N²·m²·s (`None` if undefined there).
    pub effort_straight_n2m2s: Option<f64>,
    /// Effort at the (possibly searched) start, N²·m²·s.
    pub effort_start_n2m2s: Option<f64>,
    /// Effort at the result, N²·m²·s.
    pub effort_end_n2m2s: Option<f64>,
    /// Inner L-BFGS iterations, summed over all subproblems.
    pub iterations: usize,
    /// Outer augmented-Lagrangian iterations.
    pub outer_iterations: usize,
    /// Objective and gradient evaluations.
    pub evaluations: usize,
    /// Whether the result satisfies every constraint (report tolerances).
    pub constraints_satisfied: bool,
    /// The free control points found, rad.
    #[serde(skip)]
    pub params: Vec<f64>,
    /// The full evaluation of the result.
    #[serde(skip)]
    pub result: StepResult,
}

/// The augmented Lagrangian (or, with `phase_one`, the violation measure).
struct Lagrangian<'a> {
    model: &'a StepModel,
    lambda: Vec<f64>,
    rho: f64,
    effort_scale: f64,
    phase_one: bool,
    evaluations: usize,
    /// The last point [`Objective::value`] evaluated, kept for its gradient.
    last: Option<(Vec<f64>, Forward, Vec<f64>, f64)>,
}

impl Lagrangian<'_> {
    /// The value at `p`, with the forward pass and the weights the
    /// gradient needs.
    fn evaluate(&mut self, p: &[f64]) -> Option<(f64, Forward, Vec<f64>, f64)> {
        self.evaluations += 1;
        let fw = self.model.forward(p).ok()?;
        let n = fw.constraints.len();
        if self.lambda.len() != n {
            self.lambda = vec![0.0; n];
        }
        let mut weights = vec![0.0; n];
        let mut value = 0.0;
        for (i, c) in fw.constraints.iter().enumerate() {
            if self.phase_one {
                // Interior samples aim a little inside (the end samples are
                // fixed by the boundary angles and cannot move).
                let interior = c.sample > 0 && c.sample + 1 < self.model.params.samples;
                let v = (c.value + if interior { PHASE_ONE_MARGIN } else { 0.0 }).max(0.0);
                value += 0.5 * v * v;
                weights[i] = v;
            } else {
                let (l, r) = (self.lambda[i], self.rho);
                if l + r * c.value > 0.0 {
                    value += l * c.value + 0.5 * r * c.value * c.value;
                    weights[i] = l + r * c.value;
                } else {
                    value -= l * l / (2.0 * r);
                }
            }
        }
        let effort_weight = if self.phase_one {
            0.0
        } else {
            1.0 / self.effort_scale
        };
        value += effort_weight * fw.effort;
        Some((value, fw, weights, effort_weight))
    }
}

impl Objective for Lagrangian<'_> {
    fn value_gradient(&mut self, p: &[f64]) -> Option<(f64, Vec<f64>)> {
        let (value, fw, weights, effort_weight) = self.evaluate(p)?;
        Some((value, self.model.gradient(&fw, effort_weight, &weights)))
    }
    fn value(&mut self, p: &[f64]) -> Option<f64> {
        let (value, fw, weights, effort_weight) = self.evaluate(p)?;
        let v = value;
        self.last = Some((p.to_vec(), fw, weights, effort_weight));
        Some(v)
    }
    fn gradient(&mut self, p: &[f64]) -> Vec<f64> {
        match self.last.take() {
            Some((x, fw, weights, effort_weight)) if x == p => {
                self.model.gradient(&fw, effort_weight, &weights)
            }
            _ => self
                .value_gradient(p)
                .map(|(_, g)| g)
                .expect("gradient asked where the value is defined"),
        }
    }
}

/// How far inside the constraints phase one aims (scaled units: rad, or
/// fractions of a link length, or of a link weight).
const PHASE_ONE_MARGIN: f64 = 1e-4;

/// Worst scaled violation at `p` (∞ where undefined).
fn violation(model: &StepModel, p: &[f64]) -> f64 {
    match model.forward(p) {
        Ok(fw) => fw.constraints.iter().fold(0.0, |m, c| m.max(c.value)),
        Err(_) => f64::INFINITY,
    }
}

/// Minimises the effort of `model`'s step from the straight-line guess.
pub fn optimise_step(model: &StepModel, opts: &OptimiseOptions) -> Optimised {
    optimise_from(model, &model.straight_line(), StartKind::StraightLine, opts)
}

/// Minimises the effort of `model`'s step from the free control points
/// `guess` (rad), searching for a feasible start first if it is not one.
pub fn optimise_step_from(model: &StepModel, guess: &[f64], opts: &OptimiseOptions) -> Optimised {
    optimise_from(model, guess, StartKind::GivenGuess, opts)
}

fn optimise_from(
    model: &StepModel,
    guess: &[f64],
    feasible_kind: StartKind,
    opts: &OptimiseOptions,
) -> Optimised {
    let (lo, hi) = model.bounds();
    let guess: Vec<f64> = guess
        .iter()
        .zip(lo.iter().zip(&hi))
        .map(|(v, (l, h))| v.clamp(*l, *h))
        .collect();
    let effort_straight = model.effort(&model.straight_line());
    let mut evaluations = 0;
    let mut iterations = 0;
    let (start, start_kind) = if violation(model, &guess) <= opts.feasibility_tol {
        (guess.clone(), feasible_kind)
    } else {
        let (p, its, evals) = search_feasible_start(model, &guess, &lo, &hi, opts);
        iterations += its;
        evaluations += evals;
        let kind = if violation(model, &p) <= opts.feasibility_tol {
            StartKind::Searched
        } else {
            StartKind::SearchFailed
        };
        (p, kind)
    };
    let effort_start = model.effort(&start);
    let effort_scale = effort_start.filter(|&e| e > 0.0).unwrap_or(1.0);
    // Best point seen under the true model: feasible with the lowest
    // effort, else least violated.
    let mut best = (start.clone(), score(model, &start, opts.feasibility_tol));
    let mut counts = Counts {
        iterations,
        evaluations,
        outer: 0,
    };
    let mut multipliers = (Vec::new(), opts.rho0);
    let mut p = start;
    // Homotopy on the friction law: smoothed stages, then the true model.
    let smoothed: &[f64] = if opts.friction_homotopy {
        &FRICTION_STAGES_M_S
    } else {
        &[]
    };
    for friction in smoothed
        .iter()
        .map(|&eps| Friction::Smoothed(eps))
        .chain([Friction::Coulomb])
    {
        let stage = model.with_friction(friction);
        // The wider smoothed stages only need to get close: looser
        // subproblems; the last smoothed stage and the true one are solved
        // to the full tolerances.
        let stage_opts = match friction {
            Friction::Smoothed(eps) if eps > FRICTION_STAGES_M_S[FRICTION_STAGES_M_S.len() - 1] => {
                OptimiseOptions {
                    max_outer: opts.max_outer.min(5),
                    inner: ProjectedLbfgs {
                        f_tol: opts.inner.f_tol.max(1e-8),
                        pg_tol: opts.inner.pg_tol.max(1e-5),
                        max_iters: opts.inner.max_iters.min(50),
                        ..opts.inner
                    },
                    ..*opts
                }
            }
            _ => *opts,
        };
        p = augmented_lagrangian(
            &stage,
            model,
            p,
            effort_scale,
            &stage_opts,
            &mut multipliers,
            &mut best,
            &mut counts,
        );
    }
    // Hand back the best point seen (never worse than a feasible start).
    let p = best.0;
    let result = model.evaluate(&p);
    Optimised {
        start: start_kind,
        effort_straight_n2m2s: effort_straight,
        effort_start_n2m2s: effort_start,
        effort_end_n2m2s: result.effort_n2m2s,
        iterations: counts.iterations,
        outer_iterations: counts.outer,
        evaluations: counts.evaluations,
        constraints_satisfied: result.feasible(),
        params: p,
        result,
    }
}

/// Smoothing widths of the friction homotopy, m/s (sliding speeds of the
/// reference gait are of order 0.1 m/s).
const FRICTION_STAGES_M_S: [f64; 2] = [1e-2, 1e-3];

/// Outer iterations without progress on the violation before a stage gives
/// up (see [`augmented_lagrangian`]).
const STALL_OUTER: usize = 3;

/// Violations (scaled) below this never count as a stall: small ones still
/// fall with more penalty.
const STALL_MIN_VIOLATION: f64 = 1e-3;

/// Nor below this penalty ρ: at moderate penalties a feasible problem may
/// still be on its way back from the effort-dominated first subproblems.
const STALL_MIN_PENALTY: f64 = 1e5;

/// Work done, summed over stages.
struct Counts {
    iterations: usize,
    evaluations: usize,
    outer: usize,
}

/// One augmented-Lagrangian run on `stage` from `p` and the `multipliers`
/// (λ, ρ) left by the previous stage; every iterate is judged under the
/// true model `judge` and kept in `best` if better.
// The optimiser's state threaded through one stage (multipliers, best
// point, counters); bundling it would only move the names.
#[allow(clippy::too_many_arguments)]
fn augmented_lagrangian(
    stage: &StepModel,
    judge: &StepModel,
    mut p: Vec<f64>,
    effort_scale: f64,
    opts: &OptimiseOptions,
    multipliers: &mut (Vec<f64>, f64),
    best: &mut (Vec<f64>, f64),
    counts: &mut Counts,
) -> Vec<f64> {
    let (lo, hi) = stage.bounds();
    let mut al = Lagrangian {
        model: stage,
        lambda: std::mem::take(&mut multipliers.0),
        rho: multipliers.1,
        effort_scale,
        phase_one: false,
        evaluations: 0,
        last: None,
    };
    let mut previous = f64::INFINITY;
    let (mut least, mut stalled) = (f64::INFINITY, 0);
    for _ in 0..opts.max_outer {
        counts.outer += 1;
        let Some(run) = opts.inner.minimise(&mut al, &p, &lo, &hi) else {
            break;
        };
        counts.iterations += run.iterations;
        p = run.x;
        let Ok(fw) = stage.forward(&p) else { break };
        let worst = fw.constraints.iter().fold(0.0f64, |m, c| m.max(c.value));
        let here = score(judge, &p, opts.feasibility_tol);
        if here < best.1 {
            *best = (p.clone(), here);
        }
        for (l, c) in al.lambda.iter_mut().zip(&fw.constraints) {
            *l = (*l + al.rho * c.value).max(0.0);
        }
        // Done when feasible and the subproblem converged or could not move
        // (stalled at a friction switch).
        if worst <= opts.feasibility_tol && (run.converged || run.iterations <= 1) {
            break;
        }
        // Stop when the violation has not fallen by a tenth in
        // STALL_OUTER outer iterations at a large penalty: the
        // constraints cannot be met from here (a base that cannot hold,
        // say), and more penalty only costs time.
        if worst <= STALL_MIN_VIOLATION || worst < 0.9 * least || al.rho < STALL_MIN_PENALTY {
            least = least.min(worst);
            stalled = 0;
        } else {
            stalled += 1;
            if stalled >= STALL_OUTER {
                break;
            }
        }
        if worst > 0.25 * previous {
            al.rho = (al.rho * 10.0).min(1e10);
        }
        previous = worst;
    }
    counts.evaluations += al.evaluations;
    *multipliers = (al.lambda, al.rho);
    p
}

/// Ranks points: feasible ones by effort (below 1e300), others by their
/// worst scaled violation (above).
fn score(model: &StepModel, p: &[f64], tol: f64) -> f64 {
    match model.forward(p) {
        Ok(fw) => {
            let worst = fw.constraints.iter().fold(0.0f64, |m, c| m.max(c.value));
            if worst <= tol && model.violations(&fw).is_empty() {
                fw.effort
            } else {
                1e300 * (1.0 + worst.min(1e300))
            }
        }
        Err(_) => f64::INFINITY,
    }
}

/// Phase one: minimise ½ Σ max(0, c_i)² under the bounds. If the straight
/// line is undefined, the free control points are pulled toward the start
/// angles until a defined point is found. Returns (point, iterations,
/// evaluations).
fn search_feasible_start(
    model: &StepModel,
    straight: &[f64],
    lo: &[f64],
    hi: &[f64],
    opts: &OptimiseOptions,
) -> (Vec<f64>, usize, usize) {
    let mut guess = straight.to_vec();
    let flat = model.params_from_rows_start();
    for k in 1..=10 {
        if model.forward(&guess).is_ok() {
            break;
        }
        let w = 1.0 - k as f64 / 10.0;
        guess = straight
            .iter()
            .zip(&flat)
            .map(|(s, f)| w * s + (1.0 - w) * f)
            .collect();
    }
    let mut phase = Lagrangian {
        model,
        lambda: Vec::new(),
        rho: 1.0,
        effort_scale: 1.0,
        phase_one: true,
        evaluations: 0,
        last: None,
    };
    let inner = ProjectedLbfgs {
        pg_tol: 1e-14,
        f_tol: 0.0,
        max_iters: 500,
        ..opts.inner
    };
    match inner.minimise(&mut phase, &guess, lo, hi) {
        Some(run) => (run.x, run.iterations, phase.evaluations),
        None => (guess, 0, phase.evaluations),
    }
}

impl StepModel {
    /// Parameters that hold every driven joint at its start angle.
    fn params_from_rows_start(&self) -> Vec<f64> {
        (0..self.plan.mechanism.driven_joints())
            .flat_map(|j| [self.plan.start_rad[j]; 3])
            .collect()
    }
}
