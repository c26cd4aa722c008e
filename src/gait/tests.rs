//! Tests of the gait model across its files: second methods for the
//! dynamics, closed-chain residuals, symmetry, static hand calculations,
//! gradients against finite differences, the optimiser and the reference
//! case's expected behaviour.
// Index loops: the finite-difference checks index parameters and
// outputs together.
#![allow(clippy::needless_range_loop)]

use super::closed_chain::{sliding_sign, ClosedChain};
use super::kinematics::kinematics;
use super::newton_euler::open_chain_torques;
use super::*;

/// A small deterministic generator (no global state, reproducible).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn reference_link() -> LinkParams {
    GaitParams::reference().link
}

/// The optimiser as the reference model has it: no stability constraints.
fn reference_model_opts() -> OptimiseOptions {
    OptimiseOptions {
        base_stability: false,
        ..OptimiseOptions::default()
    }
}

// ---------------------------------------------------------------------------
// Open chain against an independent Lagrangian.

/// Centroid Jacobian column j of link i (0-based) for relative angles q:
/// ∂c_i/∂q_j = Σ_{k=j..=i} ∂c_i/∂φ_k with ∂c_i/∂φ_k = r_k (−sin φ_k, cos φ_k),
/// r_k = l for k < i, l/2 for k = i.
fn centroid_jacobian(l: f64, q: &[f64]) -> Vec<Vec<[f64; 2]>> {
    let n = q.len();
    let phi: Vec<f64> = q
        .iter()
        .scan(0.0, |s, v| {
            *s += v;
            Some(*s)
        })
        .collect();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let mut col = [0.0, 0.0];
                    for k in j..=i {
                        let r = if k < i { l } else { l / 2.0 };
                        col[0] -= r * phi[k].sin();
                        col[1] += r * phi[k].cos();
                    }
                    col
                })
                .collect()
        })
        .collect()
}

/// Mass matrix M(q) = Σ m J_ciᵀ J_ci + I J_φiᵀ J_φi (J_φi[j] = 1 for j ≤ i).
fn mass_matrix(link: &LinkParams, q: &[f64]) -> Vec<Vec<f64>> {
    let n = q.len();
    let jac = centroid_jacobian(link.length_m, q);
    let mut m = vec![vec![0.0; n]; n];
    for i in 0..n {
        for a in 0..n {
            for b in 0..n {
                let jv = jac[i][a][0] * jac[i][b][0] + jac[i][a][1] * jac[i][b][1];
                let jw = if a <= i && b <= i { 1.0 } else { 0.0 };
                m[a][b] += link.mass_kg * jv + link.izz_kg_m2 * jw;
            }
        }
    }
    m
}

/// τ = M q̈ + Ṁ q̇ − ½ q̇ᵀ (∂M/∂q) q̇ + ∂V/∂q, with ∂M/∂q by central
/// differences (h = 1e-6) and ∂V/∂q_k = m g Σ_i J_ci,y[k].
fn lagrangian_torques(link: &LinkParams, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = q.len();
    let h = 1e-6;
    let dm: Vec<Vec<Vec<f64>>> = (0..n)
        .map(|k| {
            let mut qp = q.to_vec();
            qp[k] += h;
            let mut qm = q.to_vec();
            qm[k] -= h;
            let (mp, mm) = (mass_matrix(link, &qp), mass_matrix(link, &qm));
            (0..n)
                .map(|a| (0..n).map(|b| (mp[a][b] - mm[a][b]) / (2.0 * h)).collect())
                .collect()
        })
        .collect();
    let m = mass_matrix(link, q);
    let jac = centroid_jacobian(link.length_m, q);
    (0..n)
        .map(|a| {
            let inertial: f64 = (0..n).map(|b| m[a][b] * qdd[b]).sum();
            let mdot: f64 = (0..n)
                .map(|b| (0..n).map(|k| dm[k][a][b] * qd[k]).sum::<f64>() * qd[b])
                .sum();
            let quad: f64 = (0..n)
                .map(|b| (0..n).map(|c| qd[b] * dm[a][b][c] * qd[c]).sum::<f64>())
                .sum();
            let grav: f64 = (0..n)
                .map(|i| link.mass_kg * GRAVITY_M_S2 * jac[i][a][1])
                .sum();
            inertial + mdot - 0.5 * quad + grav
        })
        .collect()
}

#[test]
fn open_chain_matches_an_independent_lagrangian_on_random_states() {
    let link = LinkParams {
        mass_kg: 0.2,
        length_m: 0.3,
        izz_kg_m2: 0.003,
        com_from_rear_m: 0.15,
    };
    let mut rng = Rng(3);
    for _ in 0..100 {
        let q: Vec<f64> = (0..3).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let qd: Vec<f64> = (0..3).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let qdd: Vec<f64> = (0..3).map(|_| rng.uniform(-10.0, 10.0)).collect();
        let cum = |v: &[f64]| -> Vec<f64> {
            v.iter()
                .scan(0.0, |s, x| {
                    *s += x;
                    Some(*s)
                })
                .collect()
        };
        let tau = open_chain_torques(&link, &cum(&q), &cum(&qd), &cum(&qdd));
        let lag = lagrangian_torques(&link, &q, &qd, &qdd);
        for j in 0..3 {
            assert!(
                (tau[j] - lag[j]).abs() < 1e-7 * (1.0 + lag[j].abs()),
                "joint {j}: NE {} vs Lagrange {}",
                tau[j],
                lag[j]
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Closed chains.

/// The spec's Newton and Euler equations, written out again from the spec
/// text, evaluated at a solution; returns every residual.
fn spec_residuals(
    chain: &ClosedChain,
    kin: &kinematics::Kin<f64>,
    x: &[f64],
    sign: f64,
) -> Vec<f64> {
    let l = chain.link.length_m;
    let (m, inertia, g) = (chain.link.mass_kg, chain.link.izz_kg_m2, GRAVITY_M_S2);
    let k = kin.links;
    let d = chain.mechanism.driven_joints();
    let f = |i: usize| [x[2 * (i - 1)], x[2 * (i - 1) + 1]];
    let tau = |j: usize| {
        if (1..=d).contains(&j) {
            x[chain.torque_index(j)]
        } else {
            0.0
        }
    };
    let fr = x[chain.normal_index()];
    let ffr = -chain.mu * fr * sign;
    let m3 = chain.mechanism == Mechanism::M3;
    let mut r = Vec::new();
    for i in 1..=k {
        let (s, c) = (kin.phi[i - 1].sin(), kin.phi[i - 1].cos());
        let a = kin.centroid_acc[i - 1];
        let ai = kin.alpha[i - 1];
        if i < k || m3 {
            // F_(i−1)i − F_i(i+1) = m (a_ci + g ŷ); Euler about the centroid.
            let (fi, fo) = (f(i), f(i + 1));
            r.push(fi[0] - fo[0] - m * a[0]);
            r.push(fi[1] - fo[1] - m * (a[1] + g));
            r.push(
                tau(i) - tau(i + 1) + l / 2.0 * s * (fi[0] + fo[0])
                    - l / 2.0 * c * (fi[1] + fo[1])
                    - inertia * ai,
            );
        } else {
            // Last link with the tip on the ground.
            let fi = f(i);
            r.push(fi[0] + ffr - m * a[0]);
            r.push(fi[1] + fr - m * (a[1] + g));
            r.push(
                tau(i) + l / 2.0 * s * fi[0] - l / 2.0 * c * fi[1] + l / 2.0 * c * fr
                    - l / 2.0 * s * ffr
                    - inertia * ai,
            );
        }
    }
    if m3 {
        let f5 = f(5);
        let a5 = kin.joint_acc[k];
        r.push(f5[0] + ffr - chain.flat_mass_kg * a5[0]);
        r.push(f5[1] + fr - chain.flat_mass_kg * (a5[1] + g));
    }
    r
}

#[test]
fn closed_chain_solutions_satisfy_every_newton_and_euler_equation() {
    let mut rng = Rng(17);
    let link = reference_link();
    for mechanism in [Mechanism::M1, Mechanism::M2, Mechanism::M3] {
        let chain = ClosedChain {
            mechanism,
            link,
            flat_mass_kg: 2.0 * link.mass_kg,
            mu: 0.4,
        };
        let mut tested = 0;
        while tested < 200 {
            let d = mechanism.driven_joints();
            let th: Vec<f64> = (0..d).map(|_| rng.uniform(-0.8, 0.8)).collect();
            let thd: Vec<f64> = (0..d).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let thdd: Vec<f64> = (0..d).map(|_| rng.uniform(-20.0, 20.0)).collect();
            let Ok(kin) = kinematics::<f64>(mechanism, link.length_m, &th, &thd, &thdd) else {
                continue;
            };
            // Feasible states only: every joint above the ground.
            if (1..kin.links).any(|i| kin.joint_pos[i][1] < 0.0) {
                continue;
            }
            let sign = sliding_sign(chain.slide_velocity(&kin));
            let (_, x) = chain.solve(&kin, sign).expect("regular system");
            let r = spec_residuals(&chain, &kin, &x[..chain.size()], sign);
            assert_eq!(r.len(), chain.size());
            for (e, v) in r.iter().enumerate() {
                assert!(v.abs() < 1e-9, "{mechanism:?} equation {e}: residual {v}");
            }
            tested += 1;
        }
    }
}

#[test]
fn static_closed_chains_give_the_hand_calculated_torques() {
    let link = reference_link();
    let mgl = link.mass_kg * GRAVITY_M_S2 * link.length_m;
    let mg = link.mass_kg * GRAVITY_M_S2;
    let solve = |mechanism: Mechanism, th: &[f64]| {
        let chain = ClosedChain {
            mechanism,
            link,
            flat_mass_kg: link.mass_kg,
            mu: 0.4,
        };
        let z = vec![0.0; th.len()];
        let kin = kinematics::<f64>(mechanism, link.length_m, th, &z, &z).unwrap();
        let sign = sliding_sign(chain.slide_velocity(&kin));
        assert_eq!(sign, 0.0, "at rest friction is off");
        let (_, x) = chain.solve(&kin, sign).unwrap();
        let taus: Vec<f64> = (1..=mechanism.driven_joints())
            .map(|j| x[chain.torque_index(j)])
            .collect();
        (taus, x[chain.normal_index()])
    };
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    // M1 flat: the tip carries half of link 3, F_R = mg/2;
    // τ2 = mg(l/2 + 3l/2) − F_R 2l = mgl, τ1 = mg(l/2 + 3l/2 + 5l/2) − F_R 3l = 3 mgl.
    let (t, fr) = solve(Mechanism::M1, &[0.0, 0.0]);
    assert!(
        close(fr, mg / 2.0) && close(t[0], 3.0 * mgl) && close(t[1], mgl),
        "{t:?} {fr}"
    );
    // M1 at the end of step 1, φ = (α, 0, −α): F_R = mg/2, τ2 = mgl, τ1 = mgl (1 + 2 cos α).
    let a = 45f64.to_radians();
    let (t, fr) = solve(Mechanism::M1, &[a, -a]);
    assert!(
        close(fr, mg / 2.0) && close(t[0], mgl * (1.0 + 2.0 * a.cos())) && close(t[1], mgl),
        "{t:?} {fr}"
    );
    // M2 flat: τ3 = mgl, τ2 = mg(l/2 + 3l/2 + 5l/2) − F_R 3l = 3 mgl, τ1 = 8 mgl − F_R 4l = 6 mgl.
    let (t, fr) = solve(Mechanism::M2, &[0.0; 3]);
    assert!(
        close(fr, mg / 2.0) && close(t[0], 6.0 * mgl) && close(t[1], 3.0 * mgl) && close(t[2], mgl),
        "{t:?} {fr}"
    );
    // M3 flat: the flat group carries its own weight plus half of link 4.
    let (t, fr) = solve(Mechanism::M3, &[0.0; 3]);
    assert!(
        close(fr, mg + mg / 2.0)
            && close(t[0], 6.0 * mgl)
            && close(t[1], 3.0 * mgl)
            && close(t[2], mgl),
        "{t:?} {fr}"
    );
}

#[test]
fn static_tent_chains_give_the_hand_calculated_torques() {
    // Moments about each driven joint of the weights outward of it against
    // F_R at the tip (friction off at rest), uniform links.
    let link = reference_link();
    let (mg, mgl) = (
        link.mass_kg * GRAVITY_M_S2,
        link.mass_kg * GRAVITY_M_S2 * link.length_m,
    );
    let solve = |mechanism: Mechanism, th: &[f64]| {
        let chain = ClosedChain {
            mechanism,
            link,
            flat_mass_kg: link.mass_kg,
            mu: 0.4,
        };
        let z = vec![0.0; th.len()];
        let kin = kinematics::<f64>(mechanism, link.length_m, th, &z, &z).unwrap();
        let (_, x) = chain.solve(&kin, 0.0).unwrap();
        let taus: Vec<f64> = (1..=mechanism.driven_joints())
            .map(|j| x[chain.torque_index(j)])
            .collect();
        (taus, x[chain.normal_index()])
    };
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    // T1 flat: F_R = mg/2, τ1 = mg (l/2 + 3l/2) − F_R 2l = mgl.
    let (t, fr) = solve(Mechanism::T1, &[0.0]);
    assert!(close(fr, mg / 2.0) && close(t[0], mgl), "{t:?} {fr}");
    // T1 as the tent, φ = (α, −α): link 2 about the peak gives F_R = mg/2;
    // τ1 = mg (l/2 + 3l/2) cos α − F_R 2 l cos α = mgl cos α.
    let a = 40f64.to_radians();
    let (t, fr) = solve(Mechanism::T1, &[a]);
    assert!(
        close(fr, mg / 2.0) && close(t[0], mgl * a.cos()),
        "{t:?} {fr}"
    );
    // T2 flat (the flat M1): τ2 = mgl, τ1 = 3 mgl.
    let (t, fr) = solve(Mechanism::T2, &[0.0; 2]);
    assert!(
        close(fr, mg / 2.0) && close(t[0], 3.0 * mgl) && close(t[1], mgl),
        "{t:?} {fr}"
    );
    // T2 at its start, the tent on links 2, 3 (φ = 0, α, −α): F_R = mg/2,
    // τ2 = mgl cos α (T1's), τ1 = mg (l/2 + l + l + 2 l cos α)
    // − F_R (l + 2 l cos α) = 2 mgl + mgl cos α.
    let (t, fr) = solve(Mechanism::T2, &[0.0, a]);
    assert!(
        close(fr, mg / 2.0) && close(t[0], mgl * (2.0 + a.cos())) && close(t[1], mgl * a.cos()),
        "{t:?} {fr}"
    );
    // T3 flat: the flat group carries its own weight plus half of link 3;
    // the torques are T2's.
    let (t, fr) = solve(Mechanism::T3, &[0.0; 2]);
    assert!(
        close(fr, mg + mg / 2.0) && close(t[0], 3.0 * mgl) && close(t[1], mgl),
        "{t:?} {fr}"
    );
}

fn reversed_rows(rows: &[[f64; 7]]) -> Vec<[f64; 7]> {
    rows.iter()
        .map(|r| {
            let mut v = *r;
            v.reverse();
            v
        })
        .collect()
}

/// Step `mirrored` run on the reversed rows of step `twin`: the largest
/// difference between its torques and the twin's reversed in time, and the
/// largest twin torque.
fn mirror_difference(
    mut params: GaitParams,
    mu: f64,
    (twin, mirrored): (usize, usize),
    seed: u64,
) -> (f64, f64) {
    params.mu = mu;
    // Controls just inside the joint range.
    let inside = params.joint_range_rad - 0.005;
    let steps = gait_steps(6, params.gait_angle_rad, params.bump);
    let a = StepModel::new(steps[twin - 1].clone(), params);
    let b = StepModel::new(steps[mirrored - 1].clone(), params);
    let mut rng = Rng(seed);
    let p: Vec<f64> = a
        .straight_line()
        .iter()
        .map(|v| (v + rng.uniform(-0.1, 0.1)).clamp(-inside, inside))
        .collect();
    let rows = a.control_rows(&p);
    let ra = a.evaluate(&p);
    let rb = b.evaluate(&StepModel::params_from_rows(&reversed_rows(&rows)));
    assert_eq!(rb.controls_rad, reversed_rows(&rows));
    let m = params.samples;
    let mut diff = 0.0f64;
    let mut peak = 0.0f64;
    for j in 0..ra.torque_nm.len() {
        for s in 0..m {
            diff = diff.max((ra.torque_nm[j][s] - rb.torque_nm[j][m - 1 - s]).abs());
            peak = peak.max(ra.torque_nm[j][s].abs());
        }
    }
    (diff, peak)
}

#[test]
fn without_friction_mirrored_steps_are_their_twins_reversed_in_time() {
    // Six links: the reference bump's steps 1/5 and 2/4; the tent's 1/6,
    // 2/5 and 3/4 (both middle steps stand on two links with one sliding).
    let cases = [
        (GaitParams::reference(), [(1, 5), (2, 4)].as_slice()),
        (tent_reference(), [(1, 6), (2, 5), (3, 4)].as_slice()),
    ];
    for (params, pairs) in cases {
        for &(twin, mirrored) in pairs {
            check_mirror_pair(params, (twin, mirrored));
        }
    }
}

/// Asserts that the mirrored step `pair.1` is its twin `pair.0` reversed
/// in time without friction, and not with it.
fn check_mirror_pair(params: GaitParams, (twin, mirrored): (usize, usize)) {
    for seed in 1..4 {
        let (diff, peak) = mirror_difference(params, 0.0, (twin, mirrored), seed);
        assert!(
            diff < 1e-12 * peak.max(1.0),
            "{:?} steps {twin}/{mirrored}: {diff} (peak {peak})",
            params.bump
        );
        // Friction breaks the symmetry.
        let (diff, peak) = mirror_difference(params, 0.4, (twin, mirrored), seed);
        assert!(
            diff > 1e-3 * peak,
            "{:?} steps {twin}/{mirrored} with μ = 0.4: only {diff} apart (peak {peak})",
            params.bump
        );
    }
}

// ---------------------------------------------------------------------------
// Gradients.

/// Random defined points near the straight line whose friction signs do not
/// change within ±h in any coordinate (so central differences are valid).
fn random_points(model: &StepModel, rng: &mut Rng, count: usize, h: f64) -> Vec<Vec<f64>> {
    let (lo, hi) = model.bounds();
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < count && tries < 1000 {
        tries += 1;
        let p: Vec<f64> = model
            .straight_line()
            .iter()
            .zip(lo.iter().zip(&hi))
            .map(|(v, (l, u))| (v + rng.uniform(-0.15, 0.15)).clamp(*l, *u))
            .collect();
        let Ok(fw) = model.forward(&p) else { continue };
        if !model.evaluate(&p).feasible_ignoring_stability() {
            continue;
        }
        let stable = (0..p.len()).all(|q| {
            [h, -h].iter().all(|dh| {
                let mut x = p.clone();
                x[q] += dh;
                model
                    .forward(&x)
                    .map(|f| model.friction != Friction::Coulomb || f.sign == fw.sign)
                    .unwrap_or(false)
            })
        });
        if stable {
            out.push(p);
        }
    }
    assert_eq!(
        out.len(),
        count,
        "step {} {:?}: too few random feasible points",
        model.plan.step,
        model.plan.mechanism
    );
    out
}

fn relative_error(g: &[f64], fd: &[f64]) -> f64 {
    let scale = g.iter().chain(fd).fold(0.0f64, |m, v| m.max(v.abs()));
    g.iter()
        .zip(fd)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

/// Every (bump, link count) from the bump's fewest links to `most`.
fn bumps_and_link_counts(most: usize) -> Vec<(Bump, usize)> {
    [Bump::Reference, Bump::Tent]
        .into_iter()
        .flat_map(|b| (b.min_links()..=most).map(move |n| (b, n)))
        .collect()
}

/// The reference parameters with the two-link tent, its joint range the
/// tent's peak joint angle 2α (as the reference's is its α).
fn tent_reference() -> GaitParams {
    let r = GaitParams::reference();
    GaitParams {
        bump: Bump::Tent,
        joint_range_rad: Bump::Tent.peak_joint_rad(r.gait_angle_rad),
        ..r
    }
}

fn all_models(params: GaitParams) -> Vec<StepModel> {
    let mut models = Vec::new();
    for plan in gait_steps(params.link_count, params.gait_angle_rad, params.bump) {
        if plan.step == 1 {
            models.push(StepModel::new(
                plan.with_mechanism(plan.mechanism.open_variant()),
                params,
            ));
        }
        models.push(StepModel::new(plan, params));
    }
    models
}

#[test]
fn effort_gradient_matches_central_differences_for_every_step_and_n() {
    let mut rng = Rng(99);
    let h = 1e-6;
    for (bump, n) in bumps_and_link_counts(8) {
        let mut params = GaitParams::reference();
        params.link_count = n;
        params.bump = bump;
        // 15° beyond the bump's peak joint angle.
        params.joint_range_rad = bump.peak_joint_rad(params.gait_angle_rad) + 15f64.to_radians();
        for model in all_models(params) {
            for p in random_points(&model, &mut rng, 3, h) {
                let (_, g) = model.effort_and_gradient(&p).unwrap();
                let fd = effort_central_differences(&model, &p, h);
                let e = relative_error(&g, &fd);
                assert!(
                    e < 1e-6,
                    "{bump:?} N {n} step {} {:?}: relative error {e:e}",
                    model.plan.step,
                    model.plan.mechanism
                );
            }
        }
    }
}

#[test]
fn constraint_gradients_match_central_differences() {
    // Σ w_i c_i with random weights covers the kinematic constraints and the
    // normal force (through the adjoint solve).
    let mut rng = Rng(5);
    let h = 1e-6;
    let models = [GaitParams::reference(), tent_reference()].map(all_models);
    for model in models.concat() {
        for p in random_points(&model, &mut rng, 2, h) {
            let fw = model.forward(&p).unwrap();
            // The stability margins are among the weighted constraints.
            assert!(fw.constraints.iter().any(|c| c.kind.is_stability()));
            let w: Vec<f64> = fw
                .constraints
                .iter()
                .map(|_| rng.uniform(-1.0, 1.0))
                .collect();
            let g = model.gradient(&fw, 0.0, &w);
            let weighted = |x: &[f64]| -> f64 {
                model
                    .forward(x)
                    .unwrap()
                    .constraints
                    .iter()
                    .zip(&w)
                    .map(|(c, w)| c.value * w)
                    .sum()
            };
            let fd: Vec<f64> = (0..p.len())
                .map(|q| {
                    let (mut a, mut b) = (p.clone(), p.clone());
                    a[q] += h;
                    b[q] -= h;
                    (weighted(&a) - weighted(&b)) / (2.0 * h)
                })
                .collect();
            let e = relative_error(&g, &fd);
            assert!(
                e < 1e-6,
                "step {} {:?}: relative error {e:e}",
                model.plan.step,
                model.plan.mechanism
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Optimiser and the reference case.

#[test]
fn optimiser_lowers_every_reference_step_from_a_feasible_straight_start() {
    // The reference model's constraints (no stability): the issue-3 behaviour.
    let with_and_without_homotopy = [
        reference_model_opts(),
        OptimiseOptions {
            friction_homotopy: false,
            ..reference_model_opts()
        },
    ];
    for (model, opts) in all_models(GaitParams::reference())
        .into_iter()
        .flat_map(|m| with_and_without_homotopy.map(|o| (m.with_stability(false), o)))
    {
        let o = optimise_step(&model, &opts);
        // The open step 1's straight line drags its tip along the floor
        // (φ3 = −φ1 throughout): a joint parked on the floor, which the
        // floor-clearance ramp rules out, so its start is searched.
        let expected = if model.plan.mechanism == Mechanism::M1Open {
            StartKind::Searched
        } else {
            StartKind::StraightLine
        };
        assert_eq!(o.start, expected, "step {}", model.plan.step);
        assert!(
            o.result.feasible_ignoring_stability(),
            "step {} {:?}: {:?}",
            model.plan.step,
            model.plan.mechanism,
            o.result.violations
        );
        let (start, end) = (o.effort_start_n2m2s.unwrap(), o.effort_end_n2m2s.unwrap());
        assert!(
            end < 0.97 * start,
            "step {} {:?}: {start} -> {end}",
            model.plan.step,
            model.plan.mechanism
        );
        // The reported result is the optimised controls, evaluated afresh.
        assert_eq!(model.evaluate(&o.params).effort_n2m2s, o.effort_end_n2m2s);
    }
}

#[test]
fn optimiser_searches_a_feasible_start_from_an_infeasible_guess() {
    let params = GaitParams::reference();
    let model = StepModel::new(
        gait_steps(6, params.gait_angle_rad, params.bump)[0].clone(),
        params,
    )
    .with_stability(false);
    // Joint 1 dips below the level: joint 2 underground at mid-step.
    let guess = vec![-0.2, -0.2, -0.1, 0.2, 0.2, 0.0];
    let r = model.evaluate(&guess);
    assert!(
        r.effort_n2m2s.is_some()
            && r.violations
                .iter()
                .any(|v| v.constraint == ConstraintKind::GroundClearance)
    );
    let o = optimise_step_from(&model, &guess, &reference_model_opts());
    assert_eq!(o.start, StartKind::Searched);
    assert!(
        o.result.feasible_ignoring_stability(),
        "{:?}",
        o.result.violations
    );
    assert!(o.effort_end_n2m2s.unwrap() <= o.effort_start_n2m2s.unwrap());
    // From a guess where the dynamics are undefined (link 3 cannot reach
    // the ground) the search first pulls the controls back.
    let undefined = vec![-0.4, -0.4, -0.4, -0.6, -0.7, -0.75];
    assert!(model.effort(&undefined).is_none());
    let o = optimise_step_from(&model, &undefined, &reference_model_opts());
    assert_eq!(o.start, StartKind::Searched);
    assert!(
        o.result.feasible_ignoring_stability(),
        "{:?}",
        o.result.violations
    );
}

fn total_optimum(params: &GaitParams) -> f64 {
    let g = optimise_gait(params, &[], Step1Choice::Best, &reference_model_opts()).unwrap();
    assert!(
        g.steps
            .iter()
            .all(|s| s.result.feasible_ignoring_stability()),
        "every step feasible"
    );
    g.total_effort_n2m2s.unwrap()
}

#[test]
fn reference_closed_step_one_is_far_cheaper_than_open() {
    let params = GaitParams::reference();
    let g = optimise_gait(
        &params,
        &[1],
        Step1Choice::Best,
        &OptimiseOptions::default(),
    )
    .unwrap();
    let alt = &g.steps[0].alternatives;
    let closed = alt
        .iter()
        .find(|a| a.0 == Mechanism::M1)
        .unwrap()
        .1
        .unwrap();
    let open = alt
        .iter()
        .find(|a| a.0 == Mechanism::M1Open)
        .unwrap()
        .1
        .unwrap();
    assert!(closed < 0.5 * open, "closed {closed} vs open {open}");
    assert_eq!(g.steps[0].result.mechanism, Mechanism::M1);
}

#[test]
fn reference_wider_joint_range_lowers_the_optimum_markedly() {
    let narrow = GaitParams::reference();
    let wide = GaitParams {
        joint_range_rad: 60f64.to_radians(),
        ..narrow
    };
    let (e45, e60) = (total_optimum(&narrow), total_optimum(&wide));
    assert!(e60 < 0.9 * e45, "45°: {e45}, 60°: {e60}");
}

/// Finding (reported to the lead): with the spec's Δt = t_s / (M − 1) the
/// effort is ≈ ½ τ² t_s; at t_s = 1 s the torques are almost all gravity, so
/// halving the step time raises the torques (peak and mean square, i.e.
/// effort per second) but lowers the effort of a cycle. Only below about
/// 0.25 s do inertial torques (∝ 1/t_s²) dominate and the cycle effort rise.
#[test]
fn reference_halving_the_step_time_raises_effort_rate_and_peak_torque() {
    let run = |t_s: f64| {
        let p = GaitParams {
            step_time_s: t_s,
            ..GaitParams::reference()
        };
        let g = optimise_gait(&p, &[], Step1Choice::Best, &reference_model_opts()).unwrap();
        assert!(
            g.steps
                .iter()
                .all(|s| s.result.feasible_ignoring_stability()),
            "t_s {t_s}"
        );
        let peak = g
            .steps
            .iter()
            .flat_map(|s| s.result.peak_torque_nm())
            .fold(0.0f64, f64::max);
        (
            g.total_effort_n2m2s.unwrap(),
            g.total_effort_n2m2s.unwrap() / g.cycle_time_s,
            peak,
        )
    };
    let (e1, rate1, peak1) = run(1.0);
    let (e05, rate05, peak05) = run(0.5);
    assert!(
        rate05 > 1.05 * rate1,
        "effort per second: {rate1} at 1 s, {rate05} at 0.5 s"
    );
    assert!(
        peak05 > 1.1 * peak1,
        "peak torque: {peak1} at 1 s, {peak05} at 0.5 s"
    );
    assert!(
        e05 < e1,
        "gravity-dominated: cycle effort {e1} at 1 s, {e05} at 0.5 s"
    );
}

#[test]
fn n_link_gaits_optimise_to_feasible_results() {
    for n in [5, 7, 8] {
        let params = GaitParams {
            link_count: n,
            ..GaitParams::reference()
        };
        let g = optimise_gait(&params, &[], Step1Choice::Best, &reference_model_opts()).unwrap();
        assert_eq!(g.steps.len(), n - 1);
        assert!(
            g.steps
                .iter()
                .all(|s| s.result.feasible_ignoring_stability()),
            "N {n}"
        );
        for s in &g.steps {
            let o = s.optimisation.as_ref().unwrap();
            assert!(
                o.effort_end_n2m2s.unwrap() <= o.effort_start_n2m2s.unwrap(),
                "N {n} step {}",
                s.result.step
            );
        }
    }
}

#[test]
fn advance_and_speed_follow_the_spec() {
    // Spec check: l = 0.089 m, α = 40°, 3 s cycle: about 4.14 cm per cycle
    // (2 l (1 − cos α) = 4.164 cm; the spec's figure is rounded).
    let p = GaitParams {
        link: LinkParams::thin_rod(0.01, 0.089),
        gait_angle_rad: 40f64.to_radians(),
        link_count: 4 + 1,
        step_time_s: 0.75,
        ..GaitParams::reference()
    };
    assert!((p.advance_m() - 0.0414).abs() < 3e-4, "{}", p.advance_m());
    assert!((p.cycle_time_s() - 3.0).abs() < 1e-12);
    assert!((p.speed_m_s() - p.advance_m() / 3.0).abs() < 1e-15);
}

#[test]
fn bad_parameters_are_rejected_with_the_field_named() {
    let r = GaitParams::reference();
    let cases = [
        (
            GaitParams {
                link: LinkParams {
                    mass_kg: -0.1,
                    ..r.link
                },
                ..r
            },
            "link-mass",
        ),
        (
            GaitParams {
                gait_angle_rad: 0.0,
                ..r
            },
            "gait-angle",
        ),
        (
            GaitParams {
                gait_angle_rad: 95f64.to_radians(),
                ..r
            },
            "gait-angle",
        ),
        (
            GaitParams {
                joint_range_rad: 30f64.to_radians(),
                ..r
            },
            "joint-range",
        ),
        (GaitParams { link_count: 4, ..r }, "links"),
        (GaitParams { samples: 2, ..r }, "samples"),
        (GaitParams { mu: f64::NAN, ..r }, "mu"),
        // The tent: from 4 links, and a range for its 2α peak joint.
        (
            GaitParams {
                link_count: 3,
                ..tent_reference()
            },
            "links",
        ),
        (
            GaitParams {
                bump: Bump::Tent,
                ..r
            },
            "joint-range",
        ),
    ];
    for (p, field) in cases {
        let e = p.validate().unwrap_err().to_string();
        assert!(e.starts_with(field), "{e}");
    }
    assert!(r.validate().is_ok());
    let four_link_tent = GaitParams {
        link_count: 4,
        ..tent_reference()
    };
    assert!(four_link_tent.validate().is_ok());
}

#[test]
fn smoothed_friction_gradient_matches_central_differences() {
    // The optimiser's homotopy stages differentiate through tanh(v/ε).
    let mut rng = Rng(123);
    let h = 1e-6;
    let models = [GaitParams::reference(), tent_reference()].map(all_models);
    for model in models.concat() {
        let model = model.with_friction(Friction::Smoothed(1e-2));
        for p in random_points(&model, &mut rng, 2, h) {
            let (_, g) = model.effort_and_gradient(&p).unwrap();
            let fd = effort_central_differences(&model, &p, h);
            let e = relative_error(&g, &fd);
            assert!(
                e < 1e-6,
                "step {} {:?}: relative error {e:e}",
                model.plan.step,
                model.plan.mechanism
            );
        }
    }
}

/// Central differences of a step's effort in every free control, step `h`.
fn effort_central_differences(model: &StepModel, p: &[f64], h: f64) -> Vec<f64> {
    (0..p.len())
        .map(|q| {
            let (mut a, mut b) = (p.to_vec(), p.to_vec());
            a[q] += h;
            b[q] -= h;
            (model.effort(&a).unwrap() - model.effort(&b).unwrap()) / (2.0 * h)
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Base and contact stability (issue 7).

/// A step that holds `rest` (local joint angles) for its whole duration,
/// on a base of `base_links`, evaluated: every sample is the static pose.
fn at_rest(
    mechanism: Mechanism,
    rest: &[f64],
    base_links: usize,
    mirrored: bool,
    link: LinkParams,
) -> StepResult {
    straight_step(mechanism, (rest, rest), base_links, mirrored, link)
}

/// A step from `ends.0` to `ends.1` (local joint angles) along the
/// straight-line controls, on a base of `base_links`, evaluated.
fn straight_step(
    mechanism: Mechanism,
    ends: (&[f64], &[f64]),
    base_links: usize,
    mirrored: bool,
    link: LinkParams,
) -> StepResult {
    let params = GaitParams {
        link,
        ..GaitParams::reference()
    };
    let plan = StepPlan {
        step: 1,
        mechanism,
        mirrored,
        global_joints: (1..=mechanism.joints()).collect(),
        start_rad: ends.0.to_vec(),
        end_rad: ends.1.to_vec(),
        base_links,
        flat_links: 0,
    };
    let model = StepModel::new(plan, params);
    let p = model.straight_line();
    model.evaluate(&p)
}

#[test]
fn stability_margins_match_hand_statics_of_a_tent_at_rest() {
    // The tent at the end of its lift, φ = (α, −α), at rest: F_R = mg/2,
    // F_01 = (0, 3mg/2), τ_1 = mgl cos α (the static test above). A base
    // of n uniform links holds W c = n² mgl / 2 about the base joint, and
    // W (L − c) + L F_y = n² mgl / 2 + 3 n mgl / 2 about its far end; it
    // slides at μ (n mg + 3 mg / 2).
    let link = reference_link();
    let (mg, mgl) = (
        link.mass_kg * GRAVITY_M_S2,
        link.mass_kg * GRAVITY_M_S2 * link.length_m,
    );
    let a = 45f64.to_radians();
    let tau1 = mgl * a.cos();
    let close = |x: f64, y: f64| (x - y).abs() < 1e-12;
    for n in 1..=2 {
        let r = at_rest(Mechanism::T1, &[a, -2.0 * a], n, false, link);
        let m = r.stability.as_ref().unwrap();
        let nf = n as f64;
        for k in 0..r.time_s.len() {
            let near = tau1 + nf * nf * mgl / 2.0 + 1.5 * nf * mgl;
            assert!(
                close(m.tip_far_end_nm[k], nf * nf * mgl / 2.0 - tau1),
                "n {n}"
            );
            assert!(close(m.tip_near_end_nm[k], near), "n {n}");
            assert!(close(m.slide_n[k], 0.4 * (nf * mg + 1.5 * mg)), "n {n}");
            assert!(close(r.normal_force_n[k], mg / 2.0), "n {n}");
        }
        // One link tips (0.5 mgl against 0.71 mgl), two hold (2 mgl, also
        // with the 10 % reserve).
        let tips = r
            .violations
            .iter()
            .any(|v| v.constraint == ConstraintKind::BaseTipFarEnd);
        assert_eq!(tips, n < 2, "n {n}: {:?}", r.violations);
    }
}

#[test]
fn sliding_tent_margins_match_quasi_static_hand_statics() {
    // The tent lifted by a hair (δ = 1e-9 rad over 1 s: accelerations and
    // the pose change are negligible) is quasi-static but sliding, so the
    // tip's friction is on: F_fr = s μ F_R with s = +1 while the tip moves
    // toward the base (rising tent), −1 away. Link 2 about the peak:
    // F_R l (cos α + s μ sin α) = mg (l/2) cos α, so
    // F_R = mg cos α / (2 (cos α + s μ sin α)); the whole tent:
    // F_01 = (−F_fr, 2 mg − F_R), τ_1 = 2 mgl cos α − 2 l cos α F_R; the
    // base of n links slides at μ (n mg + F_01,y) against |F_fr|.
    let link = reference_link();
    let (mg, l, mu) = (link.mass_kg * GRAVITY_M_S2, link.length_m, 0.4);
    let a = 45f64.to_radians();
    let (c, sn) = (a.cos(), a.sin());
    for (delta, s) in [(1e-9, 1.0), (-1e-9, -1.0)] {
        let end = [a + delta, -2.0 * (a + delta)];
        for n in 1..=2 {
            let r = straight_step(Mechanism::T1, (&[a, -2.0 * a], &end), n, false, link);
            let m = r.stability.as_ref().unwrap();
            let normal = mg * c / (2.0 * (c + s * mu * sn));
            let friction = s * mu * normal;
            let (fy, tau1) = (2.0 * mg - normal, 2.0 * mg * l * c - 2.0 * l * c * normal);
            let nf = n as f64;
            let w = nf * mg;
            let sliding: Vec<usize> = (0..r.time_s.len())
                .filter(|&k| r.friction_n[k] != 0.0)
                .collect();
            assert!(sliding.len() >= r.time_s.len() - 2, "{delta} n {n}");
            // The pose is off by ~δ: forces by ~mg δ ≈ 1.5e-10 N.
            let close = |x: f64, y: f64| (x - y).abs() < 1e-9;
            for k in sliding {
                assert!(close(r.friction_n[k], friction), "{delta} n {n} k {k}");
                assert!(
                    close(m.slide_n[k], mu * (w + fy) - friction.abs()),
                    "{delta} n {n}"
                );
                assert!(
                    close(m.tip_far_end_nm[k], w * nf * l / 2.0 - tau1),
                    "{delta} n {n}"
                );
                let near = tau1 + w * nf * l / 2.0 + nf * l * fy;
                assert!(close(m.tip_near_end_nm[k], near), "{delta} n {n}");
            }
        }
    }
}

#[test]
fn stability_margins_match_hand_statics_of_a_bump_at_rest() {
    // The three-link bump at the end of step 1, φ = (α, 0, −α), at rest:
    // F_R = mg/2, F_01 = (0, 5mg/2), τ_1 = mgl (1 + 2 cos α) (the static
    // test above). A base of n uniform links holds W c = n² mgl / 2 about
    // the base joint, and W (L − c) + L F_y = n² mgl / 2 + 5 n mgl / 2
    // about its far end; it slides at μ (n mg + 5 mg / 2).
    let link = reference_link();
    let (mg, mgl) = (
        link.mass_kg * GRAVITY_M_S2,
        link.mass_kg * GRAVITY_M_S2 * link.length_m,
    );
    let a = 45f64.to_radians();
    let tau1 = mgl * (1.0 + 2.0 * a.cos());
    let close = |x: f64, y: f64| (x - y).abs() < 1e-12;
    for n in 1..=3 {
        let r = at_rest(Mechanism::M1, &[a, -a, -a], n, false, link);
        let m = r.stability.as_ref().unwrap();
        let nf = n as f64;
        for k in 0..r.time_s.len() {
            assert!(
                close(m.tip_far_end_nm[k], nf * nf * mgl / 2.0 - tau1),
                "n {n}"
            );
            assert!(
                close(
                    m.tip_near_end_nm[k],
                    tau1 + nf * nf * mgl / 2.0 + 2.5 * nf * mgl
                ),
                "n {n}"
            );
            assert!(close(m.slide_n[k], 0.4 * (nf * mg + 2.5 * mg)), "n {n}");
        }
        // 1 and 2 links tip (0.5 and 2 mgl against 2.41 mgl), 3 hold (4.5).
        let tips = r
            .violations
            .iter()
            .any(|v| v.constraint == ConstraintKind::BaseTipFarEnd);
        assert_eq!(tips, n < 3, "n {n}: {:?}", r.violations);
    }
}

#[test]
fn the_base_weight_moment_follows_the_links_centre_of_mass() {
    // A two-link base with its mass 0.3 l ahead of each link's rear joint:
    // about the base joint (a head-side base pivots at its rear end)
    // c = l/2 + 0.3 l; a tail-side (mirrored) base pivots at its front
    // end: c = l/2 + 0.7 l. W = 2 mg.
    let link = LinkParams {
        com_from_rear_m: 0.3 * 0.14,
        ..reference_link()
    };
    let (mg, l) = (link.mass_kg * GRAVITY_M_S2, link.length_m);
    let a = 45f64.to_radians();
    for (mirrored, c) in [(false, 0.8 * l), (true, 1.2 * l)] {
        let r = at_rest(Mechanism::M1, &[a, -a, -a], 2, mirrored, link);
        let m = r.stability.unwrap();
        assert!((m.base.weight_moment_nm() - 2.0 * mg * c).abs() < 1e-15);
        assert!((m.base.com_from_near_end_m - c).abs() < 1e-15);
    }
}

#[test]
fn a_base_at_the_edge_of_tipping_has_zero_margin_and_needs_the_reserve() {
    // Two links whose centre of mass sits x ahead of the rear joint hold
    // 2 mg (l/2 + x) against τ_1 = mgl (1 + 2 cos α): the edge is
    // x = l cos α. Feasibility asks for the 10 % reserve on top, so the
    // base passes only once 0.9 · 2 mg (l/2 + x) ≥ τ_1.
    let base = reference_link();
    let (mg, l) = (base.mass_kg * GRAVITY_M_S2, base.length_m);
    let a = 45f64.to_radians();
    let tau1 = mg * l * (1.0 + 2.0 * a.cos());
    let tips = |x: f64| {
        let link = LinkParams {
            com_from_rear_m: x,
            ..base
        };
        let r = at_rest(Mechanism::M1, &[a, -a, -a], 2, false, link);
        let margin = r.stability.as_ref().unwrap().min_tip_far_end_nm().unwrap();
        let flagged = r
            .violations
            .iter()
            .any(|v| v.constraint == ConstraintKind::BaseTipFarEnd);
        (margin, flagged)
    };
    let (edge, flagged) = tips(l * a.cos());
    assert!(edge.abs() < 1e-12, "margin at the edge {edge}");
    assert!(flagged, "zero margin leaves no reserve");
    let holds = tau1 / (0.9 * 2.0 * mg) - 0.5 * l;
    assert!(!tips(holds * 1.001).1 && tips(holds * 0.999).1);
}

#[test]
fn a_tent_on_one_link_at_the_edge_of_tipping_has_zero_margin() {
    // One base link whose centre of mass sits x ahead of its rear joint
    // holds mg x against the tent's τ_1 = mgl cos α: the edge is
    // x = l cos α; with the 10 % reserve it passes once 0.9 mg x ≥ τ_1.
    let base = reference_link();
    let (mg, l) = (base.mass_kg * GRAVITY_M_S2, base.length_m);
    let a = 30f64.to_radians();
    let tips = |x: f64| {
        let link = LinkParams {
            com_from_rear_m: x,
            ..base
        };
        let r = at_rest(Mechanism::T1, &[a, -2.0 * a], 1, false, link);
        let margin = r.stability.as_ref().unwrap().min_tip_far_end_nm().unwrap();
        let flagged = r
            .violations
            .iter()
            .any(|v| v.constraint == ConstraintKind::BaseTipFarEnd);
        (margin, flagged)
    };
    let (edge, flagged) = tips(l * a.cos());
    assert!(edge.abs() < 1e-12, "margin at the edge {edge}");
    assert!(flagged, "zero margin leaves no reserve");
    let holds = mg * l * a.cos() / (0.9 * mg);
    assert!(holds < l, "a stable centre of mass lies on the link");
    assert!(!tips(holds * 1.001).1 && tips(holds * 0.999).1);
}

#[test]
fn a_stable_gait_exists_where_the_reference_cycle_tips() {
    // The reference six-link cycle cannot keep its base down (step 3
    // stands on one link); eleven links at 30° with a 60° joint range can.
    let reference = optimise_gait(
        &GaitParams::reference(),
        &[],
        Step1Choice::Closed,
        &OptimiseOptions::default(),
    )
    .unwrap();
    assert!(!reference.feasible);
    let step3 = &reference.steps[2].result;
    assert!(step3
        .violations
        .iter()
        .any(|v| v.constraint == ConstraintKind::BaseTipFarEnd));
    let stable = GaitParams {
        link_count: 11,
        gait_angle_rad: 30f64.to_radians(),
        joint_range_rad: 60f64.to_radians(),
        ..GaitParams::reference()
    };
    let g = optimise_gait(
        &stable,
        &[],
        Step1Choice::Closed,
        &OptimiseOptions::default(),
    )
    .unwrap();
    assert!(
        g.feasible,
        "{:?}",
        g.steps
            .iter()
            .map(|s| &s.result.violations)
            .collect::<Vec<_>>()
    );
}

#[test]
fn the_searches_find_the_boundary_of_stability() {
    let opts = OptimiseOptions::default();
    let at30 = GaitParams {
        gait_angle_rad: 30f64.to_radians(),
        joint_range_rad: 60f64.to_radians(),
        ..GaitParams::reference()
    };
    let n = smallest_stable_links(&at30, Step1Choice::Closed, &opts)
        .unwrap()
        .expect("a stable count at 30°");
    let feasible = |p: GaitParams| {
        optimise_gait(&p, &[], Step1Choice::Closed, &opts)
            .unwrap()
            .feasible
    };
    assert!(
        feasible(GaitParams {
            link_count: n,
            ..at30
        }),
        "N {n}"
    );
    assert!(
        !feasible(GaitParams {
            link_count: n - 1,
            ..at30
        }),
        "N {}",
        n - 1
    );
    let on_n = GaitParams {
        link_count: n,
        ..at30
    };
    let alpha = largest_stable_angle(&on_n, Step1Choice::Closed, &opts)
        .unwrap()
        .expect("a stable angle");
    assert!(
        alpha >= 30f64.to_radians() - 1e-12,
        "{}",
        alpha.to_degrees()
    );
    assert!(feasible(GaitParams {
        gait_angle_rad: alpha,
        ..on_n
    }));
    assert!(!feasible(GaitParams {
        gait_angle_rad: alpha + 2.0 * stability::ANGLE_RESOLUTION_RAD,
        ..on_n
    }));
    // Six links never hold: no angle is stable.
    assert_eq!(
        largest_stable_angle(&GaitParams::reference(), Step1Choice::Closed, &opts).unwrap(),
        None
    );
}

#[test]
fn the_searches_find_the_tents_boundary_of_stability() {
    // At the requested bump: the tent's smallest stable count is stable and
    // one fewer is not; the largest stable angle on it holds and a little
    // more does not; the tent needs fewer links than the reference bump.
    let opts = OptimiseOptions::default();
    let tent = GaitParams {
        bump: Bump::Tent,
        gait_angle_rad: 30f64.to_radians(),
        joint_range_rad: 90f64.to_radians(),
        ..GaitParams::reference()
    };
    let feasible = |p: GaitParams| {
        optimise_gait(&p, &[], Step1Choice::Closed, &opts)
            .unwrap()
            .feasible
    };
    let n = smallest_stable_links(&tent, Step1Choice::Closed, &opts)
        .unwrap()
        .expect("a stable tent count at 30°");
    let with = |link_count: usize| GaitParams { link_count, ..tent };
    assert!(feasible(with(n)), "N {n}");
    assert!(!feasible(with(n - 1)), "N {}", n - 1);
    let reference = GaitParams {
        bump: Bump::Reference,
        ..tent
    };
    let n_reference = smallest_stable_links(&reference, Step1Choice::Closed, &opts)
        .unwrap()
        .expect("a stable reference count at 30°");
    assert!(n < n_reference, "tent {n}, reference {n_reference}");
    let alpha = largest_stable_angle(&with(n), Step1Choice::Closed, &opts)
        .unwrap()
        .expect("a stable tent angle");
    let at = |gait_angle_rad: f64| GaitParams {
        gait_angle_rad,
        ..with(n)
    };
    assert!(feasible(at(alpha)), "{}", alpha.to_degrees());
    assert!(!feasible(at(alpha + 2.0 * stability::ANGLE_RESOLUTION_RAD)));
    // The search stays within what the range allows the tent: 2α ≤ 90°.
    assert!(alpha <= 45f64.to_radians(), "{}", alpha.to_degrees());
}
