//! Grain shapes: spheres, spheroids (DLM/FD only), convex polyhedra and glued-convex
//! composites (non-convex grains), with their volume, principal moments of inertia
//! and bounding radius.
//!
//! Every non-spherical shape is stored in its *body frame*: the centre of mass at the
//! origin and the axes along the principal axes of inertia, so that the rigid-body
//! equations (Esteghamatian, Rahmani & Wachs 2017, eq. 17, `I dω/dt + ω × Iω = T`) hold with a diagonal `I`.
//! Hulls and mass properties come from `parry3d` (exact polyhedral integrals).

mod build;
mod error;
pub mod packing;
pub mod spheroid;

pub use build::{Part, Shape};
pub use error::{PackingError, ShapeError};
