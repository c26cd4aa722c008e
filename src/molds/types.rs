//! Plain data the molds stage hands to later stages (toolpaths, costing,
//! exports). Lengths in mm in the module frame (x towards the head, z up,
//! the U-joint centre at the origin) unless a name says otherwise; volumes
//! in m³ like every JSON field of the project.

use crate::checks::CheckResult;
use crate::geometry::Mesh;
use crate::parts::PartKind;
use serde::Serialize;

/// Which shot of the two-stage process a mold belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MoldStage {
    /// First shot: one mold per casing half.
    Stage1,
    /// Second shot: the overmold that forms the U-joint cross between the
    /// two stage-1 parts, which sit in it as inserts.
    Stage2,
}

/// What a mold piece is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PieceKind {
    /// One of the two halves split by the parting surface (`top`, `bottom`).
    Half,
    /// A core the moldability check declares (split core, side core),
    /// pulled along its own direction.
    Core,
    /// The stage-2 piece that closes the space between the inserts.
    Closure,
    /// A thin release sleeve that holds the pin-interface clearance in a
    /// bore during the second shot (cut from PTFE tube, not machined).
    Sleeve,
    /// A release shim that holds a joint gap during the second shot (cut
    /// from PTFE sheet of the gap's thickness, not machined); it slides out
    /// of the gap into the space the side pieces leave.
    Shim,
}

/// The side of a piece a 3-axis mill cuts it from: the piece is fixtured
/// with `up` pointing at the spindle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MachiningSide {
    /// The face, e.g. `+z` or `-x` (the piece's outward axis that faces the
    /// spindle).
    pub face: String,
    /// Unit vector of that face in the module frame.
    pub up: [f64; 3],
}

/// One piece of a mold.
#[derive(Debug, Clone, Serialize)]
pub struct MoldPiece {
    /// Piece name within its mold: `top`, `bottom`, `split_core_…`,
    /// `side_core_…`, `closure`, ….
    pub name: String,
    /// What it is.
    pub kind: PieceKind,
    /// File stem of its STL in `molds/`, e.g. `stage1_casing_1_top`.
    pub file_stem: String,
    /// The solid, mm, watertight, in the module frame (closed-mold position).
    #[serde(skip)]
    pub mesh: Mesh,
    /// Unit direction the piece moves to leave the cast part.
    pub pull_direction: [f64; 3],
    /// The face a 3-axis mill cuts the piece from first; `None` when the
    /// piece is not milled (see `machining_flag`).
    pub machining_side: Option<MachiningSide>,
    /// Further setups, refixtured with another face up, that cut what the
    /// first cannot see (a bore through a wall); empty for most pieces.
    pub further_setups: Vec<MachiningSide>,
    /// Per setup (the first, then the further ones), per triangle of
    /// `mesh`: whether that setup forms the face and no earlier one does.
    /// The toolpaths of a further setup cut only round its faces.
    #[serde(skip)]
    pub setup_faces: Vec<Vec<bool>>,
    /// Why the piece is not milled, or what no setup can form.
    pub machining_flag: Option<String>,
    /// Bounding box, smallest corner, mm.
    pub bbox_min_mm: [f64; 3],
    /// Bounding box, largest corner, mm.
    pub bbox_max_mm: [f64; 3],
    /// Volume, m³.
    pub volume_m3: f64,
}

/// A cylindrical opening of the cavity to the top of the block: the pour
/// sprue or a vent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Opening {
    /// `sprue` or `vent_N`.
    pub name: String,
    /// The high point of the cavity it starts from, mm.
    pub at_mm: [f64; 3],
    /// Diameter, mm.
    pub diameter_mm: f64,
    /// Length from the cavity to the block face, mm.
    pub length_mm: f64,
    /// Height where the opening's solid starts, sunk below the crest into
    /// the part (the bore is cavity down to here), mm.
    pub start_z_mm: f64,
    /// The catalog twist drill that bores it from the block face, when the
    /// cavity's crest is narrower than the mold cutter (the opening is then
    /// that drill's size); `None`: milled with the end mills.
    pub drill: Option<String>,
}

/// An operation done on the cast part after demolding instead of being
/// molded (the drilled holes the moldability check declares).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PostOperation {
    /// `drill`.
    pub operation: String,
    /// The part's feature name, e.g. `screw_hole_1`.
    pub feature: String,
    /// Hole axis in the module frame.
    pub axis: [f64; 3],
    /// Hole centre at its mouth, mm.
    pub mouth_mm: [f64; 3],
    /// Drill diameter, mm.
    pub diameter_mm: f64,
    /// Depth from the mouth, mm.
    pub depth_mm: f64,
}

/// One mold: a block of tooling board cut into pieces around a cavity.
#[derive(Debug, Clone, Serialize)]
pub struct Mold {
    /// `stage1_casing_1`, `stage1_casing_2` or `stage2`.
    pub name: String,
    /// Which shot.
    pub stage: MoldStage,
    /// The part it forms.
    pub part: PartKind,
    /// Stage-1 parts that sit in the mold as inserts (stage 2 only).
    pub inserts: Vec<PartKind>,
    /// Unit pull direction of the halves (`top` moves along it, `bottom`
    /// against it).
    pub pull_direction: [f64; 3],
    /// Height of the parting plane along the pull where the part allows a
    /// plane, mm; the surface steps where the part needs it.
    pub parting_plane_mm: f64,
    /// Cavity scale factor applied for the material's shrinkage (1 + s/100).
    pub shrinkage_scale: f64,
    /// The pieces.
    pub pieces: Vec<MoldPiece>,
    /// The pour sprue.
    pub sprue: Opening,
    /// The vents.
    pub vents: Vec<Opening>,
    /// The cavity the shot fills: the (scaled) part plus sprue and vents,
    /// mm, watertight.
    #[serde(skip)]
    pub cavity: Mesh,
    /// Volume of urethane poured: part plus sprue and vents, m³.
    pub casting_volume_m3: f64,
    /// Volume of the cast part alone (as formed, scaled), m³.
    pub part_volume_m3: f64,
    /// Volume of the inserts inside the closed block (stage 2), m³.
    pub insert_volume_m3: f64,
    /// The inserts as they sit in the closed block (stage 2; each the
    /// stage-1 part clipped to the block), mm.
    #[serde(skip)]
    pub insert_meshes: Vec<Mesh>,
    /// The cast part as the mold forms it, at design size (after it has
    /// shrunk): the stage-1 casings with their drilled holes still solid,
    /// which the overmold holds as inserts; the cross for stage 2. mm.
    #[serde(skip)]
    pub formed_part: Mesh,
    /// The closed block, smallest corner, mm.
    pub block_min_mm: [f64; 3],
    /// The closed block, largest corner, mm.
    pub block_max_mm: [f64; 3],
    /// Volume of the closed block, m³.
    pub block_volume_m3: f64,
    /// Tooling-board stock the block is cut from (x, y, z edge lengths,
    /// mm): the block rounded up to whole millimetres.
    pub stock_mm: [f64; 3],
    /// Done to the cast part after demolding.
    pub post_operations: Vec<PostOperation>,
}

/// Everything the molds stage produces.
#[derive(Debug, Clone, Serialize)]
pub struct MoldSet {
    /// Stage-1 molds (casing 1, casing 2), then the stage-2 overmold.
    pub molds: Vec<Mold>,
    /// The mold checks, in the same form as the design checks.
    pub checks: Vec<CheckResult>,
}

impl Mold {
    /// The step of the demolding at which `piece` leaves. Stage 1: the
    /// cores slide out of the closed mold (0), the top lifts off (1) and the
    /// part is lifted off the bottom (2). Stage 2: the top lifts off (0),
    /// the cast joint is lifted off the bottom (1) with the side pieces,
    /// shims and sleeves still in it (loose pieces: the side pieces' run-outs
    /// give board to the halves across their path, so they cannot leave
    /// before the halves), then the side pieces slide out of the joint (2)
    /// and last the shims and sleeves (3), the shims into the space the side
    /// pieces leave. A piece must clear, along its pull, the cast part, the
    /// inserts and every other piece of its own step or a later one: those
    /// are still in place when it moves (pieces of one step leave in any
    /// order).
    pub fn demold_step(&self, piece: &MoldPiece) -> u8 {
        let top = piece.kind == PieceKind::Half && piece.pull_direction[2] > 0.0;
        match (self.stage, piece.kind) {
            (MoldStage::Stage1, PieceKind::Half) => 1 + u8::from(!top),
            (MoldStage::Stage1, _) => 0,
            (MoldStage::Stage2, PieceKind::Half) => u8::from(!top),
            (MoldStage::Stage2, PieceKind::Core | PieceKind::Closure) => 2,
            (MoldStage::Stage2, PieceKind::Shim | PieceKind::Sleeve) => 3,
        }
    }

    /// The openings `piece` drills: those sized to a drill, in the top half
    /// (the openings run up +z from the cavity through it), from its +z
    /// setup; none for any other piece or a top half without that setup.
    pub fn drilled_openings(&self, piece: &MoldPiece) -> Vec<&Opening> {
        let from_top = piece.kind == PieceKind::Half
            && piece.pull_direction == [0.0, 0.0, 1.0]
            && piece
                .machining_side
                .iter()
                .chain(&piece.further_setups)
                .any(|s| s.up == [0.0, 0.0, 1.0]);
        if !from_top {
            return Vec::new();
        }
        std::iter::once(&self.sprue)
            .chain(&self.vents)
            .filter(|o| o.drill.is_some())
            .collect()
    }
}

impl MoldSet {
    /// Every piece of every mold with its mold, in file order.
    pub fn pieces(&self) -> impl Iterator<Item = (&Mold, &MoldPiece)> + '_ {
        self.molds
            .iter()
            .flat_map(|m| m.pieces.iter().map(move |p| (m, p)))
    }

    /// The mold of a name.
    pub fn mold(&self, name: &str) -> Option<&Mold> {
        self.molds.iter().find(|m| m.name == name)
    }
}
