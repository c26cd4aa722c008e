//! The design report PDF, checked with poppler (pdfinfo, pdftotext,
//! pdftoppm; `.ci/setup` installs poppler-utils): it opens, it holds the
//! headline numbers and the BOM rows, every page renders, the drawing pages
//! are not blank, and two builds give the same bytes.

mod common;
use common::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn build(name: &str, extra: &[&str]) -> PathBuf {
    let dir = scratch(name);
    let mut args = vec!["build", "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = modgen(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

fn run(tool: &str, args: &[&str]) -> String {
    require_tool(tool);
    let out = Command::new(tool).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{tool} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn pages(pdf: &Path) -> usize {
    let info = run("pdfinfo", &[pdf.to_str().unwrap()]);
    let line = info
        .lines()
        .find(|l| l.starts_with("Pages:"))
        .expect("pdfinfo: Pages");
    line[6..].trim().parse().unwrap()
}

/// Renders every page to greyscale PGM and returns, per page, the fraction
/// of pixels darker than the white background.
fn ink_per_page(pdf: &Path, dir: &Path) -> Vec<f64> {
    let prefix = dir.join("page");
    run(
        "pdftoppm",
        &[
            "-gray",
            "-r",
            "40",
            pdf.to_str().unwrap(),
            prefix.to_str().unwrap(),
        ],
    );
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "pgm"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|f| ink(&std::fs::read(f).unwrap()))
        .collect()
}

/// Fraction of non-white pixels of a binary PGM (P5, maxval 255).
fn ink(pgm: &[u8]) -> f64 {
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        while pgm[i].is_ascii_whitespace() {
            i += 1;
        }
        let start = i;
        while !pgm[i].is_ascii_whitespace() {
            i += 1;
        }
        fields.push(String::from_utf8_lossy(&pgm[start..i]).into_owned());
    }
    assert_eq!(fields[0], "P5");
    let (w, h): (usize, usize) = (fields[1].parse().unwrap(), fields[2].parse().unwrap());
    let data = &pgm[i + 1..i + 1 + w * h];
    data.iter().filter(|&&v| v < 200).count() as f64 / (w * h) as f64
}

#[test]
fn the_report_opens_holds_the_numbers_and_every_page_renders() {
    let dir = build("report_pdf_reference", &[]);
    let pdf = dir.join("reports/report.pdf");
    let n = pages(&pdf);
    // Summary (and checks), three drawings, BOM, cost table, cost plots.
    assert!(n >= 7, "{n} pages");
    let text = run("pdftotext", &["-layout", pdf.to_str().unwrap(), "-"]);
    let cost: Value =
        serde_json::from_slice(&std::fs::read(dir.join("reports/cost.json")).unwrap()).unwrap();
    let chosen = cost["chosen_quantity"].as_u64().unwrap();
    let q = cost["quantities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|q| q["quantity"].as_u64() == Some(chosen))
        .unwrap();
    let per_module = format!("{:.2}", q["per_module_usd"].as_f64().unwrap());
    assert!(
        text.contains(&per_module),
        "cost per module {per_module} not in the PDF"
    );
    let mass: Value =
        serde_json::from_slice(&std::fs::read(dir.join("reports/mass.json")).unwrap()).unwrap();
    let module_g = format!("{:.1} g", mass["module"]["mass_kg"].as_f64().unwrap() * 1e3);
    assert!(
        text.contains(&module_g),
        "module mass {module_g} not in the PDF"
    );
    let link_mm = format!(
        "length {:.1} mm",
        mass["link"]["length_m"].as_f64().unwrap() * 1e3
    );
    assert!(text.contains(&link_mm), "{link_mm}");
    // Every check with its verdict.
    let checks: Value =
        serde_json::from_slice(&std::fs::read(dir.join("reports/checks.json")).unwrap()).unwrap();
    for c in checks["checks"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let line = text
            .lines()
            .find(|l| l.contains(name))
            .unwrap_or_else(|| panic!("check {name}"));
        let verdict = if c["pass"].as_bool().unwrap() {
            "pass"
        } else {
            "FAIL"
        };
        assert!(line.contains(verdict), "{name}: {line}");
    }
    // The loop ran in the build: the summary says the verdict of
    // reports/gait.json, and every gait step has its torque plot with the
    // servo's available torque drawn beside it.
    let gait: Value =
        serde_json::from_slice(&std::fs::read(dir.join("reports/gait.json")).unwrap()).unwrap();
    let pass = gait["verdict"]["pass"].as_bool().unwrap();
    assert!(text.contains(if pass { "PASS" } else { "FAIL: servo" }));
    let steps = gait["steps"].as_array().unwrap().len();
    assert!(steps > 0);
    for k in 1..=steps {
        assert!(
            text.contains(&format!("step {k} (")),
            "torque plot of step {k}"
        );
    }
    assert!(
        text.matches("servo available").count() >= steps,
        "an available-torque line per step"
    );
    // The BOM rows: every line of bom.csv's MPNs and extended prices.
    let csv = std::fs::read_to_string(dir.join("reports/bom.csv")).unwrap();
    let bom: Value =
        serde_json::from_slice(&std::fs::read(dir.join("reports/bom.json")).unwrap()).unwrap();
    for l in bom["robot"].as_array().unwrap() {
        if let Some(mpn) = l["mpn"].as_str() {
            assert!(text.contains(mpn), "MPN {mpn}");
            assert!(csv.contains(mpn));
        }
        let ext = format!("{:.2}", l["extended_usd"].as_f64().unwrap());
        assert!(text.contains(&ext), "extended {ext} of {}", l["key"]);
    }
    // Every page renders; each has ink; the drawing pages (2nd to 4th after
    // the summary's pages) are real drawings, not a title on a blank page.
    let ink = ink_per_page(&pdf, &dir);
    assert_eq!(ink.len(), n);
    assert!(ink.iter().all(|&f| f > 0.001), "{ink:?}");
    let drawing_pages: Vec<usize> = (0..n)
        .filter(|&i| {
            let t = run(
                "pdftotext",
                &[
                    "-f",
                    &(i + 1).to_string(),
                    "-l",
                    &(i + 1).to_string(),
                    pdf.to_str().unwrap(),
                    "-",
                ],
            );
            t.contains("Drawing:")
        })
        .collect();
    assert_eq!(drawing_pages.len(), 3, "one drawing per part");
    for i in drawing_pages {
        assert!(
            ink[i] > 0.01,
            "drawing page {} has ink on {:.4} of it",
            i + 1,
            ink[i]
        );
    }
}

#[test]
fn two_builds_give_the_same_report_bytes() {
    let a = build("report_pdf_det_a", &[]);
    let b = build("report_pdf_det_b", &[]);
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    for f in [
        "reports/report.pdf",
        "reports/bom.csv",
        "reports/bom.json",
        "reports/cost.json",
    ] {
        assert!(read(&a, f) == read(&b, f), "{f} differs between two builds");
    }
    // A different quantity changes the report.
    let c = build("report_pdf_det_c", &["--quantity", "100"]);
    assert!(read(&a, "reports/report.pdf") != read(&c, "reports/report.pdf"));
}
