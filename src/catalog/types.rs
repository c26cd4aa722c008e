//! Catalog entry types. Field names carry their units.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Where an entry's numbers come from.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The datasheet, vendor page or secondary source the numbers come from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// True when the whole entry is an estimate with no source.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub estimate: bool,
    /// Names of fields that the source did not give and that are estimates.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub estimated: Vec<String>,
}

/// A unit price valid from a quantity upwards.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriceBreak {
    /// Smallest order quantity for this price.
    pub qty: u32,
    /// Unit price, US dollars.
    pub usd: f64,
}

/// Servo performance at one supply voltage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoRating {
    /// Supply voltage, V.
    pub volts: f64,
    /// Stall torque, kg·cm (the unit datasheets use; 1 kg·cm = 0.0980665 N·m).
    pub stall_torque_kg_cm: f64,
    /// No-load speed, seconds per 60° of output travel.
    pub speed_s_per_60deg: f64,
    /// No-load running current, mA.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub running_current_ma: Option<f64>,
    /// Idle current, mA.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub idle_current_ma: Option<f64>,
    /// Stall current at this voltage, A (the servo's `stall_current_a`
    /// where not given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stall_current_a: Option<f64>,
}

/// A hobby servo. Body frame: length along the case's long side, width
/// across, height from the case bottom (z = 0) towards the output shaft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Servo {
    /// Catalog key (lower case, e.g. `hs55`).
    pub name: String,
    /// Maker and model.
    pub model: String,
    /// Case length × width × height without ears or shaft, mm.
    pub body_mm: [f64; 3],
    /// Mass, g.
    pub mass_g: f64,
    /// Mounting ear span end to end along the length, mm; the case length
    /// for a servo without ears that stand out ([`Servo::has_ears`]).
    pub ear_span_mm: f64,
    /// Ear thickness, mm.
    pub ear_thickness_mm: f64,
    /// Height of the ears' underside above the case bottom, mm.
    pub ear_underside_z_mm: f64,
    /// Mounting hole diameter in the ears, mm; for a servo without ears,
    /// of the screw holes in its case.
    pub mount_hole_diameter_mm: f64,
    /// Output shaft centre from the near end of the case, mm.
    pub shaft_from_near_end_mm: f64,
    /// Top of the output spline above the case bottom, mm.
    pub shaft_top_z_mm: f64,
    /// Horn radius from the shaft to the push-rod hole, mm.
    pub horn_radius_mm: f64,
    /// Output travel either side of neutral, degrees.
    pub travel_deg: f64,
    /// Performance at each rated voltage, lowest voltage first.
    pub ratings: Vec<ServoRating>,
    /// Stall current, A.
    pub stall_current_a: f64,
    /// Gear train material.
    pub gears: String,
    /// Manufacturer, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub manufacturer: Option<String>,
    /// Manufacturer's part number, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mpn: Option<String>,
    /// Supply voltage range the servo runs on, V ([`Servo::supply_range_v`]
    /// gives the hobby-servo 4.8-6.0 V where absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub supply_v: Option<[f64; 2]>,
    /// How it is commanded: `pwm` (hobby pulse) or `serial` (smart bus
    /// servo); `pwm` where absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<String>,
    /// Unit price by quantity.
    pub price_usd: Vec<PriceBreak>,
    /// Command pulse convention; `None` where no source gave it (the
    /// firmware stage then uses [`ServoPulse::RC_STANDARD`] and says so).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pulse: Option<ServoPulse>,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// The supply range assumed for a hobby servo whose entry gives none, V:
/// the 4.8 V (4-cell NiCd/NiMH) and 6.0 V (5-cell) ratings hobby servos are
/// specified at.
pub const HOBBY_SERVO_SUPPLY_V: [f64; 2] = [4.8, 6.0];
/// How a servo reads its command pulse: the output sits at neutral for
/// `neutral_us` and turns by `travel_deg` (the servo's field) for
/// `travel_us` either side; widths outside `range_us` are not accepted;
/// changes below `deadband_us` do not move the output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoPulse {
    /// Pulse width at neutral, µs.
    pub neutral_us: f64,
    /// Pulse offset from neutral that turns the output by `travel_deg`, µs.
    pub travel_us: f64,
    /// Shortest and longest accepted pulse, µs.
    pub range_us: [f64; 2],
    /// Deadband, µs.
    pub deadband_us: f64,
}

impl ServoPulse {
    /// The common hobby-RC convention (1500 µs neutral, ±400 µs for the
    /// rated travel, 1000–2000 µs accepted, 8 µs deadband), used for servos
    /// whose own pulse data no source gave.
    pub const RC_STANDARD: ServoPulse = ServoPulse {
        neutral_us: 1500.0,
        travel_us: 400.0,
        range_us: [1000.0, 2000.0],
        deadband_us: 8.0,
    };
}

/// A battery pack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Battery {
    /// Catalog key.
    pub name: String,
    /// Maker and model.
    pub model: String,
    /// Series cell count.
    pub cells: u32,
    /// Nominal voltage, V.
    pub nominal_v: f64,
    /// Capacity, mAh.
    pub capacity_mah: f64,
    /// Continuous discharge rating, C.
    pub c_rating: f64,
    /// Length × width × height, mm.
    pub body_mm: [f64; 3],
    /// Mass, g.
    pub mass_g: f64,
    /// Manufacturer, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub manufacturer: Option<String>,
    /// Manufacturer's part number, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mpn: Option<String>,
    /// Unit price by quantity.
    pub price_usd: Vec<PriceBreak>,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// A control board, populated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Board {
    /// Catalog key.
    pub name: String,
    /// Description.
    pub model: String,
    /// Length × width × height including components, mm.
    pub body_mm: [f64; 3],
    /// Mass, g.
    pub mass_g: f64,
    /// Input voltage range, V.
    pub input_v: [f64; 2],
    /// Regulated output, V.
    pub output_v: f64,
    /// Current the board itself draws from the pack (microcontroller and
    /// regulator quiescent current), mA; the power verdict adds it to each
    /// module's servos.
    pub supply_current_ma: f64,
    /// Parts on the board with their counts (bill of materials).
    pub parts: BTreeMap<String, u32>,
    /// Manufacturer, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub manufacturer: Option<String>,
    /// Manufacturer's part number, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mpn: Option<String>,
    /// Unit price of the populated board by quantity.
    pub price_usd: Vec<PriceBreak>,
    /// The microcontroller's program memory, instruction words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub program_memory_words: Option<u32>,
    /// Program words the firmware itself needs besides the gait table
    /// (pulse generation, tick timer, bus), instruction words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub firmware_code_words: Option<u32>,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// A toggle switch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Switch {
    /// Catalog key.
    pub name: String,
    /// Description.
    pub model: String,
    /// Body length × width × height, mm.
    pub body_mm: [f64; 3],
    /// How far the lever stands out of the body, mm.
    pub lever_length_mm: f64,
    /// Lever diameter, mm.
    pub lever_diameter_mm: f64,
    /// Mass, g.
    pub mass_g: f64,
    /// Manufacturer, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub manufacturer: Option<String>,
    /// Manufacturer's part number, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mpn: Option<String>,
    /// Unit price by quantity.
    pub price_usd: Vec<PriceBreak>,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// A piece of purchased hardware.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hardware {
    /// Catalog key.
    pub name: String,
    /// Description.
    pub model: String,
    /// What it is: screw, nut, ball_link, ball_stud, rod, tie.
    pub kind: String,
    /// Major (thread or rod) diameter, mm.
    pub diameter_mm: f64,
    /// Length, mm (0 where it does not apply).
    pub length_mm: f64,
    /// Mass, g.
    pub mass_g: f64,
    /// Manufacturer, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub manufacturer: Option<String>,
    /// Manufacturer's part number, where known (bill of materials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mpn: Option<String>,
    /// Unit price by quantity.
    pub price_usd: Vec<PriceBreak>,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// A material for parts or tooling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Catalog key.
    pub name: String,
    /// Trade name.
    pub model: String,
    /// `casting` (parts), `tooling` (mold blocks) or `injection` (production
    /// resins, for costing only; a design's part material must be `casting`).
    pub kind: String,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Tensile strength, MPa, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_mpa: Option<f64>,
    /// Compressive strength, MPa, where known: the structural check's
    /// bearing strength at the U-joint pins.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compressive_mpa: Option<f64>,
    /// Price, US dollars per kg.
    pub price_usd_per_kg: f64,
    /// Linear cure shrinkage of a casting material, percent, where a source
    /// gives one: the molds stage scales the cavity by `1 + s/100` unless
    /// the design sets `shrinkage_percent`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shrinkage_percent: Option<f64>,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// One electronic part of a control board (the board's `parts` map names
/// these entries), for the bill of materials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Electronic {
    /// Catalog key (the key in a board's `parts` map).
    pub name: String,
    /// Description.
    pub model: String,
    /// Manufacturer, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub manufacturer: Option<String>,
    /// Manufacturer's part number, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mpn: Option<String>,
    /// Solder joints (pins or leads) per piece, for the board's assembly time.
    pub pins: u32,
    /// Unit price by quantity; empty when no price is known ("price unknown"
    /// in every cost output, never a silent zero).
    #[serde(default)]
    pub price_usd: Vec<PriceBreak>,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// A manufacturing-cost rate (labour, machine, process time), read by the
/// cost stage by name. Every rate carries its source or is an estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rate {
    /// Rate key, e.g. `labour_usd_per_h` (the unit is in the name).
    pub name: String,
    /// The value, in `unit`; non-negative.
    pub value: f64,
    /// Unit of `value`, e.g. `USD/h`.
    pub unit: String,
    /// What the rate prices and how it is used.
    pub description: String,
    /// Trust of the number.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// The whole catalog, keyed by kind then by name (sorted, so listings and
/// outputs are deterministic).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Catalog {
    /// Servos by name.
    #[serde(default)]
    pub servos: BTreeMap<String, Servo>,
    /// Batteries by name.
    #[serde(default)]
    pub batteries: BTreeMap<String, Battery>,
    /// Control boards by name.
    #[serde(default)]
    pub boards: BTreeMap<String, Board>,
    /// Switches by name.
    #[serde(default)]
    pub switches: BTreeMap<String, Switch>,
    /// Hardware by name.
    #[serde(default)]
    pub hardware: BTreeMap<String, Hardware>,
    /// Materials by name.
    #[serde(default)]
    pub materials: BTreeMap<String, Material>,
    /// Board electronic parts by name.
    #[serde(default)]
    pub electronics: BTreeMap<String, Electronic>,
    /// Manufacturing-cost rates by name.
    #[serde(default)]
    pub rates: BTreeMap<String, Rate>,
    /// Mold cutters by name.
    #[serde(default)]
    pub cutters: BTreeMap<String, Cutter>,
    /// Machining tables by name (one per stock material).
    #[serde(default)]
    pub machining: BTreeMap<String, Machining>,
}

/// A mold cutter: an end mill, or a twist drill for the holes narrower
/// than the smallest end mill (a mold's vents and sprue).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cutter {
    /// Catalog key.
    pub name: String,
    /// What it is, as sold.
    pub model: String,
    /// `flat` (square end), `ball`, or `drill` (a twist drill: cuts only a
    /// round hole along its axis).
    pub shape: String,
    /// Cutting diameter, mm.
    pub diameter_mm: f64,
    /// Length of the cutting flutes, mm.
    pub flute_length_mm: f64,
    /// Usable length below the holder (flutes plus relieved neck), mm: the
    /// deepest cavity the cutter reaches.
    pub reach_mm: f64,
    /// Shank diameter, mm.
    pub shank_diameter_mm: f64,
    /// Number of flutes.
    pub flutes: u32,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// The allowed values of [`Cutter::shape`].
pub const CUTTER_SHAPES: &[&str] = &["flat", "ball", "drill"];

impl Cutter {
    /// Whether the cutter is an end mill (forms surfaces), not a drill.
    pub fn is_end_mill(&self) -> bool {
        self.shape != "drill"
    }
}

/// How a stock material is cut: speeds, feeds and engagements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Machining {
    /// Catalog key.
    pub name: String,
    /// The stock material (a `tooling` material's name).
    pub material: String,
    /// Spindle speed, rev/min.
    pub spindle_rpm: f64,
    /// Chip load per tooth by cutter diameter: `[diameter_mm, mm_per_tooth]`
    /// pairs, ascending; interpolated linearly, held at the ends.
    pub chip_load_mm_per_tooth: Vec<[f64; 2]>,
    /// Roughing depth per z-level as a fraction of the cutter diameter.
    pub roughing_axial_depth_fraction: f64,
    /// Roughing stepover as a fraction of the cutter diameter.
    pub roughing_radial_depth_fraction: f64,
    /// Plunge (downward) feed as a fraction of the cutting feed.
    pub plunge_fraction_of_feed: f64,
    /// Material roughing leaves on the target surface for finishing, mm.
    pub stock_to_leave_mm: f64,
    /// Largest scallop the finishing passes may leave, mm.
    pub scallop_mm: f64,
    /// Rapid traverse rate of the mill, mm/min.
    pub rapid_mm_per_min: f64,
    /// Time of one tool change, s.
    pub tool_change_s: f64,
    /// Trust of the numbers.
    #[serde(flatten)]
    pub provenance: Provenance,
}

impl Machining {
    /// Chip load per tooth for a cutter of `diameter_mm`, mm.
    pub fn chip_load_mm(&self, diameter_mm: f64) -> f64 {
        let t = &self.chip_load_mm_per_tooth;
        match t.iter().position(|p| p[0] >= diameter_mm) {
            None => t.last().map_or(0.0, |p| p[1]),
            Some(0) => t[0][1],
            Some(i) => {
                let (a, b) = (t[i - 1], t[i]);
                a[1] + (b[1] - a[1]) * (diameter_mm - a[0]) / (b[0] - a[0])
            }
        }
    }

    /// Cutting feed of `cutter`, mm/min: rpm × flutes × chip load.
    pub fn feed_mm_per_min(&self, cutter: &Cutter) -> f64 {
        self.spindle_rpm * cutter.flutes as f64 * self.chip_load_mm(cutter.diameter_mm)
    }
}

impl Servo {
    /// The rating at the highest voltage not above `volts` (or the lowest
    /// rating when all are above it).
    pub fn rating_at(&self, volts: f64) -> &ServoRating {
        self.ratings
            .iter()
            .rev()
            .find(|r| r.volts <= volts + 1e-9)
            .unwrap_or(&self.ratings[0])
    }

    /// Whether the mounting ears stand out beyond the case (a smart serial
    /// servo's ear span is its case length: it is screwed through its case).
    pub fn has_ears(&self) -> bool {
        self.ear_span_mm > self.body_mm[0] + 1e-9
    }

    /// The supply voltage range the servo runs on, V.
    pub fn supply_range_v(&self) -> [f64; 2] {
        self.supply_v.unwrap_or(HOBBY_SERVO_SUPPLY_V)
    }

    /// Stall current at a rating, A.
    pub fn stall_current_at(&self, rating: &ServoRating) -> f64 {
        rating.stall_current_a.unwrap_or(self.stall_current_a)
    }
}

/// Unit price at an order quantity: the break with the largest `qty` not
/// above it (the first break when the quantity is below all).
pub fn unit_price(breaks: &[PriceBreak], qty: u32) -> f64 {
    breaks
        .iter()
        .filter(|b| b.qty <= qty)
        .max_by_key(|b| b.qty)
        .or(breaks.first())
        .map_or(0.0, |b| b.usd)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn breaks() -> Vec<PriceBreak> {
        vec![
            PriceBreak { qty: 1, usd: 10.0 },
            PriceBreak { qty: 10, usd: 8.0 },
            PriceBreak { qty: 100, usd: 5.0 },
        ]
    }

    #[test]
    fn unit_price_takes_the_largest_break_not_above_the_quantity() {
        let b = breaks();
        assert_eq!(unit_price(&b, 1), 10.0);
        assert_eq!(unit_price(&b, 9), 10.0);
        assert_eq!(unit_price(&b, 10), 8.0);
        assert_eq!(unit_price(&b, 99), 8.0);
        assert_eq!(unit_price(&b, 1000), 5.0);
        assert_eq!(unit_price(&b[1..], 2), 8.0, "below every break: the first");
        assert_eq!(unit_price(&[], 5), 0.0);
    }

    #[test]
    fn rating_at_takes_the_highest_rating_not_above_the_voltage() {
        let cat = crate::catalog::load_builtin().unwrap();
        let hs55 = &cat.servos["hs55"];
        assert_eq!(hs55.rating_at(4.8).volts, 4.8);
        assert_eq!(hs55.rating_at(5.5).volts, 4.8);
        assert_eq!(hs55.rating_at(6.0).volts, 6.0);
        assert_eq!(hs55.rating_at(7.4).volts, 6.0);
        assert_eq!(
            hs55.rating_at(3.7).volts,
            4.8,
            "below every rating: the lowest"
        );
    }
}
