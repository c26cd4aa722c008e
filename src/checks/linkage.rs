//! Push-rod linkage: the four-bar of servo horn, rod, lever point and joint.
//!
//! For a joint angle θ the lever point turns about the joint axis; the horn
//! angle φ that keeps the rod at its length solves, with the horn point
//! `H(φ) = c + r (u cos φ + w sin φ)` (`c` shaft centre, `a` shaft axis, `u`
//! horn direction at neutral, `w = a × u`, `r` horn radius) and lever point
//! `L`, the rod-length constraint `|H(φ) − L|² = ℓ²`:
//!
//! `A cos φ + B sin φ = C`, `A = 2r d·u`, `B = 2r d·w`, `C = ℓ² − |d|² − r²`,
//! `d = c − L`, so `φ = atan2(B, A) ± acos(C / √(A² + B²))`, the sign being
//! the branch the linkage is assembled in at neutral. No solution means the
//! rod cannot reach: the linkage is past a toggle.
//!
//! The transmission ratio `dφ/dθ` follows by implicit differentiation of
//! the constraint; by virtual work (τ_servo dφ = τ_joint dθ) its magnitude
//! is the joint torque per unit servo torque. The rod is treated in 3-D
//! (ball links at both ends), so a rod swinging out of its plane is handled.

use super::{Bound, CheckOptions, CheckResult};
use crate::parts::{JointAxis, PushRod};
use nalgebra::{Point3, Rotation3, Unit, Vector3};
use serde::Serialize;

/// Sampling step of the linkage curves, degrees.
const CURVE_STEP_DEG: f64 = 0.5;
/// Horn-to-rod angle, degrees, below which the linkage counts as at a
/// toggle (rod in line with the horn: the servo loses control of the joint).
const TOGGLE_ANGLE_DEG: f64 = 2.0;

/// The four-bar of one push-rod as plain data, servo side held fixed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkageMap {
    /// Joint the rod drives.
    pub axis: JointAxis,
    /// Unit joint axis through the origin, turned by the joint angle.
    pub joint_axis: [f64; 3],
    /// +1 when the lever's half is the one turning by +θ, −1 when the
    /// servo's half turns (the lever then turns by −θ relative to it).
    pub lever_turn_sign: f64,
    /// Servo shaft centre in the horn plane, mm.
    pub shaft_center_mm: [f64; 3],
    /// Unit shaft axis; the servo angle is positive about it.
    pub shaft_axis: [f64; 3],
    /// Unit horn direction at neutral.
    pub horn_neutral_dir: [f64; 3],
    /// Horn radius, mm.
    pub horn_radius_mm: f64,
    /// Lever point at neutral, mm.
    pub lever_point_mm: [f64; 3],
    /// Rod length ball centre to ball centre, mm.
    pub rod_length_mm: f64,
    /// Servo travel either side of neutral, degrees.
    pub servo_travel_deg: f64,
    /// Branch of the constraint's two solutions the linkage is assembled in.
    branch: f64,
}

/// The linkage state at one joint angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkageState {
    /// Joint angle, degrees.
    pub joint_deg: f64,
    /// Servo (horn) angle, degrees.
    pub servo_deg: f64,
    /// dφ_servo/dθ_joint; |ratio| is joint torque per servo torque.
    pub ratio: f64,
    /// Angle between the rod and the lever arm, degrees (90 is ideal, 0 a
    /// dead point: the rod pushes through the joint axis).
    pub transmission_angle_deg: f64,
    /// Angle between the rod and the horn arm, degrees (0 is a toggle).
    pub horn_angle_deg: f64,
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn angle_between_lines_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let c = (a.dot(b) / (a.norm() * b.norm())).abs().min(1.0);
    c.acos().to_degrees()
}

impl LinkageMap {
    /// The map of a push-rod from the parts stage. The moving half of the
    /// rod's joint is [`JointAxis::moving_part`].
    pub fn from_rod(rod: &PushRod) -> LinkageMap {
        let lever_moves = rod.lever_carrier.part() == rod.axis.moving_part();
        let mut m = LinkageMap {
            axis: rod.axis,
            joint_axis: rod.axis.direction().into(),
            lever_turn_sign: if lever_moves { 1.0 } else { -1.0 },
            shaft_center_mm: rod.shaft_center_mm.coords.into(),
            shaft_axis: rod.shaft_axis.normalize().into(),
            horn_neutral_dir: rod.horn_neutral_dir.normalize().into(),
            horn_radius_mm: rod.horn_radius_mm,
            lever_point_mm: rod.lever_point_mm.coords.into(),
            rod_length_mm: rod.rod_length_mm,
            servo_travel_deg: rod.servo_travel_deg,
            branch: 1.0,
        };
        m.branch = m.neutral_branch();
        m
    }

    /// Lever point at joint angle `joint_deg`, in the servo half's frame, mm.
    pub fn lever_point_at(&self, joint_deg: f64) -> Point3<f64> {
        let rot = Rotation3::from_axis_angle(
            &Unit::new_normalize(v3(self.joint_axis)),
            self.lever_turn_sign * joint_deg.to_radians(),
        );
        rot * Point3::from(v3(self.lever_point_mm))
    }

    /// Horn ball-link centre at servo angle `servo_deg`, mm.
    pub fn horn_point_at(&self, servo_deg: f64) -> Point3<f64> {
        let (a, u) = (v3(self.shaft_axis), v3(self.horn_neutral_dir));
        let w = a.cross(&u);
        let f = servo_deg.to_radians();
        Point3::from(v3(self.shaft_center_mm)) + self.horn_radius_mm * (u * f.cos() + w * f.sin())
    }

    /// The two solutions (radians) of the rod constraint for a lever point,
    /// as `(atan2(B, A), acos(C/R))`, or `None` when the rod cannot reach.
    fn constraint(&self, lever: &Point3<f64>) -> Option<(f64, f64)> {
        let (a, u) = (v3(self.shaft_axis), v3(self.horn_neutral_dir));
        let w = a.cross(&u);
        let r = self.horn_radius_mm;
        let d = Point3::from(v3(self.shaft_center_mm)) - lever;
        let (ca, cb) = (2.0 * r * d.dot(&u), 2.0 * r * d.dot(&w));
        let cc = self.rod_length_mm.powi(2) - d.norm_squared() - r * r;
        let rr = ca.hypot(cb);
        if rr == 0.0 || cc.abs() > rr * (1.0 + 1e-12) {
            return None;
        }
        Some((cb.atan2(ca), (cc / rr).clamp(-1.0, 1.0).acos()))
    }

    fn neutral_branch(&self) -> f64 {
        match self.constraint(&self.lever_point_at(0.0)) {
            Some((base, spread)) => {
                let wrap = |x: f64| {
                    (x + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI
                };
                if wrap(base + spread).abs() <= wrap(base - spread).abs() {
                    1.0
                } else {
                    -1.0
                }
            }
            None => 1.0,
        }
    }

    /// The horn ball-link centre, mm, that meets `lever` at the rod length
    /// when the servo half is placed with shaft centre `c`, unit shaft axis
    /// `a` and unit neutral horn direction `u` (all in one frame), on the
    /// branch the linkage is assembled in; `None` when the rod cannot reach.
    /// The range-of-motion sweep uses it for combined poses.
    pub fn horn_point_in_frame(
        &self,
        c: &Point3<f64>,
        a: &Vector3<f64>,
        u: &Vector3<f64>,
        lever: &Point3<f64>,
    ) -> Option<Point3<f64>> {
        let w = a.cross(u);
        let r = self.horn_radius_mm;
        let d = c - lever;
        let (ca, cb) = (2.0 * r * d.dot(u), 2.0 * r * d.dot(&w));
        let cc = self.rod_length_mm.powi(2) - d.norm_squared() - r * r;
        let rr = ca.hypot(cb);
        if rr == 0.0 || cc.abs() > rr * (1.0 + 1e-12) {
            return None;
        }
        let phi = cb.atan2(ca) + self.branch * (cc / rr).clamp(-1.0, 1.0).acos();
        Some(c + r * (u * phi.cos() + w * phi.sin()))
    }

    /// Servo angle, degrees, that holds the joint at `joint_deg`; `None` when
    /// the rod cannot reach (past a toggle).
    pub fn servo_angle_deg(&self, joint_deg: f64) -> Option<f64> {
        let (base, spread) = self.constraint(&self.lever_point_at(joint_deg))?;
        let phi = base + self.branch * spread;
        let wrapped =
            (phi + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        Some(wrapped.to_degrees())
    }

    /// The full state at `joint_deg`, or `None` past a toggle.
    pub fn state(&self, joint_deg: f64) -> Option<LinkageState> {
        let servo_deg = self.servo_angle_deg(joint_deg)?;
        let l = self.lever_point_at(joint_deg);
        let h = self.horn_point_at(servo_deg);
        let c = Point3::from(v3(self.shaft_center_mm));
        let (j, a) = (v3(self.joint_axis), v3(self.shaft_axis));
        let rod = h - l;
        // Implicit differentiation of |H(φ) − L(θ)|² = ℓ² (module doc).
        let dl = self.lever_turn_sign * j.cross(&l.coords);
        let dh = a.cross(&(h - c));
        let ratio = rod.dot(&dl) / rod.dot(&dh);
        let arm = l.coords - j * j.dot(&l.coords);
        Some(LinkageState {
            joint_deg,
            servo_deg,
            ratio,
            transmission_angle_deg: angle_between_lines_deg(&rod, &arm),
            horn_angle_deg: angle_between_lines_deg(&rod, &(h - c)),
        })
    }

    /// dφ_servo/dθ_joint at `joint_deg` (|ratio| = joint torque per servo
    /// torque), or `None` past a toggle.
    pub fn ratio(&self, joint_deg: f64) -> Option<f64> {
        self.state(joint_deg).map(|s| s.ratio)
    }

    /// Transmission angle at `joint_deg`, degrees, or `None` past a toggle.
    pub fn transmission_angle_deg(&self, joint_deg: f64) -> Option<f64> {
        self.state(joint_deg).map(|s| s.transmission_angle_deg)
    }

    /// Largest joint angle, degrees, the servo can drive the joint to from
    /// neutral toward `sign` (±1): the rod solvable, the servo within its
    /// travel and the ratio keeping its neutral sign (past a dead point the
    /// servo would have to turn back), up to `max_deg`; bisected to 0.001°.
    pub fn joint_limit_deg(&self, sign: f64, max_deg: f64) -> f64 {
        let neutral = self.ratio(0.0).map_or(1.0, f64::signum);
        let ok = |t: f64| {
            self.state(sign * t).is_some_and(|s| {
                s.servo_deg.abs() <= self.servo_travel_deg && s.ratio.signum() == neutral
            })
        };
        let mut lo = 0.0;
        let step = CURVE_STEP_DEG;
        while lo < max_deg {
            let hi = (lo + step).min(max_deg);
            if !ok(hi) {
                let (mut a, mut b) = (lo, hi);
                while b - a > 1e-3 {
                    let m = 0.5 * (a + b);
                    if ok(m) {
                        a = m
                    } else {
                        b = m
                    }
                }
                return a;
            }
            lo = hi;
        }
        max_deg
    }
}

/// A toggle or dead point found over the joint range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SingularPoint {
    /// `toggle` (rod in line with the horn, or no rod position beyond) or
    /// `dead_point` (rod through the joint axis: zero ratio).
    pub kind: &'static str,
    /// Joint angle where it occurs, degrees.
    pub joint_deg: f64,
}

/// Everything the linkage check found for one rod.
#[derive(Debug, Clone, Serialize)]
pub struct LinkageReport {
    /// The map the gait stage calls.
    pub map: LinkageMap,
    /// Joint range it must drive either way, degrees.
    pub required_range_deg: f64,
    /// The curve over the required range, every 0.5°.
    pub curve: Vec<LinkageState>,
    /// Joint range the servo travel covers (negative side, positive side), degrees.
    pub covered_range_deg: [f64; 2],
    /// Largest |servo angle| over the required range, degrees.
    pub max_servo_deg: f64,
    /// Smallest and largest |ratio| over the required range.
    pub ratio_range: [f64; 2],
    /// Toggles and dead points over the required range.
    pub singular_points: Vec<SingularPoint>,
    /// Check results: travel, transmission angle, toggle/dead points.
    #[serde(skip)]
    pub results: Vec<CheckResult>,
}

/// Checks one push-rod over ±`required_deg` of its joint.
pub fn check_linkage(rod: &PushRod, required_deg: f64, opts: &CheckOptions) -> LinkageReport {
    let map = LinkageMap::from_rod(rod);
    let axis = match rod.axis {
        JointAxis::Pitch => "pitch",
        JointAxis::Yaw => "yaw",
    };
    let n = (required_deg / CURVE_STEP_DEG).ceil() as i64;
    let mut curve = Vec::new();
    let mut singular = Vec::new();
    let mut unreachable: Option<f64> = None;
    let mut prev: Option<LinkageState> = None;
    for i in -n..=n {
        let joint = (i as f64 * CURVE_STEP_DEG).clamp(-required_deg, required_deg);
        match map.state(joint) {
            Some(s) => {
                if s.horn_angle_deg < TOGGLE_ANGLE_DEG {
                    singular.push(SingularPoint {
                        kind: "toggle",
                        joint_deg: joint,
                    });
                }
                if let Some(p) = prev {
                    if p.ratio.signum() != s.ratio.signum() {
                        singular.push(SingularPoint {
                            kind: "dead_point",
                            joint_deg: 0.5 * (p.joint_deg + joint),
                        });
                    }
                }
                prev = Some(s);
                curve.push(s);
            }
            None => {
                if unreachable.is_none_or(|u: f64| joint.abs() < u.abs()) {
                    unreachable = Some(joint);
                }
                if prev.is_some() {
                    singular.push(SingularPoint {
                        kind: "toggle",
                        joint_deg: joint,
                    });
                }
                prev = None;
            }
        }
    }
    let max_servo = curve.iter().map(|s| s.servo_deg.abs()).fold(0.0, f64::max);
    let ratios = curve.iter().map(|s| s.ratio.abs());
    let ratio_range = [
        ratios.clone().fold(f64::INFINITY, f64::min),
        ratios.fold(0.0, f64::max),
    ];
    let min_mu = curve
        .iter()
        .map(|s| s.transmission_angle_deg)
        .fold(90.0, f64::min);
    let sweep = 90.0;
    let covered = [
        -map.joint_limit_deg(-1.0, sweep),
        map.joint_limit_deg(1.0, sweep),
    ];
    let travel_detail = match unreachable {
        Some(j) => format!("the rod cannot reach joint angle {j:.1} deg (past a toggle); servo covers joint {:.1}..{:.1} deg", covered[0], covered[1]),
        None => format!(
            "servo angle for joint +/-{required_deg:.1} deg peaks at {max_servo:.2} deg; servo travel covers joint {:.1}..{:.1} deg; |ratio| {:.3}..{:.3}",
            covered[0], covered[1], ratio_range[0], ratio_range[1]
        ),
    };
    let travel_value = if unreachable.is_some() {
        f64::NAN
    } else {
        max_servo
    };
    let mut results = vec![CheckResult::new(
        format!("linkage_{axis}_servo_travel"),
        travel_value,
        map.servo_travel_deg,
        "deg",
        Bound::AtMost,
        travel_detail,
    )];
    let worst = curve.iter().min_by(|a, b| {
        a.transmission_angle_deg
            .total_cmp(&b.transmission_angle_deg)
    });
    results.push(CheckResult::new(
        format!("linkage_{axis}_transmission_angle"),
        min_mu,
        opts.min_transmission_angle_deg,
        "deg",
        Bound::AtLeast,
        match worst {
            Some(w) => format!(
                "smallest rod-to-lever-arm angle over +/-{required_deg:.1} deg, at joint {:.1} deg",
                w.joint_deg
            ),
            None => "no rod position anywhere in the range".into(),
        },
    ));
    results.push(CheckResult::new(
        format!("linkage_{axis}_toggle_points"),
        singular.len() as f64,
        0.0,
        "count",
        Bound::AtMost,
        if singular.is_empty() {
            format!("no toggle or dead point over +/-{required_deg:.1} deg")
        } else {
            singular
                .iter()
                .map(|s| format!("{} at {:.1} deg", s.kind, s.joint_deg))
                .collect::<Vec<_>>()
                .join(", ")
        },
    ));
    LinkageReport {
        map,
        required_range_deg: required_deg,
        curve,
        covered_range_deg: covered,
        max_servo_deg: max_servo,
        ratio_range,
        singular_points: singular,
        results,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parts::Carrier;

    /// A planar four-bar in the x-y plane: joint (lever pivot) at the origin
    /// about +z, servo shaft at (g, 0, 0) about +z.
    fn planar(lever: [f64; 3], horn_dir: [f64; 3], g: f64, r: f64, travel: f64) -> PushRod {
        let shaft = Point3::new(g, 0.0, 0.0);
        let u = Vector3::from(horn_dir).normalize();
        let l = Point3::from(lever);
        PushRod {
            axis: JointAxis::Yaw,
            servo: "s".into(),
            servo_carrier: Carrier::Casing1,
            shaft_center_mm: shaft,
            shaft_axis: Vector3::z(),
            horn_radius_mm: r,
            horn_neutral_dir: u,
            lever_point_mm: l,
            lever_carrier: Carrier::Casing2,
            rod_length_mm: (shaft + u * r - l).norm(),
            rod_diameter_mm: 1.6,
            ball_radius_mm: 2.0,
            servo_travel_deg: travel,
        }
    }

    /// Horn angle (from +x) by circle-circle intersection: the horn point is
    /// on the circle (shaft, r) and on the circle (lever, ℓ); `near` picks
    /// the intersection on the assembled side.
    fn circle_circle_horn_angle(
        shaft: Point3<f64>,
        r: f64,
        lever: Point3<f64>,
        rod: f64,
        near: Point3<f64>,
    ) -> f64 {
        let d = (lever - shaft).norm();
        let a = (d * d + r * r - rod * rod) / (2.0 * d);
        let h = (r * r - a * a).sqrt();
        let e = (lever - shaft) / d;
        let p = shaft + e * a;
        let perp = Vector3::new(-e.y, e.x, 0.0);
        let (p1, p2) = (p + perp * h, p - perp * h);
        let q = if (p1 - near).norm() < (p2 - near).norm() {
            p1
        } else {
            p2
        };
        (q.y - shaft.y).atan2(q.x - shaft.x)
    }

    #[test]
    fn servo_angle_matches_circle_intersection_and_ratio_matches_velocity_closed_form() {
        let rod = planar([-12.0, 7.0, 0.0], [0.0, 1.0, 0.0], 26.0, 8.9, 40.0);
        let m = LinkageMap::from_rod(&rod);
        assert!(m.servo_angle_deg(0.0).unwrap().abs() < 1e-9);
        let shaft = rod.shaft_center_mm;
        let a_len = rod.lever_point_mm.coords.norm();
        let theta2_0 = rod.lever_point_mm.y.atan2(rod.lever_point_mm.x);
        for joint in [-30.0, -12.5, 7.0, 25.0] {
            let l = m.lever_point_at(joint);
            let near = m.horn_point_at(0.0);
            let theta4 =
                circle_circle_horn_angle(shaft, rod.horn_radius_mm, l, rod.rod_length_mm, near);
            let servo = m.servo_angle_deg(joint).unwrap();
            assert!(
                (servo - (theta4.to_degrees() - 90.0)).abs() < 1e-7,
                "joint {joint}: {servo} vs {}",
                theta4.to_degrees() - 90.0
            );
            // Four-bar velocity analysis (Norton, Design of Machinery):
            // ω4/ω2 = a sin(θ2 − θ3) / (c sin(θ4 − θ3)).
            let h = m.horn_point_at(servo);
            let theta3 = (h.y - l.y).atan2(h.x - l.x);
            let theta2 = theta2_0 + joint.to_radians();
            let closed =
                a_len * (theta2 - theta3).sin() / (rod.horn_radius_mm * (theta4 - theta3).sin());
            let ratio = m.ratio(joint).unwrap();
            assert!(
                (ratio - closed).abs() < 1e-9,
                "joint {joint}: {ratio} vs {closed}"
            );
        }
    }

    #[test]
    fn ratio_matches_finite_difference_of_the_servo_map_on_the_reference() {
        let (d, p) = crate::checks::test_support::reference();
        let _ = d;
        for rod in &p.rods {
            let m = LinkageMap::from_rod(rod);
            for joint in [-40.0, -20.0, 0.0, 15.0, 40.0] {
                let h = 1e-4;
                let (Some(a), Some(b)) =
                    (m.servo_angle_deg(joint - h), m.servo_angle_deg(joint + h))
                else {
                    continue;
                };
                let fd = (b - a) / (2.0 * h);
                let r = m.ratio(joint).unwrap();
                assert!(
                    (fd - r).abs() < 1e-6 * r.abs().max(1.0),
                    "{:?} at {joint}: fd {fd} vs {r}",
                    rod.axis
                );
            }
        }
    }

    #[test]
    fn a_servo_with_too_little_travel_fails_with_the_needed_angle() {
        // Lever arm 8 mm straight across the rod, horn 8 mm: ratio 1 at
        // neutral, so ±30° of joint needs about ±30° of servo.
        let rod = planar([0.0, 8.0, 0.0], [0.0, 1.0, 0.0], 40.0, 8.0, 20.0);
        let r = check_linkage(&rod, 30.0, &CheckOptions::default());
        let travel = &r.results[0];
        assert!(!travel.pass, "{travel:?}");
        assert!((travel.limit - 20.0).abs() < 1e-12);
        assert!(travel.value > 28.0 && travel.value < 32.0, "{travel:?}");
        // The covered joint range is where |servo angle| = 20°.
        let m = &r.map;
        assert!((m.servo_angle_deg(r.covered_range_deg[1]).unwrap().abs() - 20.0).abs() < 0.01);
        // The same linkage with ±40° travel passes.
        let ok = check_linkage(
            &planar([0.0, 8.0, 0.0], [0.0, 1.0, 0.0], 40.0, 8.0, 40.0),
            30.0,
            &CheckOptions::default(),
        );
        assert!(ok.results.iter().all(|c| c.pass), "{:?}", ok.results);
    }

    #[test]
    fn reference_linkages_report_what_the_layout_gives() {
        // Numbers pinned from the reference layout. Each lever point sits on
        // the other joint's axis and each horn points across the body at
        // neutral, so at neutral both the lever point and the horn's ball
        // move along x: the ratio is lever arm over horn radius, 0.8 (servo
        // travel 40 deg over the 50 deg sized range), whatever the rod's 3-D
        // direction. Pitch: 36.1 deg of servo for +-45 deg of joint, the rod
        // never closer than 26.3 deg to the lever arm. Yaw: 34.5 deg of
        // servo, transmission above 52 deg. Neither has a toggle.
        let (d, p) = crate::checks::test_support::reference();
        let opts = CheckOptions::default();
        let pitch = check_linkage(&p.rods[0], 45.0, &opts);
        let yaw = check_linkage(&p.rods[1], 45.0, &opts);
        assert_eq!(pitch.map.axis, JointAxis::Pitch);
        assert_eq!(yaw.map.axis, JointAxis::Yaw);
        for (r, servo_peak, min_mu) in [(&pitch, 36.13, 26.30), (&yaw, 34.51, 52.66)] {
            let [travel, transmission, toggles] = [&r.results[0], &r.results[1], &r.results[2]];
            assert!(
                travel.pass && (travel.value - servo_peak).abs() < 0.05,
                "{travel:?}"
            );
            assert_eq!(travel.limit, d.servo.travel_deg);
            assert!(
                transmission.pass && (transmission.value - min_mu).abs() < 0.05,
                "{transmission:?}"
            );
            assert!(
                toggles.pass && r.singular_points.is_empty(),
                "{:?}",
                r.singular_points
            );
            assert!(
                r.covered_range_deg[0] < -45.0 && r.covered_range_deg[1] > 45.0,
                "{:?}",
                r.covered_range_deg
            );
        }
        // The ratio at neutral: lever arm over horn radius, and positive.
        for (rod, m) in [(&p.rods[0], &pitch.map), (&p.rods[1], &yaw.map)] {
            let arm = rod.lever_point_mm.coords.norm();
            let r0 = arm / rod.horn_radius_mm;
            assert!((m.ratio(0.0).unwrap() - r0).abs() < 1e-9, "{:?}", rod.axis);
            assert!((r0 - 0.8).abs() < 1e-9, "ratio {r0}");
        }
    }

    #[test]
    fn each_rod_is_decoupled_from_the_other_joint() {
        // A lever point on the other joint's axis does not move when that
        // joint turns: the pitch lever (on casing 2) lies on the yaw axis,
        // the yaw lever (on casing 1) on the pitch axis.
        let (_, p) = crate::checks::test_support::reference();
        for rod in &p.rods {
            let other = match rod.axis {
                JointAxis::Pitch => JointAxis::Yaw,
                JointAxis::Yaw => JointAxis::Pitch,
            };
            let l = rod.lever_point_mm.coords;
            let off_axis = l - other.direction() * other.direction().dot(&l);
            assert!(off_axis.norm() < 1e-9, "{:?}: {l:?}", rod.axis);
        }
    }

    #[test]
    fn a_rod_through_the_joint_axis_is_a_dead_point() {
        // Lever point on the x axis in line with the rod: zero moment arm.
        let rod = planar([-8.0, 0.5, 0.0], [0.0, 1.0, 0.0], 30.0, 8.0, 40.0);
        let r = check_linkage(&rod, 20.0, &CheckOptions::default());
        assert!(
            r.singular_points.iter().any(|s| s.kind == "dead_point"),
            "{:?}",
            r.singular_points
        );
        assert!(!r.results[1].pass && !r.results[2].pass);
    }
}
