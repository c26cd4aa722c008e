//! Binary STL in millimetres.

use crate::geometry::Mesh;
use nalgebra::Point3;
use stl_io::{Normal, Triangle, Vertex};

/// The mesh as binary STL bytes (f32 coordinates, mm, unit normals computed
/// from the rounded coordinates so they agree with what a reader sees).
pub fn stl_bytes(mesh: &Mesh) -> Vec<u8> {
    let tris: Vec<Triangle> = mesh
        .triangles_points()
        .map(|ps| {
            let v = ps.map(|p| Vertex::new([p.x as f32, p.y as f32, p.z as f32]));
            let [a, b, c] =
                v.map(|q| nalgebra::Vector3::new(q[0] as f64, q[1] as f64, q[2] as f64));
            let n = (b - a).cross(&(c - a));
            let n = if n.norm() > 0.0 { n.normalize() } else { n };
            Triangle {
                normal: Normal::new([n.x as f32, n.y as f32, n.z as f32]),
                vertices: v,
            }
        })
        .collect();
    let mut out = Vec::with_capacity(84 + 50 * tris.len());
    stl_io::write_stl(&mut out, tris.iter()).expect("writing to memory cannot fail");
    out
}

/// Reads an STL back into a mesh (vertices merged by stl_io).
pub fn read_stl(bytes: &[u8]) -> std::io::Result<Mesh> {
    let indexed = stl_io::read_stl(&mut std::io::Cursor::new(bytes))?;
    let vertices = indexed
        .vertices
        .iter()
        .map(|v| Point3::new(v[0] as f64, v[1] as f64, v[2] as f64))
        .collect();
    let triangles = indexed
        .faces
        .iter()
        .map(|f| f.vertices.map(|i| i as u32))
        .collect();
    Ok(Mesh::new(vertices, triangles))
}
