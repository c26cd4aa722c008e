//! The cutter as the toolpath stage sees it: shape, radius, reach and the
//! feeds the machining table gives it.

use crate::catalog::{Cutter, Machining};
use serde::Serialize;

/// End shape of a cutter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CutterShape {
    /// Square end: a flat disc at the tip.
    Flat,
    /// Ball end: a hemisphere of the cutter radius at the tip.
    Ball,
    /// A twist drill's 118° point: a cone at the tip (it only moves along
    /// its axis, see [`super::drilling`]).
    Drill,
}

/// Rise of a 118° drill point per mm from its axis: cot 59°.
pub const DRILL_POINT_RISE: f64 = 0.600_9;

/// A cutter with its cutting data, numbered as in the program's tool table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tool {
    /// Tool number (T word and tool-table line).
    pub number: u32,
    /// Catalog name.
    pub name: String,
    /// End shape.
    pub shape: CutterShape,
    /// Cutting radius, mm.
    pub radius_mm: f64,
    /// Usable length below the holder, mm.
    pub reach_mm: f64,
    /// Spindle speed, rev/min.
    pub spindle_rpm: f64,
    /// Cutting feed, mm/min.
    pub feed_mm_per_min: f64,
    /// Downward feed, mm/min.
    pub plunge_mm_per_min: f64,
}

impl Tool {
    /// The tool for catalog cutter `c` cut with table `m`.
    pub fn from_catalog(number: u32, c: &Cutter, m: &Machining) -> Tool {
        let feed = m.feed_mm_per_min(c);
        Tool {
            number,
            name: c.name.clone(),
            shape: match c.shape.as_str() {
                "ball" => CutterShape::Ball,
                "drill" => CutterShape::Drill,
                _ => CutterShape::Flat,
            },
            radius_mm: 0.5 * c.diameter_mm,
            reach_mm: c.reach_mm,
            spindle_rpm: m.spindle_rpm,
            feed_mm_per_min: feed,
            plunge_mm_per_min: feed * m.plunge_fraction_of_feed,
        }
    }

    /// Height of the cutter's profile above its tip at distance `d` from
    /// its axis (d ≤ radius), mm: 0 for a flat end, R − √(R² − d²) for a ball,
    /// d cot 59° for a drill's point.
    pub fn profile_mm(&self, d: f64) -> f64 {
        match self.shape {
            CutterShape::Flat => 0.0,
            CutterShape::Drill => DRILL_POINT_RISE * d,
            CutterShape::Ball => {
                let r = self.radius_mm;
                r - (r * r - d * d).max(0.0).sqrt()
            }
        }
    }
}
