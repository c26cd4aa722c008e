//! The N-link rectilinear gait as a list of steps (gait-model.md, "The gait:
//! five steps, three mechanisms"), each with its mechanism, local↔global
//! joint map and boundary angles.
//!
//! For N links there are N − 1 steps: M1 and M2 form the three-link bump at
//! the tail, N − 5 M3 steps move it one link per step toward the head (the
//! flat links on one side slide as one rigid group of `flat_links` links,
//! the longer flat stretch on the other side is the base: the head side
//! while the bump is in the tail half, the tail side, mirrored, once it is
//! in the head half, so that no step stands on a needlessly short base),
//! and the mirrored M2 and M1 flatten it at the head with the tail as the
//! base. For N = 6 this is exactly the reference five-step gait.

use serde::Serialize;

/// The mechanism of one step (local numbering: base link 0, moving links
/// 1, 2, … away from it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Mechanism {
    /// Three links lifted clear of the ground, all three joints driven.
    M1Open,
    /// Three links, tip of link 3 slides; joints 1, 2 driven, 3 passive.
    M1,
    /// Four links, tip of link 4 slides; joints 1–3 driven, 4 passive.
    M2,
    /// Four links plus a flat sliding group; joints 1–3 driven, 4 and 5
    /// passive (θ_5 = −φ_4 keeps the group level).
    M3,
}

impl Mechanism {
    /// Moving rigid links with their own rotation (the flat group of M3 is
    /// not counted).
    pub fn rigid_links(self) -> usize {
        match self {
            Mechanism::M1Open | Mechanism::M1 => 3,
            Mechanism::M2 | Mechanism::M3 => 4,
        }
    }
    /// Driven joints (local 1..=driven).
    pub fn driven_joints(self) -> usize {
        match self {
            Mechanism::M1 => 2,
            _ => 3,
        }
    }
    /// All local joints, driven then passive.
    pub fn joints(self) -> usize {
        match self {
            Mechanism::M1Open | Mechanism::M1 => 3,
            Mechanism::M2 => 4,
            Mechanism::M3 => 5,
        }
    }
    /// Whether the moving part touches the ground (closed chain).
    pub fn is_closed(self) -> bool {
        self != Mechanism::M1Open
    }
    /// Unknowns of the per-sample linear system (0 for the open chain).
    pub fn unknowns(self) -> usize {
        match self {
            Mechanism::M1Open => 0,
            Mechanism::M1 => 9,
            Mechanism::M2 => 12,
            Mechanism::M3 => 14,
        }
    }
    /// A short name for reports ("M1 open", "M2", …).
    pub fn name(self) -> &'static str {
        match self {
            Mechanism::M1Open => "M1 open",
            Mechanism::M1 => "M1",
            Mechanism::M2 => "M2",
            Mechanism::M3 => "M3",
        }
    }
    /// Boundary angles in local joint order (driven first, then passive) of
    /// the unmirrored step, for gait angle α (rad): (start, end).
    pub fn boundary_rad(self, alpha: f64) -> (Vec<f64>, Vec<f64>) {
        let a = alpha;
        match self {
            Mechanism::M1Open | Mechanism::M1 => (vec![0.0, 0.0, 0.0], vec![a, -a, -a]),
            Mechanism::M2 => (vec![0.0, a, -a, -a], vec![a, -a, -a, a]),
            Mechanism::M3 => (vec![0.0, a, -a, -a, a], vec![a, -a, -a, a, 0.0]),
        }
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
    /// Links of the flat sliding group (M3 only, else 0).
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

/// The N − 1 steps of an N-link gait (N ≥ 5), gait angle α in rad.
pub fn gait_steps(link_count: usize, alpha_rad: f64) -> Vec<StepPlan> {
    let n = link_count;
    let mut steps = Vec::with_capacity(n.saturating_sub(1));
    let make = |step: usize,
                mechanism: Mechanism,
                mirrored: bool,
                global: Vec<usize>,
                base: usize,
                flat: usize| {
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
    steps.push(make(
        1,
        Mechanism::M1,
        false,
        (n - 3..n).collect(),
        n - 3,
        0,
    ));
    steps.push(make(
        2,
        Mechanism::M2,
        false,
        (n - 4..n).collect(),
        n - 4,
        0,
    ));
    for s in 3..=n.saturating_sub(3) {
        // The bump moves from links b..b+2 to b−1..b+1, b = N − s. The
        // base is the longer of the two flat stretches: the head side
        // (links 1..b−2, the tail side sliding as the flat group), or, when
        // the tail side is longer, the tail (links b+3..N), the head side
        // sliding: the mirrored M3, its twin reversed in time with the
        // joints in reverse order, like the mirrored M2 and M1.
        let b = n - s;
        let (head, tail) = (b - 2, n - b - 2);
        if tail > head {
            steps.push(make(
                s,
                Mechanism::M3,
                true,
                (b - 2..=b + 2).rev().collect(),
                tail,
                head,
            ));
        } else {
            steps.push(make(
                s,
                Mechanism::M3,
                false,
                (b - 2..=b + 2).collect(),
                head,
                tail,
            ));
        }
    }
    steps.push(make(n - 2, Mechanism::M2, true, vec![4, 3, 2, 1], n - 4, 0));
    steps.push(make(n - 1, Mechanism::M1, true, vec![3, 2, 1], n - 3, 0));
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
        let s = gait_steps(6, a);
        let mech: Vec<_> = s.iter().map(|p| (p.mechanism, p.mirrored)).collect();
        use Mechanism::*;
        assert_eq!(
            mech,
            vec![
                (M1, false),
                (M2, false),
                (M3, false),
                (M2, true),
                (M1, true)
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
        let s = gait_steps(9, 0.5);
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
    fn every_n_link_gait_is_continuous_and_returns_flat() {
        for n in 5..=9 {
            let s = gait_steps(n, 0.5);
            assert_eq!(s.len(), n - 1);
            let mut g = vec![0.0; n - 1];
            for plan in &s {
                for (local, &j) in plan.global_joints.iter().enumerate() {
                    assert_eq!(plan.start_rad[local], g[j - 1], "N {n} step {}", plan.step);
                }
                assert_eq!(
                    plan.base_links + plan.mechanism.rigid_links() + plan.flat_links,
                    n,
                    "N {n} step {}",
                    plan.step
                );
                g = apply_step(&g, plan);
            }
            assert!(g.iter().all(|&v| v == 0.0), "N {n}: {g:?}");
        }
    }
}
