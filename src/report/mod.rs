//! The PDF design report: a summary page (design inputs, headline numbers,
//! every check with its verdict), line drawings of each part made from its
//! mesh, the BOM and cost tables, and plots (cost per module against
//! quantity on log axes, the cost breakdown, and the joint torque against
//! time with the servo's available torque when the gait has run).
//!
//! # Purpose and design
//! Written with printpdf's drawing operations only (its HTML layout and font
//! loading are off): text in the base-14 Helvetica, which every PDF reader
//! has, so the file renders on a machine with no fonts installed. The file
//! is deterministic: its dates are fixed and its /ID is a hash of its
//! content, so the same inputs give the same bytes.

mod drawing;
mod error;
mod page;
mod pages;
mod plot;
mod table;

pub use drawing::{draw_view, draw_views, standard_views, View, ViewDrawing, SHARP_DEG};
pub use error::ReportError;
pub use page::{text_width_mm, winansi};
pub use plot::{PlotAxis, PALETTE};

use crate::checks::CheckReport;
use crate::cost::CostReport;
use crate::design::ResolvedDesign;
use crate::mass::MassReport;
use crate::parts::ModuleParts;

/// Joint torque against time over one gait step, with what the servo can give.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueTrace {
    /// Step name, e.g. `step 2`.
    pub step: String,
    /// Sample times, s.
    pub t_s: Vec<f64>,
    /// Each joint's name and its torque at each sample, N·m.
    pub joints: Vec<(String, Vec<f64>)>,
    /// The servo's available torque at the joint at each sample, N·m
    /// (through the linkage, at the speed, derated), when known.
    pub available_nm: Option<Vec<f64>>,
}

/// What the gait and the loop found, when they have run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GaitFigures {
    /// Gait speed, m/s.
    pub speed_m_s: Option<f64>,
    /// The servo verdict in one line.
    pub servo_verdict: Option<String>,
    /// Torque traces per step.
    pub traces: Vec<TorqueTrace>,
}

/// Everything the report reads (plain data of the earlier stages).
#[derive(Debug, Clone, Copy)]
pub struct ReportInputs<'a> {
    /// The design.
    pub design: &'a ResolvedDesign,
    /// The parts (meshes for the drawings).
    pub parts: &'a ModuleParts,
    /// Mass properties.
    pub mass: &'a MassReport,
    /// The checks, when run.
    pub checks: Option<&'a CheckReport>,
    /// The cost, when run.
    pub cost: Option<&'a CostReport>,
    /// The gait, when run.
    pub gait: Option<&'a GaitFigures>,
}

/// The report as PDF bytes.
pub fn report_pdf(inp: &ReportInputs) -> Result<Vec<u8>, ReportError> {
    let pages = pages::all_pages(inp);
    save(pages, "modgen design report")
}

/// FNV-1a, 64 bit: a stable hash for the document id.
fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn save(pages: Vec<page::Page>, title: &str) -> Result<Vec<u8>, ReportError> {
    use printpdf::{Mm, PdfDocument, PdfPage, PdfSaveOptions};
    let mut doc = PdfDocument::new(title);
    doc.metadata.info.creator = "modgen".into();
    doc.metadata.info.producer = format!("modgen {} (printpdf)", env!("CARGO_PKG_VERSION"));
    // Dates stay at printpdf's fixed default (the Unix epoch), never the clock.
    doc.pages = pages
        .into_iter()
        .map(|p| {
            PdfPage::new(
                Mm(page::PAGE_W_MM as f32),
                Mm(page::PAGE_H_MM as f32),
                p.into_ops(),
            )
        })
        .collect();
    let opts = PdfSaveOptions::default();
    let mut warnings = Vec::new();
    let mut lo = printpdf::serialize::to_lopdf_doc(&doc, &opts, &mut warnings);
    // printpdf draws the trailer /ID from a process-wide counter; replace it
    // with a hash of the content so equal inputs give equal bytes.
    let content = serde_json::to_vec(&doc.pages).map_err(|e| ReportError::Save {
        reason: e.to_string(),
    })?;
    let id = format!(
        "{:016x}{:016x}",
        fnv1a(&content, 0xcbf2_9ce4_8422_2325),
        fnv1a(&content, 0x8422_2325_cbf2_9ce4)
    );
    lo.trailer.set(
        "ID",
        lopdf::Object::Array(vec![
            lopdf::Object::String(id.clone().into_bytes(), lopdf::StringFormat::Literal),
            lopdf::Object::String(id.into_bytes(), lopdf::StringFormat::Literal),
        ]),
    );
    lo.compress();
    let mut bytes = Vec::new();
    lo.save_to(&mut bytes).map_err(|e| ReportError::Save {
        reason: e.to_string(),
    })?;
    Ok(bytes)
}

/// The torque traces of a gait result, one per step, each driven joint by
/// its global number; `available_nm(step, joint)` gives the servo's
/// available joint torque per sample when the verdict has computed it.
pub fn gait_figures(
    result: &crate::gait::gait_run::GaitResult,
    available_nm: &dyn Fn(usize) -> Option<Vec<f64>>,
    servo_verdict: Option<String>,
) -> GaitFigures {
    let traces = result
        .steps
        .iter()
        .map(|s| {
            let r = &s.result;
            TorqueTrace {
                step: format!("step {} ({})", r.step, r.mechanism.name()),
                t_s: r.time_s.clone(),
                joints: r
                    .torque_nm
                    .iter()
                    .zip(&r.global_joints)
                    .map(|(t, j)| (format!("joint {j}"), t.clone()))
                    .collect(),
                available_nm: available_nm(r.step),
            }
        })
        .collect();
    GaitFigures {
        speed_m_s: Some(result.speed_m_s),
        servo_verdict,
        traces,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::load_builtin;
    use crate::design::{resolve, DesignInput};

    #[test]
    fn the_same_inputs_give_the_same_bytes_in_one_process_and_gait_pages_are_added() {
        let design = resolve(&DesignInput::default(), &load_builtin().unwrap()).unwrap();
        let parts = crate::parts::build_module(&design).unwrap();
        let mass = crate::mass::mass_report(&design, &parts);
        let inp = ReportInputs {
            design: &design,
            parts: &parts,
            mass: &mass,
            checks: None,
            cost: None,
            gait: None,
        };
        let a = report_pdf(&inp).unwrap();
        let b = report_pdf(&inp).unwrap();
        assert!(a.starts_with(b"%PDF-") && a == b, "two renders differ");
        let t: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.01).collect();
        let trace = |step: &str| TorqueTrace {
            step: step.into(),
            t_s: t.clone(),
            joints: vec![(
                "joint 1".into(),
                t.iter().map(|x| 0.05 * (9.0 * x).sin()).collect(),
            )],
            available_nm: Some(vec![0.06; t.len()]),
        };
        let gait = GaitFigures {
            speed_m_s: Some(0.02),
            servo_verdict: Some("margin 1.2".into()),
            traces: vec![trace("step 1"), trace("step 2"), trace("step 3")],
        };
        let without = pages::all_pages(&inp).len();
        let with = pages::all_pages(&ReportInputs {
            gait: Some(&gait),
            ..inp
        })
        .len();
        assert_eq!(with, without + 2, "two torque plots per page");
    }
}
