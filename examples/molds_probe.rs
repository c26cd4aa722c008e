use modgen::catalog::load_builtin;
use modgen::design::{resolve, DesignInput};
use modgen::geometry::check_solid;
use modgen::molds::{build_molds, MoldOptions};
use modgen::parts::build_module;
fn main() {
    let d = resolve(&DesignInput::default(), &load_builtin().unwrap()).unwrap();
    let p = build_module(&d).unwrap();
    let t = std::time::Instant::now();
    let set = build_molds(&d, &p, &MoldOptions::default()).unwrap();
    println!("built in {:?}", t.elapsed());
    for m in &set.molds {
        let sum: f64 = m.pieces.iter().map(|p| p.volume_m3).sum();
        println!(
            "{}: block {:.3e} pieces {:.3e} cavity {:.3e} part {:.3e} diff {:.3e}",
            m.name,
            m.block_volume_m3,
            sum,
            m.casting_volume_m3,
            m.part_volume_m3,
            m.block_volume_m3 - sum - m.casting_volume_m3 - m.insert_volume_m3
        );
        println!("  sprue {:?}", m.sprue);
        for v in &m.vents {
            println!("  vent {:?}", v);
        }
        for pc in &m.pieces {
            let ok = check_solid(&pc.file_stem, &pc.mesh)
                .map(|_| "ok".to_string())
                .unwrap_or_else(|e| e.to_string());
            println!(
                "  {} {:?} tris {} vol {:.3e} pull {:?} side {:?} flag {:?} {}",
                pc.name,
                pc.kind,
                pc.mesh.triangles.len(),
                pc.volume_m3,
                pc.pull_direction,
                pc.machining_side.as_ref().map(|s| s.face.clone()),
                pc.machining_flag,
                ok
            );
            let _ = std::fs::create_dir_all("/tmp/molds");
            std::fs::write(
                format!("/tmp/molds/{}.stl", pc.file_stem),
                modgen::export::stl_bytes(&pc.mesh),
            )
            .unwrap();
        }
        std::fs::write(
            format!("/tmp/molds/{}_cavity.stl", m.name),
            modgen::export::stl_bytes(&m.cavity),
        )
        .unwrap();
        for op in &m.post_operations {
            println!("  post {:?}", op);
        }
    }
}
