//! Range of motion: how far each U-joint axis turns, each way, before two
//! bodies touch.
//!
//! Pose convention (module frame, the cross held still): pitch θ turns
//! casing 1 by θ about +y, yaw ψ turns casing 2 by ψ about +z, both right-
//! handed. The push-rods follow the linkage at every pose: each rod runs
//! from its lever point (on its half) to the horn ball-link centre that
//! keeps the rod at its length, solved in 3-D for the combined corners. A
//! rod is a capsule of its diameter between the two ball links, shortened
//! by the ball radius at each end (the balls are part of the attachments).
//! Each servo horn turns with its servo to the angle its rod needs, and a
//! rod whose servo would have to turn past its travel blocks the motion as
//! a toggle does.
//!
//! The sweep steps outward by [`CheckOptions::rom_step_deg`] with parry3d
//! intersection tests between every pair of bodies whose relative pose
//! changed, then bisects the first contact to
//! [`CheckOptions::rom_tolerance_deg`]. A rod that cannot be placed (its
//! linkage is past a toggle) blocks the motion too.

use super::collision::{
    rod_body, touching_parts, trimesh_shape, Body, Invariant, QueryCount, TouchingParts,
};
use super::linkage::LinkageMap;
use super::{Bound, CheckError, CheckOptions, CheckResult};
use crate::design::ResolvedDesign;
use crate::parts::{Carrier, JointAxis, ModuleParts, PushRod};
use nalgebra::{Isometry3, Vector3};
use parry3d_f64::shape::SharedShape;
use serde::Serialize;

fn axis_name(a: JointAxis) -> &'static str {
    match a {
        JointAxis::Pitch => "pitch",
        JointAxis::Yaw => "yaw",
    }
}

/// The joint range a rod's axis must reach either way, degrees: pitch
/// drives the gait, so at least the gait angle; yaw the design's range.
pub fn required_range_deg(design: &ResolvedDesign, opts: &CheckOptions, axis: JointAxis) -> f64 {
    match axis {
        JointAxis::Pitch => design.joint_range_deg.max(opts.gait_angle_deg),
        JointAxis::Yaw => design.joint_range_deg,
    }
}

/// What stopped a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Contact {
    /// Two bodies touch.
    Bodies {
        /// First body.
        a: String,
        /// Second body.
        b: String,
    },
    /// A push-rod cannot be placed (past its toggle).
    RodToggle {
        /// The rod.
        rod: String,
    },
    /// The servo driving a rod would have to turn past its travel.
    ServoTravel {
        /// The rod.
        rod: String,
        /// Servo angle the pose needs, degrees.
        servo_deg: f64,
    },
}

impl Contact {
    fn describe(&self) -> String {
        match self {
            Contact::Bodies { a, b } => format!("{a} touches {b}"),
            Contact::RodToggle { rod } => format!("{rod} cannot reach (linkage toggle)"),
            Contact::ServoTravel { rod, servo_deg } => {
                format!("{rod} needs {servo_deg:.1} deg of servo, past its travel")
            }
        }
    }
}

/// The result of sweeping one direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// Check name, e.g. `rom_pitch_positive`.
    pub name: String,
    /// Unit pose direction: (pitch, yaw) change per unit of the sweep parameter.
    pub direction: [f64; 2],
    /// Largest collision-free (pitch, yaw) reached, degrees.
    pub limit_deg: [f64; 2],
    /// Required (pitch, yaw) at the end of the sweep's requirement, degrees.
    pub required_deg: [f64; 2],
    /// What stops the motion at the limit; `None` when the sweep reached its maximum free.
    pub first_contact: Option<Contact>,
}

/// The range-of-motion check's findings.
#[derive(Debug, Clone, Serialize)]
pub struct RangeOfMotion {
    /// Pitch ±, yaw ±, then the four combined corners.
    pub sweeps: Vec<Sweep>,
    /// Achievable range per axis: [negative, positive] degrees.
    pub pitch_range_deg: [f64; 2],
    /// Yaw range, [negative, positive] degrees (NaN when not swept: the
    /// gait scope, [`super::CheckScope::Gait`]).
    pub yaw_range_deg: [f64; 2],
    /// Collision queries made by the sweeps.
    pub collision_queries: u64,
    /// Check results.
    #[serde(skip)]
    pub results: Vec<CheckResult>,
}

/// How one pair of bodies is tested.
pub(crate) enum PairTest<'s> {
    /// Their whole shapes.
    Whole,
    /// These shapes in place of theirs (their touching parts,
    /// [`super::collision::touching_parts`]).
    Parts(&'s SharedShape, &'s SharedShape),
    /// Never: no part of one can reach the other.
    Apart,
}

/// The colliding pairs among `bodies`, skipping pairs whose relative pose is
/// the neutral one (`neutral[i]` is body i's neutral pose; checked free)
/// unless one of them is `always[i]` (its shape changes with the pose);
/// `test(i, j)` says how pair (i, j) is tested.
pub(crate) fn colliding_pair<'s>(
    bodies: &[Body],
    neutral: &[Isometry3<f64>],
    always: &[bool],
    test: impl Fn(usize, usize) -> PairTest<'s>,
    q: &mut QueryCount,
) -> Result<Option<(usize, usize)>, CheckError> {
    for i in 0..bodies.len() {
        for j in i + 1..bodies.len() {
            if !always[i] && !always[j] {
                let rel = bodies[i].iso.inverse() * bodies[j].iso;
                let rel0 = neutral[i].inverse() * neutral[j];
                let same = (rel.translation.vector - rel0.translation.vector).norm() < 1e-12
                    && rel.rotation.angle_to(&rel0.rotation) < 1e-12;
                if same {
                    continue;
                }
            }
            let hit = match test(i, j) {
                PairTest::Whole => q.intersects(&bodies[i], &bodies[j])?,
                PairTest::Parts(a, b) => q.intersects_parts(&bodies[i], a, &bodies[j], b)?,
                PairTest::Apart => q.proven_apart(),
            };
            if hit {
                return Ok(Some((i, j)));
            }
        }
    }
    Ok(None)
}

/// Steps `blocked` from 0 to `max` by `step`, then bisects the first
/// contact to `tol`. Returns the largest free parameter and what blocks
/// just past it.
pub(crate) fn first_contact(
    mut blocked: impl FnMut(f64) -> Result<Option<Contact>, CheckError>,
    step: f64,
    tol: f64,
    max: f64,
) -> Result<(f64, Option<Contact>), CheckError> {
    if let Some(c) = blocked(0.0)? {
        return Ok((0.0, Some(c)));
    }
    let mut free = 0.0;
    while free < max {
        let next = (free + step).min(max);
        if let Some(mut contact) = blocked(next)? {
            let (mut a, mut b) = (free, next);
            while b - a > tol {
                let m = 0.5 * (a + b);
                match blocked(m)? {
                    Some(c) => {
                        b = m;
                        contact = c;
                    }
                    None => a = m,
                }
            }
            return Ok((a, Some(contact)));
        }
        free = next;
    }
    Ok((max, None))
}

/// The module's bodies, built once; poses are applied per query.
struct ModuleScene<'a> {
    shapes: Vec<(String, SharedShape, Option<Carrier>)>,
    rods: Vec<(&'a PushRod, LinkageMap, String)>,
    /// The horn on each rod's servo (same order as `rods`), when the parts
    /// have one.
    horns: Vec<Option<(String, SharedShape)>>,
    /// Per pair (i, j), i < j, of `shapes`: the parts of the two that can
    /// touch at any pose (`None`: none can).
    parts: Vec<((usize, usize), Option<TouchingParts>)>,
    /// Largest |pitch| and |yaw| the casings' cut pair holds for, degrees.
    max_deg: f64,
}

/// The coordinate axis a carrier turns about ([`carrier_iso`]).
fn carrier_axis(c: Option<Carrier>) -> Option<usize> {
    match c {
        Some(Carrier::Casing1) => Some(1),
        Some(Carrier::Casing2) => Some(2),
        None => None,
    }
}

/// What the relative motion of two carriers keeps, whatever the pose
/// (see [`carrier_iso`]): casing 1 turns about y and casing 2 about z, both
/// through the joint centre (the origin), the cross stays. So casing 1
/// against the cross keeps each point's y and distance from the y axis,
/// casing 2 against the cross its z and distance from the z axis, and the
/// two casings against each other each point's distance from the origin.
/// `None` for two bodies on the same carrier (they never move apart).
fn relative_invariant(a: Option<Carrier>, b: Option<Carrier>) -> Option<Invariant> {
    match (a, b) {
        (Some(Carrier::Casing1), None) | (None, Some(Carrier::Casing1)) => {
            Some(Invariant::AxisTurn(Vector3::y_axis()))
        }
        (Some(Carrier::Casing2), None) | (None, Some(Carrier::Casing2)) => {
            Some(Invariant::AxisTurn(Vector3::z_axis()))
        }
        (Some(Carrier::Casing1), Some(Carrier::Casing2))
        | (Some(Carrier::Casing2), Some(Carrier::Casing1)) => Some(Invariant::OriginTurn),
        _ => None,
    }
}

fn carrier_iso(c: Option<Carrier>, pitch_deg: f64, yaw_deg: f64) -> Isometry3<f64> {
    match c {
        Some(Carrier::Casing1) => Isometry3::rotation(Vector3::y() * pitch_deg.to_radians()),
        Some(Carrier::Casing2) => Isometry3::rotation(Vector3::z() * yaw_deg.to_radians()),
        None => Isometry3::identity(),
    }
}

impl<'a> ModuleScene<'a> {
    /// The scene for poses within `max_deg` of neutral on each axis
    /// (beyond it the casings' pair is tested whole).
    fn new(parts: &'a ModuleParts, max_deg: f64) -> Result<Self, CheckError> {
        let meshes = [
            ("casing_1", &parts.casing_1.mesh, Some(Carrier::Casing1)),
            ("casing_2", &parts.casing_2.mesh, Some(Carrier::Casing2)),
            ("ujoint_cross", &parts.cross.mesh, None),
        ];
        let shapes = meshes
            .iter()
            .map(|(n, m, c)| Ok((n.to_string(), trimesh_shape(n, m)?, *c)))
            .collect::<Result<Vec<_>, CheckError>>()?;
        // The rigid bodies' pairs are tested on the triangles that can come
        // near each other at all (the bodies keep most of their surface far
        // from the others: the pins in their bores, the casings' far ends).
        let mut pair_parts = Vec::new();
        for i in 0..meshes.len() {
            for j in i + 1..meshes.len() {
                let Some(inv) = relative_invariant(meshes[i].2, meshes[j].2) else {
                    continue;
                };
                let cut = match (carrier_axis(meshes[i].2), carrier_axis(meshes[j].2)) {
                    // Both casings turn: within the sweep's range each
                    // sweeps only part of a turn, which keeps their far
                    // ends apart.
                    (Some(ai), Some(aj)) => super::collision::touching_parts_in_range(
                        meshes[i].1,
                        meshes[j].1,
                        inv,
                        (ai, aj),
                        max_deg.to_radians(),
                    )?,
                    _ => touching_parts(meshes[i].1, meshes[j].1, inv)?,
                };
                pair_parts.push(((i, j), cut));
            }
        }
        let rods = parts
            .rods
            .iter()
            .map(|r| {
                let name = match r.axis {
                    JointAxis::Pitch => "push_rod_pitch",
                    JointAxis::Yaw => "push_rod_yaw",
                };
                (r, LinkageMap::from_rod(r), name.to_string())
            })
            .collect();
        let horns = parts
            .rods
            .iter()
            .map(|r| {
                parts
                    .horns
                    .iter()
                    .find(|h| h.axis == r.axis)
                    .map(|h| {
                        let name = format!("horn_{}", axis_name(h.axis));
                        trimesh_shape(&name, &h.mesh).map(|s| (name, s))
                    })
                    .transpose()
            })
            .collect::<Result<_, _>>()?;
        Ok(ModuleScene {
            shapes,
            rods,
            horns,
            parts: pair_parts,
            max_deg,
        })
    }

    /// The parts' bodies (casings, cross, servos, ...) at a pose, without
    /// the rods and horns.
    fn carried_bodies(&self, pitch_deg: f64, yaw_deg: f64) -> Vec<Body> {
        self.shapes
            .iter()
            .map(|(n, s, c)| Body {
                name: n.clone(),
                shape: s.clone(),
                iso: carrier_iso(*c, pitch_deg, yaw_deg),
            })
            .collect()
    }

    /// The bodies at a pose, or the rod that cannot be placed.
    fn bodies(&self, pitch_deg: f64, yaw_deg: f64) -> Result<Vec<Body>, Contact> {
        let mut out = self.carried_bodies(pitch_deg, yaw_deg);
        let mut horn_bodies = Vec::new();
        for ((rod, map, name), horn_shape) in self.rods.iter().zip(&self.horns) {
            let servo = carrier_iso(Some(rod.servo_carrier), pitch_deg, yaw_deg);
            let lever =
                carrier_iso(Some(rod.lever_carrier), pitch_deg, yaw_deg) * rod.lever_point_mm;
            let c = servo * rod.shaft_center_mm;
            let a = servo.rotation * rod.shaft_axis.normalize();
            let u = servo.rotation * rod.horn_neutral_dir.normalize();
            let horn = map
                .horn_point_in_frame(&c, &a, &u, &lever)
                .ok_or_else(|| Contact::RodToggle { rod: name.clone() })?;
            // The servo angle this pose needs: the horn's turn about its shaft.
            let arm = horn - c;
            let servo_deg = arm.dot(&a.cross(&u)).atan2(arm.dot(&u)).to_degrees();
            if servo_deg.abs() > rod.servo_travel_deg + 1e-9 {
                return Err(Contact::ServoTravel {
                    rod: name.clone(),
                    servo_deg,
                });
            }
            let along = (lever - horn).normalize() * rod.ball_radius_mm;
            out.push(rod_body(
                name,
                horn + along,
                lever - along,
                0.5 * rod.rod_diameter_mm,
            ));
            if let Some((horn_name, shape)) = horn_shape {
                // The horn turns with the servo about its shaft axis.
                let shaft = Isometry3::translation(c.x, c.y, c.z)
                    * Isometry3::rotation(a * servo_deg.to_radians())
                    * Isometry3::translation(-c.x, -c.y, -c.z);
                horn_bodies.push(Body {
                    name: horn_name.clone(),
                    shape: shape.clone(),
                    iso: shaft * servo,
                });
            }
        }
        out.extend(horn_bodies);
        Ok(out)
    }

    fn always(&self) -> Vec<bool> {
        self.shapes
            .iter()
            .map(|_| false)
            .chain(self.rods.iter().map(|_| true))
            .chain(self.horns.iter().flatten().map(|_| true))
            .collect()
    }

    fn blocked(
        &self,
        pitch_deg: f64,
        yaw_deg: f64,
        neutral: &[Isometry3<f64>],
        q: &mut QueryCount,
    ) -> Result<Option<Contact>, CheckError> {
        let bodies = match self.bodies(pitch_deg, yaw_deg) {
            Ok(b) => b,
            Err(c) => return Ok(Some(c)),
        };
        // The casings' pair is cut for poses in range only (the cross's
        // pairs hold at every angle).
        let in_range = pitch_deg.abs() <= self.max_deg && yaw_deg.abs() <= self.max_deg;
        let test = |i: usize, j: usize| match self
            .parts
            .iter()
            .find(|(p, _)| *p == (i, j) && (in_range || p.1 == 2))
        {
            Some((_, Some((a, b)))) => PairTest::Parts(a, b),
            Some((_, None)) => PairTest::Apart,
            None => PairTest::Whole,
        };
        Ok(
            colliding_pair(&bodies, neutral, &self.always(), test, q)?.map(|(i, j)| {
                Contact::Bodies {
                    a: bodies[i].name.clone(),
                    b: bodies[j].name.clone(),
                }
            }),
        )
    }
}

/// Sweeps both axes both ways and the four corners of the required range.
pub fn check_range_of_motion(
    design: &ResolvedDesign,
    parts: &ModuleParts,
    opts: &CheckOptions,
) -> Result<RangeOfMotion, CheckError> {
    let scene = ModuleScene::new(parts, opts.rom_sweep_max_deg)?;
    let neutral: Vec<Isometry3<f64>> = match scene.bodies(0.0, 0.0) {
        Ok(b) => b.iter().map(|b| b.iso).collect(),
        Err(_) => vec![
            Isometry3::identity();
            scene.shapes.len() + scene.rods.len() + scene.horns.iter().flatten().count()
        ],
    };
    let req_p = required_range_deg(design, opts, JointAxis::Pitch);
    let req_y = required_range_deg(design, opts, JointAxis::Yaw);
    let mut q = QueryCount::default();
    let mut sweeps = Vec::new();
    let mut results = Vec::new();
    let axes: [(&str, [f64; 2], f64); 4] = [
        ("rom_pitch_positive", [1.0, 0.0], req_p),
        ("rom_pitch_negative", [-1.0, 0.0], req_p),
        ("rom_yaw_positive", [0.0, 1.0], req_y),
        ("rom_yaw_negative", [0.0, -1.0], req_y),
    ];
    // The gait scope sweeps pitch only (the usable range the gait reads).
    let swept = match opts.scope {
        super::CheckScope::Full => axes.len(),
        super::CheckScope::Gait => 2,
    };
    for (name, dir, req) in axes.into_iter().take(swept) {
        let (t, contact) = first_contact(
            |t| scene.blocked(dir[0] * t, dir[1] * t, &neutral, &mut q),
            opts.rom_step_deg,
            opts.rom_tolerance_deg,
            opts.rom_sweep_max_deg,
        )?;
        let detail = match &contact {
            Some(c) => format!("free to {t:.2} deg; first contact: {}", c.describe()),
            None => format!("free over the whole sweep to {t:.2} deg"),
        };
        results.push(CheckResult::new(
            name,
            t,
            req,
            "deg",
            Bound::AtLeast,
            detail,
        ));
        sweeps.push(Sweep {
            name: name.into(),
            direction: dir,
            limit_deg: [dir[0] * t, dir[1] * t],
            required_deg: [dir[0] * req, dir[1] * req],
            first_contact: contact,
        });
    }
    // Corners: along the ray from neutral to (±req_p, ±req_y), parameter k in
    // percent of the way to the corner.
    let req_max = req_p.max(req_y).max(1e-9);
    let corners: &[(f64, f64, &str)] = match opts.scope {
        super::CheckScope::Full => &[
            (1.0, 1.0, "pp"),
            (1.0, -1.0, "pn"),
            (-1.0, 1.0, "np"),
            (-1.0, -1.0, "nn"),
        ],
        super::CheckScope::Gait => &[],
    };
    for &(sp, sy, tag) in corners {
        let name = format!("rom_corner_{tag}");
        let dir = [sp * req_p / 100.0, sy * req_y / 100.0];
        let (k, contact) = first_contact(
            |k| scene.blocked(dir[0] * k, dir[1] * k, &neutral, &mut q),
            100.0 * opts.rom_step_deg / req_max,
            100.0 * opts.rom_tolerance_deg / req_max,
            100.0 * opts.rom_sweep_max_deg / req_max,
        )?;
        let at = [dir[0] * k, dir[1] * k];
        let detail = match &contact {
            Some(c) => format!(
                "free to pitch {:.2}, yaw {:.2} deg ({k:.1}% of the corner); first contact: {}",
                at[0],
                at[1],
                c.describe()
            ),
            None => format!("free to pitch {:.2}, yaw {:.2} deg", at[0], at[1]),
        };
        results.push(CheckResult::new(
            name.clone(),
            k,
            100.0,
            "%",
            Bound::AtLeast,
            detail,
        ));
        sweeps.push(Sweep {
            name,
            direction: [sp, sy],
            limit_deg: at,
            required_deg: [sp * req_p, sy * req_y],
            first_contact: contact,
        });
    }
    Ok(RangeOfMotion {
        pitch_range_deg: [sweeps[1].limit_deg[0], sweeps[0].limit_deg[0]],
        yaw_range_deg: match sweeps.get(2..4) {
            Some(y) => [y[1].limit_deg[1], y[0].limit_deg[1]],
            None => [f64::NAN; 2],
        },
        sweeps,
        collision_queries: q.0,
        results,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checks::test_support;
    use crate::geometry::{cuboid, union_all};
    use nalgebra::Point3;

    #[test]
    fn bar_in_a_yoke_stops_at_the_closed_form_angle() {
        // A bar x in [0, a], z in [-h, h] pivots about y between the yoke's
        // two arms; the yoke's base top face is at z = -c. Turning tip-down
        // by θ, the bar's lower tip corner (a, -h) sits at
        // z = -(a sin θ + h cos θ), so it meets the base when
        // a sin θ + h cos θ = c: θ = asin(c / √(a²+h²)) − atan(h / a).
        let (a, h, c, w) = (30.0, 2.0, 6.0, 3.0);
        let bar = cuboid(Point3::new(0.0, -w, -h), Point3::new(a, w, h)).unwrap();
        let yoke = union_all(&[
            cuboid(
                Point3::new(-5.0, -w - 3.0, -c - 4.0),
                Point3::new(a + 10.0, w + 3.0, -c),
            )
            .unwrap(),
            cuboid(
                Point3::new(-5.0, -w - 3.0, -c - 1.0),
                Point3::new(5.0, -w - 0.5, 5.0),
            )
            .unwrap(),
            cuboid(
                Point3::new(-5.0, w + 0.5, -c - 1.0),
                Point3::new(5.0, w + 3.0, 5.0),
            )
            .unwrap(),
        ])
        .unwrap();
        let bodies0 = vec![
            Body {
                name: "bar".into(),
                shape: trimesh_shape("bar", &bar).unwrap(),
                iso: Isometry3::identity(),
            },
            Body {
                name: "yoke".into(),
                shape: trimesh_shape("yoke", &yoke).unwrap(),
                iso: Isometry3::identity(),
            },
        ];
        let neutral = vec![Isometry3::identity(); 2];
        // The bar turns about y against the still yoke: tested whole and
        // on the parts that can touch under that motion, the sweep must
        // stop at the same angle on the same contact.
        let parts = touching_parts(&bar, &yoke, Invariant::AxisTurn(Vector3::y_axis()))
            .unwrap()
            .expect("the base is within the bar's reach");
        let sweep = |cut: bool| {
            let mut q = QueryCount::default();
            // Tip down is a rotation about +y (it lowers z for x > 0).
            let found = first_contact(
                |deg| {
                    let mut b = bodies0.clone();
                    b[0].iso = Isometry3::rotation(Vector3::y() * deg.to_radians());
                    let test = |_: usize, _: usize| {
                        if cut {
                            PairTest::Parts(&parts.0, &parts.1)
                        } else {
                            PairTest::Whole
                        }
                    };
                    Ok(
                        colliding_pair(&b, &neutral, &[false, false], test, &mut q)?.map(
                            |(i, j)| Contact::Bodies {
                                a: b[i].name.clone(),
                                b: b[j].name.clone(),
                            },
                        ),
                    )
                },
                0.5,
                0.01,
                90.0,
            )
            .unwrap();
            (found, q.0)
        };
        let ((t, contact), queries) = sweep(false);
        assert_eq!(sweep(true), ((t, contact.clone()), queries));
        let closed = ((c / (a * a + h * h).sqrt()).asin() - (h / a).atan()).to_degrees();
        assert!((t - closed).abs() <= 0.011, "{t} vs {closed}");
        assert_eq!(
            contact,
            Some(Contact::Bodies {
                a: "bar".into(),
                b: "yoke".into()
            })
        );
        assert!(queries > 10);
    }

    /// Pair (i, j) of the scene at a pose, tested whole and on its parts.
    fn whole_and_parts(
        scene: &ModuleScene,
        (i, j): (usize, usize),
        pitch: f64,
        yaw: f64,
    ) -> (bool, bool) {
        let b = scene.carried_bodies(pitch, yaw);
        let mut q = QueryCount::default();
        let whole = q.intersects(&b[i], &b[j]).unwrap();
        let parts = match scene.parts.iter().find(|(p, _)| *p == (i, j)) {
            Some((_, Some((sa, sb)))) => q.intersects_parts(&b[i], sa, &b[j], sb).unwrap(),
            Some((_, None)) => q.proven_apart(),
            None => panic!("no parts for pair {i}, {j}"),
        };
        (whole, parts)
    }

    #[test]
    fn the_reference_rigid_pairs_touch_on_their_parts_exactly_when_whole() {
        // Over the sweeps' whole pose range (each axis to 90 deg either
        // way, so every corner too), at 4.5 deg steps and at poses the
        // casings touch, the cut-down pairs answer as the whole bodies.
        for lightening in [false, true] {
            let (_, p) = test_support::design_with(crate::design::DesignInput {
                lightening: Some(lightening),
                ..Default::default()
            });
            let scene = ModuleScene::new(&p, 90.0).unwrap();
            let mut touching = 0;
            for k in -20..=20 {
                for m in -20..=20 {
                    let (pitch, yaw) = (4.5 * k as f64, 4.5 * m as f64);
                    for pair in [(0, 1), (0, 2), (1, 2)] {
                        let (whole, parts) = whole_and_parts(&scene, pair, pitch, yaw);
                        assert_eq!(whole, parts, "{pair:?} at pitch {pitch}, yaw {yaw}");
                        touching += whole as usize;
                    }
                }
            }
            assert!(touching > 50, "{touching} touching poses");
            // Where the sweeps stop on the casings, either side of contact.
            let r = check_range_of_motion(
                &test_support::design_with(crate::design::DesignInput {
                    lightening: Some(lightening),
                    ..Default::default()
                })
                .0,
                &p,
                &CheckOptions::default(),
            )
            .unwrap();
            for s in &r.sweeps {
                for f in [1.0, 1.0 + 1e-3] {
                    let (pitch, yaw) = (s.limit_deg[0] * f, s.limit_deg[1] * f);
                    for pair in [(0, 1), (0, 2), (1, 2)] {
                        let (whole, parts) = whole_and_parts(&scene, pair, pitch, yaw);
                        assert_eq!(whole, parts, "{pair:?} at {pitch}, {yaw}");
                    }
                }
            }
            // The pins turn in their bores, clear at every angle: the
            // cross's pairs keep few or none of their triangles.
            for (pair, cut) in &scene.parts {
                let kept = cut.as_ref().map_or(0, |(a, b)| {
                    a.as_trimesh().unwrap().indices().len()
                        + b.as_trimesh().unwrap().indices().len()
                });
                eprintln!("lightening {lightening}: pair {pair:?} keeps {kept} triangles");
                if pair.1 == 2 {
                    assert!(kept < 200, "{pair:?} keeps {kept}");
                }
            }
        }
    }

    #[test]
    fn reference_reaches_the_gait_angle_both_ways_on_pitch() {
        let (d, p) = test_support::reference();
        let r = check_range_of_motion(&d, &p, &CheckOptions::default()).unwrap();
        for s in &r.results {
            eprintln!("{} {:.2} {}", s.name, s.value, s.detail);
        }
        assert!(
            r.pitch_range_deg[1] >= 45.0 && r.pitch_range_deg[0] <= -45.0,
            "{:?}",
            r.pitch_range_deg
        );
        assert!(r.collision_queries > 100);
        // Every limit below the sweep maximum names what touches.
        for s in &r.sweeps {
            if s.limit_deg[0].abs().max(s.limit_deg[1].abs()) < 89.99 {
                assert!(s.first_contact.is_some(), "{}", s.name);
            }
        }
    }

    #[test]
    fn casings_too_close_to_the_joint_fail_the_pitch_range() {
        // A design laid out for 20° of joint range (its casings sit close
        // to the joint) checked against the 45° gait angle.
        let (d, p) = test_support::design_with(crate::design::DesignInput {
            joint_range_deg: Some(20.0),
            ..Default::default()
        });
        let r = check_range_of_motion(&d, &p, &CheckOptions::default()).unwrap();
        let pos = r
            .results
            .iter()
            .find(|c| c.name == "rom_pitch_positive")
            .unwrap();
        assert!(!pos.pass, "{pos:?}");
        assert_eq!(pos.limit, 45.0);
        assert!(pos.value < 45.0 && pos.value > 20.0, "{pos:?}");
        assert!(pos.detail.contains("touches"), "{pos:?}");
    }
}
