//! Mass properties: volume, mass, centre of mass and full inertia tensor of
//! each part (from its material density), each component (a uniform solid of
//! its catalog mass filling its body box), combined per module and per gait
//! link.
//!
//! # Purpose and design
//! [`RigidBody`] is the one value type: mass, centre of mass and inertia
//! about the centre of mass in the module frame's axes, all SI. Combination
//! uses the parallel-axis theorem ([`RigidBody::combine`]). Part bodies come
//! from `parry3d-f64`'s exact polyhedral integration of the watertight mesh
//! (millimetres converted to metres first).
//!
//! A gait link (shared/spec/gait-model.md) is the rigid body between two
//! consecutive pitch axes: the cross and casing half 2 of one module with
//! what it carries, plus casing half 1 of the next module (one link length
//! further along x) with what it carries.

mod hardware;
mod link;
mod rigid_body;

pub use link::{mass_report, BodyMass, LinkMass, MassReport, ModuleMass, THIN_ROD_GUESS_KG};
pub use rigid_body::RigidBody;
