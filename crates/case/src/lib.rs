//! Case files: versioned TOML input, read and checked before anything runs.
//!
//! `load` / `parse` go through four stages (syntax, version, schema, ranges); a
//! `CaseError` from any of them names the file, the line, the dotted key and what
//! would have been allowed, e.g.
//!
//! ```text
//! cases/foo.toml:12: key 'mesh.max_level' = 20 is out of range: allowed 0..=16 (and >= mesh.level) (mesh.level = 4)
//! ```
//!
//! A `Case` that `parse` returns is valid: every range in `keys::KEYS` holds, so the
//! layers below need not check their input again. Unknown keys are errors (a typo must
//! not silently fall back to a default).

mod calibrate;
pub mod calibrate_check;
mod checker;
mod dem;
mod dem_check;
mod dlmfd;
mod dlmfd_check;
mod error;
mod flow;
pub mod keys;
mod load;
pub mod memory;
mod spans;
mod spec;
mod twel;
pub mod twel_check;
mod validate;

#[cfg(test)]
mod tests;

pub use calibrate::{CalibrateSpec, CalibrationRun, RUN_MOTIONS, UNRESOLVED_T};
pub use checker::{list, real, Checker};
pub use dem::{
    ContactSpec, DemSpec, GrainShape, InsertSpec, Model, Orientation, Placement,
    RadiusDistribution, WallKind, WallSpec,
};
pub use dlmfd::{
    ContactsSpec, DlmfdSpec, MotionSpec, ParticleShape, ParticleSpec, RefineSurfaceSpec, UzawaSpec,
    WallContactSpec,
};
pub use error::CaseError;
pub use flow::{FlowAdaptSpec, FlowSpec, Initial, Side, SidesSpec, SIDE_KEYS};
pub use load::{load, load_indexed, parse, parse_indexed, Parsed, VERSION};
pub use spans::SpanIndex;
pub use spec::{
    Beta, Boundary, Case, DomainSpec, MeshSpec, OutputSpec, ParallelSpec, PoissonSpec, Problem,
    RefineSpec, Region, RunSpec,
};
pub use twel::{StochasticSpec, TwelSpec, CLOSURES, KERNELS};
pub use validate::MAX_STEPS;
