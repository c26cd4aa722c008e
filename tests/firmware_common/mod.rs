//! The checked reference build and its optimised gait, shared by the
//! firmware and URDF replay tests.
#![allow(dead_code)]

use modgen::catalog::load_builtin;
use modgen::checks::CheckOptions;
use modgen::design::{resolve, DesignInput};
use modgen::gait::{
    optimise_gait, GaitParams, GaitResult, LinkParams, OptimiseOptions, Step1Choice,
};
use modgen::parts::JointAxis;
use modgen::pipeline::{build, BuildOutput};
use std::sync::OnceLock;

/// The gait of a checked build: its computed link, N = modules + 1 links,
/// bounded by the usable pitch range; 45°, 1 s steps, μ 0.4, 21 samples.
pub fn gait_for(out: &BuildOutput) -> GaitResult {
    let link = &out.mass.link;
    let params = GaitParams {
        link: LinkParams {
            mass_kg: link.mass_kg,
            length_m: link.length_m,
            izz_kg_m2: link.izz_kg_m2,
            // The link frame sits at the rear pitch axis (issue 7's base margins).
            com_from_rear_m: link.com_m[0],
        },
        link_count: out.design.modules as usize + 1,
        gait_angle_rad: 45f64.to_radians(),
        step_time_s: 1.0,
        mu: 0.4,
        joint_range_rad: out.usable_range_deg(JointAxis::Pitch).to_radians(),
        samples: 21,
    };
    optimise_gait(&params, &[], Step1Choice::Best, &OptimiseOptions::default()).unwrap()
}

/// The checked reference build (the CLI's defaults) and its gait, once.
pub fn reference() -> &'static (BuildOutput, GaitResult) {
    static CELL: OnceLock<(BuildOutput, GaitResult)> = OnceLock::new();
    CELL.get_or_init(|| {
        let cat = load_builtin().unwrap();
        let design = resolve(&DesignInput::default(), &cat).unwrap();
        let out = build(&design)
            .unwrap()
            .checked(&CheckOptions::default())
            .unwrap();
        let gait = gait_for(&out);
        (out, gait)
    })
}
