//! One step as a function of its free control points: the forward pass
//! (trajectories → kinematics → dynamics → effort and constraints) and the
//! plain-data result of evaluating it.
//!
//! Parameters p are the free control points C1–C3 of each driven joint,
//! joint-major: p = [C1¹, C2¹, C3¹, C1², …] (rad).
// Index loops: joint j indexes the time series of several quantities
// together.
#![allow(clippy::needless_range_loop)]

use super::bspline::{self, Basis, CONTROL_COUNT, FIRST_FREE, FREE_COUNT};
use super::closed_chain::{sliding_sign, ClosedChain};
use super::constraints::{self, ConstraintKind, Sampled, Violation};
use super::dual::{Dual, Real, MAX_PARAMS};
use super::effort;
use super::kinematics::{kinematics, Kin};
use super::lu::MAX_N;
use super::newton_euler::open_chain;
use super::stability::{wedge_sine, wedge_sine_limit, LyingGroup, StabilityMargins};
use super::steps::{Mechanism, StepPlan};
use super::{GaitParams, GRAVITY_M_S2};
use serde::Serialize;

/// The friction law at the sliding contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Friction {
    /// The spec's Coulomb law: sign(v), 0 for |v| < 1e-12 m/s. Every
    /// reported result uses it.
    Coulomb,
    /// tanh(v / ε) in place of sign(v), ε in m/s: a smooth stand-in the
    /// optimiser uses on the way (homotopy), never for reported results.
    Smoothed(f64),
}

impl Friction {
    /// The sign factor at sliding speed `v` (m/s).
    pub fn sign<S: Real>(self, v: S) -> S {
        match self {
            Friction::Coulomb => S::cst(sliding_sign(v.val())),
            Friction::Smoothed(eps) => v.scale(1.0 / eps).tanh(),
        }
    }
}

/// A step ready to be evaluated and optimised.
#[derive(Debug, Clone)]
pub struct StepModel {
    /// The step.
    pub plan: StepPlan,
    /// The gait parameters.
    pub params: GaitParams,
    /// The friction law (Coulomb unless the optimiser smooths it).
    pub friction: Friction,
    /// Whether the base- and contact-stability margins are among the
    /// constraints the forward pass hands the optimiser (default on).
    /// Reports judge them either way.
    pub stability: bool,
    basis: Vec<Basis>,
}

/// Everything the gradient needs from a forward pass.
#[derive(Debug, Clone)]
pub(crate) struct Forward {
    pub kin: Vec<Kin<f64>>,
    /// Closed chains: solution and friction sign per sample.
    pub x: Vec<[f64; MAX_N]>,
    pub sign: Vec<f64>,
    /// Open chain: torques with their derivatives, per sample.
    pub open_torque: Vec<[Dual; 3]>,
    /// Open chain: force of the base on link 1 with its derivatives, per
    /// sample, N.
    pub open_base_force: Vec<[Dual; 2]>,
    /// Driven torques [joint][sample], N·m.
    pub torque_nm: Vec<Vec<f64>>,
    pub effort: f64,
    pub constraints: Vec<Sampled>,
}

/// The result of evaluating a step's trajectories.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepResult {
    /// 1-based step number.
    pub step: usize,
    /// Mechanism.
    pub mechanism: Mechanism,
    /// Whether the base is the tail.
    pub mirrored: bool,
    /// Global joint of each local joint.
    pub global_joints: Vec<usize>,
    /// Control points per driven joint, rad.
    pub controls_rad: Vec<[f64; CONTROL_COUNT]>,
    /// Effort, N²·m²·s; `None` where the dynamics are undefined (asin domain).
    pub effort_n2m2s: Option<f64>,
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Local joint angles `[joint][sample]`, rad.
    pub theta_rad: Vec<Vec<f64>>,
    /// Local joint speeds `[joint][sample]`, rad/s.
    pub theta_dot_rad_s: Vec<Vec<f64>>,
    /// Driven joint torques `[joint][sample]`, N·m.
    pub torque_nm: Vec<Vec<f64>>,
    /// Normal force at the sliding contact per sample, N (empty if open).
    pub normal_force_n: Vec<f64>,
    /// Friction force at the sliding contact per sample, N (empty if open).
    pub friction_n: Vec<f64>,
    /// Force the base exerts on link 1 per sample, N.
    pub base_force_n: Vec<[f64; 2]>,
    /// Friction coefficient the base needs per sample, |F_x| / (W_base + F_y);
    /// `None` where the base would lift.
    pub base_friction_demand: Vec<Option<f64>>,
    /// Base- and contact-stability margins per sample (`None` where the
    /// dynamics are undefined).
    pub stability: Option<StabilityMargins>,
    /// Broken constraints (empty when feasible).
    pub violations: Vec<Violation>,
}

impl StepResult {
    /// Whether every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violations.is_empty()
    }
    /// Whether every constraint of the reference model holds (joint range,
    /// clearance, normal force, asin domain), the stability margins aside.
    pub fn feasible_ignoring_stability(&self) -> bool {
        self.violations.iter().all(|v| v.constraint.is_stability())
    }
    /// Peak |τ| per driven joint, N·m.
    pub fn peak_torque_nm(&self) -> Vec<f64> {
        self.torque_nm
            .iter()
            .map(|t| t.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .collect()
    }
    /// RMS torque per driven joint (midpoint rule of the effort), N·m.
    pub fn rms_torque_nm(&self) -> Vec<f64> {
        let dt = self.dt_s();
        self.torque_nm
            .iter()
            .map(|t| effort::rms_torque(t, dt))
            .collect()
    }
    /// Peak |θ̇| per local joint, rad/s.
    pub fn peak_joint_speed_rad_s(&self) -> Vec<f64> {
        self.theta_dot_rad_s
            .iter()
            .map(|t| t.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .collect()
    }
    /// Smallest normal force, N (`None` for the open chain).
    pub fn min_normal_force_n(&self) -> Option<f64> {
        self.normal_force_n.iter().copied().reduce(f64::min)
    }
    /// Largest friction coefficient the base needs; `None` if it would lift
    /// at some sample or nothing was computed.
    pub fn peak_base_friction_demand(&self) -> Option<f64> {
        if self.base_friction_demand.is_empty() {
            return None;
        }
        self.base_friction_demand
            .iter()
            .try_fold(0.0f64, |m, v| v.map(|v| m.max(v)))
    }
    fn dt_s(&self) -> f64 {
        if self.time_s.len() > 1 {
            self.time_s[1] - self.time_s[0]
        } else {
            0.0
        }
    }
}

/// One sample's loads on the base and the sliding contact.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SampleLoads {
    /// Force of the base on link 1, N.
    pub force_n: [f64; 2],
    /// Torque of the base on link 1, N·m.
    pub tau1_nm: f64,
    /// Normal force at the sliding contact, N (closed chains).
    pub normal_n: Option<f64>,
    /// Wedge sine of the tip link (closed chains).
    pub wedge: Option<f64>,
}

/// Why a forward pass has no result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Undefined {
    /// asin argument out of (−1, 1) at a sample.
    Asin { sample: usize, argument: f64 },
    /// A singular linear system at a sample.
    Singular { sample: usize },
}

impl StepModel {
    /// The model of `plan` under `params`.
    pub fn new(plan: StepPlan, params: GaitParams) -> Self {
        let m = params.samples;
        let basis = (0..m)
            .map(|i| Basis::at(i as f64 / (m - 1) as f64))
            .collect();
        StepModel {
            plan,
            params,
            friction: Friction::Coulomb,
            stability: true,
            basis,
        }
    }

    /// The same step with the stability constraints on or off for the
    /// optimiser.
    pub fn with_stability(&self, stability: bool) -> StepModel {
        StepModel {
            stability,
            ..self.clone()
        }
    }

    /// The base of this step.
    pub fn base(&self) -> LyingGroup {
        LyingGroup::base(&self.params.link, self.plan.base_links, self.plan.mirrored)
    }

    /// The flat group of M3 or T3 (`None` for the other mechanisms).
    pub fn flat_group(&self) -> Option<LyingGroup> {
        self.plan.mechanism.has_flat_group().then(|| {
            LyingGroup::flat_group(&self.params.link, self.plan.flat_links, self.plan.mirrored)
        })
    }

    /// One sample's loads on the base and the contact: force and torque
    /// of the base on link 1 (N, N·m), the tip's normal force (N) and
    /// wedge sine (closed chains only).
    pub(crate) fn sample_loads(&self, fw: &Forward, m: usize) -> SampleLoads {
        if self.plan.mechanism.is_closed() {
            let chain = self.closed_chain();
            let x = &fw.x[m];
            let kin = &fw.kin[m];
            let last = kin.links - 1;
            SampleLoads {
                force_n: [x[0], x[1]],
                tau1_nm: x[chain.torque_index(1)],
                normal_n: Some(x[chain.normal_index()]),
                wedge: Some(wedge_sine(
                    self.params.mu,
                    fw.sign[m],
                    kin.sin_phi[last],
                    kin.cos_phi[last],
                )),
            }
        } else {
            let f = fw.open_base_force[m];
            SampleLoads {
                force_n: [f[0].v, f[1].v],
                tau1_nm: fw.open_torque[m][0].v,
                normal_n: None,
                wedge: None,
            }
        }
    }

    /// The stability constraints of one sample, scaled (moments over
    /// m g l, forces over m g).
    fn stability_constraints(&self, m: usize, loads: &SampleLoads, out: &mut Vec<Sampled>) {
        let mg = self.params.link.mass_kg * GRAVITY_M_S2;
        let mgl = mg * self.params.link.length_m;
        let base = self.base();
        let mu = self.params.mu;
        let hold = 1.0 - constraints::STABILITY_RESERVE;
        let [fx, fy] = loads.force_n;
        let mut push = |kind, joint, value| {
            out.push(Sampled {
                kind,
                sample: m,
                joint,
                value,
            })
        };
        // τ_1 ≤ (1 − r) W c and −τ_1 ≤ (1 − r) (W (L − c) + L F_y).
        push(
            ConstraintKind::BaseTipFarEnd,
            0,
            (loads.tau1_nm - hold * base.weight_moment_nm()) / mgl,
        );
        push(
            ConstraintKind::BaseTipNearEnd,
            0,
            (-loads.tau1_nm - hold * base.near_end_hold_nm(fy)) / mgl,
        );
        let normal_load = hold * mu * (base.weight_n + fy);
        push(ConstraintKind::BaseSlide, 0, (fx - normal_load) / mg);
        push(ConstraintKind::BaseSlide, 1, (-fx - normal_load) / mg);
        if let Some(w) = loads.wedge {
            push(ConstraintKind::TipWedge, 0, wedge_sine_limit() - w);
        }
        if let (Some(group), Some(normal)) = (self.flat_group(), loads.normal_n) {
            push(
                ConstraintKind::GroupLift,
                0,
                -(normal - (1.0 + constraints::STABILITY_RESERVE) * group.min_normal_force_n())
                    / mg,
            );
        }
    }

    /// The same step under another friction law.
    pub fn with_friction(&self, friction: Friction) -> StepModel {
        StepModel {
            friction,
            ..self.clone()
        }
    }

    /// Number of free control points.
    pub fn param_count(&self) -> usize {
        FREE_COUNT * self.plan.mechanism.driven_joints()
    }

    /// The straight-line guess.
    pub fn straight_line(&self) -> Vec<f64> {
        (0..self.plan.mechanism.driven_joints())
            .flat_map(|j| bspline::straight_line(self.plan.start_rad[j], self.plan.end_rad[j]))
            .collect()
    }

    /// Control rows (one per driven joint) for parameters `p`.
    pub fn control_rows(&self, p: &[f64]) -> Vec<[f64; CONTROL_COUNT]> {
        (0..self.plan.mechanism.driven_joints())
            .map(|j| {
                bspline::controls(
                    self.plan.start_rad[j],
                    &p[FREE_COUNT * j..FREE_COUNT * (j + 1)],
                    self.plan.end_rad[j],
                )
            })
            .collect()
    }

    /// Parameters from control rows (the free C1–C3 of each row).
    pub fn params_from_rows(rows: &[[f64; CONTROL_COUNT]]) -> Vec<f64> {
        rows.iter()
            .flat_map(|r| r[FIRST_FREE..FIRST_FREE + FREE_COUNT].to_vec())
            .collect()
    }

    /// Bounds of every parameter: the joint range (convex-hull property).
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let r = self.params.joint_range_rad;
        (vec![-r; self.param_count()], vec![r; self.param_count()])
    }

    /// Sample spacing, s.
    pub fn dt_s(&self) -> f64 {
        self.params.step_time_s / (self.params.samples - 1) as f64
    }

    pub(crate) fn closed_chain(&self) -> ClosedChain {
        ClosedChain {
            mechanism: self.plan.mechanism,
            link: self.params.link,
            flat_mass_kg: self.plan.flat_links as f64 * self.params.link.mass_kg,
            mu: self.params.mu,
        }
    }

    /// Driven joint states at sample `m` with derivatives w.r.t. p (the
    /// open chain's torques are carried in dual numbers).
    pub(crate) fn driven_state(&self, m: usize, p: &[f64]) -> ([Dual; 3], [Dual; 3], [Dual; 3]) {
        let b = &self.basis[m];
        let ts = self.params.step_time_s;
        let zero = Dual::cst(0.0);
        let (mut th, mut thd, mut thdd) = ([zero; 3], [zero; 3], [zero; 3]);
        for j in 0..self.plan.mechanism.driven_joints() {
            let c = bspline::controls(
                self.plan.start_rad[j],
                &p[FREE_COUNT * j..FREE_COUNT * (j + 1)],
                self.plan.end_rad[j],
            );
            let (v, d1, d2) = b.eval(&c);
            let (mut g0, mut g1, mut g2) =
                ([0.0; MAX_PARAMS], [0.0; MAX_PARAMS], [0.0; MAX_PARAMS]);
            let [n0, n1, n2] = b.free_derivatives();
            for f in 0..FREE_COUNT {
                g0[FREE_COUNT * j + f] = n0[f];
                g1[FREE_COUNT * j + f] = n1[f] / ts;
                g2[FREE_COUNT * j + f] = n2[f] / (ts * ts);
            }
            th[j] = Dual::new(v, g0);
            thd[j] = Dual::new(d1 / ts, g1);
            thdd[j] = Dual::new(d2 / (ts * ts), g2);
        }
        (th, thd, thdd)
    }

    /// Driven joint states at sample `m` in plain numbers (the values of
    /// [`StepModel::driven_state`]).
    fn driven_values(
        &self,
        m: usize,
        rows: &[[f64; CONTROL_COUNT]; 3],
    ) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let b = &self.basis[m];
        let ts = self.params.step_time_s;
        let (mut th, mut thd, mut thdd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for j in 0..self.plan.mechanism.driven_joints() {
            let (v, d1, d2) = b.eval(&rows[j]);
            th[j] = v;
            thd[j] = d1 / ts;
            thdd[j] = d2 / (ts * ts);
        }
        (th, thd, thdd)
    }

    /// Adds to `grad` the derivative w.r.t. p of a scalar whose
    /// derivatives w.r.t. the driven states at sample `m` are `bar`
    /// ([∂/∂θ, ∂/∂θ̇, ∂/∂θ̈]): the trajectories are linear in p.
    pub(crate) fn add_driven_adjoint(&self, m: usize, bar: &[[f64; 3]; 3], grad: &mut [f64]) {
        let [n0, n1, n2] = self.basis[m].free_derivatives();
        let ts = self.params.step_time_s;
        for j in 0..self.plan.mechanism.driven_joints() {
            for f in 0..FREE_COUNT {
                grad[FREE_COUNT * j + f] +=
                    bar[0][j] * n0[f] + bar[1][j] * (n1[f] / ts) + bar[2][j] * (n2[f] / (ts * ts));
            }
        }
    }

    /// The forward pass at parameters `p`, in plain numbers (the gradient
    /// runs backwards through it, see [`super::gradient`]).
    pub(crate) fn forward(&self, p: &[f64]) -> Result<Forward, Undefined> {
        let mech = self.plan.mechanism;
        let m_count = self.params.samples;
        let d = mech.driven_joints();
        let l = self.params.link.length_m;
        let chain = self.closed_chain();
        let mut fw = Forward {
            kin: Vec::with_capacity(m_count),
            x: Vec::new(),
            sign: Vec::new(),
            open_torque: Vec::new(),
            open_base_force: Vec::new(),
            torque_nm: vec![Vec::with_capacity(m_count); d],
            effort: 0.0,
            constraints: Vec::with_capacity(m_count * (mech.joints() + mech.rigid_links() + 1)),
        };
        if mech.is_closed() {
            fw.x.reserve(m_count);
            fw.sign.reserve(m_count);
        }
        let mut rows = [[0.0; CONTROL_COUNT]; 3];
        for (j, row) in rows.iter_mut().enumerate().take(d) {
            *row = bspline::controls(
                self.plan.start_rad[j],
                &p[FREE_COUNT * j..FREE_COUNT * (j + 1)],
                self.plan.end_rad[j],
            );
        }
        for m in 0..m_count {
            let (th, thd, thdd) = self.driven_values(m, &rows);
            // Straight into its place (the state is large; no stack copy).
            fw.kin.push(
                kinematics(mech, l, &th[..d], &thd[..d], &thdd[..d]).map_err(|e| {
                    Undefined::Asin {
                        sample: m,
                        argument: e.argument,
                    }
                })?,
            );
            let kin = fw.kin.last().expect("just pushed");
            self.kinematic_constraints(m, kin, &mut fw.constraints);
            if mech.is_closed() {
                let sign = self.friction.sign(kin.joint_vel[kin.links][0]);
                let x = chain
                    .solve_structured(kin, sign)
                    .ok_or(Undefined::Singular { sample: m })?;
                for j in 0..d {
                    fw.torque_nm[j].push(x[chain.torque_index(j + 1)]);
                }
                let normal = x[chain.normal_index()];
                fw.constraints.push(Sampled {
                    kind: ConstraintKind::NormalForce,
                    sample: m,
                    joint: 0,
                    value: -normal / (self.params.link.mass_kg * GRAVITY_M_S2),
                });
                fw.x.push(x);
                fw.sign.push(sign);
                if self.stability {
                    let loads = self.sample_loads(&fw, m);
                    self.stability_constraints(m, &loads, &mut fw.constraints);
                }
            } else {
                let (th, thd, thdd) = self.driven_state(m, p);
                let (mut phi, mut omega, mut alpha) = (th, thd, thdd);
                for j in 1..d {
                    phi[j] = phi[j - 1] + th[j];
                    omega[j] = omega[j - 1] + thd[j];
                    alpha[j] = alpha[j - 1] + thdd[j];
                }
                let (t, f) = open_chain(&self.params.link, &phi[..d], &omega[..d], &alpha[..d]);
                for j in 0..d {
                    fw.torque_nm[j].push(t[j].v);
                }
                fw.open_torque.push([t[0], t[1], t[2]]);
                fw.open_base_force.push([f[0], f[1]]);
                if self.stability {
                    let loads = self.sample_loads(&fw, m);
                    self.stability_constraints(m, &loads, &mut fw.constraints);
                }
            }
        }
        let dt = self.dt_s();
        fw.effort = fw
            .torque_nm
            .iter()
            .map(|t| effort::joint_effort(t, dt))
            .sum();
        Ok(fw)
    }

    fn kinematic_constraints(&self, m: usize, kin: &Kin<f64>, out: &mut Vec<Sampled>) {
        let mech = self.plan.mechanism;
        let range = self.params.joint_range_rad;
        for j in 0..mech.joints() {
            let th = kin.theta[j];
            let s = if th >= 0.0 { 1.0 } else { -1.0 };
            out.push(Sampled {
                kind: ConstraintKind::JointRange,
                sample: m,
                joint: j,
                value: s * th - range,
            });
        }
        // Joints 2..=k (the tip of a closed chain is on the ground by construction).
        let last = if mech.is_closed() {
            kin.links - 1
        } else {
            kin.links
        };
        let inv_l = 1.0 / self.params.link.length_m;
        let clearance = self.floor_clearance_m(m);
        for i in 1..=last {
            let y = kin.joint_pos[i][1];
            out.push(Sampled {
                kind: ConstraintKind::GroundClearance,
                sample: m,
                joint: i,
                value: (clearance - y) * inv_l,
            });
        }
    }

    /// The floor clearance a lifted joint needs at sample `m`, m
    /// ([`constraints::FLOOR_CLEARANCE_FRAC`]).
    fn floor_clearance_m(&self, m: usize) -> f64 {
        let u = m as f64 / (self.params.samples - 1) as f64;
        constraints::FLOOR_CLEARANCE_FRAC
            * self.params.link.length_m
            * constraints::clearance_ramp(u)
    }

    /// Effort (N²·m²·s) and its gradient w.r.t. p; `None` where undefined.
    pub fn effort_and_gradient(&self, p: &[f64]) -> Option<(f64, Vec<f64>)> {
        let fw = self.forward(p).ok()?;
        let g = self.gradient(&fw, 1.0, &[]);
        Some((fw.effort, g))
    }

    /// Effort alone (N²·m²·s); `None` where undefined.
    pub fn effort(&self, p: &[f64]) -> Option<f64> {
        self.forward(p).ok().map(|f| f.effort)
    }

    /// Evaluates trajectories `p` in full.
    pub fn evaluate(&self, p: &[f64]) -> StepResult {
        let mut res = StepResult {
            step: self.plan.step,
            mechanism: self.plan.mechanism,
            mirrored: self.plan.mirrored,
            global_joints: self.plan.global_joints.clone(),
            controls_rad: self.control_rows(p),
            effort_n2m2s: None,
            time_s: Vec::new(),
            theta_rad: Vec::new(),
            theta_dot_rad_s: Vec::new(),
            torque_nm: Vec::new(),
            normal_force_n: Vec::new(),
            friction_n: Vec::new(),
            base_force_n: Vec::new(),
            base_friction_demand: Vec::new(),
            stability: None,
            violations: Vec::new(),
        };
        // Reports judge stability whether or not the optimiser was told to.
        let judge;
        let this = if self.stability {
            self
        } else {
            judge = self.with_stability(true);
            &judge
        };
        let fw = match this.forward(p) {
            Ok(fw) => fw,
            Err(Undefined::Asin { sample, argument }) => {
                res.violations.push(Violation {
                    constraint: ConstraintKind::AsinDomain,
                    joint: None,
                    time_s: sample as f64 * self.dt_s(),
                    value: argument,
                    limit: argument.signum(),
                });
                return res;
            }
            Err(Undefined::Singular { sample }) => {
                res.violations.push(Violation {
                    constraint: ConstraintKind::RegularSystem,
                    joint: None,
                    time_s: sample as f64 * self.dt_s(),
                    value: 0.0,
                    limit: 0.0,
                });
                return res;
            }
        };
        this.fill_result(&fw, &mut res);
        res
    }

    fn fill_result(&self, fw: &Forward, res: &mut StepResult) {
        let mech = self.plan.mechanism;
        let dt = self.dt_s();
        let chain = self.closed_chain();
        let link = self.params.link;
        res.effort_n2m2s = Some(fw.effort);
        res.time_s = (0..fw.kin.len()).map(|m| m as f64 * dt).collect();
        res.theta_rad = (0..mech.joints())
            .map(|j| fw.kin.iter().map(|k| k.theta[j]).collect())
            .collect();
        res.theta_dot_rad_s = (0..mech.joints())
            .map(|j| fw.kin.iter().map(|k| k.theta_dot[j]).collect())
            .collect();
        res.torque_nm = fw.torque_nm.clone();
        if mech.is_closed() {
            res.normal_force_n = fw.x.iter().map(|x| x[chain.normal_index()]).collect();
            res.friction_n =
                fw.x.iter()
                    .zip(&fw.sign)
                    .map(|(x, s)| -self.params.mu * s * x[chain.normal_index()])
                    .collect();
            res.base_force_n = fw.x.iter().map(|x| [x[0], x[1]]).collect();
        } else {
            res.base_force_n = fw
                .open_base_force
                .iter()
                .map(|f| [f[0].v, f[1].v])
                .collect();
        }
        res.stability = Some(self.margins(fw));
        let base_weight_n = self.plan.base_links as f64 * link.mass_kg * GRAVITY_M_S2;
        res.base_friction_demand = res
            .base_force_n
            .iter()
            .map(|f| {
                let normal = base_weight_n + f[1];
                (normal > 0.0).then(|| f[0].abs() / normal)
            })
            .collect();
        res.violations = self.violations(fw);
    }

    /// A stability condition at one sample as (demand, what is allowed,
    /// the reserve included): torque at the base joint against (1 − r) of
    /// the weight moment (far end), the reverse torque against (1 − r) of
    /// what holds the near end, |F_x| against (1 − r) μ (W + F_y), the
    /// wedge sine against sin 5°, F_R against (1 + r) times the flat
    /// group's minimum. The first three must stay at or below their limit,
    /// the last two at or above.
    fn stability_value_limit(&self, kind: ConstraintKind, fw: &Forward, m: usize) -> (f64, f64) {
        let loads = self.sample_loads(fw, m);
        let base = self.base();
        let [fx, fy] = loads.force_n;
        let r = constraints::STABILITY_RESERVE;
        match kind {
            ConstraintKind::BaseTipFarEnd => (loads.tau1_nm, (1.0 - r) * base.weight_moment_nm()),
            ConstraintKind::BaseTipNearEnd => {
                (-loads.tau1_nm, (1.0 - r) * base.near_end_hold_nm(fy))
            }
            ConstraintKind::BaseSlide => {
                (fx.abs(), (1.0 - r) * self.params.mu * (base.weight_n + fy))
            }
            ConstraintKind::TipWedge => (loads.wedge.unwrap_or(1.0), wedge_sine_limit()),
            _ => (
                loads.normal_n.unwrap_or(0.0),
                (1.0 + r) * self.flat_group().map_or(0.0, |g| g.min_normal_force_n()),
            ),
        }
    }

    /// Every stability margin at every sample, physical units.
    fn margins(&self, fw: &Forward) -> StabilityMargins {
        let base = self.base();
        let group = self.flat_group();
        let mut out = StabilityMargins {
            base,
            flat_group: group,
            tip_far_end_nm: Vec::with_capacity(fw.kin.len()),
            tip_near_end_nm: Vec::with_capacity(fw.kin.len()),
            slide_n: Vec::with_capacity(fw.kin.len()),
            wedge: Vec::new(),
            group_lift_n: Vec::new(),
        };
        for m in 0..fw.kin.len() {
            let loads = self.sample_loads(fw, m);
            out.tip_far_end_nm
                .push(base.tip_far_end_margin_nm(loads.tau1_nm));
            out.tip_near_end_nm
                .push(base.tip_near_end_margin_nm(loads.tau1_nm, loads.force_n[1]));
            out.slide_n
                .push(base.slide_margin_n(self.params.mu, loads.force_n));
            if let Some(w) = loads.wedge {
                out.wedge.push(w - wedge_sine_limit());
            }
            if let (Some(g), Some(n)) = (group, loads.normal_n) {
                out.group_lift_n.push(n - g.min_normal_force_n());
            }
        }
        out
    }

    /// The worst violation per (kind, joint), in physical units.
    pub(crate) fn violations(&self, fw: &Forward) -> Vec<Violation> {
        let range = self.params.joint_range_rad;
        let l = self.params.link.length_m;
        let mg = self.params.link.mass_kg * GRAVITY_M_S2;
        let mut worst: Vec<(ConstraintKind, usize, usize, f64)> = Vec::new();
        for c in &fw.constraints {
            let excess = match c.kind {
                ConstraintKind::JointRange => c.value - constraints::JOINT_RANGE_TOL_RAD,
                ConstraintKind::GroundClearance => c.value * l - constraints::GROUND_TOL_M,
                ConstraintKind::NormalForce => c.value * mg - constraints::NORMAL_FORCE_TOL_N,
                ConstraintKind::AsinDomain | ConstraintKind::RegularSystem => c.value,
                _ => c.value - constraints::STABILITY_TOL,
            };
            if excess <= 0.0 {
                continue;
            }
            match worst.iter_mut().find(|w| w.0 == c.kind && w.1 == c.joint) {
                Some(w) if w.3 >= excess => {}
                Some(w) => *w = (c.kind, c.joint, c.sample, excess),
                None => worst.push((c.kind, c.joint, c.sample, excess)),
            }
        }
        let dt = self.dt_s();
        worst
            .into_iter()
            .map(|(kind, joint, sample, _)| {
                let k = &fw.kin[sample];
                let (joint, value, limit) = match kind {
                    ConstraintKind::JointRange => {
                        let th = k.theta[joint];
                        (Some(joint + 1), th, range.copysign(th))
                    }
                    ConstraintKind::GroundClearance => (
                        Some(joint + 1),
                        k.joint_pos[joint][1],
                        self.floor_clearance_m(sample),
                    ),
                    ConstraintKind::NormalForce => {
                        (None, fw.x[sample][self.closed_chain().normal_index()], 0.0)
                    }
                    ConstraintKind::AsinDomain | ConstraintKind::RegularSystem => (None, 0.0, 0.0),
                    stability => {
                        let (value, limit) = self.stability_value_limit(stability, fw, sample);
                        (None, value, limit)
                    }
                };
                let _ = l;
                Violation {
                    constraint: kind,
                    joint,
                    time_s: sample as f64 * dt,
                    value,
                    limit,
                }
            })
            .collect()
    }
}
