//! Range of motion for every catalog servo (issue 9): every servo in the
//! built-in catalog that resolves into a module (fits the width limit), of
//! every class (micro, mini and standard PWM servos, serial-bus servos),
//! must pass the range-of-motion sweeps (both axes both ways, the four
//! corners), the linkage rows (servo travel, transmission angle, toggle
//! points) and the wall and clearance rows, not only the reference hs55.
//!
//! A short servo used to stand on the pocket floor with its horn low, so
//! the pitch rod sloped down from the horn and met casing 2's upper lug when
//! the joint pitched down (hs40 at 27 deg, es08ma2 at 43 deg, against 45);
//! and a narrow one left a web under a wall between its pocket and the rod
//! notch (hs40, 0.46 mm). The pitch servo now hangs as high as its rod
//! needs (`parts::layout`), the horn never above the casing top.
//!
//! A tall servo (mg92b's 31.5 mm case, the standard and serial servos) used
//! to hold its horn high above the lever ball: the pitch rod ran steeply
//! down (transmission angle 14-19 deg at +45 deg, the servo past its travel
//! at -45, the rod through the case's near end), the tall bodies' top edges
//! met when the joint pitched up, the horns' square ends swept out of their
//! recesses, and a serial servo's ±60 deg horn sweep notched casing 2's
//! pitch bracket to 3.07 mm. The lever ball now rises on its bracket until
//! the linkage works, casing 1 starts clear of the bodies' edges, the horn
//! ends are round, the rod notch follows the horn as far as the sized
//! range turns it, and a horn recess that would end inside the wall to the
//! next pocket runs through it.
use modgen::catalog::load_builtin;
use modgen::checks::{linkage, range_of_motion, walls, CheckOptions, CheckResult};
use modgen::design::{resolve, DesignInput};
use modgen::parts::{build_module, JointAxis};

/// Servos this layout does not yet serve, with the rows they fail
/// (asserted: when the layout learns them, this list must shrink). The
/// XL430's 46.5 mm case puts its yaw servo's near end in the yaw rod's
/// path at neutral (the yaw lever stays on the pitch axis, low, while the
/// horn stands high).
const KNOWN_LAYOUT_LIMITS: &[(&str, &[&str])] = &[("xl430-w250", &["interference_neutral"])];

/// Fewest servos the test must cover for its verdict to mean anything.
const MIN_SERVOS: usize = 5;

/// The failing range-of-motion, linkage and wall rows of one servo's
/// module (its default pairing), each as one line naming the servo.
fn failing_rows(servo: &str) -> Vec<String> {
    let cat = load_builtin().unwrap();
    let input = DesignInput {
        servo: Some(servo.to_string()),
        ..Default::default()
    };
    let d = resolve(&input, &cat).unwrap();
    let parts = build_module(&d).unwrap();
    let opts = CheckOptions::default();
    let rom = range_of_motion::check_range_of_motion(&d, &parts, &opts).unwrap();
    let mut rows: Vec<CheckResult> = rom.results;
    assert_eq!(rows.len(), 8, "{servo}: 4 axis sweeps and 4 corners");
    for rod in &parts.rods {
        let required = range_of_motion::required_range_deg(&d, &opts, rod.axis);
        rows.extend(linkage::check_linkage(rod, required, &opts).results);
    }
    rows.extend(walls::check_walls(&d, &parts).unwrap().results);
    let mut out: Vec<String> = rows
        .iter()
        .filter(|r| !r.pass)
        .map(|r| {
            format!(
                "{servo}: {} = {:.3} {} (limit {:.3}): {}",
                r.name, r.value, r.unit, r.limit, r.detail
            )
        })
        .collect();
    // The pitch horn turns just under the casing top, not proud of it.
    let top = parts.casing_1.mesh.aabb().unwrap().max.z;
    for h in parts.horns.iter().filter(|h| h.axis == JointAxis::Pitch) {
        let horn_top = h.mesh.aabb().unwrap().max.z;
        if horn_top > top {
            out.push(format!(
                "{servo}: pitch horn top {horn_top:.2} mm above casing_1's top {top:.2} mm"
            ));
        }
    }
    out
}

#[test]
fn every_servo_that_fits_passes_range_of_motion_linkage_and_walls() {
    let cat = load_builtin().unwrap();
    let fitting: Vec<String> = cat
        .servos
        .values()
        .map(|s| &s.name)
        .filter(|s| KNOWN_LAYOUT_LIMITS.iter().all(|(k, _)| k != s))
        .filter(|s| {
            let input = DesignInput {
                servo: Some(s.to_string()),
                ..Default::default()
            };
            resolve(&input, &cat).is_ok()
        })
        .cloned()
        .collect();
    eprintln!(
        "covering {} of {} catalog servos: {}",
        fitting.len(),
        cat.servos.len(),
        fitting.join(", ")
    );
    assert!(
        fitting.len() >= MIN_SERVOS,
        "only {} catalog servos resolve into a module ({}), at least {MIN_SERVOS} expected",
        fitting.len(),
        fitting.join(", ")
    );
    // Two threads: the sweeps dominate and the machine has two cores.
    let failures: Vec<String> = std::thread::scope(|s| {
        let halves: Vec<_> = fitting
            .chunks(fitting.len().div_ceil(2))
            .map(|chunk| {
                s.spawn(move || {
                    chunk
                        .iter()
                        .flat_map(|n| failing_rows(n))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        halves.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_known_layout_limits_fail_exactly_their_rows() {
    for (servo, rows) in KNOWN_LAYOUT_LIMITS {
        let failing: Vec<String> = failing_rows(servo)
            .iter()
            .map(|r| r.split(" = ").next().unwrap().to_string())
            .collect();
        let expected: Vec<String> = rows.iter().map(|r| format!("{servo}: {r}")).collect();
        assert_eq!(failing, expected);
    }
}
