//! The face a 3-axis mill cuts a mold piece from.
//!
//! A piece fixtured with `up` towards the spindle is cut from one side when
//! every face the cutter must form can be seen from above and lies within
//! the cutter's reach below the stock's top: faces turned towards the
//! spindle or standing vertical must have nothing of the piece above them,
//! and no point deeper than the reach. Faces lying on the stock's own faces
//! (the piece's bounding box, the board it is cut from) are not cut. A half
//! no single side serves (a pin seat bored through a wall under the parting
//! face, a sprue through a block taller than the reach) is cut in further
//! setups from the axis sides that form the rest; a core no axis direction
//! passes (a round pin) is turned, not milled, and is flagged.

use super::{MachiningSide, MoldPiece, PieceKind};
use crate::checks::raycast::TriangleSoup;
use crate::geometry::Mesh;
use nalgebra::{Rotation3, Vector3};

/// Tolerance for a face lying on one of the stock's faces, mm.
const ON_STOCK_MM: f64 = 1e-6;
/// |n·up| below which a face counts as vertical.
const VERTICAL_COS: f64 = 1e-6;
/// Tolerance on the cutter's reach, mm (a face exactly at the reach is
/// reached).
const REACH_TOLERANCE_MM: f64 = 1e-6;

/// The six axis faces, in the order they are tried after the preferred one.
const FACES: [(&str, [f64; 3]); 6] = [
    ("+z", [0.0, 0.0, 1.0]),
    ("-z", [0.0, 0.0, -1.0]),
    ("+x", [1.0, 0.0, 0.0]),
    ("-x", [-1.0, 0.0, 0.0]),
    ("+y", [0.0, 1.0, 0.0]),
    ("-y", [0.0, -1.0, 0.0]),
];

/// The rotation that turns `up` to +z: a setup's machining frame (the
/// mold checks and the toolpaths both turn a piece by it; `up` = −z, where
/// the shortest arc is undefined, turns half a turn about x).
pub fn machining_rotation(up: &Vector3<f64>) -> Rotation3<f64> {
    Rotation3::rotation_between(up, &Vector3::z())
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
}

/// Per triangle of `mesh`: whether it lies on a face of the piece's
/// bounding box, turned outwards (the board's own face: not cut).
fn on_stock_faces(mesh: &Mesh, soup: &TriangleSoup) -> Vec<bool> {
    let Some(b) = mesh.aabb() else {
        return vec![false; mesh.triangles.len()];
    };
    (0..mesh.triangles.len())
        .map(|t| {
            let n = soup.normal[t];
            let pts = mesh.triangle_points(t);
            (0..3).any(|i| {
                let on = |plane: f64| pts.iter().all(|p| (p[i] - plane).abs() < ON_STOCK_MM);
                (n[i] > 1.0 - VERTICAL_COS && on(b.max[i]))
                    || (n[i] < -1.0 + VERTICAL_COS && on(b.min[i]))
            })
        })
        .collect()
}

/// Per triangle of `mesh`: whether a cutter coming down along `-up`, with
/// `reach_mm` below its holder, forms it (or the face is the stock's own).
/// A face turned away is formed only as the stock's bottom face; a face
/// any of whose corners lies deeper than the reach below the stock's top is
/// not formed from this side.
pub fn faces_cut_from(mesh: &Mesh, up: &Vector3<f64>, reach_mm: f64) -> Vec<bool> {
    let soup = TriangleSoup::new(mesh);
    let stock = on_stock_faces(mesh, &soup);
    let top = mesh
        .vertices
        .iter()
        .map(|p| p.coords.dot(up))
        .fold(f64::NEG_INFINITY, f64::max);
    (0..mesh.triangles.len())
        .map(|t| {
            if stock[t] || soup.area[t] <= 0.0 {
                return true;
            }
            let n = soup.normal[t];
            if n.dot(up) < -VERTICAL_COS {
                return false;
            }
            let within_reach = mesh
                .triangle_points(t)
                .iter()
                .all(|p| top - p.coords.dot(up) <= reach_mm + REACH_TOLERANCE_MM);
            within_reach
                && soup.samples(t).iter().all(|p| {
                    soup.first_hit(&(p + n * 1e-5), up, 1e-6, |_| true)
                        .is_none()
                })
        })
        .collect()
}

/// How a piece is milled: its first setup, the further setups that cut
/// what the first cannot see, and why it has none or what no setup sees.
pub struct Setups {
    /// The first setup (`None`: not milled).
    pub first: Option<MachiningSide>,
    /// Further setups, in the order they are cut.
    pub further: Vec<MachiningSide>,
    /// Why the piece is not milled, or what no setup forms.
    pub flag: Option<String>,
    /// Per setup (the first, then the further ones), per triangle: whether
    /// that setup forms the face and no earlier one does.
    pub faces: Vec<Vec<bool>>,
}

fn side(face: &str, up: [f64; 3]) -> MachiningSide {
    MachiningSide {
        face: face.into(),
        up,
    }
}

/// The machining setups of a piece of `kind` that pulls along `pull`, for
/// a cutter reaching `reach_mm` below its holder. A single side that forms
/// every face is preferred (the parting face of a half first). A half no
/// single side serves is cut from its parting face first, then from the
/// axis sides that form the most of what is still uncut (by area), until
/// every face is formed or no side adds any.
pub fn machining_setups(mesh: &Mesh, kind: PieceKind, pull: [f64; 3], reach_mm: f64) -> Setups {
    // A half is cut from its parting face; a core lying flat, from +z.
    let preferred = match kind {
        PieceKind::Half => [-pull[0], -pull[1], -pull[2]],
        _ => [0.0, 0.0, 1.0],
    };
    let mut order: Vec<(&str, [f64; 3])> = FACES.to_vec();
    order.sort_by_key(|(_, u)| u != &preferred);
    let seen: Vec<Vec<bool>> = order
        .iter()
        .map(|(_, up)| faces_cut_from(mesh, &Vector3::from(*up), reach_mm))
        .collect();
    if let Some(k) = seen.iter().position(|s| s.iter().all(|&c| c)) {
        return Setups {
            first: Some(side(order[k].0, order[k].1)),
            further: Vec::new(),
            flag: None,
            faces: vec![seen[k].clone()],
        };
    }
    if kind != PieceKind::Half {
        return Setups {
            first: None,
            further: Vec::new(),
            flag: Some(
                "no single side sees every forming face (a round pin: turned on a lathe, not milled)"
                    .into(),
            ),
            faces: Vec::new(),
        };
    }
    let area: Vec<f64> = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.triangle_points(t);
            0.5 * (b - a).cross(&(c - a)).norm()
        })
        .collect();
    let mut uncut: Vec<bool> = seen[0].iter().map(|&c| !c).collect();
    let mut further = Vec::new();
    let mut faces = vec![seen[0].clone()];
    loop {
        let gain = |s: &Vec<bool>| -> f64 {
            (0..uncut.len())
                .filter(|&t| uncut[t] && s[t])
                .map(|t| area[t])
                .sum()
        };
        let best = (1..order.len())
            .map(|k| (k, gain(&seen[k])))
            .filter(|&(_, g)| g > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
        let Some((k, _)) = best else { break };
        further.push(side(order[k].0, order[k].1));
        faces.push(uncut.iter().zip(&seen[k]).map(|(&u, &c)| u && c).collect());
        for (u, &c) in uncut.iter_mut().zip(&seen[k]) {
            *u = *u && !c;
        }
    }
    let left: Vec<usize> = (0..uncut.len()).filter(|&t| uncut[t]).collect();
    let flag = (!left.is_empty()).then(|| unseen_faces(mesh, &left, &area));
    Setups {
        first: Some(side(order[0].0, order[0].1)),
        further,
        flag,
        faces,
    }
}

/// What no setup forms: the faces' area and their centre.
fn unseen_faces(mesh: &Mesh, faces: &[usize], area: &[f64]) -> String {
    let total: f64 = faces.iter().map(|&t| area[t]).sum();
    let mut c = Vector3::zeros();
    for &t in faces {
        let [a, b, d] = mesh.triangle_points(t);
        c += (a.coords + b.coords + d.coords) / 3.0 * area[t];
    }
    let c = c / total.max(f64::MIN_POSITIVE);
    format!(
        "{total:.1} mm2 of forming faces ({} triangles, centred at {:.1}, {:.1}, {:.1}) no axis side sees within the cutter's reach: a 3-axis mill cannot form them",
        faces.len(),
        c.x,
        c.y,
        c.z
    )
}

impl MoldPiece {
    /// The piece as a turned part: a round pin is cut from rod on a lathe,
    /// so it has no milling side and no CNC program.
    pub fn turned(self) -> Self {
        MoldPiece {
            machining_side: None,
            further_setups: Vec::new(),
            setup_faces: Vec::new(),
            machining_flag: Some(
                "a round pin: turned on a lathe from rod, not milled from one side".into(),
            ),
            ..self
        }
    }

    /// The piece as a sleeve cut from PTFE tube: bought, not milled.
    pub fn cut_from_tube(self) -> Self {
        MoldPiece {
            machining_side: None,
            further_setups: Vec::new(),
            setup_faces: Vec::new(),
            machining_flag: Some(
                "a release sleeve: cut to length from PTFE tube, not milled".into(),
            ),
            ..self
        }
    }

    /// The piece as a shim cut from PTFE sheet: bought, not milled.
    pub fn cut_from_sheet(self) -> Self {
        MoldPiece {
            machining_side: None,
            further_setups: Vec::new(),
            setup_faces: Vec::new(),
            machining_flag: Some(
                "a release shim: cut from PTFE sheet of the joint gap's thickness, not milled"
                    .into(),
            ),
            ..self
        }
    }

    /// A piece of mold `mold` named `name`, with its box, volume and
    /// machining setups worked out for a cutter reaching `reach_mm`.
    pub fn new(
        mold: &str,
        name: &str,
        kind: PieceKind,
        mesh: Mesh,
        pull: [f64; 3],
        reach_mm: f64,
    ) -> Self {
        let b = mesh.aabb().unwrap_or(crate::geometry::Aabb {
            min: nalgebra::Point3::origin(),
            max: nalgebra::Point3::origin(),
        });
        let setups = machining_setups(&mesh, kind, pull, reach_mm);
        MoldPiece {
            name: name.into(),
            kind,
            file_stem: format!("{mold}_{name}"),
            volume_m3: mesh.signed_volume() * 1e-9,
            bbox_min_mm: b.min.into(),
            bbox_max_mm: b.max.into(),
            mesh,
            pull_direction: pull,
            machining_side: setups.first,
            further_setups: setups.further,
            setup_faces: setups.faces,
            machining_flag: setups.flag,
        }
    }
}
