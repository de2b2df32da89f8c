//! Incompressible Navier–Stokes on the adaptive tree: boundary conditions
//! (`boundary`), the shared discrete operators (`operators`), the fluid's state
//! (`solver`), its start (`start`) and the projection time step as named stages
//! (`step`). The particle-resolved and meso models plug into the step's hooks
//! (`hooks`); the volume-averaged form is the field ε (`voidage`) set on a flow
//! (`meso`).

pub mod adapt;
pub mod boundary;
pub mod checkpoint;
pub mod error;
pub mod hooks;
pub mod initial;
pub mod meso;
pub mod operators;
mod rows;
pub mod solver;
pub mod start;
pub mod step;
pub mod voidage;

pub use adapt::{AdaptParams, AdaptStats};
pub use boundary::{Boundaries, BoundaryError, Wall};
pub use error::FlowError;
pub use hooks::{HookState, Hooks, NoHooks};
pub use operators::FlowMesh;
pub use solver::{Flow, FlowParams, StepStats};
pub use voidage::{Voidage, VoidageError};
