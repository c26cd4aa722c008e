//! The N-link rectilinear gait as a list of steps (gait-model.md, "The gait:
//! five steps, three mechanisms"), each with its mechanism, local↔global
//! joint map and boundary angles, for a bump of b links: the reference
//! three-link bump (up-slope α, flat, down-slope −α) or the two-link tent
//! (up-slope α, down-slope −α, peak joint −2α).
//!
//! For N links there are N − b + 2 steps: the lift (M1; T1 for the tent)
//! and the travel with a sliding tip (M2; T2) form the bump at the tail,
//! N − b − 2 travels with a flat sliding group (M3; T3) move it one link
//! per step toward the head (the flat links on one side slide as one rigid
//! group of `flat_links` links, the longer flat stretch on the other side
//! is the base: the head side while the bump is in the tail half, the tail
//! side, mirrored, once it is in the head half, so that no step stands on
//! a needlessly short base), and the mirrored travel and lift flatten it at
//! the head with the tail as the base. For N = 6 and b = 3 this is exactly
//! the reference five-step gait.
//!
//! Every mechanism follows from its rigid-link count k: the lift moves the
//! b bump links (k = b), the travels the bump and one flat link (k = b + 1);
//! a closed chain (tip on the ground) has k − 1 degrees of freedom, so its
//! joints 1..k−1 are driven and joint k is passive; the open lift drives all
//! k; the flat group adds the passive joint k + 1 with θ_(k+1) = −φ_k.

use serde::{Serialize, Serializer};

/// How many links the travelling bump spans.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Bump {
    /// The two-link tent: link angles (α, −α), joint angles (α, −2α, α).
    Tent,
    /// The reference three-link bump: link angles (α, 0, −α).
    Reference,
}

impl Bump {
    /// What `--bump` accepts, for messages.
    pub const ALLOWED: &'static str = "2 (the two-link tent) or 3 (the reference three-link bump)";

    /// The bump of `links` links, if the model has it.
    pub fn from_links(links: usize) -> Option<Bump> {
        match links {
            2 => Some(Bump::Tent),
            3 => Some(Bump::Reference),
            _ => None,
        }
    }
    /// Links in the bump, b.
    pub fn links(self) -> usize {
        match self {
            Bump::Tent => 2,
            Bump::Reference => 3,
        }
    }
    /// Whether this is the reference three-link bump (the default).
    pub fn is_reference(&self) -> bool {
        *self == Bump::Reference
    }
    /// Absolute angles of the bump's links from the base side, rad.
    pub fn link_angles_rad(self, alpha_rad: f64) -> Vec<f64> {
        match self {
            Bump::Tent => vec![alpha_rad, -alpha_rad],
            Bump::Reference => vec![alpha_rad, 0.0, -alpha_rad],
        }
    }
    /// The largest |joint angle| of the bump's boundary tables, rad: the
    /// joints along the flat-bump-flat profile (0, ψ, 0) — α for the
    /// reference bump, 2α at the tent's peak.
    pub fn peak_joint_rad(self, alpha_rad: f64) -> f64 {
        let mut profile = vec![0.0];
        profile.extend(self.link_angles_rad(alpha_rad));
        profile.push(0.0);
        profile
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    }
    /// The largest gait angle a joint range allows, rad: the α whose peak
    /// joint angle is the range (the peak is linear in α).
    pub fn largest_angle_rad(self, joint_range_rad: f64) -> f64 {
        joint_range_rad / self.peak_joint_rad(1.0)
    }
    /// The fewest links a gait with this bump has: the travel step moves
    /// b + 1 links and needs a base of at least one.
    pub fn min_links(self) -> usize {
        self.links() + 2
    }
    /// Steps per cycle on `link_count` links, N − b + 2: the bump forms on
    /// the last b links, moves N − b times one link headward, flattens.
    pub fn steps(self, link_count: usize) -> usize {
        link_count + 2 - self.links()
    }
}

impl Serialize for Bump {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(self.links() as u64)
    }
}

/// What a step does with the bump.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// The bump's links lifted clear of the ground, all joints driven.
    LiftOpen,
    /// The bump's links lifted into shape, the tip sliding.
    Lift,
    /// The bump moved one link, the tip of the flat link ahead sliding.
    Travel,
    /// The bump moved one link, a flat group of links sliding behind it.
    TravelWithGroup,
}

/// The mechanism of one step (local numbering: base link 0, moving links
/// 1, 2, … away from it): its role and the bump it shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Mechanism {
    /// What the step does.
    pub role: Role,
    /// The bump.
    pub bump: Bump,
}

// The spec's mechanism names (M1 open, M1, M2, M3) and their tent twins.
#[allow(non_upper_case_globals)]
impl Mechanism {
    /// Three links lifted clear of the ground, all three joints driven.
    pub const M1Open: Mechanism = Mechanism::of(Role::LiftOpen, Bump::Reference);
    /// Three links, tip of link 3 slides; joints 1, 2 driven, 3 passive.
    pub const M1: Mechanism = Mechanism::of(Role::Lift, Bump::Reference);
    /// Four links, tip of link 4 slides; joints 1–3 driven, 4 passive.
    pub const M2: Mechanism = Mechanism::of(Role::Travel, Bump::Reference);
    /// Four links plus a flat sliding group; joints 1–3 driven, 4 and 5
    /// passive (θ_5 = −φ_4 keeps the group level).
    pub const M3: Mechanism = Mechanism::of(Role::TravelWithGroup, Bump::Reference);
    /// The tent's two links lifted clear, both joints driven.
    pub const T1Open: Mechanism = Mechanism::of(Role::LiftOpen, Bump::Tent);
    /// Two links, tip of link 2 slides; joint 1 driven, 2 passive.
    pub const T1: Mechanism = Mechanism::of(Role::Lift, Bump::Tent);
    /// Three links, tip of link 3 slides; joints 1, 2 driven, 3 passive.
    pub const T2: Mechanism = Mechanism::of(Role::Travel, Bump::Tent);
    /// Three links plus a flat sliding group; joints 1, 2 driven, 3 and 4
    /// passive (θ_4 = −φ_3).
    pub const T3: Mechanism = Mechanism::of(Role::TravelWithGroup, Bump::Tent);
}

impl Mechanism {
    /// The mechanism of `role` for `bump`.
    pub const fn of(role: Role, bump: Bump) -> Mechanism {
        Mechanism { role, bump }
    }
    /// The same step lifted clear of the ground (the open variant of a
    /// lift; other roles have none and are returned unchanged).
    pub fn open_variant(self) -> Mechanism {
        match self.role {
            Role::Lift => Mechanism::of(Role::LiftOpen, self.bump),
            _ => self,
        }
    }
    /// Moving rigid links with their own rotation, k (the flat group is
    /// not counted): the bump's b links, plus the flat link it moves onto
    /// in a travel.
    pub fn rigid_links(self) -> usize {
        match self.role {
            Role::LiftOpen | Role::Lift => self.bump.links(),
            Role::Travel | Role::TravelWithGroup => self.bump.links() + 1,
        }
    }
    /// Driven joints (local 1..=driven): all k of the open chain, k − 1
    /// (its degrees of freedom) of a closed one.
    pub fn driven_joints(self) -> usize {
        match self.role {
            Role::LiftOpen => self.rigid_links(),
            _ => self.rigid_links() - 1,
        }
    }
    /// All local joints, driven then passive.
    pub fn joints(self) -> usize {
        self.rigid_links() + usize::from(self.has_flat_group())
    }
    /// Whether the moving part touches the ground (closed chain).
    pub fn is_closed(self) -> bool {
        self.role != Role::LiftOpen
    }
    /// Whether a flat group of links slides behind the moving part.
    pub fn has_flat_group(self) -> bool {
        self.role == Role::TravelWithGroup
    }
    /// Unknowns of the per-sample linear system (0 for the open chain):
    /// two per joint force (k, plus the joint into the flat group), F_R
    /// and the driven torques (9, 12, 14 for M1, M2, M3).
    pub fn unknowns(self) -> usize {
        if !self.is_closed() {
            return 0;
        }
        2 * (self.rigid_links() + usize::from(self.has_flat_group())) + 1 + self.driven_joints()
    }
    /// A short name for reports ("M1 open", "M2", "T1", …).
    pub fn name(self) -> &'static str {
        self.names().0
    }
    /// (report name, serialised name).
    fn names(self) -> (&'static str, &'static str) {
        match (self.bump, self.role) {
            (Bump::Reference, Role::LiftOpen) => ("M1 open", "M1Open"),
            (Bump::Reference, Role::Lift) => ("M1", "M1"),
            (Bump::Reference, Role::Travel) => ("M2", "M2"),
            (Bump::Reference, Role::TravelWithGroup) => ("M3", "M3"),
            (Bump::Tent, Role::LiftOpen) => ("T1 open", "T1Open"),
            (Bump::Tent, Role::Lift) => ("T1", "T1"),
            (Bump::Tent, Role::Travel) => ("T2", "T2"),
            (Bump::Tent, Role::TravelWithGroup) => ("T3", "T3"),
        }
    }
    /// Boundary link angles φ of the unmirrored step (start, end), rad:
    /// the lift raises the b flat links into the bump's shape ψ; a travel
    /// moves ψ one link from (0, ψ) to (ψ, 0).
    fn boundary_link_angles(self, alpha: f64) -> (Vec<f64>, Vec<f64>) {
        let bump = self.bump.link_angles_rad(alpha);
        match self.role {
            Role::LiftOpen | Role::Lift => (vec![0.0; bump.len()], bump),
            Role::Travel | Role::TravelWithGroup => {
                let start = std::iter::once(0.0).chain(bump.iter().copied());
                let end = bump.iter().copied().chain(std::iter::once(0.0));
                (start.collect(), end.collect())
            }
        }
    }
    /// Local joint angles from link angles: θ_1 = φ_1, θ_j = φ_j − φ_(j−1),
    /// and with a flat group θ_(k+1) = 0 − φ_k (level group; written so
    /// that a level link gives +0).
    fn joint_angles(self, phi: &[f64]) -> Vec<f64> {
        let mut theta: Vec<f64> = (0..phi.len())
            .map(|j| if j == 0 { phi[0] } else { phi[j] - phi[j - 1] })
            .collect();
        if self.has_flat_group() {
            theta.push(0.0 - phi[phi.len() - 1]);
        }
        theta
    }
    /// Boundary angles in local joint order (driven first, then passive) of
    /// the unmirrored step, for gait angle α (rad): (start, end).
    pub fn boundary_rad(self, alpha: f64) -> (Vec<f64>, Vec<f64>) {
        let (start, end) = self.boundary_link_angles(alpha);
        (self.joint_angles(&start), self.joint_angles(&end))
    }
}

impl Serialize for Mechanism {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // As the unit variants the enum of the reference mechanisms had.
        let index = match self.role {
            Role::LiftOpen => 0,
            Role::Lift => 1,
            Role::Travel => 2,
            Role::TravelWithGroup => 3,
        } + if self.bump.is_reference() { 0 } else { 4 };
        s.serialize_unit_variant("Mechanism", index, self.names().1)
    }
}

/// One step of the gait.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepPlan {
    /// 1-based step number.
    pub step: usize,
    /// Its mechanism.
    pub mechanism: Mechanism,
    /// Whether the base is the tail (the last two steps): the boundary
    /// angles are those of the unmirrored twin swapped in time.
    pub mirrored: bool,
    /// Global joint (1-based) of each local joint; θ_global = S θ_local
    /// with the same signs, torques map the same way.
    pub global_joints: Vec<usize>,
    /// Local joint angles at the start, rad.
    pub start_rad: Vec<f64>,
    /// Local joint angles at the end, rad.
    pub end_rad: Vec<f64>,
    /// Links lying still on the ground as the base.
    pub base_links: usize,
    /// Links of the flat sliding group (M3 and T3 only, else 0).
    pub flat_links: usize,
}

impl StepPlan {
    /// The same step with another mechanism of the same joint count (used
    /// for the open variant of step 1).
    pub fn with_mechanism(&self, mechanism: Mechanism) -> StepPlan {
        StepPlan {
            mechanism,
            ..self.clone()
        }
    }
}

/// The N − b + 2 steps of an N-link gait with `bump` (N ≥
/// [`Bump::min_links`]), gait angle α in rad.
pub fn gait_steps(link_count: usize, alpha_rad: f64, bump: Bump) -> Vec<StepPlan> {
    let n = link_count;
    let b = bump.links();
    let mut steps = Vec::with_capacity(bump.steps(n));
    let make =
        |step: usize, role: Role, mirrored: bool, global: Vec<usize>, base: usize, flat: usize| {
            let mechanism = Mechanism::of(role, bump);
            let (mut start, mut end) = mechanism.boundary_rad(alpha_rad);
            if mirrored {
                std::mem::swap(&mut start, &mut end);
            }
            StepPlan {
                step,
                mechanism,
                mirrored,
                global_joints: global,
                start_rad: start,
                end_rad: end,
                base_links: base,
                flat_links: flat,
            }
        };
    // The lift raises links N − b + 1..N on joints N − b..N − 1; the travel
    // adds link N − b and its joint.
    steps.push(make(1, Role::Lift, false, (n - b..n).collect(), n - b, 0));
    steps.push(make(
        2,
        Role::Travel,
        false,
        (n - b - 1..n).collect(),
        n - b - 1,
        0,
    ));
    for s in 3..=n.saturating_sub(b) {
        // The bump moves from links f..f+b−1 to f−1..f+b−2, f = N − b + 3 − s,
        // on joints f−2..=f+b−1. The base is the longer of the two flat
        // stretches: the head side (links 1..f−2, the tail side sliding as
        // the flat group), or, when the tail side is longer, the tail
        // (links f+b..N), the head side sliding: the mirrored travel, its
        // twin reversed in time with the joints in reverse order, like the
        // mirrored lift and travel.
        let f = n + 3 - b - s;
        let (head, tail) = (f - 2, n + 1 - f - b);
        let joints = f - 2..=f + b - 1;
        if tail > head {
            let global = joints.rev().collect();
            steps.push(make(s, Role::TravelWithGroup, true, global, tail, head));
        } else {
            let global = joints.collect();
            steps.push(make(s, Role::TravelWithGroup, false, global, head, tail));
        }
    }
    let last = bump.steps(n);
    let travel = (1..=b + 1).rev().collect();
    steps.push(make(last - 1, Role::Travel, true, travel, n - b - 1, 0));
    steps.push(make(
        last,
        Role::Lift,
        true,
        (1..=b).rev().collect(),
        n - b,
        0,
    ));
    steps
}

/// Global joint angles (index j−1 for joint j) after applying a step's end
/// angles to `before`.
pub fn apply_step(before: &[f64], plan: &StepPlan) -> Vec<f64> {
    let mut after = before.to_vec();
    for (local, &g) in plan.global_joints.iter().enumerate() {
        after[g - 1] = plan.end_rad[local];
    }
    after
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn six_links_give_the_reference_five_steps() {
        let a = 0.7;
        let s = gait_steps(6, a, Bump::Reference);
        let mech: Vec<_> = s.iter().map(|p| (p.mechanism, p.mirrored)).collect();
        use Mechanism as M;
        assert_eq!(
            mech,
            vec![
                (M::M1, false),
                (M::M2, false),
                (M::M3, false),
                (M::M2, true),
                (M::M1, true)
            ]
        );
        assert_eq!(s[0].global_joints, vec![3, 4, 5]);
        assert_eq!(s[1].global_joints, vec![2, 3, 4, 5]);
        assert_eq!(s[2].global_joints, vec![1, 2, 3, 4, 5]);
        assert_eq!(s[3].global_joints, vec![4, 3, 2, 1]);
        assert_eq!(s[4].global_joints, vec![3, 2, 1]);
        // The spec's table of global joints after each step.
        let expect = [
            vec![0.0, 0.0, a, -a, -a],
            vec![0.0, a, -a, -a, a],
            vec![a, -a, -a, a, 0.0],
            vec![-a, -a, a, 0.0, 0.0],
            vec![0.0; 5],
        ];
        let mut g = vec![0.0; 5];
        for (plan, want) in s.iter().zip(&expect) {
            // Each step starts where the previous one ended.
            for (local, &j) in plan.global_joints.iter().enumerate() {
                assert_eq!(
                    plan.start_rad[local],
                    g[j - 1],
                    "step {} joint {j}",
                    plan.step
                );
            }
            g = apply_step(&g, plan);
            assert_eq!(&g, want, "after step {}", plan.step);
        }
    }

    #[test]
    fn middle_steps_stand_on_the_longer_flat_stretch() {
        // N = 9: the bump moves through links 5..7 → 2..4 in steps 3..6;
        // the base is the head side while it is longer, then the tail.
        let s = gait_steps(9, 0.5, Bump::Reference);
        let middle: Vec<_> = s[2..6]
            .iter()
            .map(|p| (p.mirrored, p.base_links, p.flat_links))
            .collect();
        assert_eq!(
            middle,
            vec![(false, 4, 1), (false, 3, 2), (true, 3, 2), (true, 4, 1)]
        );
        assert_eq!(s[4].global_joints, vec![6, 5, 4, 3, 2]);
    }

    #[test]
    fn six_links_give_the_tent_six_steps() {
        // The tent forms on links 5, 6, moves to 1, 2 and flattens: N − b + 2
        // = 6 steps, global joints after each (joint 1 first).
        let a = 0.6;
        let s = gait_steps(6, a, Bump::Tent);
        use Mechanism as M;
        let mech: Vec<_> = s.iter().map(|p| (p.mechanism, p.mirrored)).collect();
        assert_eq!(
            mech,
            vec![
                (M::T1, false),
                (M::T2, false),
                (M::T3, false),
                (M::T3, true),
                (M::T2, true),
                (M::T1, true)
            ]
        );
        let joints: Vec<_> = s.iter().map(|p| p.global_joints.clone()).collect();
        assert_eq!(
            joints,
            vec![
                vec![4, 5],
                vec![3, 4, 5],
                vec![2, 3, 4, 5],
                vec![4, 3, 2, 1],
                vec![3, 2, 1],
                vec![2, 1]
            ]
        );
        let base: Vec<_> = s.iter().map(|p| (p.base_links, p.flat_links)).collect();
        assert_eq!(base, vec![(4, 0), (3, 0), (2, 1), (2, 1), (3, 0), (4, 0)]);
        let t = 2.0 * a;
        let expect = [
            vec![0.0, 0.0, 0.0, a, -t],
            vec![0.0, 0.0, a, -t, a],
            vec![0.0, a, -t, a, 0.0],
            vec![a, -t, a, 0.0, 0.0],
            vec![-t, a, 0.0, 0.0, 0.0],
            vec![0.0; 5],
        ];
        let mut g = vec![0.0; 5];
        for (plan, want) in s.iter().zip(&expect) {
            g = apply_step(&g, plan);
            assert_eq!(&g, want, "after step {}", plan.step);
        }
    }

    #[test]
    fn tent_mechanisms_follow_from_their_link_counts() {
        // (rigid links, driven, joints, unknowns): a closed chain of k links
        // has k − 1 degrees of freedom; 2 per joint force, F_R, torques.
        let counts = |m: Mechanism| (m.rigid_links(), m.driven_joints(), m.joints(), m.unknowns());
        assert_eq!(counts(Mechanism::T1Open), (2, 2, 2, 0));
        assert_eq!(counts(Mechanism::T1), (2, 1, 2, 6));
        assert_eq!(counts(Mechanism::T2), (3, 2, 3, 9));
        assert_eq!(counts(Mechanism::T3), (3, 2, 4, 11));
        // The spec's sizes of the reference mechanisms.
        assert_eq!(counts(Mechanism::M1), (3, 2, 3, 9));
        assert_eq!(counts(Mechanism::M2), (4, 3, 4, 12));
        assert_eq!(counts(Mechanism::M3), (4, 3, 5, 14));
        let a = 0.3;
        assert_eq!(
            Mechanism::T1.boundary_rad(a),
            (vec![0.0, 0.0], vec![a, -2.0 * a])
        );
        assert_eq!(
            Mechanism::T2.boundary_rad(a),
            (vec![0.0, a, -2.0 * a], vec![a, -2.0 * a, a])
        );
        assert_eq!(
            Mechanism::T3.boundary_rad(a),
            (vec![0.0, a, -2.0 * a, a], vec![a, -2.0 * a, a, 0.0])
        );
    }

    /// Joint positions p_0 (head end) … p_N (tail end) of the chain with
    /// global joint angles `theta`, links of length `l`, placed so that its
    /// base (`base` links lying at the head, or at the tail if `mirrored`)
    /// is level and its end point sits at `anchor`.
    fn placed(theta: &[f64], l: f64, mirrored: bool, anchor: [f64; 2]) -> Vec<[f64; 2]> {
        let mut phi = vec![0.0];
        for t in theta {
            phi.push(phi.last().unwrap() + t);
        }
        let level = if mirrored { *phi.last().unwrap() } else { 0.0 };
        let mut p = vec![[0.0, 0.0]];
        for f in &phi {
            let q = *p.last().unwrap();
            p.push([q[0] + l * (f - level).cos(), q[1] + l * (f - level).sin()]);
        }
        let end = if mirrored { p[p.len() - 1] } else { p[0] };
        p.iter()
            .map(|q| [q[0] - end[0] + anchor[0], q[1] - end[1] + anchor[1]])
            .collect()
    }

    #[test]
    fn every_n_link_gait_is_continuous_and_returns_flat() {
        for bump in [Bump::Reference, Bump::Tent] {
            for n in bump.min_links()..=9 {
                let s = gait_steps(n, 0.5, bump);
                assert_eq!(s.len(), bump.steps(n));
                let mut g = vec![0.0; n - 1];
                for plan in &s {
                    for (local, &j) in plan.global_joints.iter().enumerate() {
                        assert_eq!(
                            plan.start_rad[local],
                            g[j - 1],
                            "{bump:?} N {n} step {}",
                            plan.step
                        );
                    }
                    assert!(plan.base_links >= 1, "{bump:?} N {n} step {}", plan.step);
                    assert_eq!(
                        plan.base_links + plan.mechanism.rigid_links() + plan.flat_links,
                        n,
                        "{bump:?} N {n} step {}",
                        plan.step
                    );
                    g = apply_step(&g, plan);
                }
                assert!(g.iter().all(|&v| v == 0.0), "{bump:?} N {n}: {g:?}");
            }
        }
    }

    #[test]
    fn a_cycle_advances_the_whole_body_by_two_l_one_minus_cos_alpha() {
        // Replay the cycle with each step's base held where it lies: every
        // pose between steps keeps the body on the floor with only the
        // bump's b − 1 inner joints raised (the tent: its peak; the bump: its
        // two corners), and after the cycle every joint has moved
        // 2 l (1 − cos α) headward (−x here: x runs from head to tail).
        let (l, a) = (0.14, 0.5f64);
        for bump in [Bump::Reference, Bump::Tent] {
            for n in bump.min_links()..=9 {
                let steps = gait_steps(n, a, bump);
                let mut g = vec![0.0; n - 1];
                let start = placed(&g, l, false, [0.0, 0.0]);
                let mut world = start.clone();
                for plan in &steps {
                    g = apply_step(&g, plan);
                    let fixed = if plan.mirrored { n } else { 0 };
                    let next = placed(&g, l, plan.mirrored, world[fixed]);
                    // The base does not move.
                    let base = if plan.mirrored {
                        n - plan.base_links..=n
                    } else {
                        0..=plan.base_links
                    };
                    for i in base {
                        let d = (next[i][0] - world[i][0]).hypot(next[i][1] - world[i][1]);
                        assert!(d < 1e-12, "{bump:?} N {n} step {} joint {i}", plan.step);
                    }
                    let raised = next.iter().filter(|q| q[1] > 1e-12).count();
                    let low = next.iter().all(|q| q[1] > -1e-12);
                    let want = if plan.step == steps.len() {
                        0
                    } else {
                        bump.links() - 1
                    };
                    assert!(low && raised == want, "{bump:?} N {n} step {}", plan.step);
                    world = next;
                }
                let advance = 2.0 * l * (1.0 - a.cos());
                for (p, q) in world.iter().zip(&start) {
                    assert!((q[0] - p[0] - advance).abs() < 1e-12, "{bump:?} N {n}");
                    assert!(p[1].abs() < 1e-12, "{bump:?} N {n}");
                }
            }
        }
    }

    #[test]
    fn bump_lengths_outside_the_model_are_refused() {
        assert_eq!(Bump::from_links(2), Some(Bump::Tent));
        assert_eq!(Bump::from_links(3), Some(Bump::Reference));
        for links in [0, 1, 4, 5] {
            assert_eq!(Bump::from_links(links), None, "{links}");
        }
    }

    #[test]
    fn mechanisms_serialise_under_their_reference_names() {
        let names: Vec<String> = [
            Mechanism::M1Open,
            Mechanism::M1,
            Mechanism::M2,
            Mechanism::M3,
            Mechanism::T1Open,
            Mechanism::T3,
        ]
        .iter()
        .map(|m| serde_json::to_string(m).unwrap())
        .collect();
        assert_eq!(
            names,
            [
                "\"M1Open\"",
                "\"M1\"",
                "\"M2\"",
                "\"M3\"",
                "\"T1Open\"",
                "\"T3\""
            ]
        );
    }
}
