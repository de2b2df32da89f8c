//! `[calibrate]`: a calibration of the meso model's stochastic drag
//! (`octograin calibrate`, Esteghamatian, Rahmani & Wachs 2017, §3) in a
//! DLM/FD case whose `[domain]` (periodic on every axis), `[mesh]`, `[flow]`
//! and `[dlmfd]` (with no particles) describe the micro runs: each
//! `[[calibrate.runs]]` entry is one periodic random array of fixed spheres of
//! `calibrate.diameter` at a solid fraction, driven by the mean pressure
//! gradient that the closure says gives the asked Reynolds number. The
//! resolved drag is compared with the closure at the filtered slip and fluid
//! fraction (`filter_width`, `kernel`), binned on `re_edges` × `eps_edges`.
//! A free run (`motion = "free"`) lets the spheres settle at density
//! `calibrate.density` instead, sampled `samples` times, every `sample_every`
//! steps after `warmup`. Checked in `calibrate_check.rs`.

use serde::{Deserialize, Serialize};

use math::Real;

/// `[calibrate]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrateSpec {
    /// The spheres' diameter d (m).
    pub diameter: Real,
    /// The spheres' density (kg/m³): free runs only.
    #[serde(default = "density")]
    pub density: Real,
    /// Free runs: flow time (s) before the first sample.
    #[serde(default)]
    pub warmup: Real,
    /// Free runs: samples per sphere.
    #[serde(default = "samples")]
    pub samples: u32,
    /// Free runs: steps between two samples.
    #[serde(default = "sample_every")]
    pub sample_every: u32,
    /// The deterministic closure the resolved drag is measured against.
    #[serde(default = "closure")]
    pub closure: String,
    /// The meso cell edge, in diameters.
    pub filter_width: Real,
    /// "bounding_cube" or "gaussian".
    #[serde(default = "kernel")]
    pub kernel: String,
    /// The Gaussian's standard deviation in diameters.
    #[serde(default = "kernel_width")]
    pub kernel_width: Real,
    /// How the Gaussian's diffusion steps: "implicit" or "explicit".
    #[serde(default = "diffusion")]
    pub diffusion: String,
    /// Implicit diffusion steps of the Gaussian.
    #[serde(default = "diffusion_steps")]
    pub diffusion_steps: u32,
    /// The smallest surface-to-surface distance of the packing, in diameters.
    #[serde(default = "gap")]
    pub gap: Real,
    /// A run is steady when the superficial velocity changed by less than this
    /// (relative) over the last hundredth of the box's viscous time L²/ν.
    #[serde(default = "steady")]
    pub steady: Real,
    /// Bin edges in the filtered particle Reynolds number.
    pub re_edges: Vec<Real>,
    /// Bin edges in the filtered fluid fraction.
    pub eps_edges: Vec<Real>,
    /// What a bin whose correlation time is not resolved gets: "bound" (the
    /// lower bound, flagged) or "refuse".
    #[serde(default = "unresolved")]
    pub unresolved_t: String,
    /// A meso case whose grains (diameter) and fluid (ν, ρ_f) the micro runs
    /// must match, relative to this file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub meso_case: Option<String>,
    pub runs: Vec<CalibrationRun>,
}

/// One `[[calibrate.runs]]` entry.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationRun {
    /// Solid fraction φ = 1 − ε of the array.
    pub solid_fraction: Real,
    /// The superficial Reynolds number ρ_f ε |w| d / μ the driving aims at.
    pub re: Real,
    /// Seed of the packing; 0: the run's position in the list, from 1.
    #[serde(default)]
    pub seed: u64,
    /// "fixed": spheres at rest; "free": spheres settling under gravity
    /// against the mean pressure gradient that carries their weight, colliding
    /// through `[dlmfd.contacts]`.
    #[serde(default = "fixed")]
    pub motion: String,
    /// A free run's gravity (m/s², along −x) when given (> 0); `re` then only
    /// sets the start's slip, and the spheres settle at the Re this gravity
    /// gives. 0: the gravity the closure says gives `re`.
    #[serde(default)]
    pub gravity: Real,
}

fn density() -> Real {
    2500.0
}
fn samples() -> u32 {
    100
}
fn sample_every() -> u32 {
    5
}
fn closure() -> String {
    "esteghamatian_2017".into()
}
fn kernel() -> String {
    "bounding_cube".into()
}
fn kernel_width() -> Real {
    1.5
}
fn diffusion() -> String {
    "explicit".into()
}
fn diffusion_steps() -> u32 {
    4
}
fn gap() -> Real {
    0.05
}
fn steady() -> Real {
    1e-4
}
fn unresolved() -> String {
    "bound".into()
}
fn fixed() -> String {
    "fixed".into()
}

/// The motions `calibrate.runs[].motion` takes.
pub const RUN_MOTIONS: [&str; 2] = ["fixed", "free"];
/// The policies `calibrate.unresolved_t` takes.
pub const UNRESOLVED_T: [&str; 2] = ["bound", "refuse"];
