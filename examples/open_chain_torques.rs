//! Prints the gait model's open-chain joint torques
//! ([`modgen::gait::newton_euler::open_chain_torques`]) for states read as
//! JSON on stdin, so an independent rigid-body library can be compared
//! with them (.ci/validators/rnea_check.py runs Pinocchio's RNEA).
//!
//! stdin: `{"link": {"mass_kg", "length_m", "izz_kg_m2"}, "states":
//! [{"phi": [rad], "omega": [rad/s], "alpha": [rad/s²]}, …]}` with absolute
//! link angles; stdout: `{"torques_nm": [[N·m per joint], …]}`.

use modgen::gait::newton_euler::open_chain_torques;
use modgen::gait::LinkParams;
use serde_json::{json, Value};

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("a list of numbers")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn main() {
    let doc: Value = serde_json::from_reader(std::io::stdin()).expect("JSON on stdin");
    let l = &doc["link"];
    let link = LinkParams {
        mass_kg: l["mass_kg"].as_f64().expect("link.mass_kg"),
        length_m: l["length_m"].as_f64().expect("link.length_m"),
        izz_kg_m2: l["izz_kg_m2"].as_f64().expect("link.izz_kg_m2"),
        // Not used by the open-chain torques (the base margins only).
        com_from_rear_m: 0.5 * l["length_m"].as_f64().expect("link.length_m"),
    };
    let torques: Vec<Vec<f64>> = doc["states"]
        .as_array()
        .expect("states")
        .iter()
        .map(|s| {
            open_chain_torques(
                &link,
                &numbers(&s["phi"]),
                &numbers(&s["omega"]),
                &numbers(&s["alpha"]),
            )
        })
        .collect();
    println!("{}", json!({ "torques_nm": torques }));
}
