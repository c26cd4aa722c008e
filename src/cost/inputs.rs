//! What the cost stage reads from earlier stages, as plain data: the molded
//! parts (from the parts stage), the molds (from the molds manifest, or a
//! documented fallback until one is given) and the machining time per mold
//! piece (from the toolpaths, or a documented removal rate).

use super::CostRates;
use crate::parts::{FeatureKind, ModuleParts};
use serde::Serialize;

/// One molded part as the cost stage sees it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoldedPart {
    /// File stem, e.g. `casing_1`.
    pub name: String,
    /// What it is.
    pub description: String,
    /// Solid volume, m³.
    pub volume_m3: f64,
    /// Surface area, mm².
    pub surface_mm2: f64,
    /// Bounding-box size, mm.
    pub size_mm: [f64; 3],
    /// Holes drilled after molding (the features the mold does not form).
    pub drilled_holes: u32,
    /// Casting stage: 1 (casing halves) or 2 (the overmolded cross).
    pub stage: u8,
}

/// The molded parts of a module, in the parts stage's order.
pub fn molded_parts(parts: &ModuleParts) -> Vec<MoldedPart> {
    use crate::parts::PartKind;
    parts
        .parts()
        .iter()
        .map(|p| {
            let size = p.mesh.aabb().map_or([0.0; 3], |b| {
                let s = b.size();
                [s.x, s.y, s.z]
            });
            let (description, stage) = match p.kind {
                PartKind::Casing1 => ("casing half 1 (tail side), cast urethane", 1),
                PartKind::Casing2 => ("casing half 2 (head side), cast urethane", 1),
                PartKind::Cross => ("U-joint cross, overmolded in the second shot", 2),
            };
            MoldedPart {
                name: p.kind.file_stem().to_string(),
                description: description.to_string(),
                volume_m3: p.mesh.signed_volume() * 1e-9,
                surface_mm2: p.mesh.surface_area(),
                size_mm: size,
                drilled_holes: p
                    .features
                    .iter()
                    .filter(|f| f.kind == FeatureKind::Drilled)
                    .count() as u32,
                stage,
            }
        })
        .collect()
}

/// One piece of a mold, cut from tooling-board stock.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoldPiece {
    /// Piece name, e.g. `casing_1_top`.
    pub name: String,
    /// Stock size, mm.
    pub stock_mm: [f64; 3],
    /// Material the cutter removes, mm³.
    pub removed_mm3: f64,
    /// Surface the finishing pass covers, mm².
    pub finished_mm2: f64,
    /// Machining time from the toolpaths, min, when they have run.
    pub machining_min: Option<f64>,
}

/// One mold: the pieces that cast one part, and the urethane one shot takes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoldFigures {
    /// Mold name, e.g. `stage1_casing_1`.
    pub name: String,
    /// The part it casts (file stem).
    pub part: String,
    /// Urethane per shot: the part plus sprue and vents, m³.
    pub cast_volume_m3: f64,
    /// Its pieces.
    pub pieces: Vec<MoldPiece>,
    /// Where the cast volume and the stock come from.
    pub source: String,
}

/// Molds estimated from the parts alone, for when no molds manifest is
/// given: per part, a two-piece block split at mid-height with
/// `mold_margin_mm` of stock beyond the part each side; each piece's cavity
/// is half the cast volume and half the part's surface; the shot is the part
/// plus `sprue_vent_allowance` of its volume.
pub fn fallback_molds(parts: &[MoldedPart], rates: &CostRates) -> Vec<MoldFigures> {
    let m = rates.mold_margin_mm;
    parts
        .iter()
        .map(|p| {
            let cast_m3 = p.volume_m3 * (1.0 + rates.sprue_vent_allowance);
            let [x, y, z] = p.size_mm;
            let piece = |side: &str| MoldPiece {
                name: format!("{}_{side}", p.name),
                stock_mm: [x + 2.0 * m, y + 2.0 * m, 0.5 * z + m],
                removed_mm3: 0.5 * cast_m3 * 1e9,
                finished_mm2: 0.5 * p.surface_mm2,
                machining_min: None,
            };
            MoldFigures {
                name: format!("stage{}_{}", p.stage, p.name),
                part: p.name.clone(),
                cast_volume_m3: cast_m3,
                pieces: vec![piece("top"), piece("bottom")],
                source: format!(
                    "fallback (no molds manifest): part volume + {:.0} % sprue and vents; two pieces of part size + {m} mm stock each side",
                    rates.sprue_vent_allowance * 100.0
                ),
            }
        })
        .collect()
}

/// Machining time of one piece, min, and where it comes from: the
/// toolpaths' time when given, else roughing the removed volume at
/// `roughing_cm3_per_min` plus finishing the cavity surface at
/// `finishing_cm2_per_min`.
pub fn machining_min(piece: &MoldPiece, rates: &CostRates) -> (f64, &'static str) {
    match piece.machining_min {
        Some(t) => (t, "toolpaths"),
        None => (
            piece.removed_mm3 * 1e-3 / rates.roughing_cm3_per_min
                + piece.finished_mm2 * 1e-2 / rates.finishing_cm2_per_min,
            "removal-rate estimate (roughing_cm3_per_min, finishing_cm2_per_min)",
        ),
    }
}

/// The molds as the cost stage reads them from the molds stage's
/// [`MoldSet`](crate::molds::MoldSet): per mold, the urethane one shot takes
/// (`casting_volume_m3`: cavity, sprue and vents), and per machined piece
/// its stock (the piece's box), the material removed from that stock and
/// the machined surface (the piece's area beyond its box faces, plus the
/// parting face). `None` when the set holds no molds.
pub fn molds_from_set(set: &crate::molds::MoldSet) -> Option<Vec<MoldFigures>> {
    if set.molds.is_empty() {
        return None;
    }
    let figures = set
        .molds
        .iter()
        .map(|m| MoldFigures {
            name: m.name.clone(),
            part: m.part.file_stem().to_string(),
            cast_volume_m3: m.casting_volume_m3,
            // Every piece is made: the milled ones get their toolpath time,
            // the others (turned pins, PTFE shims and sleeves)
            // keep the removal-rate estimate.
            pieces: m
                .pieces
                .iter()
                .map(|p| {
                    let s = [0, 1, 2].map(|i| p.bbox_max_mm[i] - p.bbox_min_mm[i]);
                    let box_mm3 = s[0] * s[1] * s[2];
                    let faces = [s[0] * s[1], s[1] * s[2], s[0] * s[2]];
                    let box_area = 2.0 * faces.iter().sum::<f64>();
                    let parting_face = faces.iter().copied().fold(0.0, f64::max);
                    MoldPiece {
                        name: p.name.clone(),
                        stock_mm: s,
                        removed_mm3: (box_mm3 - p.volume_m3 * 1e9).max(0.0),
                        finished_mm2: (p.mesh.surface_area() - box_area).max(0.0) + parting_face,
                        machining_min: None,
                    }
                })
                .collect(),
            source: "molds stage: casting volume per shot and machined pieces from the mold set"
                .to_string(),
        })
        .collect();
    Some(figures)
}

/// Sets each piece's machining time from the toolpaths (per program: the
/// mold piece's file stem `<mold>_<piece>` and its seconds; a piece cut in
/// several setups takes the sum of its programs); pieces the toolpaths did
/// not cover keep the removal-rate estimate. Returns how many pieces were
/// matched.
pub fn apply_machining_times(molds: &mut [MoldFigures], times_s: &[(String, f64)]) -> usize {
    let mut matched = 0;
    for m in molds.iter_mut() {
        for piece in m.pieces.iter_mut() {
            let stem = format!("{}_{}", m.name, piece.name);
            let mine: Vec<f64> = times_s
                .iter()
                .filter(|(n, _)| *n == stem)
                .map(|(_, t)| *t)
                .collect();
            if !mine.is_empty() {
                piece.machining_min = Some(mine.iter().sum::<f64>() / 60.0);
                matched += 1;
            }
        }
    }
    matched
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::load_builtin;

    fn piece(name: &str, min: Option<f64>) -> MoldPiece {
        MoldPiece {
            name: name.into(),
            stock_mm: [50.0, 40.0, 20.0],
            removed_mm3: 6000.0,
            finished_mm2: 4500.0,
            machining_min: min,
        }
    }

    #[test]
    fn machining_falls_back_to_the_removal_rates_and_takes_the_toolpaths_time() {
        let r = CostRates::from_catalog(&load_builtin().unwrap()).unwrap();
        let (t, src) = machining_min(&piece("a", None), &r);
        // 6 cm3 roughed at 20 cm3/min plus 45 cm2 finished at 4.5 cm2/min.
        let expect = 6.0 / r.roughing_cm3_per_min + 45.0 / r.finishing_cm2_per_min;
        assert!(
            (t - expect).abs() < 1e-12 && src.contains("estimate"),
            "{t} {src}"
        );
        let (t, src) = machining_min(&piece("a", Some(12.5)), &r);
        assert_eq!((t, src), (12.5, "toolpaths"));
    }

    #[test]
    fn toolpath_times_are_applied_by_mold_and_piece_and_summed_over_setups() {
        let mold = |name: &str| MoldFigures {
            name: name.into(),
            part: "casing_1".into(),
            cast_volume_m3: 1e-5,
            pieces: vec![piece("top", None), piece("bottom", None)],
            source: String::new(),
        };
        // Two molds with pieces of the same names: each takes its own
        // programs' time; a piece cut in two setups takes both.
        let mut molds = vec![mold("m1"), mold("m2")];
        let n = apply_machining_times(
            &mut molds,
            &[
                ("m1_bottom".into(), 900.0),
                ("m2_top".into(), 600.0),
                ("m2_top".into(), 120.0),
                ("other".into(), 60.0),
            ],
        );
        assert_eq!(n, 2);
        assert_eq!(molds[0].pieces[1].machining_min, Some(15.0));
        assert_eq!(molds[0].pieces[0].machining_min, None);
        assert_eq!(molds[1].pieces[0].machining_min, Some(12.0));
        assert_eq!(molds[1].pieces[1].machining_min, None);
    }

    #[test]
    fn an_empty_mold_set_gives_no_figures() {
        let set = crate::molds::MoldSet {
            molds: Vec::new(),
            checks: Vec::new(),
        };
        assert!(molds_from_set(&set).is_none());
    }
}
