//! From a case to the solvers: the one place that knows both the case file's
//! schema (`case`) and the physics' parameter structs. Each physics crate takes
//! `Params`; nothing below this floor reads a case file.
//!
//! - `mesh`: the domain and the starting tree of a case, and its refinement marks;
//! - `flow`: `[flow]` → boundaries, `FlowParams`, the initial field, the adaptation;
//! - `dlmfd`: `[flow]` + `[dlmfd]` → the particles, `DlmfdParams`, the surface mesh;
//! - `dem`: `[dem]` → the grains, their contact laws and walls;
//! - `suspension`: `[dlmfd.contacts]` → the DEM laws of colliding DLM/FD particles;
//! - `calibrate`: `[calibrate]` → the random arrays of a calibration, each the
//!   DLM/FD case it stands for, and its filter;
//! - `twel`: `[twel]` (with `[flow]`, `[dem]`) → the meso model's `MesoParams`;
//! - `check`: the checks of a case that need the solvers built, after the case
//!   reader's own; `read`: `setup::load`, `setup::parse` and `setup::from_text`
//!   read a case with both.

pub mod calibrate;
pub mod check;
pub mod dem;
pub mod dlmfd;
pub mod flow;
pub mod mesh;
pub mod read;
pub mod suspension;
pub mod twel;

pub use read::{from_text, load, parse};

#[cfg(test)]
mod tests;
