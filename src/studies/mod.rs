//! The validation studies: users of the physics like a user's own program, each
//! comparing a run with a published value or an exact solution (the references
//! with their sources are in `docs/validation.md`).
//!
//! - `flow`: Taylor–Green, Poiseuille, Couette, the uniform stream, the lid-driven
//!   cavity;
//! - `dem`: restitution, the Chung & Ooi tests, energy, the incline, the pours;
//! - `dlmfd`: the fixed spheres and their drag curve, the spheroid, the oscillating
//!   sphere, ten Cate's settling sphere, the settling cube, the cubic arrays;
//! - `twel`: the meso model's settling sphere on three grids.
//!
//! What they report is in `report` (one figure type for the fluid's and the
//! particles' studies, one check type for the contacts'); where a result comes
//! from (commit, solver code) in `provenance`.

pub mod calibrate;
pub mod dem;
pub mod dlmfd;
pub mod flow;
pub mod provenance;
pub mod report;
pub mod twel;
