//! # modgen
//!
//! Designs a molded snake-robot module around the components a user picks and
//! produces what is needed to build it and to judge whether it will walk.
//!
//! ## Architecture
//! One module per pipeline stage. Data flows one way: each stage takes plain
//! data produced by earlier stages and returns plain data; no stage reaches
//! into another's internals and there is no global state.
//!
//! | stage | module | takes | gives |
//! |---|---|---|---|
//! | inputs | [`catalog`], [`design`] | built-in and user TOML, flags | [`design::ResolvedDesign`] |
//! | geometry kernel | [`geometry`] | primitives, booleans | watertight [`geometry::Mesh`] solids |
//! | parts | [`parts`] | a resolved design | [`parts::ModuleParts`]: meshes, component placements, features |
//! | mass properties | [`mass`] | parts and components | [`mass::MassReport`] per part, module and gait link |
//! | checks | [`checks`] | parts, mass | numbered pass/fail checks |
//! | molds | [`molds`] | design, parts (features, pull directions) | [`molds::MoldSet`]: stage-1 and stage-2 mold pieces, cavities, checks |
//! | gait | [`gait`] | link mass, length, inertia, joint range | torques, effort, speed |
//! | verdict | [`verdict`] | gait, pitch linkage, servo, battery, board | servo-shaft margins, runtime, range, pass/fail, computed fixes |
//! | firmware | [`firmware`] | optimised gait, linkage maps, servo, board | servo command table per module, C header |
//! | toolpaths | [`toolpath`] | mold pieces, cutter catalog | RS-274 programs, times, simulated gouge and leftover |
//! | cost | [`cost`] | design, parts, catalog rates and board parts, molds and machining times when given | [`cost::CostReport`]: BOM, cost per module and robot by quantity, DFA index |
//! | report | [`report`] | design, parts, mass, checks, cost, gait when run | the PDF design report |
//! | sweeps | [`sweep`] | a design grid | every design's loop result, Pareto set, CSV, SVG |
//! | exports | [`export`] | everything above | STL, JSON, URDF, CSV, PDF, written atomically |
//!
//! [`pipeline`] runs the stages in order for `modgen build`; [`cli`] holds the
//! argument definitions and the mapping of errors to exit codes.
//!
//! ## Units
//! Millimetres inside geometry and in STL files; SI (kg, m, kg·m², N·m, s)
//! in mass properties, the gait model and every JSON field, whose names carry
//! the unit (`mass_kg`, `com_m`).
#![warn(missing_docs)]

pub mod catalog;
pub mod checks;
pub mod cli;
pub mod cost;
pub mod design;
pub mod export;
pub mod firmware;
pub mod gait;
pub mod geometry;
pub mod mass;
pub mod molds;
pub mod parts;
pub mod pipeline;
pub mod report;
pub mod sweep;
pub mod toolpath;
pub mod verdict;
