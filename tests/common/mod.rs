//! Helpers shared by the end-to-end tests.
// Each test crate that includes this module uses only some of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the modgen binary with `args`.
pub fn modgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_modgen"))
        .args(args)
        .output()
        .expect("modgen runs")
}

/// A fresh empty folder under the target dir for one test's outputs.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every file below `dir`, sorted.
pub fn files_below(dir: &Path) -> Vec<PathBuf> {
    paths_below(dir, false)
}

/// Every file below `dir`, and with `folders` every folder too, sorted
/// (a failed run must leave neither behind).
pub fn paths_below(dir: &Path, folders: bool) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                if folders {
                    out.push(p.clone());
                }
                stack.push(p)
            } else {
                out.push(p)
            }
        }
    }
    out.sort();
    out
}

/// The reference design's mold set and every setup of its milled pieces,
/// in their machining frames (what `modgen build` programs).
pub fn reference_mold_setups() -> (
    modgen::molds::MoldSet,
    Vec<modgen::toolpath::PieceToMachine>,
) {
    modgen::toolpath::reference::reference_mold_setups().unwrap()
}

/// A tool the tests need; `.ci/setup` installs it.
pub fn require_tool(name: &str) {
    let found = Command::new("sh")
        .arg("-c")
        .arg(format!("command -v {name}"))
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(
        found,
        "{name} is not installed: run `bash .ci/setup` (the README's test command does)"
    );
}

/// Writes `text` to `dir/name` and returns the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// Runs rs274 on a program with its tool table: the canonical output, or
/// the interpreter's complaint.
pub fn rs274(program: &str, table: &str) -> Result<String, String> {
    // A directory per call: the tests run in parallel in one process.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!("modgen-rs274-{}-{n}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (ngc, tbl, out) = (
        dir.join("p.ngc"),
        dir.join("tool.tbl"),
        dir.join("canon.txt"),
    );
    std::fs::write(&ngc, program).unwrap();
    std::fs::write(&tbl, table).unwrap();
    // Run inside that directory, with HOME there too: rs274 keeps its
    // parameter file (rs274ngc.var) in the working directory and maps the
    // tool table into $HOME/.tool.mmap (LinuxCNC 2.9 tooldata_mmap.cc), both
    // of which parallel calls would otherwise share: one call's table then
    // shows in another as "Requested tool 6 not found in the tool table".
    let run = std::process::Command::new("rs274")
        .current_dir(&dir)
        .env("HOME", &dir)
        .arg("-t")
        .arg(&tbl)
        .arg("-g")
        .arg(&ngc)
        .arg(&out)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("rs274 (LinuxCNC, installed by .ci/setup) runs");
    let canon = std::fs::read_to_string(&out).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&dir);
    if run.status.success() {
        Ok(canon)
    } else {
        Err(format!(
            "{} (stdout: {} stderr: {})",
            run.status,
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        ))
    }
}
