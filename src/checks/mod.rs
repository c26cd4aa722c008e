//! Stage: design checks. Each check turns a question a designer asks into a
//! number with a limit and a verdict.
//!
//! # Purpose and design
//! The stage reads only plain data: the [`ResolvedDesign`] and the
//! [`ModuleParts`] the parts stage produced (meshes, features, components,
//! push-rods, key dimensions). One file per check, each a small function
//! returning its [`CheckResult`]s plus the detailed data behind them:
//!
//! | file | question |
//! |---|---|
//! | [`range_of_motion`] | how far can each joint turn before two bodies touch? |
//! | [`linkage`] | what servo angle and torque ratio does each joint angle need? |
//! | [`cross_section`] | how big is the module seen from the front, and the gait envelope? |
//! | [`walls`] | are walls thick enough for the cutter, pockets clear, nothing interfering? |
//! | [`moldability`] | can each casing half leave its two-piece mold? |
//! | [`machinability`] | can a vertical cutter mill each mold half's cavity? |
//! | [`structure`] | can each casing half carry the servos' stall torque (bending, pin bearing)? |
//!
//! A failed check is a result (`pass: false`), never an error: [`run_all`]
//! fails only when a mesh cannot be turned into a collision shape or the
//! options are out of range ([`CheckError`]). Lengths are mm and angles
//! degrees inside the stage, as in the geometry; every JSON field names its
//! unit.

mod collision;
pub mod cross_section;
mod error;
pub mod linkage;
pub mod machinability;
pub mod moldability;
pub mod range_of_motion;
pub(crate) mod raycast;
pub mod structure;
pub mod walls;

pub use error::CheckError;

use crate::design::ResolvedDesign;
use crate::parts::ModuleParts;
use serde::Serialize;

/// Which side of the limit passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// The value must be at least the limit.
    AtLeast,
    /// The value must be at most the limit.
    AtMost,
}

impl Bound {
    /// The comparison sign for text output.
    pub fn symbol(self) -> &'static str {
        match self {
            Bound::AtLeast => ">=",
            Bound::AtMost => "<=",
        }
    }
}

/// One check: a number, its limit and the verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckResult {
    /// Stable name, e.g. `rom_pitch_positive`.
    pub name: String,
    /// The measured value, in `unit`.
    pub value: f64,
    /// The limit, in `unit`.
    pub limit: f64,
    /// Unit of `value` and `limit` (`deg`, `mm`, `mm2`, `cm2`, `count`).
    pub unit: &'static str,
    /// Which side of the limit passes.
    pub bound: Bound,
    /// True when the value is on the passing side of the limit.
    pub pass: bool,
    /// One line saying what was measured and, on failure, where.
    pub detail: String,
}

impl CheckResult {
    /// A result whose verdict follows from `value`, `limit` and `bound`
    /// (a NaN value fails).
    pub fn new(
        name: impl Into<String>,
        value: f64,
        limit: f64,
        unit: &'static str,
        bound: Bound,
        detail: impl Into<String>,
    ) -> Self {
        let pass = match bound {
            Bound::AtLeast => value >= limit,
            Bound::AtMost => value <= limit,
        };
        CheckResult {
            name: name.into(),
            value,
            limit,
            unit,
            bound,
            pass,
            detail: detail.into(),
        }
    }
}

/// Which checks run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum CheckScope {
    /// Every check.
    #[default]
    Full,
    /// What the gait and its verdict read, and the cheap rows: the
    /// linkages, the pitch sweeps (the usable pitch range), the cross
    /// section and the structure; no yaw or corner sweeps, walls,
    /// moldability or machinability. For screening a fixes candidate, which
    /// is checked in full if it passes the screen.
    Gait,
}

/// Options of the check stage (what is not part of the design itself).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckOptions {
    /// Which checks run (not written to the reports: a written report is
    /// always a full one).
    #[serde(skip)]
    pub scope: CheckScope,
    /// Largest allowed frontal cross-section, cm² (module and gait envelope).
    pub max_section_cm2: f64,
    /// Gait lift angle α, degrees: the pitch range must reach it and the gait
    /// envelope is l sin α plus the module height.
    pub gait_angle_deg: f64,
    /// Smallest acceptable transmission angle of a push-rod linkage,
    /// degrees. Default 20°: below it most of the rod force loads the pins
    /// instead of turning the joint (textbooks ask 40° for fast machines;
    /// a slow servo-driven joint tolerates less).
    pub min_transmission_angle_deg: f64,
    /// Coarse step of the range-of-motion sweep, degrees. 1° moves the
    /// casing tip at 65 mm by 1.1 mm, less than a 3.2 mm wall or a 3 mm
    /// pin, and the casing near a rod's lever end (radius under 25 mm) by
    /// 0.44 mm, less than the 1.6 mm rod: no contact is stepped over.
    pub rom_step_deg: f64,
    /// Bisection tolerance of the first contact, degrees.
    pub rom_tolerance_deg: f64,
    /// Largest angle the sweep looks at, degrees.
    pub rom_sweep_max_deg: f64,
    /// Cell size of the machinability height fields, mm.
    pub machining_grid_mm: f64,
    /// The mold cutters the shop has (reach and diameter for the
    /// machinability check); the built-in catalog's by default.
    pub cutters: Vec<crate::catalog::Cutter>,
    /// Safety factor the structural check asks of each casing half's
    /// material strength over its stress at servo stall. Default 3.
    pub safety_factor: f64,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            scope: CheckScope::Full,
            max_section_cm2: 50.0,
            gait_angle_deg: 45.0,
            min_transmission_angle_deg: 20.0,
            rom_step_deg: 1.0,
            rom_tolerance_deg: 0.01,
            rom_sweep_max_deg: 90.0,
            machining_grid_mm: 0.2,
            cutters: crate::catalog::load_builtin()
                .map(|c| c.cutters.into_values().collect())
                .unwrap_or_default(),
            safety_factor: 3.0,
        }
    }
}

impl CheckOptions {
    /// The longest reach below the holder among the shop's end mills, mm
    /// (0 with none): what the molds stage's reach check grants a cutter.
    /// Drills are left out: they only bore round holes along their axis.
    pub fn longest_reach_mm(&self) -> f64 {
        self.cutters
            .iter()
            .filter(|c| c.is_end_mill())
            .map(|c| c.reach_mm)
            .fold(0.0, f64::max)
    }

    /// Rejects values out of range, naming the option, its value and what is
    /// allowed.
    pub fn validate(&self) -> Result<(), CheckError> {
        let rules: [(&'static str, f64, f64, f64); 8] = [
            ("safety_factor", self.safety_factor, 0.0, 100.0),
            ("max_section_cm2", self.max_section_cm2, 0.0, 10_000.0),
            ("gait_angle_deg", self.gait_angle_deg, 0.0, 90.0),
            (
                "min_transmission_angle_deg",
                self.min_transmission_angle_deg,
                0.0,
                90.0,
            ),
            ("rom_step_deg", self.rom_step_deg, 0.0, 10.0),
            ("rom_tolerance_deg", self.rom_tolerance_deg, 0.0, 1.0),
            ("rom_sweep_max_deg", self.rom_sweep_max_deg, 0.0, 180.0),
            ("machining_grid_mm", self.machining_grid_mm, 0.01, 2.0),
        ];
        for (name, value, lo, hi) in rules {
            if !(value.is_finite() && value > lo && value <= hi) {
                return Err(CheckError::BadOption {
                    name,
                    value,
                    allowed: format!("more than {lo} and at most {hi}"),
                });
            }
        }
        Ok(())
    }
}

/// Every check's result plus the data behind them.
#[derive(Debug, Clone, Serialize)]
pub struct CheckReport {
    /// All results, in a fixed order.
    pub checks: Vec<CheckResult>,
    /// True when every check passed.
    pub all_pass: bool,
    /// The options the checks ran with.
    pub options: CheckOptions,
    /// Range of motion per axis and direction, corners, query count.
    pub range_of_motion: range_of_motion::RangeOfMotion,
    /// Push-rod linkages: curves and maps.
    pub linkages: Vec<linkage::LinkageReport>,
    /// Frontal silhouette and gait envelope.
    pub cross_section: cross_section::CrossSection,
    /// Wall thickness, clearances, interference.
    pub walls: walls::WallsReport,
    /// Undercuts and draft per casing half.
    pub moldability: Vec<moldability::MoldabilityReport>,
    /// Cutter reach per mold half.
    pub machinability: Vec<machinability::MachinabilityReport>,
    /// Bending at the weakest body station and pin bearing per casing half.
    pub structure: structure::StructureReport,
}

impl CheckReport {
    /// The results that failed.
    pub fn failed(&self) -> impl Iterator<Item = &CheckResult> {
        self.checks.iter().filter(|c| !c.pass)
    }

    /// The linkage map of a joint axis (servo angle and torque ratio as
    /// functions of the joint angle), for the gait stage.
    pub fn linkage_map(&self, axis: crate::parts::JointAxis) -> Option<&linkage::LinkageMap> {
        self.linkages
            .iter()
            .map(|l| &l.map)
            .find(|m| m.axis == axis)
    }
}

/// Runs every check on a built module.
pub fn run_all(
    design: &ResolvedDesign,
    parts: &ModuleParts,
    opts: &CheckOptions,
) -> Result<CheckReport, CheckError> {
    opts.validate()?;
    let mut checks = Vec::new();
    let linkages: Vec<linkage::LinkageReport> = parts
        .rods
        .iter()
        .map(|rod| {
            linkage::check_linkage(
                rod,
                range_of_motion::required_range_deg(design, opts, rod.axis),
                opts,
            )
        })
        .collect();
    let structure = structure::check_structure(design, parts, &linkages, opts.safety_factor);
    // The checks share nothing mutable: the range-of-motion sweep, the
    // walls and each mold half's machinability run on rayon's pool (one
    // thread per core), their results gathered in the fixed order.
    let (rom, rest) = rayon::join(
        || range_of_motion::check_range_of_motion(design, parts, opts),
        || run_static_checks(design, parts, opts),
    );
    let rom = rom?;
    let (section, walls, moldability, machinability) = rest?;
    checks.extend(rom.results.iter().cloned());
    finish(
        checks,
        linkages,
        rom,
        section,
        walls,
        moldability,
        machinability,
        structure,
        opts,
    )
}

type StaticChecks = (
    cross_section::CrossSection,
    walls::WallsReport,
    Vec<moldability::MoldabilityReport>,
    Vec<machinability::MachinabilityReport>,
);

/// The checks of the neutral pose: section, walls, moldability, cutter reach.
fn run_static_checks(
    design: &ResolvedDesign,
    parts: &ModuleParts,
    opts: &CheckOptions,
) -> Result<StaticChecks, CheckError> {
    let section = cross_section::check_cross_section(parts, opts)?;
    if opts.scope == CheckScope::Gait {
        let none = walls::WallsReport {
            walls: Vec::new(),
            clearances: Vec::new(),
            interferences: Vec::new(),
            bodies: Vec::new(),
            results: Vec::new(),
        };
        return Ok((section, none, Vec::new(), Vec::new()));
    }
    use rayon::prelude::*;
    let (walls, machinability) = rayon::join(
        || walls::check_walls(design, parts),
        || {
            [&parts.casing_1, &parts.casing_2]
                .into_par_iter()
                .map(|p| machinability::check_machinability(p, design.cutter_diameter_mm, opts))
                .collect::<Vec<_>>()
        },
    );
    let walls = walls?;
    let machinability: Vec<_> = machinability.into_iter().flatten().collect();
    let moldability: Vec<_> = [&parts.casing_1, &parts.casing_2]
        .into_iter()
        .map(moldability::check_moldability)
        .collect();
    Ok((section, walls, moldability, machinability))
}

/// Collects every result in the fixed order and builds the report.
// One argument per check stage's report, each moved into the
// CheckReport; a struct of them would be the CheckReport itself.
#[allow(clippy::too_many_arguments)]
fn finish(
    mut checks: Vec<CheckResult>,
    linkages: Vec<linkage::LinkageReport>,
    rom: range_of_motion::RangeOfMotion,
    section: cross_section::CrossSection,
    walls: walls::WallsReport,
    moldability: Vec<moldability::MoldabilityReport>,
    machinability: Vec<machinability::MachinabilityReport>,
    structure: structure::StructureReport,
    opts: &CheckOptions,
) -> Result<CheckReport, CheckError> {
    for l in &linkages {
        checks.extend(l.results.iter().cloned());
    }
    checks.extend(section.results.iter().cloned());
    checks.extend(walls.results.iter().cloned());
    checks.extend(structure.results.iter().cloned());
    for m in &moldability {
        checks.push(m.result.clone());
    }
    for m in &machinability {
        checks.push(m.result.clone());
    }
    let all_pass = checks.iter().all(|c| c.pass);
    Ok(CheckReport {
        checks,
        all_pass,
        options: opts.clone(),
        range_of_motion: rom,
        linkages,
        cross_section: section,
        walls,
        moldability,
        machinability,
        structure,
    })
}

#[cfg(test)]
pub(crate) mod test_support {
    use crate::catalog::load_builtin;
    use crate::design::{resolve, DesignInput, ResolvedDesign};
    use crate::parts::{build_module, ModuleParts};

    /// The reference design and its parts.
    pub fn reference() -> (ResolvedDesign, ModuleParts) {
        design_with(DesignInput::default())
    }

    /// A design from an input over the defaults, and its parts.
    pub fn design_with(input: DesignInput) -> (ResolvedDesign, ModuleParts) {
        let d = resolve(&input, &load_builtin().unwrap()).unwrap();
        let p = build_module(&d).unwrap();
        (d, p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn result_verdicts_follow_the_bound() {
        assert!(CheckResult::new("a", 5.0, 4.0, "mm", Bound::AtLeast, "").pass);
        assert!(!CheckResult::new("a", 3.0, 4.0, "mm", Bound::AtLeast, "").pass);
        assert!(CheckResult::new("a", 3.0, 4.0, "mm", Bound::AtMost, "").pass);
        assert!(!CheckResult::new("a", f64::NAN, 4.0, "mm", Bound::AtMost, "").pass);
    }

    #[test]
    fn bad_options_are_rejected_with_the_name() {
        let o = CheckOptions {
            max_section_cm2: -1.0,
            ..CheckOptions::default()
        };
        let e = o.validate().unwrap_err().to_string();
        assert!(e.contains("max_section_cm2") && e.contains("-1"), "{e}");
        assert!(CheckOptions::default().validate().is_ok());
    }

    #[test]
    fn reference_report_serialises_and_lists_every_check() {
        let (d, p) = test_support::reference();
        let r = run_all(&d, &p, &CheckOptions::default()).unwrap();
        let json = serde_json::to_string(&r).unwrap();
        let pitch = r.linkage_map(crate::parts::JointAxis::Pitch).unwrap();
        assert!(pitch.servo_angle_deg(10.0).unwrap() > 0.0 && pitch.ratio(10.0).unwrap() > 0.0);
        for name in [
            "rom_pitch_positive",
            "linkage_pitch_servo_travel",
            "frontal_section",
            "wall_casing_1",
            "undercuts_casing_1",
            "machinability_casing_1_top",
            "structure_bending_casing_1",
            "structure_bearing_casing_2",
        ] {
            assert!(r.checks.iter().any(|c| c.name == name), "{name} missing");
            assert!(json.contains(name));
        }
        for c in &r.checks {
            eprintln!(
                "{:40} {:>10.3} {} {:>8.3} {:5} {} | {}",
                c.name,
                c.value,
                c.bound.symbol(),
                c.limit,
                c.unit,
                c.pass,
                c.detail
            );
        }
    }
}
