//! Does the base stay down and hold? The conditions the reference model's
//! fixed base hides (gait-model.md, "What the fixed base hides"), as
//! margins (≥ 0 when the condition holds) from one sample's loads, and the
//! searches for the gaits that satisfy them.
//!
//! The base is the n_b links lying on the floor in front of the moving part
//! (joint 1 at the origin, the base along −x in the step's local frame),
//! rigid (its joints are held), loaded at the base joint by the moving part
//! with −F_01 and −τ_1 (F_01, τ_1: force and torque of the base on link 1).
//! With W its weight, c the distance of its centre of mass from the base
//! joint and L = n_b l its length, the floor's reaction N = W + F_01,y acts
//! at x_N = (τ_1 − W c) / N (moments about the base joint), which must lie
//! on the base, −L ≤ x_N ≤ 0:
//!
//! - far end down (pivot at the base joint): W c − τ_1 ≥ 0 (for uniform
//!   links W c = n_b² m g l / 2; the joint force acts at the pivot);
//! - near end down (pivot at the far end): τ_1 + W (L − c) + L F_01,y ≥ 0;
//! - no sliding: μ (W + F_01,y) − |F_01,x| ≥ 0 (two smooth conditions, one
//!   per direction, for the optimiser);
//! - the sliding tip does not wedge: with D = cos φ_k + μ sign(v) sin φ_k
//!   (the normal force is ∝ 1 / D), D / √(1 + μ²) = cos(φ_k − atan(μ sign v))
//!   is the sine of the link's angle off the self-locking line, kept above
//!   sin [`WEDGE_MARGIN_RAD`];
//! - M3's flat group (passive joint at its near end, so no moment there)
//!   keeps its near end down: the floor's reaction F_R must put its centre
//!   of pressure inside the group, F_R ≥ W_f c_f / L_f.
//!
//! The margins reported are these physical ones; the constraints (and so
//! feasibility) ask for a reserve on top
//! ([`super::constraints::STABILITY_RESERVE`]).
//!
//! c and c_f come from the link's own centre of mass
//! ([`LinkParams::com_from_rear_m`], the mass feed's), not the uniform rod.

use super::constraints::WEDGE_MARGIN_RAD;
use super::gait_run::Step1Choice;
use super::optimise::{optimise_step, OptimiseOptions};
use super::step_model::StepModel;
use super::steps::{gait_steps, Mechanism};
use super::{GaitError, GaitParams, LinkParams, GRAVITY_M_S2};
use serde::Serialize;
use std::collections::HashMap;

/// A rigid group of links lying on the floor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LyingGroup {
    /// Links in the group.
    pub links: usize,
    /// Weight, N.
    pub weight_n: f64,
    /// Distance of its centre of mass from its near end (the base joint,
    /// or the flat group's passive joint), m.
    pub com_from_near_end_m: f64,
    /// Length, m.
    pub length_m: f64,
}

impl LyingGroup {
    /// `links` links lying in a row; `near_end_is_rear` says whether the
    /// group's near end is at its links' rear (tail-side) joints (a base on
    /// the head side, a flat group on the head side) or their front joints.
    pub fn new(link: &LinkParams, links: usize, near_end_is_rear: bool) -> Self {
        let l = link.length_m;
        let nearest = if near_end_is_rear {
            link.com_from_rear_m
        } else {
            l - link.com_from_rear_m
        };
        LyingGroup {
            links,
            weight_n: links as f64 * link.mass_kg * GRAVITY_M_S2,
            com_from_near_end_m: if links == 0 {
                0.0
            } else {
                0.5 * (links - 1) as f64 * l + nearest
            },
            length_m: links as f64 * l,
        }
    }

    /// The base of a step: on the head side (near end at its rear joints)
    /// unless the step is mirrored.
    pub fn base(link: &LinkParams, links: usize, mirrored: bool) -> Self {
        LyingGroup::new(link, links, !mirrored)
    }

    /// M3's flat group: on the tail side (near end at its front joints)
    /// unless the step is mirrored.
    pub fn flat_group(link: &LinkParams, links: usize, mirrored: bool) -> Self {
        LyingGroup::new(link, links, mirrored)
    }

    /// The moment of its weight about its near end, N·m: what it holds
    /// against a torque lifting its far end.
    pub fn weight_moment_nm(&self) -> f64 {
        self.weight_n * self.com_from_near_end_m
    }

    /// Far end down: W c − τ_1, N·m.
    pub fn tip_far_end_margin_nm(&self, tau1_nm: f64) -> f64 {
        self.weight_moment_nm() - tau1_nm
    }

    /// What holds the near end down against a reverse torque at the base
    /// joint: W (L − c) + L F_01,y, N·m.
    pub fn near_end_hold_nm(&self, force_y_n: f64) -> f64 {
        self.weight_n * (self.length_m - self.com_from_near_end_m) + self.length_m * force_y_n
    }

    /// Near end down: τ_1 + W (L − c) + L F_01,y, N·m.
    pub fn tip_near_end_margin_nm(&self, tau1_nm: f64, force_y_n: f64) -> f64 {
        tau1_nm + self.near_end_hold_nm(force_y_n)
    }

    /// No sliding: μ (W + F_01,y) − |F_01,x|, N.
    pub fn slide_margin_n(&self, mu: f64, force_n: [f64; 2]) -> f64 {
        mu * (self.weight_n + force_n[1]) - force_n[0].abs()
    }

    /// The smallest normal force that keeps a flat group's near end down,
    /// W_f c_f / L_f, N (0 for no group).
    pub fn min_normal_force_n(&self) -> f64 {
        if self.length_m > 0.0 {
            self.weight_moment_nm() / self.length_m
        } else {
            0.0
        }
    }
}

/// D / √(1 + μ²) with D = cos φ_k + μ sign sin φ_k: the sine of the tip
/// link's angle off the self-locking line.
pub fn wedge_sine(mu: f64, sign: f64, sin_phi: f64, cos_phi: f64) -> f64 {
    (cos_phi + mu * sign * sin_phi) / (1.0 + mu * mu).sqrt()
}

/// The smallest wedge sine allowed, sin [`WEDGE_MARGIN_RAD`].
pub fn wedge_sine_limit() -> f64 {
    WEDGE_MARGIN_RAD.sin()
}

/// The stability margins of one step, per sample (≥ 0 where the condition
/// holds).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityMargins {
    /// The base.
    pub base: LyingGroup,
    /// M3's flat group (`None` otherwise).
    pub flat_group: Option<LyingGroup>,
    /// Far end down, W c − τ_1, N·m.
    pub tip_far_end_nm: Vec<f64>,
    /// Near end down, τ_1 + W (L − c) + L F_01,y, N·m.
    pub tip_near_end_nm: Vec<f64>,
    /// No sliding, μ (W + F_01,y) − |F_01,x|, N.
    pub slide_n: Vec<f64>,
    /// No wedging, D / √(1 + μ²) − sin 5° (empty for the open chain).
    pub wedge: Vec<f64>,
    /// M3's flat group down, F_R − W_f c_f / L_f, N (empty otherwise).
    pub group_lift_n: Vec<f64>,
}

fn smallest(v: &[f64]) -> Option<f64> {
    v.iter().copied().reduce(f64::min)
}

impl StabilityMargins {
    /// Smallest far-end margin, N·m.
    pub fn min_tip_far_end_nm(&self) -> Option<f64> {
        smallest(&self.tip_far_end_nm)
    }
    /// Smallest near-end margin, N·m.
    pub fn min_tip_near_end_nm(&self) -> Option<f64> {
        smallest(&self.tip_near_end_nm)
    }
    /// Smallest sliding margin, N.
    pub fn min_slide_n(&self) -> Option<f64> {
        smallest(&self.slide_n)
    }
    /// Smallest wedge margin.
    pub fn min_wedge(&self) -> Option<f64> {
        smallest(&self.wedge)
    }
    /// Smallest flat-group margin, N.
    pub fn min_group_lift_n(&self) -> Option<f64> {
        smallest(&self.group_lift_n)
    }
}

/// Angle resolution of [`largest_stable_angle`], rad (0.25°).
pub const ANGLE_RESOLUTION_RAD: f64 = 0.25 * std::f64::consts::PI / 180.0;

/// The smallest gait angle [`largest_stable_angle`] tries, rad (1°).
pub const SMALLEST_ANGLE_RAD: f64 = std::f64::consts::PI / 180.0;

/// Which step problems a search has already solved: a step's problem
/// depends on its mechanism, side and the lengths of its base and flat
/// group, not on where in the chain it sits, so gaits of different link
/// counts share most of them.
type StepKey = (Mechanism, bool, usize, usize);

/// Whether every step of the gait at `params` can be optimised to meet
/// every constraint (what [`optimise_gait`] would report as `feasible`,
/// with the same per-step optimisations), hardest steps first (the
/// smallest base for what it drags), stopping at the first that cannot.
fn stable(
    params: &GaitParams,
    step1: Step1Choice,
    opts: &OptimiseOptions,
    known: &mut HashMap<StepKey, bool>,
) -> Result<bool, GaitError> {
    params.validate()?;
    let mut plans = gait_steps(params.link_count, params.gait_angle_rad, params.bump);
    plans.sort_by_key(|p| (p.base_links as isize - p.flat_links as isize, p.step));
    for plan in plans {
        let lift = plan.mechanism;
        let variants = match (plan.step, step1) {
            (1, Step1Choice::Open) => vec![lift.open_variant()],
            (1, Step1Choice::Best) => vec![lift, lift.open_variant()],
            _ => vec![lift],
        };
        let mut ok = false;
        for mechanism in variants {
            let key = (mechanism, plan.mirrored, plan.base_links, plan.flat_links);
            let feasible = match known.get(&key) {
                Some(&f) => f,
                None => {
                    let model = StepModel::new(plan.with_mechanism(mechanism), *params)
                        .with_stability(true);
                    let f = optimise_step(&model, opts).constraints_satisfied;
                    known.insert(key, f);
                    f
                }
            };
            if feasible {
                ok = true;
                break;
            }
        }
        if !ok {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The smallest number of links (modules), from the bump's fewest (5 for
/// the reference bump, 4 for the tent) to 20, for which the optimiser finds
/// a gait at `params`' link, angle, friction and bump that meets every
/// constraint, base stability included (`opts.base_stability` is forced
/// on); `None` if no count up to 20 does. Every count is tried from the
/// fewest upwards (no monotonicity assumed); step problems shared between
/// counts are solved once.
pub fn smallest_stable_links(
    params: &GaitParams,
    step1: Step1Choice,
    opts: &OptimiseOptions,
) -> Result<Option<usize>, GaitError> {
    params.validate()?;
    let opts = OptimiseOptions {
        base_stability: true,
        ..*opts
    };
    let mut known = HashMap::new();
    for links in params.link_count_range() {
        let p = GaitParams {
            link_count: links,
            ..*params
        };
        if stable(&p, step1, &opts, &mut known)? {
            return Ok(Some(links));
        }
    }
    Ok(None)
}

/// The largest gait angle (rad) up to what the joint range allows (the
/// range for the reference bump, half of it for the tent, whose peak joint
/// turns 2α; and below 90°) for
/// which the optimiser finds a gait on `params.link_count` links that meets
/// every constraint, base stability included, to [`ANGLE_RESOLUTION_RAD`]
/// by bisection between [`SMALLEST_ANGLE_RAD`] and the range; `None` if
/// even the smallest angle is not stable. Assumes that stability, once
/// lost with a growing angle, does not come back (bisection finds one
/// boundary).
pub fn largest_stable_angle(
    params: &GaitParams,
    step1: Step1Choice,
    opts: &OptimiseOptions,
) -> Result<Option<f64>, GaitError> {
    params.validate()?;
    let opts = OptimiseOptions {
        base_stability: true,
        ..*opts
    };
    let at = |alpha: f64| {
        stable(
            &GaitParams {
                gait_angle_rad: alpha,
                ..*params
            },
            step1,
            &opts,
            &mut HashMap::new(),
        )
    };
    let widest = params.bump.largest_angle_rad(params.joint_range_rad);
    let mut hi = widest.min(89.75f64.to_radians());
    if at(hi)? {
        return Ok(Some(hi));
    }
    let mut lo = SMALLEST_ANGLE_RAD.min(hi);
    if !at(lo)? {
        return Ok(None);
    }
    while hi - lo > ANGLE_RESOLUTION_RAD {
        let mid = 0.5 * (lo + hi);
        if at(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some(lo))
}
