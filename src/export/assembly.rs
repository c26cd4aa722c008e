//! The assembled module for viewing: parts, component envelopes, horns and
//! push-rods at the neutral pose, as one multi-shell mesh (each shell closed).

use crate::geometry::{GeometryError, Mesh};
use crate::parts::ModuleParts;

/// Every shell of the module at neutral.
pub fn module_assembly(parts: &ModuleParts) -> Result<Mesh, GeometryError> {
    let mut all = Mesh::default();
    for p in parts.parts() {
        all.append(&p.mesh);
    }
    for c in &parts.components {
        all.append(&c.envelope);
    }
    for rod in &parts.rods {
        all.append(&rod.solid()?);
    }
    for horn in &parts.horns {
        all.append(&horn.mesh);
    }
    Ok(all)
}
