//! Purchased components placed in their pockets, and the push-rods.

use super::casing::block;
use super::layout::{
    BoxPlan, Layout, ServoPlan, BALL_RADIUS_MM, HORN_THICKNESS_MM, HORN_WIDTH_MM, HUB_RADIUS_MM,
    ROD_DIAMETER_MM,
};
use super::model::{
    Carrier, ComponentKind, Horn, JointAxis, ModuleLayout, PlacedComponent, PushRod,
};
use crate::design::ResolvedDesign;
use crate::geometry::{cuboid, cylinder_between, union_all, Aabb, Axis, GeometryError, Mesh};
use nalgebra::{Point3, Vector3};

/// Output spline radius used for the shaft envelope, mm (micro servos have a
/// 4-5 mm spline, shared/reference/components.md).
const SPLINE_RADIUS_MM: f64 = 2.0;

fn aabb(b: &BoxPlan) -> Aabb {
    Aabb {
        min: Point3::new(b.x[0], b.y[0], b.z[0]),
        max: Point3::new(b.x[1], b.y[1], b.z[1]),
    }
}

fn servo_envelope(s: &ServoPlan) -> Result<Mesh, GeometryError> {
    let shaft = cylinder_between(
        Axis::Z,
        Point3::from(s.shaft),
        SPLINE_RADIUS_MM,
        s.body.z[1] - 0.5,
        s.spline_top,
    )?;
    let mut solids = vec![block(&s.body)?];
    for ear in &s.ears {
        solids.push(block(ear)?);
    }
    solids.push(shaft);
    union_all(&solids)
}

/// Gap between the spline top and the horn solid in the check model, mm:
/// the horn sits on the spline; the gap keeps the two solids from sharing
/// a face.
const HORN_SEAT_GAP_MM: f64 = 0.1;

/// The horn on a servo: a hub over the spline and an arm out to the ball
/// link, pointing across the body (±y) at neutral, its end rounded about
/// the ball stud's hole as a horn arm's (or a crank's) is: turned, its
/// square corners would sweep past the ball the horn recess is sized for.
fn horn_solid(s: &ServoPlan) -> Result<Mesh, GeometryError> {
    let z0 = s.spline_top + HORN_SEAT_GAP_MM;
    let z1 = z0 + HORN_THICKNESS_MM;
    let hub = cylinder_between(Axis::Z, Point3::from(s.shaft), HUB_RADIUS_MM, z0, z1)?;
    let half = 0.5 * HORN_WIDTH_MM;
    let ball_y = s.shaft[1] + s.horn_dir * s.horn_r;
    let (y0, y1) = (s.shaft[1].min(ball_y), s.shaft[1].max(ball_y));
    let arm = cuboid(
        Point3::new(s.shaft[0] - half, y0, z0),
        Point3::new(s.shaft[0] + half, y1, z1),
    )?;
    let end = cylinder_between(Axis::Z, Point3::new(s.shaft[0], ball_y, z0), half, z0, z1)?;
    union_all(&[hub, arm, end])
}

/// The two horns (pitch, yaw).
pub(super) fn horns(l: &Layout, _d: &ResolvedDesign) -> Result<Vec<Horn>, GeometryError> {
    [
        (
            JointAxis::Pitch,
            "servo_pitch",
            Carrier::Casing1,
            &l.servo_pitch,
        ),
        (JointAxis::Yaw, "servo_yaw", Carrier::Casing2, &l.servo_yaw),
    ]
    .into_iter()
    .map(|(axis, servo, carrier, s)| {
        Ok(Horn {
            axis,
            servo: servo.to_string(),
            carrier,
            mesh: horn_solid(s)?,
            shaft_center_mm: Point3::from(s.shaft),
            shaft_axis: -Vector3::z(),
            radius_mm: s.horn_r,
        })
    })
    .collect()
}

// One placed component: each argument is one of its independent facts.
#[allow(clippy::too_many_arguments)]
fn component(
    name: &str,
    catalog_name: &str,
    kind: ComponentKind,
    carrier: Carrier,
    envelope: Mesh,
    body: &BoxPlan,
    pocket: &BoxPlan,
    mass_g: f64,
) -> PlacedComponent {
    PlacedComponent {
        name: name.to_string(),
        catalog_name: catalog_name.to_string(),
        kind,
        carrier,
        envelope,
        body: aabb(body),
        pocket: aabb(pocket),
        mass_kg: mass_g * 1e-3,
    }
}

/// The five components of a module in their pockets.
pub(super) fn place(l: &Layout, d: &ResolvedDesign) -> Result<Vec<PlacedComponent>, GeometryError> {
    let sw = &l.switch;
    let lever = cylinder_between(
        Axis::Z,
        Point3::new(0.5 * (sw.x[0] + sw.x[1]), 0.5 * (sw.y[0] + sw.y[1]), 0.0),
        l.lever.1,
        sw.z[1] - 0.5,
        sw.z[1] + l.lever.0,
    )?;
    Ok(vec![
        component(
            "servo_pitch",
            &d.servo.name,
            ComponentKind::Servo,
            Carrier::Casing1,
            servo_envelope(&l.servo_pitch)?,
            &l.servo_pitch.body,
            &l.servo_pitch.pocket,
            d.servo.mass_g,
        ),
        component(
            "battery",
            &d.battery.name,
            ComponentKind::Battery,
            Carrier::Casing1,
            block(&l.battery)?,
            &l.battery,
            &l.battery.grown(l.clearance),
            d.battery.mass_g,
        ),
        component(
            "servo_yaw",
            &d.servo.name,
            ComponentKind::Servo,
            Carrier::Casing2,
            servo_envelope(&l.servo_yaw)?,
            &l.servo_yaw.body,
            &l.servo_yaw.pocket,
            d.servo.mass_g,
        ),
        component(
            "board",
            &d.board.name,
            ComponentKind::Board,
            Carrier::Casing2,
            block(&l.board)?,
            &l.board,
            &l.board.grown(l.clearance),
            d.board.mass_g,
        ),
        component(
            "switch",
            &d.switch.name,
            ComponentKind::Switch,
            Carrier::Casing2,
            union_all(&[block(sw)?, lever])?,
            sw,
            &sw.grown(l.clearance),
            d.switch.mass_g,
        ),
    ])
}

// One push-rod between a servo horn and its lever: each argument is one
// end or carrier of the rod.
#[allow(clippy::too_many_arguments)]
fn rod(
    axis: JointAxis,
    servo: &str,
    carrier: Carrier,
    s: &ServoPlan,
    lever: [f64; 3],
    lever_carrier: Carrier,
    d: &ResolvedDesign,
) -> PushRod {
    let shaft = Point3::from(s.shaft);
    let dir = Vector3::y() * s.horn_dir;
    let horn = shaft + dir * s.horn_r;
    let lever = Point3::from(lever);
    PushRod {
        axis,
        servo: servo.to_string(),
        servo_carrier: carrier,
        shaft_center_mm: shaft,
        // The servo angle counts clockwise seen from above, so that a
        // positive joint angle takes a positive servo angle on both rods.
        shaft_axis: -Vector3::z(),
        horn_radius_mm: s.horn_r,
        horn_neutral_dir: dir,
        lever_point_mm: lever,
        lever_carrier,
        rod_length_mm: (horn - lever).norm(),
        rod_diameter_mm: ROD_DIAMETER_MM,
        ball_radius_mm: BALL_RADIUS_MM,
        servo_travel_deg: d.servo.travel_deg,
    }
}

/// The pitch rod (servo on casing 1, lever on casing 2 on the yaw axis) and
/// the yaw rod (servo on casing 2, lever on casing 1 on the pitch axis).
pub(super) fn push_rods(l: &Layout, d: &ResolvedDesign) -> Vec<PushRod> {
    vec![
        rod(
            JointAxis::Pitch,
            "servo_pitch",
            Carrier::Casing1,
            &l.servo_pitch,
            l.lever_pitch,
            Carrier::Casing2,
            d,
        ),
        rod(
            JointAxis::Yaw,
            "servo_yaw",
            Carrier::Casing2,
            &l.servo_yaw,
            l.lever_yaw,
            Carrier::Casing1,
            d,
        ),
    ]
}

/// The key dimensions later stages read.
pub(super) fn summary(l: &Layout) -> ModuleLayout {
    ModuleLayout {
        link_length_mm: l.link_length(),
        casing_1_x_mm: [l.tail_x, -l.d1],
        casing_2_x_mm: [l.d2, l.head_x],
        body_width_mm: l.width,
        body_z_mm: l.z,
        width_over_rods_mm: l.width_over_rods(),
        y_extent_mm: l.y_extent(),
        cross_half_size_mm: l.cross_half,
        pin_radius_mm: l.pin_r,
        bore_radius_mm: l.bore_r,
        lug_inner_mm: l.lug_inner,
        lug_thickness_mm: l.lug_t,
        lug_end_radius_mm: l.lug_r,
        casing_1_clear_mm: l.d1,
        casing_2_clear_mm: l.d2,
        boss_length_mm: l.boss.1,
    }
}
