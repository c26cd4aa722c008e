//! Layout: where every pocket, lug, rod and feature goes, computed from the
//! resolved design alone (numbers only; the solids are built from this in
//! `casing.rs` and `cross.rs`).
//!
//! Arrangement (module frame, mm; see `model.rs`):
//! - Each servo drives the joint next to it with its lever point on the
//!   *other* joint's axis, so each linkage sees one joint only. The pitch
//!   servo (casing 1) pushes a lever point on casing 2 straight above the
//!   joint centre, on the yaw axis: turning the yaw joint does not move it.
//!   The yaw servo (casing 2) pushes a lever point on casing 1 on the pitch
//!   axis, outboard of casing 1's +y lug: turning the pitch joint does not
//!   move it. (A rod from one casing to the other anywhere else is coupled
//!   to both joints.)
//! - Both servos stand upright (case length along x, the mounting ears
//!   overhanging along x, output shaft up along z), so each horn turns in a
//!   horizontal plane at the top of its pocket, in a recess open to the top.
//!   At neutral each horn points across the body (pitch horn to -y, yaw horn
//!   to +y): its ball link moves along x, as the lever point does.
//!   A short pitch servo hangs on its ears above the floor (its pocket still
//!   runs down to it), as high as its rod needs to clear casing 2's upper
//!   lug when the joint pitches down, its horn at most just under the top.
//!   A servo without ears (a smart serial servo, whose ear span is its case)
//!   stands on the bottom of its pocket instead, raised on the floor where
//!   its rod needs, screwed from below through the floor into its case.
//! - A tall servo's pitch lever ball rises on its bracket until its rod,
//!   steep from the high horn, meets the lever arm at a working angle over
//!   the range, the servo within its travel and the rod clear of the case
//!   (the horn longer by the drive ratio, casing 1 further from the joint);
//!   casing 1 also starts far enough out that the bodies' tall end faces
//!   pass each other at the corners.
//! - The lever arm is as short as the lugs allow (lug face, a gap, the ball);
//!   the horn arm is that over the drive ratio travel / (range + margin), so
//!   the servo's travel covers the sized range.
//! - Casing 1 also carries the battery standing on edge; casing 2 the board
//!   standing on edge with the switch above it, lever up out of the top.
//!   Pockets run in a row along x, separated by walls of the wall thickness;
//!   each servo stands against the side away from its rod.
//! - Every pocket, recess and rod notch opens to +z (the stage-1 pull).

use crate::design::{DesignError, ResolvedDesign};

/// Horn arm thickness, mm (typical micro-servo horn) \[estimate\].
pub const HORN_THICKNESS_MM: f64 = 1.5;
/// Ball-link centre below the horn's underside, mm (3/16 in ball on a
/// screw through the horn) [estimate].
const BALL_OFFSET_MM: f64 = 3.0;
/// Ball-link ball radius, mm (3/16 in ball, shared/reference/components.md).
pub const BALL_RADIUS_MM: f64 = 2.38;
/// Push-rod diameter, mm (M1.6 threaded rod, in the M1.3-M2 range).
pub const ROD_DIAMETER_MM: f64 = 1.6;
/// Horn hub radius, mm.
pub const HUB_RADIUS_MM: f64 = 3.5;
/// Horn arm width, mm.
pub const HORN_WIDTH_MM: f64 = 4.0;
/// 0-80 tap drill (3/64 in), mm: mounting holes the screws thread into.
pub const TAP_DRILL_0_80_MM: f64 = 1.191;
/// Depth of a drilled mounting hole below the ear or board face, mm.
const MOUNT_HOLE_DEPTH_MM: f64 = 6.0;
/// Alignment boss radius and length, mm; socket clearance, mm.
const BOSS_RADIUS_MM: f64 = 4.0;
const BOSS_LENGTH_MM: f64 = 4.0;
const SOCKET_CLEARANCE_MM: f64 = 0.2;
/// Extra joint range, degrees, the yoke and linkages are sized for beyond
/// the required range.
const RANGE_MARGIN_DEG: f64 = 5.0;
/// Half size of the bracket that carries a lever point's ball stud, mm
/// (the 1.19 mm tap drill with 1.4 mm of material each side).
pub const LEVER_BOSS_RADIUS_MM: f64 = 2.0;
/// Depth of material a lever's ball stud threads into, mm [estimate].
const STUD_BLOCK_MM: f64 = 3.0;
/// Extra angle, degrees, the combined (pitch and yaw together) corners are
/// cleared for beyond the required range.
const CORNER_MARGIN_DEG: f64 = 1.5;
/// Smallest angle, degrees, the layout lets a push-rod meet its lever arm
/// at over the required range (the linkage check's default limit, 20 deg,
/// and a degree for the check's own sampling).
const MIN_TRANSMISSION_ANGLE_DEG: f64 = 21.0;
/// Least gap between a push-rod's surface and its servo's case or ears at
/// neutral, mm (a tall servo's steep rod crosses its case's near end).
const ROD_SERVO_GAP_MM: f64 = 0.5;
/// Step, mm, by which a tall servo's pitch lever ball rises on its bracket.
const LEVER_RAISE_STEP_MM: f64 = 0.25;
/// Gap between a lever ball and the lug or bracket face next to it, mm.
const LEVER_GAP_MM: f64 = 0.5;
/// Longest horn arm allowed, mm. A micro servo's own long arm reaches
/// 14-15 mm to its outer hole (shared/reference/components.md); beyond that
/// the horn is a crank screwed to the round horn, which stiffness and the
/// spline's torque limit keep short \[estimate\].
pub const MAX_HORN_RADIUS_MM: f64 = 25.0;

/// An axis-aligned box given by its ranges, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxPlan {
    /// x range.
    pub x: [f64; 2],
    /// y range.
    pub y: [f64; 2],
    /// z range.
    pub z: [f64; 2],
}

impl BoxPlan {
    /// Grown by `d` on every side.
    pub fn grown(&self, d: f64) -> BoxPlan {
        BoxPlan {
            x: [self.x[0] - d, self.x[1] + d],
            y: [self.y[0] - d, self.y[1] + d],
            z: [self.z[0] - d, self.z[1] + d],
        }
    }
    /// Distance from `q` to the box (0 inside), mm.
    pub fn distance(&self, q: [f64; 3]) -> f64 {
        let gap = |r: [f64; 2], v: f64| (r[0] - v).max(v - r[1]).max(0.0);
        let d = [gap(self.x, q[0]), gap(self.y, q[1]), gap(self.z, q[2])];
        dot(d, d).sqrt()
    }
    /// Centre point.
    pub fn center(&self) -> [f64; 3] {
        [
            0.5 * (self.x[0] + self.x[1]),
            0.5 * (self.y[0] + self.y[1]),
            0.5 * (self.z[0] + self.z[1]),
        ]
    }
}

/// A drilled hole: centre of its mouth, axis and signed depth along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HolePlan {
    /// Point on the hole axis at the mouth, mm.
    pub mouth: [f64; 3],
    /// Axis index (0 x, 1 y, 2 z).
    pub axis: usize,
    /// Signed extent along the axis from the mouth (into the material), mm.
    pub depth: f64,
    /// Diameter, mm.
    pub diameter: f64,
}

/// A servo standing upright in its pocket, with its horn and rod clearances.
#[derive(Debug, Clone, PartialEq)]
pub struct ServoPlan {
    /// Case body.
    pub body: BoxPlan,
    /// The body's pocket: the body grown by the clearance, from the casing
    /// floor up (a servo seated above the floor hangs on its ears); for a
    /// servo without ears, from the clearance under its case (one seated
    /// above the floor stands on the floor left under it).
    pub pocket: BoxPlan,
    /// The two ears, one at each end of the case; none for a servo whose
    /// ear span does not exceed its case (a smart serial servo, screwed
    /// through its own case).
    pub ears: Vec<BoxPlan>,
    /// Height of the ears' underside (for a servo without ears, of the
    /// flange its catalog entry describes), mm.
    pub ear_underside: f64,
    /// Centre of the circle the horn's ball-link centre turns on.
    pub shaft: [f64; 3],
    /// Top of the output spline (the horn's underside), mm.
    pub spline_top: f64,
    /// Horn direction at neutral along y: +1 or -1.
    pub horn_dir: f64,
    /// Horn radius (shaft to ball-link centre), mm.
    pub horn_r: f64,
    /// Recess at the top of the casing the horn and its ball turn in.
    pub horn_recess: BoxPlan,
    /// Notch the rod passes through, open to the top and the side.
    pub rod_notch: BoxPlan,
    /// Mounting holes, one per ear (vertical, drilled down from the ear
    /// slot); for a servo without ears, two drilled up through the floor
    /// under its case for screws into the case's own holes.
    pub holes: [HolePlan; 2],
}

/// The whole module laid out, mm.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Pocket clearance per side.
    pub clearance: f64,
    /// Wall thickness.
    pub wall: f64,
    /// Pin radius in the cross.
    pub pin_r: f64,
    /// Radius of the cross's pins as cast: the bore less the pin-interface
    /// clearance a release sleeve holds during the second shot.
    pub cast_pin_r: f64,
    /// Bore radius in the lugs.
    pub bore_r: f64,
    /// Lug end radius around the pin axis (bore plus a wall).
    pub lug_r: f64,
    /// Cross centre block half edge.
    pub cross_half: f64,
    /// Joint centre to lug inner face.
    pub lug_inner: f64,
    /// Lug thickness.
    pub lug_t: f64,
    /// Half width of the bar joining a lug's disc to its body.
    pub lug_bar_half: f64,
    /// Joint centre to casing 1's body (x = -d1).
    pub d1: f64,
    /// Joint centre to casing 2's body (x = +d2).
    pub d2: f64,
    /// Inner width of the pockets.
    pub width_in: f64,
    /// Outer body width.
    pub width: f64,
    /// Body bottom and top.
    pub z: [f64; 2],
    /// Casing 1 tail face x.
    pub tail_x: f64,
    /// Head face x.
    pub head_x: f64,
    /// Pitch lever arm: pitch axis to the pitch lever ball centre.
    pub lever_arm_pitch: f64,
    /// Yaw lever arm: yaw axis to the yaw lever ball centre.
    pub lever_arm_yaw: f64,
    /// Pitch servo (casing 1).
    pub servo_pitch: ServoPlan,
    /// Yaw servo (casing 2).
    pub servo_yaw: ServoPlan,
    /// Battery body (casing 1).
    pub battery: BoxPlan,
    /// Board body (casing 2).
    pub board: BoxPlan,
    /// Board mounting holes.
    pub board_holes: [HolePlan; 2],
    /// Switch body (casing 2); the lever stands up out of the top.
    pub switch: BoxPlan,
    /// Switch lever length and radius.
    pub lever: (f64, f64),
    /// Pitch lever point, on casing 2 above the joint centre (yaw axis).
    pub lever_pitch: [f64; 3],
    /// Yaw lever point, on casing 1 on the pitch axis.
    pub lever_yaw: [f64; 3],
    /// Casing 2's bracket carrying the pitch lever's ball stud beside the
    /// ball, from the body over the upper lug to just behind the joint centre.
    pub pitch_bracket: BoxPlan,
    /// Its stud hole (through, along y).
    pub pitch_stud: HolePlan,
    /// z range of casing 1's bracket under the yaw lever's ball.
    pub yaw_post_z: [f64; 2],
    /// Casing 1's bracket from its end face to just past the pitch axis,
    /// carrying the yaw lever's ball stud (vertical) under the ball.
    pub yaw_bracket: BoxPlan,
    /// The pad joining the yaw bracket to casing 1's side.
    pub yaw_bracket_pad: BoxPlan,
    /// Its stud hole (blind, down along z).
    pub yaw_stud: HolePlan,
    /// Boss radius, length; socket radius, depth.
    pub boss: (f64, f64),
    /// Socket radius and depth.
    pub socket: (f64, f64),
    /// z of the alignment boss and socket axis.
    pub align_z: f64,
    /// Joint range the linkages and yoke are sized for, degrees.
    pub sized_range_deg: f64,
    /// Lightening cuts of casing 1 (empty with lightening off).
    pub lightening_1: Vec<LighteningCut>,
    /// Lightening cuts of casing 2.
    pub lightening_2: Vec<LighteningCut>,
}

/// One lightening cut: a box of material removed, open along the pull
/// (to +z, or through the floor), so the casing's two-piece mold forms it.
#[derive(Debug, Clone, PartialEq)]
pub struct LighteningCut {
    /// Feature name, e.g. `pitch_side_pocket`.
    pub name: String,
    /// The box removed.
    pub cut: BoxPlan,
}

/// What the lightening of one casing half needs to know.
struct LighteningSite<'a> {
    /// Feature name prefix (`pitch`, `yaw`).
    prefix: &'a str,
    /// The servo the half carries.
    servo: &'a ServoPlan,
    /// The servo pocket's x range, ears included.
    servo_x: [f64; 2],
    /// The other component pockets (main boxes, clearance included).
    pockets: Vec<(&'a str, BoxPlan)>,
}

/// The lightening cuts of one casing half. Every cut leaves at least
/// `m` (the lightening margin, at least the cutter diameter) to any pocket
/// and every rib or ledge it leaves is `m` wide:
/// - a side pocket beside the servo on its horn side, from the floor up and
///   open to the top: the block there only carried the horn recess floor;
///   a rib of `m` stays between it and the servo pocket;
/// - a window through the outer wall beside that side pocket, open to the
///   top, above a lip of `m` over the floor, `m` short of each end wall;
/// - a window through the wall on the servo's other side above its ears
///   (the ears, screwed down, hold the servo; the wall below them locates it);
/// - a window through the floor under each pocket, leaving a ledge of `m`.
///
/// Each cut is open to +z or through the floor along z: the stage-1 mold
/// halves form it as they form the pockets. A cut narrower than the cutter
/// (a narrow pocket's floor window) is left out.
fn lightening_cuts(l: &Layout, site: &LighteningSite, m: f64, cutter: f64) -> Vec<LighteningCut> {
    let s = site.servo;
    let c = l.clearance;
    let (w_in, w) = (0.5 * l.width_in, 0.5 * l.width);
    let floor_top = l.z[0] + l.wall;
    let top = l.z[1] + 1.0;
    let horn = s.horn_dir;
    let servo_pocket = s.pocket;
    // A y range `a..b` from the centre line on one side (+1 the horn's),
    // as a sorted pair; empty (dropped below) when `a >= b`.
    let side = |sign: f64, a: f64, b: f64| {
        if a < b {
            sorted(sign * horn * a, sign * horn * b)
        } else {
            [0.0, 0.0]
        }
    };
    let rib_edge = if horn > 0.0 {
        servo_pocket.y[1] + m
    } else {
        -(servo_pocket.y[0] - m)
    };
    let mut cuts = Vec::new();
    // The side pocket, and the window beside it only where it exists (a
    // window without it would leave a sliver of the wall inside).
    if w_in - rib_edge >= cutter {
        cuts.push((
            "side_pocket",
            BoxPlan {
                x: site.servo_x,
                y: side(1.0, rib_edge, w_in),
                z: [floor_top, top],
            },
        ));
        cuts.push((
            "side_window",
            BoxPlan {
                x: [site.servo_x[0] + m, site.servo_x[1] - m],
                y: side(1.0, w_in - 0.5, w + 1.0),
                z: [floor_top + m, top],
            },
        ));
    }
    // The servo stands against the other side's wall (see `servo_plan`).
    if (servo_pocket.y[0] + w_in).abs() < 1e-9 || (servo_pocket.y[1] - w_in).abs() < 1e-9 {
        cuts.push((
            "wall_window",
            BoxPlan {
                x: [servo_pocket.x[0] + m, servo_pocket.x[1] - m],
                y: side(-1.0, w_in - 0.5, w + 1.0),
                z: [s.ear_underside, top],
            },
        ));
    }
    let floor = |p: &BoxPlan| BoxPlan {
        x: [p.x[0] + m, p.x[1] - m],
        y: [p.y[0] + m, p.y[1] - m],
        z: [l.z[0] - 1.0, floor_top + 1.0],
    };
    // The floor under a servo without ears carries its screws: no window.
    if !s.ears.is_empty() {
        cuts.push(("servo_floor_window", floor(&servo_pocket)));
    }
    let mut named: Vec<LighteningCut> = cuts
        .into_iter()
        .map(|(n, b)| LighteningCut {
            name: format!("{}_{n}", site.prefix),
            cut: b,
        })
        .collect();
    for (n, p) in &site.pockets {
        named.push(LighteningCut {
            name: format!("{n}_floor_window"),
            cut: floor(&p.grown(c)),
        });
    }
    named.retain(|k| {
        let b = &k.cut;
        b.x[1] - b.x[0] >= cutter && b.y[1] - b.y[0] >= cutter && b.z[1] > b.z[0]
    });
    named
}

/// Smallest distance from the joint centre to a casing body end face so
/// that, turned by up to `max_deg`, no point of the face within the band
/// |v| <= `band` comes nearer than `obstacle` along x: the band is the other
/// half's lugs (or the cross), which reach `obstacle` from the axis.
fn clear_distance(band: f64, obstacle: f64, gap: f64, max_deg: f64) -> f64 {
    // A face point at distance D along x and s across, turned by θ, lies at
    // x' = D cosθ - s sinθ, v' = D sinθ + s cosθ. The worst point in the
    // band has v' = band + gap, so x' >= obstacle + gap needs
    // D >= (obstacle + gap) cosθ + (band + gap) sinθ.
    let steps = 200;
    (0..=steps)
        .map(|i| (max_deg * i as f64 / steps as f64).to_radians())
        .map(|th| (obstacle + gap) * th.cos() + (band + gap) * th.sin())
        .fold(obstacle + gap, f64::max)
}

/// Half width of the bar that joins a lug's disc to its body, mm: narrow
/// enough that with both joints turned by `max_deg` the two halves' bars
/// stay `gap` apart. A bar edge at half width w, turned by θ about its own
/// pin axis, enters the other half's lug band (from `lug_inner` out) only
/// beyond x' = -lug_inner cotθ + w / sinθ; the other half's bar mirrors it,
/// so w <= lug_inner cosθ - (gap / 2) sinθ keeps them apart. Never wider than
/// the disc.
fn lug_bar_half(lug_inner: f64, lug_r: f64, gap: f64, max_deg: f64) -> f64 {
    let (s, c) = max_deg.to_radians().sin_cos();
    (lug_inner * c - 0.5 * gap * s).min(lug_r)
}

/// Which half a feature belongs to, for [`combined_reach`].
#[derive(Clone, Copy)]
enum Half {
    One,
    Two,
}

/// The (pitch, yaw) poses, radians, the halves are cleared for: one joint
/// turned up to ±`max_deg`, or both up to ±`corner_deg` together.
fn poses(max_deg: f64, corner_deg: f64) -> Vec<(f64, f64)> {
    let n = 24;
    let span = |m: f64| -> Vec<f64> {
        (-n..=n)
            .map(|i| (m * i as f64 / n as f64).to_radians())
            .collect()
    };
    let (single, both) = (span(max_deg), span(corner_deg));
    single
        .iter()
        .flat_map(|&a| [(a, 0.0), (0.0, a)])
        .chain(both.iter().flat_map(|&a| both.iter().map(move |&b| (a, b))))
        .collect()
}

/// The two casing bodies' end faces: their height range, half width and
/// the radius their vertical edges are rounded to, mm.
struct BodyEnds {
    z: [f64; 2],
    half_width: f64,
    corner_r: f64,
}

impl BodyEnds {
    /// Points along an end face's top and bottom edges, rounded corners
    /// included, as (distance behind the face along x, y, z), mm.
    fn edge_points(&self) -> Vec<[f64; 3]> {
        let r = self.corner_r;
        let mut pts = Vec::new();
        for &z in &self.z {
            for i in 0..=8 {
                let f = (90.0 * i as f64 / 8.0f64).to_radians();
                for side in [-1.0, 1.0] {
                    pts.push([
                        r - r * f.cos(),
                        side * (self.half_width - r + r * f.sin()),
                        z,
                    ]);
                }
            }
        }
        pts
    }

    /// Whether, with the end faces at `d1` (casing 1) and `d2` (casing 2)
    /// from the joint centre, no edge point of either face comes within
    /// `gap` of the other body over the `poses` (pitch θ turning casing 1
    /// about y, yaw ψ casing 2 about z, as in [`combined_reach`]).
    fn clear(&self, d1: f64, d2: f64, gap: f64, poses: &[(f64, f64)]) -> bool {
        let hw = self.half_width + gap;
        let inside = |x_beyond: f64, y: f64, z: f64| {
            x_beyond > -gap && y.abs() < hw && z > self.z[0] - gap && z < self.z[1] + gap
        };
        let pts = self.edge_points();
        poses.iter().all(|&(th, ps)| {
            let (st, ct) = th.sin_cos();
            let (sp, cp) = ps.sin_cos();
            pts.iter().all(|&[behind, y, z]| {
                // Casing 1's edge point in casing 2's frame.
                let x1 = -d1 - behind;
                let (x, zw) = (x1 * ct + z * st, -x1 * st + z * ct);
                let (x2, y2) = (x * cp + y * sp, -x * sp + y * cp);
                // Casing 2's edge point in casing 1's frame.
                let x2b = d2 + behind;
                let (xw, yw) = (x2b * cp - y * sp, x2b * sp + y * cp);
                let (x1b, z1b) = (xw * ct - z * st, xw * st + z * ct);
                !inside(x2 - d2, y2, zw) && !inside(-d1 - x1b, yw, z1b)
            })
        })
    }

    /// Smallest distance from the joint centre to casing 1's end face, mm,
    /// from `from` up in 0.1 mm steps, with casing 2's at `d2`, that keeps
    /// the bodies [`BodyEnds::clear`] over the corner poses; `from` when it
    /// already does.
    fn casing_1_clear(&self, from: f64, d2: f64, gap: f64, max_deg: f64, corner_deg: f64) -> f64 {
        let poses = poses(max_deg, corner_deg);
        (0..400)
            .map(|k| from + 0.1 * k as f64)
            .find(|&d1| self.clear(d1, d2, gap, &poses))
            .unwrap_or(from + 40.0)
    }
}

/// Largest reach of the corners of `b` (a feature of `half`) towards the
/// other half's end face, over every pose with one joint turned up to
/// ±`max_deg` or both up to ±`corner_deg` together: the other half's body
/// must start beyond it. With the cross held still, casing 1 turns by θ
/// about y and casing 2 by ψ about z.
fn combined_reach(b: &BoxPlan, half: Half, max_deg: f64, corner_deg: f64) -> f64 {
    let poses = poses(max_deg, corner_deg);
    let mut reach = f64::MIN;
    for &x in &b.x {
        for &y in &b.y {
            for &z in &b.z {
                for &(th, ps) in &poses {
                    let (st, ct) = th.sin_cos();
                    let (sp, cp) = ps.sin_cos();
                    reach = reach.max(match half {
                        // Turn by θ about y, then into casing 2's frame.
                        Half::One => {
                            let (xr, yr) = (x * ct + z * st, y);
                            xr * cp + yr * sp
                        }
                        // Turn by ψ about z, then into casing 1's frame.
                        Half::Two => {
                            let (xr, zr) = (x * cp - y * sp, z);
                            -(xr * ct - zr * st)
                        }
                    });
                }
            }
        }
    }
    reach
}

struct Row {
    x: f64,
    step: f64,
    wall: f64,
}

impl Row {
    /// Next pocket of length `len` along the row, after a wall.
    fn pocket(&mut self, len: f64) -> [f64; 2] {
        let a = self.x + self.step * self.wall;
        let b = a + self.step * len;
        self.x = b;
        if self.step > 0.0 {
            [a, b]
        } else {
            [b, a]
        }
    }
}

/// Where the rod of one servo runs, in the servo casing's frame: the lever
/// point over the sized joint range and the horn ball over the servo travel.
struct RodSweep {
    /// Lever ball centres.
    lever: Vec<[f64; 3]>,
    /// Horn ball centres.
    horn: Vec<[f64; 3]>,
}

impl RodSweep {
    /// Bounding box of every rod position's points beyond the casing's end
    /// face (|x| >= `face`), or `None` when the rod never enters the casing.
    fn inside_box(&self, face: f64) -> Option<BoxPlan> {
        let mut b = BoxPlan {
            x: [f64::MAX, f64::MIN],
            y: [f64::MAX, f64::MIN],
            z: [f64::MAX, f64::MIN],
        };
        let mut any = false;
        for l in &self.lever {
            for h in &self.horn {
                for k in 0..=40 {
                    let s = k as f64 / 40.0;
                    let p = [0, 1, 2].map(|i| l[i] + s * (h[i] - l[i]));
                    if p[0].abs() < face {
                        continue;
                    }
                    any = true;
                    for (r, v) in [&mut b.x, &mut b.y, &mut b.z].into_iter().zip(p) {
                        r[0] = r[0].min(v);
                        r[1] = r[1].max(v);
                    }
                }
            }
        }
        any.then_some(b)
    }
}

/// Inputs of one upright servo's plan.
struct ServoSite {
    /// Pocket x range (ears included).
    pocket_x: [f64; 2],
    /// +1 when the joint is at larger x (casing 1), -1 otherwise.
    toward_joint: f64,
    /// Horn direction at neutral along y.
    horn_dir: f64,
    /// Case bottom z.
    seat: f64,
    /// Floor top z (the pocket's bottom).
    floor: f64,
    /// Lever ball centres over the sized range, in this casing's frame.
    lever_path: Vec<[f64; 3]>,
    /// The casing's end face distance from the joint centre.
    face: f64,
    /// Casing top z (cuts open above it).
    top: f64,
}

fn servo_plan(
    d: &ResolvedDesign,
    site: ServoSite,
    width_in: f64,
    width: f64,
    horn_r: f64,
    sized_deg: f64,
) -> ServoPlan {
    let s = &d.servo;
    let c = d.component_clearance_mm;
    let [len, wid, hgt] = s.body_mm;
    let over = 0.5 * (s.ear_span_mm - len);
    let x0 = site.pocket_x[0] + c + over;
    // The case stands against the side away from its horn, leaving the
    // other side for the rod.
    let y_off = -site.horn_dir * (0.5 * width_in - c - 0.5 * wid).max(0.0);
    let body = BoxPlan {
        x: [x0, x0 + len],
        y: [y_off - 0.5 * wid, y_off + 0.5 * wid],
        z: [site.seat, site.seat + hgt],
    };
    let mut pocket_box = body.grown(c);
    let ear_z = [
        site.seat + s.ear_underside_z_mm,
        site.seat + s.ear_underside_z_mm + s.ear_thickness_mm,
    ];
    let (ears, holes) = if s.has_ears() {
        pocket_box.z[0] = site.floor;
        let ears = [[x0 - over, x0], [x0 + len, x0 + len + over]].map(|x| BoxPlan {
            x,
            y: body.y,
            z: ear_z,
        });
        // Screws go down through the ears into the casing below the ear slots.
        let holes = [x0 - 0.5 * over, x0 + len + 0.5 * over].map(|x| HolePlan {
            mouth: [x, y_off, ear_z[0] - c],
            axis: 2,
            depth: -MOUNT_HOLE_DEPTH_MM,
            diameter: TAP_DRILL_0_80_MM,
        });
        (ears.to_vec(), holes)
    } else {
        // No ears: the case stands on the bottom of its pocket (the floor,
        // or the floor left under it when it is seated higher) and two
        // screws come up through the casing bottom into the case's own
        // holes, of the catalog's hole diameter, a quarter of the case
        // length in from each end [estimate: the catalog gives no hole
        // positions]. Each hole runs 1 mm on into the pocket (no face
        // shared with the pocket's bottom).
        let bottom = site.floor - d.wall_mm;
        let holes = [x0 + 0.25 * len, x0 + 0.75 * len].map(|x| HolePlan {
            mouth: [x, y_off, bottom],
            axis: 2,
            depth: pocket_box.z[0] - bottom + 1.0,
            diameter: s.mount_hole_diameter_mm,
        });
        (Vec::new(), holes)
    };
    // The shaft sits at the case end nearer the joint.
    let xs = if site.toward_joint > 0.0 {
        x0 + len - s.shaft_from_near_end_mm
    } else {
        x0 + s.shaft_from_near_end_mm
    };
    let spline_top = site.seat + s.shaft_top_z_mm;
    let shaft = [xs, y_off, spline_top - BALL_OFFSET_MM];
    let travel = s.travel_deg.to_radians();
    // The rod follows the horn as far as the sized joint range turns it (a
    // servo with more travel than that, its horn arm no longer than the
    // lever arm, turns about as far as the joint, plus the range margin
    // for the linkage's nonlinearity), at most over the servo's travel.
    let turned = travel.min((sized_deg + RANGE_MARGIN_DEG).to_radians());
    let horn: Vec<[f64; 3]> = (-20..=20)
        .map(|i| turned * i as f64 / 20.0)
        .map(|a| {
            [
                xs - site.horn_dir * horn_r * a.sin(),
                y_off + site.horn_dir * horn_r * a.cos(),
                shaft[2],
            ]
        })
        .collect();
    // The horn and its ball turn in a recess over the servo pocket, through
    // the side wall on the horn's side.
    let reach = horn_r * travel.sin() + BALL_RADIUS_MM + c;
    let pocket = [site.pocket_x[0] + c, site.pocket_x[1] - c];
    let outside = 0.5 * width + 1.0;
    let near = y_off - site.horn_dir * (HUB_RADIUS_MM + c);
    // Towards the joint the horn may swing past the pocket: the recess then
    // runs out through the end wall (nothing thinner than a wall is left).
    let (mut x_lo, mut x_hi) = ((xs - reach).max(pocket[0]), (xs + reach).min(pocket[1]));
    if site.toward_joint < 0.0 && xs - reach < pocket[0] {
        x_lo = site.face - 1.0;
    }
    if site.toward_joint > 0.0 && xs + reach > pocket[1] {
        x_hi = -site.face + 1.0;
    }
    // Away from the joint a long horn on a servo with a wide travel may
    // swing past the pocket too: the recess then runs through the wall
    // into the next pocket, 1 mm on (again no sliver of the wall is left).
    if site.toward_joint > 0.0 && xs - reach < pocket[0] {
        x_lo = site.pocket_x[0] - d.wall_mm - 1.0;
    }
    if site.toward_joint < 0.0 && xs + reach > pocket[1] {
        x_hi = site.pocket_x[1] + d.wall_mm + 1.0;
    }
    let horn_recess = BoxPlan {
        x: [x_lo, x_hi],
        y: sorted(near, site.horn_dir * outside),
        z: [shaft[2] - BALL_RADIUS_MM - c, site.top + 1.0],
    };
    // The rod's notch: every rod position inside the casing, grown by the
    // rod radius and the clearance, opened to the top and out of the side.
    let sweep = RodSweep {
        lever: site.lever_path,
        horn,
    };
    let grow = 0.5 * ROD_DIAMETER_MM + c;
    let rod_notch = match sweep.inside_box(site.face) {
        Some(b) => {
            let inner = if site.horn_dir > 0.0 {
                b.y[0] - grow
            } else {
                b.y[1] + grow
            };
            let x = [b.x[0] - grow, b.x[1] + grow];
            let inner = notch_inner_edge(inner, x, &pocket_box, site.horn_dir, d.wall_mm);
            BoxPlan {
                x,
                y: sorted(inner, site.horn_dir * outside),
                z: [b.z[0] - grow, site.top + 1.0],
            }
        }
        None => horn_recess,
    };
    ServoPlan {
        body,
        pocket: pocket_box,
        ears,
        ear_underside: ear_z[0],
        shaft,
        spline_top,
        horn_dir: site.horn_dir,
        horn_r,
        horn_recess,
        rod_notch,
        holes,
    }
}

/// The rod notch's inner edge (y), given the edge the rod's sweep needs:
/// where that would leave a web thinner than a wall between the notch and
/// the servo pocket beside it (a narrow servo standing against the far
/// wall), the notch runs into the pocket instead, as it does beside a
/// wider servo; a web that thin could not be milled into the mold, and
/// carries nothing the ears and the far wall do not.
fn notch_inner_edge(
    inner: f64,
    notch_x: [f64; 2],
    pocket: &BoxPlan,
    horn_dir: f64,
    wall: f64,
) -> f64 {
    let near_face = if horn_dir > 0.0 {
        pocket.y[1]
    } else {
        pocket.y[0]
    };
    let web = horn_dir * (inner - near_face);
    let beside = notch_x[0] < pocket.x[1] && notch_x[1] > pocket.x[0];
    if beside && web > 0.0 && web < wall {
        // 1 mm into the pocket, so the two cuts share no face.
        near_face - horn_dir
    } else {
        inner
    }
}

fn sorted(a: f64, b: f64) -> [f64; 2] {
    [a.min(b), a.max(b)]
}

/// Lever ball centres of a lever point turned about `axis` (1 = y, 2 = z)
/// by ±`max_deg`, seen from the other half.
fn lever_path(p: [f64; 3], axis: usize, max_deg: f64) -> Vec<[f64; 3]> {
    (-20..=20)
        .map(|i| (max_deg * i as f64 / 20.0).to_radians())
        .map(|t| {
            let (s, c) = t.sin_cos();
            match axis {
                1 => [p[0] * c + p[2] * s, p[1], -p[0] * s + p[2] * c],
                _ => [p[0] * c - p[1] * s, p[0] * s + p[1] * c, p[2]],
            }
        })
        .collect()
}

/// A yoke lug of the other half seen by a rod: a disc of radius `r` about
/// that half's pin axis (z here), between heights `z`.
struct LugDisc {
    r: f64,
    z: [f64; 2],
}

impl LugDisc {
    /// Distance from `q` to the disc (0 inside).
    fn distance(&self, q: [f64; 3]) -> f64 {
        let radial = ((q[0] * q[0] + q[1] * q[1]).sqrt() - self.r).max(0.0);
        let axial = (q[2] - self.z[1]).max(self.z[0] - q[2]).max(0.0);
        radial.hypot(axial)
    }
}

/// `v` turned by `t` radians about y (the pitch axis).
fn turned_about_y(v: [f64; 3], t: f64) -> [f64; 3] {
    let (s, c) = t.sin_cos();
    [v[0] * c + v[2] * s, v[1], -v[0] * s + v[2] * c]
}

/// Nearest distance of the pitch rod to casing 2's upper lug with the joint
/// pitched by every angle up to ±`max_deg` (0.5 deg steps) the servo's
/// travel reaches, the horn turned to the angle that keeps the rod at its
/// neutral length (the circle-sphere intersection nearest neutral). The rod
/// runs between its ball links, short of each ball centre by the ball
/// radius, as in the range-of-motion check. Casing 1 (the horn) turns by θ
/// about y; the lever ball on casing 2 stands still.
fn pitch_rod_lug_distance(
    s: &ServoPlan,
    travel_deg: f64,
    lever: [f64; 3],
    lug: &LugDisc,
    max_deg: f64,
) -> f64 {
    let length = dist(horn_ball(s, 0.0), lever);
    let mut nearest = f64::INFINITY;
    for sign in [-1.0, 1.0] {
        for i in 0..=(2.0 * max_deg).ceil() as usize {
            let th = sign * (0.5 * i as f64).min(max_deg).to_radians();
            let Some(a) = pitch_horn_angle(s, lever, length, th) else {
                break; // past a toggle: the linkage stops the joint first
            };
            if a.abs() > travel_deg.to_radians() {
                break; // the servo's travel stops the joint first
            }
            let h = turned_about_y(horn_ball(s, a), th);
            let u = [0, 1, 2].map(|j| (h[j] - lever[j]) / length);
            let span = length - 2.0 * BALL_RADIUS_MM;
            for k in 0..=64 {
                let t = BALL_RADIUS_MM + span * k as f64 / 64.0;
                nearest = nearest.min(lug.distance([0, 1, 2].map(|j| lever[j] + t * u[j])));
            }
        }
    }
    nearest - 0.5 * ROD_DIAMETER_MM
}

/// The horn ball-link centre of `s` turned by `a` radians, in its casing's
/// frame.
fn horn_ball(s: &ServoPlan, a: f64) -> [f64; 3] {
    let (c, r, hd) = (s.shaft, s.horn_r, s.horn_dir);
    [c[0] - hd * r * a.sin(), c[1] + hd * r * a.cos(), c[2]]
}

/// The pitch horn angle, radians, that keeps the rod at `length` from the
/// lever ball `lever` (on casing 2) with the joint pitched by `th` radians:
/// the circle-sphere intersection nearest neutral, or `None` past a toggle.
fn pitch_horn_angle(s: &ServoPlan, lever: [f64; 3], length: f64, th: f64) -> Option<f64> {
    let (c, r, hd) = (s.shaft, s.horn_r, s.horn_dir);
    // The lever ball in casing 1's frame, and the horn angle a with
    // |horn_ball(a) - p| = length: with e = c - p,
    // hd (e_y cos a - e_x sin a) = (length² - |e|² - r²) / 2r.
    let p = turned_about_y(lever, -th);
    let e = [c[0] - p[0], c[1] - p[1], c[2] - p[2]];
    let k = (length * length - dot(e, e) - r * r) / (2.0 * r * hd);
    let m = e[0].hypot(e[1]);
    if k.abs() > m {
        return None;
    }
    let psi = (-e[0]).atan2(e[1]);
    Some(
        [psi + (k / m).acos(), psi - (k / m).acos()]
            .map(|a| {
                (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
            })
            .into_iter()
            .fold(f64::NAN, |b, a| {
                if b.is_nan() || a.abs() < b.abs() {
                    a
                } else {
                    b
                }
            }),
    )
}

/// Whether the pitch linkage of `s` (servo on casing 1, lever ball on
/// casing 2 at `lever`) drives the joint over ±`max_deg` (0.5 deg steps):
/// the rod reaches, the servo stays within its travel, and the rod meets
/// the lever arm at no less than [`MIN_TRANSMISSION_ANGLE_DEG`]; at neutral
/// the rod (between its ball links) also passes `clear` off every box of
/// `servo` (the case and its ears) beyond its own radius. (Turned, the rod
/// swings over the ears with the horn; the range-of-motion check sweeps it.)
/// All in casing 1's frame.
fn pitch_linkage_works(
    s: &ServoPlan,
    travel_deg: f64,
    lever: [f64; 3],
    max_deg: f64,
    clear: f64,
) -> bool {
    let length = dist(horn_ball(s, 0.0), lever);
    let min_cos = MIN_TRANSMISSION_ANGLE_DEG.to_radians().cos();
    let boxes: Vec<&BoxPlan> = std::iter::once(&s.body).chain(&s.ears).collect();
    let steps = (2.0 * max_deg).ceil() as i64;
    (-steps..=steps).all(|i| {
        let th = (0.5 * i as f64).clamp(-max_deg, max_deg).to_radians();
        let Some(a) = pitch_horn_angle(s, lever, length, th) else {
            return false;
        };
        if a.abs() > travel_deg.to_radians() {
            return false;
        }
        let (p, h) = (turned_about_y(lever, -th), horn_ball(s, a));
        let rod = [h[0] - p[0], h[1] - p[1], h[2] - p[2]];
        // The lever arm is p itself (the lever ball on the yaw axis, y = 0).
        let cos = dot(rod, p).abs() / (length * dot(p, p).sqrt());
        let span = length - 2.0 * BALL_RADIUS_MM;
        cos <= min_cos
            && (i != 0
                || (0..=64).all(|k| {
                    let t = BALL_RADIUS_MM + span * k as f64 / 64.0;
                    let q = [0, 1, 2].map(|j| p[j] + t * rod[j] / length);
                    boxes
                        .iter()
                        .all(|b| b.distance(q) >= 0.5 * ROD_DIAMETER_MM + clear)
                }))
    })
}

/// How far above the floor the pitch servo must hang for its rod to clear
/// casing 2's upper lug over ±`max_deg`: the lowest rise in 0.1 mm steps,
/// at most `highest`. The margin is in angle (`max_deg` is the corner
/// range, the required range plus the corner margin), not a distance: the
/// rod meets the lug's rim almost tangentially, so its distance grows by
/// only about 0.15 mm per mm of rise (0.06 mm at 46.5 deg on the floor for
/// the hs55, touching at 47.3 deg).
fn pitch_servo_rise(
    on_floor: &ServoPlan,
    travel_deg: f64,
    lever: [f64; 3],
    lug: &LugDisc,
    max_deg: f64,
    highest: f64,
) -> f64 {
    let steps = (highest.max(0.0) / 0.1).floor() as usize;
    (0..=steps)
        .map(|i| 0.1 * i as f64)
        .find(|&rise| {
            let mut s = on_floor.clone();
            s.shaft[2] += rise;
            pitch_rod_lug_distance(&s, travel_deg, lever, lug, max_deg) > 0.0
        })
        .unwrap_or(highest.max(0.0))
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    dot(d, d).sqrt()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Lays out the module for a resolved design.
pub fn layout(d: &ResolvedDesign) -> Layout {
    let c = d.component_clearance_mm;
    let t = d.wall_mm;
    let s = &d.servo;
    let [_, s_wid, _] = s.body_mm;
    // --- U-joint: pins, bores, lugs, cross block.
    let pin_r = 0.5 * d.pin_diameter_mm;
    let bore_r = pin_r + d.bore_clearance_mm;
    let lug_r = bore_r + t;
    let cross_half = lug_r;
    let lug_inner = cross_half + d.joint_gap_mm;
    let lug_t = t;
    let lug_top = lug_inner + lug_t;
    let max_deg = d.joint_range_deg + RANGE_MARGIN_DEG;
    let lug_bar_half = lug_bar_half(lug_inner, lug_r, d.joint_gap_mm, max_deg);
    // --- Linkages. The pitch lever ball sits just above casing 2's upper
    // lug. The yaw lever ball sits outboard of casing 1's +y lug far enough
    // that its rod, swung by the yaw, passes over the lug (a lug radius and
    // a gap beyond its face). Horn arm = lever arm / drive ratio (servo
    // travel over the sized range, at most 1).
    let gap = d.joint_gap_mm;
    // The pitch lever ball sits as low as the lug allows; a taller servo
    // raises it (below).
    let lowest_arm_pitch = lug_top + LEVER_GAP_MM + BALL_RADIUS_MM;
    let lever_arm_yaw = lug_top + lug_r + gap;
    let ratio = (s.travel_deg / max_deg).min(1.0);
    let horn = |arm: f64| (arm / ratio).max(s.horn_radius_mm);
    let lever_yaw = [0.0, lever_arm_yaw, 0.0];
    // Stud bosses: 3 mm of material for the 0-80 stud, 2 mm either side of
    // its axis.
    let stud_block = STUD_BLOCK_MM;
    let ball_face = BALL_RADIUS_MM + LEVER_GAP_MM;
    let r_b = LEVER_BOSS_RADIUS_MM;
    let corner_deg = d.joint_range_deg + CORNER_MARGIN_DEG;
    // The pitch boss stands beside its ball (+y, away from the rod); the
    // yaw post under its ball (its stud along the yaw axis, about which the
    // rod swings).
    // (The pitch boss is a wall across the pull: at least a wall thick.)
    let pitch_boss_y = [ball_face, ball_face + stud_block.max(t + 0.3)];
    let z_bot = -lug_top;
    let yaw_post_z = [-ball_face - stud_block, -ball_face];
    // --- Clearances from the joint: the other half's lugs, and the lever
    // bosses turning with the other half.
    let lugs = clear_distance(lug_top, lug_r, gap, max_deg);
    let pitch_bracket_near = |arm: f64| BoxPlan {
        x: [-r_b, 0.0],
        y: pitch_boss_y,
        z: [lug_top - 0.3, arm + r_b],
    };
    let yaw_post_box = BoxPlan {
        x: [-r_b, r_b],
        y: [lever_arm_yaw - r_b, lever_arm_yaw + r_b],
        z: yaw_post_z,
    };
    let d2 = lugs.max(combined_reach(&yaw_post_box, Half::One, max_deg, corner_deg) + gap);
    // --- Cross-section: pockets as wide as the widest component on its side.
    let width_in = [
        s_wid,
        d.battery.body_mm[1],
        d.board.body_mm[1],
        d.switch.body_mm[0],
    ]
    .into_iter()
    .fold(0.0, f64::max)
        + 2.0 * c;
    let width = width_in + 2.0 * t;
    // --- Heights: the bottom is flush with the lugs' bottom.
    let floor_top = z_bot + t;
    let bottom = floor_top + c;
    let sw = &d.switch;
    let board_stack = d.board.body_mm[0] + c + sw.body_mm[2];
    let z_top = [
        bottom + s.shaft_top_z_mm + HORN_THICKNESS_MM,
        bottom + d.battery.body_mm[0],
        bottom + board_stack,
        lug_top,
    ]
    .into_iter()
    .fold(f64::MIN, f64::max)
        + c;
    // A tall body's top edges swing into the other half when the joint
    // pitches: casing 1 starts far enough from the joint that neither
    // half's end face edge (its rounded vertical corners included) reaches
    // the other's face.
    let bodies = BodyEnds {
        z: [z_bot, z_top],
        half_width: 0.5 * width,
        corner_r: 0.5 * d.cutter_diameter_mm + 0.05,
    };
    let body_d1 = bodies.casing_1_clear(lugs, d2, gap, max_deg, corner_deg);
    // The pitch side for a lever arm: casing 1's end face beyond the lever
    // bracket turning with casing 2 (and the bodies' edges), the servo
    // next to it hung on its ears as high as its rod needs. Pitching down
    // drops the horn ball
    // while the lever ball stays just above casing 2's upper lug: the rod
    // clears that lug only while it climbs steeply enough from the lever
    // ball to the horn, so a short servo on the floor lets its rod meet
    // the lug early (hs40 at 27 deg). Too high a horn steepens the rod at
    // positive pitch instead (the transmission angle falls), so the servo
    // rises only as far as the lug needs, at most until its horn is just
    // under the casing top. The yaw rod meets no such obstacle, so the yaw
    // servo stays on the floor.
    let lug = LugDisc {
        r: lug_r,
        z: [lug_inner, lug_top],
    };
    let pitch_side = |arm: f64| {
        let lever_pitch = [0.0, 0.0, arm];
        let d1 = lugs
            .max(combined_reach(&pitch_bracket_near(arm), Half::Two, max_deg, corner_deg) + gap)
            .max(body_d1);
        let mut row1 = Row {
            x: -d1,
            step: -1.0,
            wall: t,
        };
        let pitch_x = row1.pocket(s.ear_span_mm + 2.0 * c);
        let pitch_site = |seat: f64| ServoSite {
            pocket_x: pitch_x,
            toward_joint: 1.0,
            horn_dir: -1.0,
            seat,
            floor: floor_top,
            lever_path: lever_path(lever_pitch, 1, max_deg),
            face: d1,
            top: z_top,
        };
        let on_floor = servo_plan(d, pitch_site(bottom), width_in, width, horn(arm), max_deg);
        let highest = z_top - c - HORN_THICKNESS_MM - s.shaft_top_z_mm;
        let rise = pitch_servo_rise(
            &on_floor,
            s.travel_deg,
            lever_pitch,
            &lug,
            corner_deg,
            highest - bottom,
        );
        let servo = servo_plan(
            d,
            pitch_site(bottom + rise),
            width_in,
            width,
            horn(arm),
            max_deg,
        );
        (d1, servo)
    };
    // A tall servo's horn stands high above the lever ball: its rod runs
    // steeply down to the lever, meets the lever arm at a small angle when
    // the joint pitches up (the servo loses leverage), needs more servo
    // travel at the other end and passes the case's near end. The lever
    // ball then rises on its bracket, in steps, until the linkage drives
    // the required range (the rod flatter, the horn longer by the drive
    // ratio, casing 1 further from the joint for the taller bracket), as
    // long as the horn stays a crank the servo can carry; a linkage that
    // never works keeps the lowest lever (and the checks say why).
    let works = |arm: f64, servo: &ServoPlan| {
        pitch_linkage_works(
            servo,
            s.travel_deg,
            [0.0, 0.0, arm],
            d.joint_range_deg,
            ROD_SERVO_GAP_MM,
        )
    };
    let lowest = pitch_side(lowest_arm_pitch);
    let (lever_arm_pitch, (d1, servo_pitch)) = if works(lowest_arm_pitch, &lowest.1) {
        (lowest_arm_pitch, lowest)
    } else {
        (1..)
            .map(|k| lowest_arm_pitch + LEVER_RAISE_STEP_MM * k as f64)
            .take_while(|&arm| horn(arm) <= MAX_HORN_RADIUS_MM)
            .map(|arm| (arm, pitch_side(arm)))
            .find(|(arm, side)| works(*arm, &side.1))
            .unwrap_or((lowest_arm_pitch, lowest))
    };
    let lever_pitch = [0.0, 0.0, lever_arm_pitch];
    // --- Rows of pockets along x, from the joint outwards.
    let mut row1 = Row {
        x: -d1,
        step: -1.0,
        wall: t,
    };
    let pitch_x = row1.pocket(s.ear_span_mm + 2.0 * c);
    let bat_x = row1.pocket(d.battery.body_mm[2] + 2.0 * c);
    let tail_x = row1.x - t;
    let mut row2 = Row {
        x: d2,
        step: 1.0,
        wall: t,
    };
    let yaw_x = row2.pocket(s.ear_span_mm + 2.0 * c);
    let board_x = row2.pocket(d.board.body_mm[2].max(d.switch.body_mm[1]) + 2.0 * c);
    let socket = (
        BOSS_RADIUS_MM + SOCKET_CLEARANCE_MM,
        BOSS_LENGTH_MM + SOCKET_CLEARANCE_MM,
    );
    let head_x = row2.x + t + socket.1;
    let servo_yaw = servo_plan(
        d,
        ServoSite {
            pocket_x: yaw_x,
            toward_joint: -1.0,
            horn_dir: 1.0,
            seat: bottom,
            floor: floor_top,
            lever_path: lever_path(lever_yaw, 2, max_deg),
            face: d2,
            top: z_top,
        },
        width_in,
        width,
        horn(lever_arm_yaw),
        max_deg,
    );
    let inset = |r: [f64; 2]| [r[0] + c, r[1] - c];
    let centered = |w: f64| [-0.5 * w, 0.5 * w];
    let bottom_up = |h: f64| [bottom, bottom + h];
    let battery = BoxPlan {
        x: inset(bat_x),
        y: centered(d.battery.body_mm[1]),
        z: bottom_up(d.battery.body_mm[0]),
    };
    let board_mid = 0.5 * (board_x[0] + board_x[1]);
    let board_t = d.board.body_mm[2];
    let board = BoxPlan {
        x: [board_mid - 0.5 * board_t, board_mid + 0.5 * board_t],
        y: centered(d.board.body_mm[1]),
        z: bottom_up(d.board.body_mm[0]),
    };
    // Board screws go through the board face into the wall behind it (+x).
    let board_holes = [-0.3, 0.3].map(|f| HolePlan {
        mouth: [
            board_x[1],
            f * d.board.body_mm[1],
            board.z[0] + 0.75 * d.board.body_mm[0],
        ],
        axis: 0,
        depth: 0.8 * t,
        diameter: TAP_DRILL_0_80_MM,
    });
    let switch = BoxPlan {
        x: [
            board_mid - 0.5 * sw.body_mm[1],
            board_mid + 0.5 * sw.body_mm[1],
        ],
        y: centered(sw.body_mm[0]),
        z: [z_top - c - sw.body_mm[2], z_top - c],
    };
    // Lever bosses: casing 2's pitch boss on a bar running from its body
    // over its upper lug; casing 1's yaw post on a bar from its end face,
    // joined to its side by a pad. The bars stop at the joint centre (x = 0)
    // so the other half's lugs, turning, pass behind them.
    let pitch_bracket = BoxPlan {
        x: [-r_b, d2 + 1.0],
        y: pitch_boss_y,
        z: [lug_top - 0.3, lever_arm_pitch + r_b],
    };
    let pitch_stud = HolePlan {
        mouth: [0.0, pitch_boss_y[0], lever_arm_pitch],
        axis: 1,
        depth: pitch_boss_y[1] - pitch_boss_y[0] + 1.0,
        diameter: TAP_DRILL_0_80_MM,
    };
    let yaw_bracket = BoxPlan {
        x: [-d1 - 1.0, r_b],
        y: [lever_arm_yaw - r_b, lever_arm_yaw + r_b],
        z: yaw_post_z,
    };
    // The pad runs down the end face into the upper lug's bar (0.5 mm
    // overlap, no coplanar faces): a pad that stopped inside the body's
    // rounded corner left the mold a wedge thinner than the cutter, and one
    // stopping on the flat face a 2.2 mm rib between pad and lug.
    let yaw_bracket_pad = BoxPlan {
        x: [-d1 - 2.0 * t, -d1 + 0.5],
        y: [lug_top - 0.5, yaw_bracket.y[1]],
        z: yaw_post_z,
    };
    let yaw_stud = HolePlan {
        mouth: [0.0, lever_arm_yaw, yaw_post_z[1]],
        axis: 2,
        // Blind, stopping short of the bracket's underside.
        depth: -(stud_block - 0.5),
        diameter: TAP_DRILL_0_80_MM,
    };
    let mut l = Layout {
        clearance: c,
        wall: t,
        pin_r,
        cast_pin_r: bore_r - d.pin_interface_clearance_mm,
        bore_r,
        lug_r,
        cross_half,
        lug_inner,
        lug_t,
        lug_bar_half,
        d1,
        d2,
        width_in,
        width,
        z: [z_bot, z_top],
        tail_x,
        head_x,
        lever_arm_pitch,
        lever_arm_yaw,
        servo_pitch,
        servo_yaw,
        battery,
        board,
        board_holes,
        switch,
        lever: (sw.lever_length_mm, 0.5 * sw.lever_diameter_mm),
        lever_pitch,
        lever_yaw,
        pitch_bracket,
        pitch_stud,
        yaw_post_z,
        yaw_bracket,
        yaw_bracket_pad,
        yaw_stud,
        boss: (BOSS_RADIUS_MM, BOSS_LENGTH_MM),
        socket,
        align_z: 0.5 * (z_bot + z_top),
        sized_range_deg: max_deg,
        lightening_1: Vec::new(),
        lightening_2: Vec::new(),
    };
    if d.lightening {
        let (m, cutter) = (d.lightening_margin_mm, d.cutter_diameter_mm);
        let one = LighteningSite {
            prefix: "pitch",
            servo: &l.servo_pitch,
            servo_x: pitch_x,
            pockets: vec![("battery", l.battery)],
        };
        let two = LighteningSite {
            prefix: "yaw",
            servo: &l.servo_yaw,
            servo_x: yaw_x,
            pockets: vec![("board", l.board)],
        };
        let (c1, c2) = (
            lightening_cuts(&l, &one, m, cutter),
            lightening_cuts(&l, &two, m, cutter),
        );
        l.lightening_1 = c1;
        l.lightening_2 = c2;
    }
    l
}

impl Layout {
    /// Extent along y over the body, horns, ball links and lever brackets,
    /// mm (lowest, highest).
    pub fn y_extent(&self) -> [f64; 2] {
        let mut lo = -0.5 * self.width;
        let mut hi = 0.5 * self.width;
        for s in [&self.servo_pitch, &self.servo_yaw] {
            let tip = s.shaft[1] + s.horn_dir * (s.horn_r + BALL_RADIUS_MM);
            lo = lo.min(tip);
            hi = hi.max(tip);
        }
        hi = hi.max(self.lever_yaw[1] + LEVER_BOSS_RADIUS_MM);
        [lo, hi]
    }
    /// Width over the horns, rods, ball links and brackets, mm.
    pub fn width_over_rods(&self) -> f64 {
        let [lo, hi] = self.y_extent();
        hi - lo
    }
    /// Pitch-axis spacing of assembled modules, mm.
    pub fn link_length(&self) -> f64 {
        self.head_x - self.tail_x
    }
}

/// Rejects a design whose components cannot be laid out within the allowed
/// width (a servo too big for any layout), before any geometry is built.
pub fn check_layout_fits(d: &ResolvedDesign) -> Result<(), DesignError> {
    let l = layout(d);
    // Each lug's bar narrows as the range widens (it keeps the two halves'
    // bars apart at the range's end, `lug_bar_half`); at a wide enough
    // range and gap it has no width left and the lug cannot be built. (A
    // bar narrower than the cutter still builds: the wall checks flag it.)
    let bar = 2.0 * l.lug_bar_half;
    if bar <= 0.0 {
        return Err(DesignError::bad(
            "joint_range_deg",
            d.joint_range_deg,
            format!(
                "the U-joint lugs' bars would be {bar:.2} mm wide at this range with joint_gap_mm = {}; allowed: a range narrow enough that the bars keep some width (narrow the range or the gap)",
                d.joint_gap_mm
            ),
        ));
    }
    // The width first: a wall or servo that makes the module too wide also
    // lengthens the lever arms, and the width is what the user changed.
    let w = l.width_over_rods();
    if w <= d.max_width_mm {
        return check_horn_reach(d, &l);
    }
    // Name what sets the width: the widest component, or the walls and
    // clearances around it.
    let widest = l.width_in - 2.0 * d.component_clearance_mm;
    let margins = 2.0 * (d.component_clearance_mm + d.wall_mm);
    let (field, value, why) = if widest >= margins {
        (
            "servo",
            d.servo.name.clone(),
            "too big for any layout".to_string(),
        )
    } else {
        (
            "wall_mm",
            d.wall_mm.to_string(),
            format!(
                "with component_clearance_mm = {} the walls and clearances add {margins:.1} mm",
                d.component_clearance_mm
            ),
        )
    };
    Err(DesignError::bad(
        field,
        value,
        format!(
            "{why}: the module would be {w:.1} mm wide over the push-rods ({widest:.1} mm widest component), allowed at most max_width_mm = {} mm (--max-width)",
            d.max_width_mm
        ),
    ))
}

/// Rejects a servo whose travel needs a horn arm longer than a crank allows.
fn check_horn_reach(d: &ResolvedDesign, l: &Layout) -> Result<(), DesignError> {
    let horn_r = l.servo_pitch.horn_r.max(l.servo_yaw.horn_r);
    if horn_r > MAX_HORN_RADIUS_MM {
        return Err(DesignError::bad(
            "servo",
            d.servo.name.clone(),
            format!(
                "its travel of +/-{} deg needs a {:.1} mm horn arm for the {:.1} deg sized joint range, longer than the {MAX_HORN_RADIUS_MM} mm horn crank allowed (lower joint_range_deg or pick a servo with more travel)",
                d.servo.travel_deg, horn_r, l.sized_range_deg
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clear_distance_at_zero_range_is_obstacle_plus_gap() {
        assert!((clear_distance(9.0, 5.0, 0.8, 0.0) - 5.8).abs() < 1e-12);
    }

    #[test]
    fn clear_distance_matches_closed_form_peak() {
        // max over θ of a cosθ + b sinθ is sqrt(a²+b²), reached at atan(b/a).
        let (a, b) = (5.8f64, 9.8f64);
        let peak_deg = (b / a).atan().to_degrees();
        let d = clear_distance(9.0, 5.0, 0.8, peak_deg + 10.0);
        assert!((d - (a * a + b * b).sqrt()).abs() < 1e-3);
    }
}
